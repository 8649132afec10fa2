"""The workflow's declared data flow is the real one.

On a built results directory (the .test configuration with the committed URANS reference and a
second polar set), changing one config key plans exactly the jobs that read it and the jobs
downstream of their outputs; a changed polar file reruns its own set only; a run killed with
SIGKILL resumes and ends with the outputs of an uninterrupted run; a second run at once is
refused with a message.

The expected job sets below are the specification, written from what each job computes (which
figure draws which table, which table reads which key), not from the workflow's declarations.
"""

from __future__ import annotations

import copy
import fcntl
import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
from dag_probe import (
    CHANGES,
    POLAR_SET,
    SECOND_SET,
    SHIPPED_POLAR,
    SNAKEMAKE,
    base_config,
    build,
    planned,
    plans,
    write_config,
)
from project_copy import DERIVED_CACHE, ROOT, environment, project_copy

PS = POLAR_SET
RUNNER = "workflow/run_workflow.sh"  # of the project the test runs in


def predictions(*tables, ps=PS):
    return {f"predictions[ps={ps}, table={t}]" for t in tables}


def figures(*figs, ps=PS):
    return {f"figure[ps={ps}, fig={f}]" for f in figs}


TABLES = ("plunge", "pitch", "added_mass", "separation")
FIT_FIGURES = ("fig4", "fig5a", "fig5b", "fig6", "fig7", "fig8", "fig9a")  # all but LESP's
# the figures drawn from each prediction table
DRAWN_FROM = {
    "plunge": ("fig5a", "fig5b", "fig9a"),  # 5(a): the bands of C_L,s and k_S
    "pitch": ("fig6",),
    "added_mass": ("fig8",),
}
DRAWN_FROM["separation"] = ("fig7",)


def downstream_of_tables(*tables, ps=PS):
    figs = [f for t in tables for f in DRAWN_FROM[t]]
    return predictions(*tables, ps=ps) | figures(*figs, ps=ps)


def downstream_of_fit(ps=PS):
    return {f"fit[ps={ps}]"} | predictions(*TABLES, ps=ps) | figures(*FIT_FIGURES, ps=ps)


# with both static branches' polars committed, the validation on each branch reads the same
# configuration as the URANS validation (but not its uncertainty bands) and the same formulas
BRANCH_POLARS = Path(__file__).resolve().parents[1] / "cfd_cases/reference/coarse/branches"
BRANCHES_COMMITTED = all((BRANCH_POLARS / f"polar_{d}.csv").exists() for d in ("up", "down"))
VALIDATION = {"plunge_validation"} | ({"branch_validation"} if BRANCHES_COMMITTED else set())
# the regime sweep's committed case (.test/config: cfd.regime): its validation reads the ROM's
# constants, its figures draw its tables
REGIME = {"regime_validation", "regime_figures"}
# the ranking per mesh (config/config.yaml: cfd.mesh_references, the committed coarse and
# medium references) reads the ROM's constants, the derived formulas and the summaries
MESHES = {"mesh_validation"}
ROM = downstream_of_tables(*TABLES) | VALIDATION | REGIME | MESHES
GRID = downstream_of_tables("plunge", "pitch", "added_mass")  # Fig. 7 spans the polar's range
LESP_KINEMATICS = {f"lesp[ps={PS}]", f"figure[ps={PS}, fig=fig12]"}
NOTHING: set[str] = set()

EXPECTED = {
    # a file polar is read, not computed: the grid and settings of a polar tool are not used
    f"polar_sets.{PS}.airfoil": {f"polar[ps={PS}]"} | downstream_of_fit(),
    f"polar_sets.{PS}.reynolds": {f"polar[ps={PS}]"} | downstream_of_fit(),
    f"polar_sets.{PS}.mach": NOTHING,
    f"polar_sets.{PS}.n_crit": NOTHING,
    f"polar_sets.{PS}.alpha_deg": NOTHING,
    f"polar_sets.{PS}.fit_range_deg": downstream_of_fit(),
    f"polar_sets.{PS}.smoothing": downstream_of_fit(),
    f"polar_sets.{PS}.cd_friction": downstream_of_fit(),
    f"polar_sets.{PS}.fit": downstream_of_fit(),
    f"polar_sets.{PS}.alpha_grid": GRID,
    "kinematics.k": downstream_of_tables("plunge", "separation") | LESP_KINEMATICS,
    "kinematics.a_eff_deg": downstream_of_tables("plunge", "separation") | LESP_KINEMATICS,
    "kinematics.pitch_amplitude_deg": downstream_of_tables("pitch", "added_mass"),
    "kinematics.pitch_k": downstream_of_tables("pitch"),
    "kinematics.pitch_axes_a": downstream_of_tables("pitch"),
    "kinematics.added_mass_k": downstream_of_tables("added_mass"),
    "kinematics.phase_deg": NOTHING,  # combined motions only; no figure of the workflow
    **{f"rom.{k}": ROM for k in ("k_hf", "lift_dynamics", "hinge_a", "k_alphadot")},
    **{f"rom.{k}": ROM for k in ("mu_v", "tau_v_hat", "tau1_hat", "tau2_hat", "stall_model")},
    # the second set has an alpha_grid range of its own, but not a step
    "alpha_grid.start_deg": GRID | VALIDATION,
    "alpha_grid.stop_deg": GRID | VALIDATION,
    "alpha_grid.step_deg": GRID
    | downstream_of_tables("plunge", "pitch", "added_mass", ps=SECOND_SET)
    | VALIDATION,
    "lesp.critical": figures("fig12") | figures("fig12", ps=SECOND_SET) | VALIDATION,
    "lesp.alpha_star_deg": LESP_KINEMATICS
    | {f"lesp[ps={SECOND_SET}]", f"figure[ps={SECOND_SET}, fig=fig12]"},
    **{
        f"uncertainty.{k}": downstream_of_tables("plunge")
        | downstream_of_tables("plunge", ps=SECOND_SET)
        | {"plunge_validation"}
        for k in ("bootstrap", "level", "seed")
    },
    "verification.quick": {"verification", "verification_figure"},
    # the URANS kinematics of the theory curve; the campaign's keys while it is off: nothing
    "cfd.convergence": {"report_page"},  # dropping the study: the page loses its table
    "cfd.regime": {"report_page"},  # dropping the sweep: the page loses its tables, figures
    "cfd.mesh_references.medium": MESHES,  # the medium left out: the ranking per mesh again
    "cfd.k": VALIDATION,
    "cfd.a_eff_deg": VALIDATION,
    **{
        f"cfd.{k}": NOTHING
        for k in (
            "airfoil",
            "reynolds",
            "iterations",
            "urans_time",
            "urans_dt",
            "urans_mean_uncertainty",
            "urans_max_time",
            "urans_from_deg",
            "steps_per_cycle",
            "cycles",
            "max_cycles",
            "plunge_outer_correctors",
            "plunge_stationary_tolerance",
            "processes",
            "branches.up_from_deg",  # the campaign's; the committed branches do not read it
        )
    },
}
# keys of the whole configuration that every kinematic or ROM change reaches in both sets
for key in [k for k in EXPECTED if k.startswith(("kinematics.", "rom."))]:
    EXPECTED[key] = EXPECTED[key] | {
        j.replace(f"ps={PS}", f"ps={SECOND_SET}") for j in EXPECTED[key] if f"ps={PS}" in j
    }


# the front page shows every figure and table and the derived formulas: it is redone when any
# of the jobs that make them is
PAGE_SOURCES = ("derive", "figure[", "verification", "plunge_validation", "mesh_sensitivity")
PAGE_SOURCES += ("plunge_convergence", "branch_validation", "static_hysteresis_figure")
PAGE_SOURCES += ("regime_validation", "regime_figures", "mesh_validation")


def with_front_page(jobs: set[str]) -> set[str]:
    return jobs | {"report_page"} if any(j.startswith(PAGE_SOURCES) for j in jobs) else jobs


EXPECTED = {key: with_front_page(jobs) for key, jobs in EXPECTED.items()}


def test_every_probed_key_has_an_expectation():
    assert set(EXPECTED) == set(CHANGES)


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """A copy of the project: the tests below edit its code and its study manifest and run
    its workflow, out of sight of the tests running in the checkout."""
    return project_copy(tmp_path_factory.mktemp("dag") / "project")


@pytest.fixture(scope="module")
def built(project, tmp_path_factory):
    """A built .test workflow with a second polar set on a copy of a shipped polar file."""
    tmp = tmp_path_factory.mktemp("dag")
    # the derivation cache of the .test run that `make test` does first, if there is one: it is
    # keyed by the engine's source, so a stale entry is never read; a cold derivation is that
    # run's (this fixture is about the data flow, not about deriving again)
    if DERIVED_CACHE.is_dir():
        shutil.copytree(DERIVED_CACHE, tmp / "results/derived/cache")
    polar = tmp / SHIPPED_POLAR.name
    shutil.copy2(SHIPPED_POLAR, polar)
    cfg = base_config(tmp / "results", polar)
    path = write_config(cfg, tmp / "base.yaml")
    proc = build(path, project=project)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert planned(path, project) == set(), "a built workflow plans nothing"
    return {"tmp": tmp, "config": cfg, "path": path, "polar": polar, "project": project}


@pytest.fixture(scope="module")
def key_plans(built):
    return plans(built["config"], built["tmp"], CHANGES, project=built["project"])


@pytest.mark.parametrize("key", sorted(CHANGES))
def test_a_config_change_plans_exactly_the_jobs_that_read_it(key_plans, key):
    got, want = key_plans[key], EXPECTED[key]
    extra, missing = sorted(got - want), sorted(want - got)
    assert got == want, f"{key}: planned, not expected {extra}; expected, not planned {missing}"


def test_a_new_polar_set_reruns_nothing_of_the_others(built, tmp_path):
    cfg = copy.deepcopy(built["config"])
    cfg["polar_sets"]["third"] = dict(cfg["polar_sets"][SECOND_SET])
    cfg["active_polar_sets"] = [*cfg["active_polar_sets"], "third"]
    jobs = planned(write_config(cfg, tmp_path / "third.yaml"), built["project"])
    assert "report_page" in jobs  # the front page gains the set's figures
    others = jobs - {"report_page"}
    assert others and all("ps=third" in j for j in others), sorted(jobs)


def edited(path: Path, planned_after):
    """What ``planned_after()`` gives with ``path`` edited (a line appended: Snakemake looks at
    the content, a touched file with its recorded checksum reruns nothing), then restored."""
    original, stat = path.read_bytes(), path.stat()
    try:
        path.write_bytes(original + b"\n# edited by tests/test_dag.py\n")
        return planned_after()
    finally:
        path.write_bytes(original)
        os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))


def test_a_changed_polar_file_reruns_its_own_set_only(built):
    jobs = edited(built["polar"], lambda: planned(built["path"], built["project"]))
    assert jobs == with_front_page({f"polar[ps={SECOND_SET}]"} | downstream_of_fit(SECOND_SET))


def test_a_touched_polar_file_reruns_nothing(built):
    polar, stat = built["polar"], built["polar"].stat()
    try:
        os.utime(polar, (stat.st_atime, time.time() + 5))
        assert planned(built["path"], built["project"]) == set()
    finally:
        os.utime(polar, ns=(stat.st_atime_ns, stat.st_mtime_ns))


def test_a_plot_change_reruns_figures_only(built):
    """Code is an input narrowly: the plotting module feeds the figure jobs, no computation
    (the URANS validation draws its figures in the job that makes its tables)."""
    project = built["project"]
    jobs = edited(project / "rom/plots/common.py", lambda: planned(built["path"], project))
    every_figure = figures(*FIT_FIGURES, "fig12") | figures(*FIT_FIGURES, "fig12", ps=SECOND_SET)
    assert jobs == every_figure | {
        "verification_figure",
        "mesh_sensitivity_figure",
        "plunge_validation",
        "regime_figures",
        "mesh_validation",  # draws its figure in the job that makes its tables, as the above
        "report_page",
    } | ({"static_hysteresis_figure"} if BRANCHES_COMMITTED else set())


def test_a_changed_convergence_study_reruns_its_table_only(built):
    manifest = built["project"] / "cfd_cases/reference/convergence/cases.json"
    original, stat = manifest.read_bytes(), manifest.stat()
    try:  # a valid change (the workflow reads the manifest when it parses)
        manifest.write_text(json.dumps({**json.loads(original), "note": "edited by test_dag"}))
        assert planned(built["path"], built["project"]) == {"plunge_convergence", "report_page"}
    finally:
        manifest.write_bytes(original)
        os.utime(manifest, ns=(stat.st_atime_ns, stat.st_mtime_ns))


CSV_AND_PROVENANCE = (".csv", "_provenance.json")


def test_committed_branch_polars_add_their_two_jobs_which_run(built):
    """Both branches' polars committed beside the reference add the hysteresis figure
    and the validation on each branch (and the front page, which shows them), and these run;
    taken away again (or the committed ones put back), the workflow is as it was."""
    import pandas as pd

    from rom.polars.urans import write_branch_polar
    from rom.records import StaticResult

    project, results = built["project"], Path(built["config"]["results_dir"])
    validation = results / "cfd_reference/coarse"
    reference = project / "cfd_cases/reference/coarse"
    campaign = [StaticResult.from_json(p) for p in sorted(reference.glob("static/a*.json"))]
    up = [StaticResult.from_json(p) for p in sorted(reference.glob("branches/up/a*.json"))]
    assert up, "the committed upward branch has angles"  # the first ones, as they finish
    # made up for this test where the branches have not run: the campaign's angles, to 25°
    # (a polar must span the plunging cases' α* ± A_eff)
    top = max(s["alpha_deg"] for s in up)
    up += [s for s in campaign if top < s["alpha_deg"] <= 25 and s["alpha_deg"] % 1 == 0]
    down = [s for s in campaign if 14 <= s["alpha_deg"] < 25 and s["alpha_deg"] % 1 == 0]
    down = down[::-1]
    start = next(s for s in campaign if s["alpha_deg"] == 25)
    branches = reference / "branches"
    files = [branches / f"polar_{d}{end}" for d in ("up", "down") for end in CSV_AND_PROVENANCE]
    kept = {f: (f.read_bytes(), f.stat()) for f in files if f.exists()}  # once committed
    try:
        for name, branch, first in (("up", up, None), ("down", down, start)):
            polar, prov = (branches / f"polar_{name}{end}" for end in CSV_AND_PROVENANCE)
            write_branch_polar(polar, prov, campaign, branch, name, first)
        jobs = planned(built["path"], project)
        assert jobs == {"static_hysteresis_figure", "branch_validation", "report_page"}
        proc = build(built["path"], project=project)
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
        table = pd.read_csv(validation / "branches/branch_validation.csv")
        assert set(table["polar"]) == {"campaign", "up", "down"}
        assert (validation / "figures/static_hysteresis.png").stat().st_size > 0
        page = (results / "report/index.html").read_text()
        assert "id='urans-static_hysteresis'" in page and "id='branch_validation'" in page
    finally:
        # the two jobs' outputs too: the tests after this one compare the built outputs
        shutil.rmtree(validation / "branches", ignore_errors=True)
        for f in [*files, validation / "figures/static_hysteresis.png"]:
            f.unlink(missing_ok=True)
            if f in kept:
                f.write_bytes(kept[f][0])
                os.utime(f, ns=(kept[f][1].st_atime_ns, kept[f][1].st_mtime_ns))
    proc = build(built["path"], project=project)  # the front page as it was
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert planned(built["path"], project) == set()


def test_an_engine_change_reruns_the_derivation_and_what_uses_its_formulas(built):
    project = built["project"]
    jobs = edited(project / "rom/engine/lie.py", lambda: planned(built["path"], project))
    uses_formulas = {"derive", "verification", "verification_figure"}
    uses_formulas |= VALIDATION | REGIME | MESHES
    for ps in (PS, SECOND_SET):
        uses_formulas |= downstream_of_tables(*TABLES, ps=ps)
    # not the polars, fits, LESP or Figs 4, 5(a), 12; the front page shows the formulas
    assert jobs == uses_formulas | {"report_page"}


def test_an_edit_of_the_result_records_reruns_what_reads_a_summary(built):
    """With the campaign off, the jobs that read the committed URANS summaries (the validation,
    the regime sweep's scores, the ranking per mesh, the convergence table) rerun, and nothing
    that fits a polar file or derives a formula."""
    project = built["project"]
    jobs = edited(project / "rom/records.py", lambda: planned(built["path"], project))
    # and what draws their tables (the regime figures), as after any change of those tables
    assert jobs == VALIDATION | REGIME | MESHES | {"plunge_convergence", "report_page"}
    assert not any(j.startswith(("polar[", "fit[", "derive", "predictions[")) for j in jobs)


def test_an_edit_of_the_mesh_reruns_no_job_while_the_campaign_is_off(built):
    project = built["project"]
    assert edited(project / "cfd_cases/mesh.py", lambda: planned(built["path"], project)) == set()


def _code_inputs_by_rule(*configs: Path) -> dict[str, set[str]]:
    """Each rule's declared inputs among the project's code, read from Snakemake's file graph
    (which lists every job's inputs whether or not its outputs exist)."""
    proc = subprocess.run(
        [SNAKEMAKE, "--filegraph", "--configfiles", *map(str, configs)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=environment(ROOT),
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    rules: dict[str, set[str]] = {}
    for label in re.findall(r"^\d+ \[ shape=none.*?label=<(.*?)>\]", proc.stdout, re.S | re.M):
        rule = re.search(r'<font point-size="18">(.*?)</font>', label).group(1)
        inputs = label.split("output</font>")[0]
        files = re.findall(r'<font face="monospace">(.*?)</font>', inputs)
        rules.setdefault(rule, set()).update(f for f in files if f.endswith(".py"))
    return rules


def test_cfd_cases_is_a_code_input_of_the_cfd_jobs_only(tmp_path):
    """With the campaign on (the .test tiny campaign), an edit of ``cfd_cases/mesh.py`` reruns
    the jobs that run OpenFOAM cases, and those alone take it as input (what reads their
    summaries reruns because the summaries change, not because of the edit); the result
    records are an input of every job that reads a summary."""
    cfg = tmp_path / "results.yaml"
    cfg.write_text(f"results_dir: {tmp_path / 'results'}\n")
    configs = (ROOT / ".test/config/config.yaml", ROOT / ".test/config/cfd.yaml", cfg)
    rules = _code_inputs_by_rule(*configs)
    runs_cases = {"cfd_static", "cfd_plunge", "cfd_regime_plunge", "cfd_branch"}
    assert {r for r, files in rules.items() if "cfd_cases/mesh.py" in files} == runs_cases
    reads = {r for r, files in rules.items() if "rom/records.py" in files}
    summaries = {"cfd_polar", "cfd_mesh_study", "plunge_validation", "branch_validation"}
    summaries |= {"regime_validation", "plunge_convergence", "mesh_validation"}
    assert reads == runs_cases | summaries
    assert not rules["fit"] & {"rom/records.py", "cfd_cases/mesh.py"}


# the outputs that measure the machine (CPU times per model and case), which no rerun reproduces
MEASUREMENTS = {"model_cost.csv"}


def _outputs(results: Path) -> dict[str, bytes]:
    """Every table, JSON and PNG under ``results`` (the derivation cache and logs aside), with
    the results directory's own path taken out (a fit's note names the file it read)."""
    out = {}
    for p in sorted(results.rglob("*")):
        rel = p.relative_to(results)
        if p.name in MEASUREMENTS:
            continue
        if p.suffix in (".csv", ".json", ".png") and "cache" not in rel.parts:
            out[str(rel)] = p.read_bytes().replace(str(results).encode(), b"<results>")
    return out


def test_a_killed_run_resumes_to_the_outputs_of_a_clean_run(built, tmp_path):
    cfg = copy.deepcopy(built["config"])
    cfg["results_dir"] = str(tmp_path / "results")
    cfg["active_polar_sets"] = [PS]  # one polar set is enough to be killed mid-way
    path = write_config(cfg, tmp_path / "crash.yaml")
    # the derivation's content-addressed cache, as a warm machine has it: the run is about the
    # workflow resuming, not about deriving again
    shutil.copytree(
        Path(built["config"]["results_dir"]) / "derived/cache", tmp_path / "results/derived/cache"
    )
    project, env = built["project"], environment(built["project"])
    args = [RUNNER, "--cores", "2", "--quiet", "rules", "--configfiles", str(path)]
    run = subprocess.Popen(
        args, cwd=project, env=env, start_new_session=True, stdout=subprocess.DEVNULL
    )
    results = tmp_path / "results"
    first = [results / f"{PS}/figures/{f}.png" for f in ("fig4", "fig5a", "fig12")]
    t0 = time.monotonic()
    while not any(p.exists() for p in first) and run.poll() is None:
        assert time.monotonic() - t0 < 600, "no job finished in 10 min"
        time.sleep(0.1)
    assert run.poll() is None, "the run ended before it could be killed"
    # mid-way: a first figure is drawn, the last job (the front page, which reads every
    # output) has not run; which other jobs ran first depends on the machine's load
    assert not (results / "report/index.html").exists()
    os.killpg(run.pid, signal.SIGKILL)
    run.wait()
    assert any((project / ".snakemake/locks").iterdir()), "the killed run left its lock"
    # resumed as `make all` runs it: from a shell whose command line names Snakemake (which
    # must not pass for a Snakemake process running here)
    shell = f"SNAKEMAKE={shlex.quote(SNAKEMAKE)} {shlex.join(args)}"
    proc = subprocess.run(["sh", "-c", shell], cwd=project, env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "clearing the lock of an interrupted run" in proc.stdout
    resumed = _outputs(results)
    clean = {
        name: data
        for name, data in _outputs(Path(built["config"]["results_dir"])).items()
        if not name.startswith(f"{SECOND_SET}/")
    }
    assert resumed.keys() == clean.keys()
    differ = [name for name in clean if resumed[name] != clean[name]]
    assert not differ, differ


def test_a_process_with_no_arguments_beside_a_stale_lock_is_not_a_snakemake_run(project):
    """The runner looks for a Snakemake process in the project before it clears a killed run's
    lock. A process beside it whose command line is short or empty (a job of the killed run
    as it exits) is not one, and must not stop the runner (bash's ``set -u`` did: "args[0]:
    unbound variable")."""
    locks = project / ".snakemake/locks"
    locks.mkdir(parents=True, exist_ok=True)
    stale = locks / "0.input.lock"
    stale.write_text("left by a killed run\n")
    # a program with argv [''] (cat waits on its open stdin)
    bare = subprocess.Popen(["bash", "-c", "exec -a '' cat"], cwd=project, stdin=subprocess.PIPE)
    try:
        time.sleep(0.5)
        assert Path(f"/proc/{bare.pid}/cmdline").read_bytes() == b"\0"
        proc = subprocess.run(
            [RUNNER, "--version"],  # the real Snakemake, with nothing to run
            cwd=project,
            env=environment(project),
            capture_output=True,
            text=True,
            timeout=120,
        )
    finally:
        bare.kill()
        bare.communicate()
        stale.unlink(missing_ok=True)
    assert proc.returncode == 0, proc.stderr
    assert "clearing the lock of an interrupted run" in proc.stdout


def test_a_second_run_at_once_is_refused_with_a_message(project):
    lock = project / ".snakemake/run_workflow.lock"
    lock.parent.mkdir(exist_ok=True)
    with open(lock, "w") as held:
        fcntl.flock(held, fcntl.LOCK_EX)  # as a run going on would
        proc = subprocess.run(
            [RUNNER, "-n"],
            cwd=project,
            env=environment(project),
            capture_output=True,
            text=True,
            timeout=60,
        )
    assert proc.returncode == 75
    assert "another run of the workflow is going on" in proc.stderr


def test_a_build_records_the_config_it_was_given_for_the_next_plan(built):
    """The workflow's onsuccess writes the configuration the run was given (config.yaml, then
    the --configfiles) beside its results: what ``make plan`` compares a new one with."""
    import yaml

    from rom.config_files import BUILD_CONFIG

    results = Path(built["config"]["results_dir"])
    recorded = yaml.safe_load((results / BUILD_CONFIG).read_text())

    def within(given, record, where=""):  # every value given is recorded (config.yaml's too)
        if isinstance(given, dict):
            for k, v in given.items():
                within(v, record[k], f"{where}.{k}")
        else:
            assert record == given, where

    within(built["config"], recorded)
    assert set(recorded["polar_sets"]) > set(built["config"]["polar_sets"])  # config.yaml's


def test_a_caption_change_redoes_the_front_page_only(built):
    project = built["project"]
    jobs = edited(
        project / "workflow/report/captions.yaml", lambda: planned(built["path"], project)
    )
    assert jobs == {"report_page"}


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if CHROMIUM is None and os.environ.get("CI") == "true":
    raise RuntimeError("CI needs Chromium for the report's screenshot: `make test` installs it")


def test_the_front_page_reads_like_the_paper(built, tmp_path):
    """results/report/index.html: the sections in the paper's order, every figure of the build
    with its own caption and a link from the contents, formulas as well-formed MathML, the
    tables as tables; one file, no outside resource; a headless browser draws it."""
    import html.parser
    import xml.etree.ElementTree as ET

    results = Path(built["config"]["results_dir"])
    page = (results / "report/index.html").read_text()
    sections = re.findall(r"<h2 id='([\w-]+)'>", page)
    assert sections == ["model", "averaged", "urans", "verification", "errata"]
    pngs = sorted(results.glob("*/figures/*.png")) + sorted(
        results.glob("cfd_reference/*/figures/*.png")
    )
    figures = re.findall(r"<figure id='([\w-]+)'><img src='data:image/png;base64,", page)
    assert len(figures) == len(pngs) + 1  # every figure of the build, and the verification's
    captions = re.findall(r"<figcaption><b>([^<]+)\.</b> (.+?)</figcaption>", page, re.S)
    assert len(captions) == len(figures) and all(len(c) > 40 for _, c in captions)
    # numbered in order, figures and tables each; one title for the page, none repeated
    numbers = [int(re.match(r"Figure (\d+)\. ", t).group(1)) for t, _ in captions]
    assert numbers == list(range(1, len(captions) + 1))
    tables = re.findall(r"<h3 id='[\w-]+'>Table (\d+)\. [A-Z]", page)
    assert [int(n) for n in tables] == list(range(1, len(tables) + 1)) and len(tables) >= 2
    assert page.count("<h1>") == 1
    assert "<th>α* (°)</th>" in page and "<th>alpha_star_deg</th>" not in page  # quantities
    assert len({c for _, c in captions}) == len(captions), "each figure its own caption"
    links = set(re.findall(r"<a href='#([\w-]+)'>", page))
    assert set(figures) | set(sections) <= links
    maths = re.findall(r"<math display=\"block\">.*?</math>", page, re.S)
    assert len(maths) >= 12  # 3 motions x (lift, drag, separation) x suction laws, as derived
    for m in maths:
        ET.fromstring(m)  # well-formed: a browser draws what it can parse
    # the errata's formulas rendered too: every printed result, and the derivation's beside
    # each one that is a whole result of its own, (5.13), (5.14), (5.19), (5.20)
    from rom.analysis.paper import PRINTED

    errata = page[page.index("<h2 id='errata'>") :]
    assert errata.count('<math display="block">') == len(PRINTED) + 4
    assert page.count("<table") >= 6 and "src='http" not in page and "href='http" not in page

    class Text(html.parser.HTMLParser):
        text = ""

        def handle_data(self, data):
            self.text += data

    reader = Text()
    reader.feed(page)
    assert PS in reader.text and SECOND_SET in reader.text
    assert "`" not in reader.text, "raw markup: a literal shows as <code>, not as backticks"
    if CHROMIUM is None:
        pytest.skip("Chromium is not installed (apt-get install chromium): no screenshot")
    shot = tmp_path / "front_page.png"
    proc = subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            f"--screenshot={shot}",
            "--window-size=1200,2400",
            (results / "report/index.html").as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert shot.is_file(), proc.stderr[-2000:]
    import matplotlib.image as mpimg

    pixels = mpimg.imread(shot)
    assert pixels.shape[:2] == (2400, 1200)
    ink = (pixels[..., :3].mean(axis=2) < 0.5).mean()  # dark pixels: text, lines, figures
    assert 0.01 < ink < 0.6, f"the page drew {ink:.1%} dark pixels"


def test_every_link_and_image_of_the_front_page_resolves(built):
    """Each ``href`` and ``src`` of the page as headless Chromium loaded it (its DOM): an anchor
    names an element of the page, a file link (a table's whole CSV, the formulas page) a file
    that exists beside the results, an image a PNG inline."""
    import base64
    import html.parser
    from urllib.parse import unquote, urlparse

    page = Path(built["config"]["results_dir"]) / "report/index.html"
    if CHROMIUM is None:
        pytest.skip("Chromium is not installed (apt-get install chromium): no DOM to follow")
    proc = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--dump-dom", page.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0 and "<body" in proc.stdout, proc.stderr[-2000:]

    class Links(html.parser.HTMLParser):
        def __init__(self):
            super().__init__()
            self.ids, self.links = set(), []

        def handle_starttag(self, tag, attrs):
            attrs = dict(attrs)
            if "id" in attrs:
                self.ids.add(attrs["id"])
            for key in ("href", "src"):
                if key in attrs:
                    self.links.append((tag, key, attrs[key]))

    dom = Links()
    dom.feed(proc.stdout)
    files = [v for _, _, v in dom.links if not v.startswith(("#", "data:"))]
    assert files, "the tables link their CSVs and the text the formulas page"
    for tag, key, value in dom.links:
        if value.startswith("#"):
            assert value[1:] in dom.ids, f"<{tag} {key}={value}>: no element with that id"
        elif value.startswith("data:"):
            assert value.startswith("data:image/png;base64,"), value[:40]
            assert base64.b64decode(value.split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n"
        else:
            url = urlparse(value)
            assert url.scheme in ("", "file"), f"<{tag} {key}={value}>: outside the results"
            target = (page.parent / unquote(url.path)).resolve()
            assert target.is_file(), f"<{tag} {key}={value}>: {target} does not exist"
    assert any(v.endswith("derived/formulas.html") for v in files)
