"""The dry-run report (workflow/plan_report.py, `make plan`): what would run, why and what it
costs, before anything runs."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from cfd_cases.cost import fit_cost_model

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "workflow"))
import plan_report  # noqa: E402

DRY_RUN = """
rule cfd_plunge:
    input: results/cfd/coarse/static/a16.json
    output: results/cfd/coarse/plunge/a16.json, results/cfd/coarse/plunge/a16_vorticity.npz
    jobid: 3
    reason: Missing output files: results/cfd/coarse/plunge/a16.json
    wildcards: alpha=16
    threads: 1

rule figure:
    input: results/p/fit.npz
    output: results/p/figures/fig4.png
    jobid: 4
    reason: Params have changed since last execution
    wildcards: ps=p, fig=fig4
    threads: 1

localrule all:
    input: results/p/figures/fig4.png
    jobid: 0
"""


def test_the_dry_run_is_read_job_by_job():
    jobs = plan_report.parse(DRY_RUN)
    assert [j.rule for j in jobs] == ["cfd_plunge", "figure"]
    assert jobs[0].wildcards == {"alpha": "16"} and jobs[1].wildcards["fig"] == "fig4"
    assert jobs[0].outputs[0] == "results/cfd/coarse/plunge/a16.json"
    assert jobs[1].reason == "Params have changed since last execution"


def test_the_cost_model_foresees_the_committed_plunges_within_their_spread():
    """The rate is the median of the committed plunging cases' CPU per cell, step and PIMPLE
    iteration: the coarse sweep's cases (run one at a time on this machine) lie within a
    factor 2 of it either way."""
    model = fit_cost_model(ROOT / "cfd_cases/reference")
    for path in sorted((ROOT / "cfd_cases/reference/coarse/plunge").glob("a*.json")):
        d = json.loads(path.read_text())
        prov = d["provenance"]
        if "time_steps" not in prov:
            continue
        foreseen = model.plunge * prov["cells"] * prov["time_steps"] * d["spec"]["outer_correctors"]
        assert 0.5 < prov["cpu_time_s"] / foreseen < 2.0, path.name


def test_the_report_of_a_run_lists_its_jobs_and_their_cost(tmp_path):
    proc = subprocess.run(
        [
            sys.executable,
            str(ROOT / "workflow/plan_report.py"),
            "--out",
            str(tmp_path),
            "--configfile",
            ".test/config/config.yaml",
            "--config",
            f"results_dir={tmp_path / 'results'}",
            "--exit-code",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1, proc.stderr[-2000:]  # a fresh results directory: all of it
    md = (tmp_path / "plan.md").read_text()
    assert "jobs would run" in md and "| `derive` | 1 |" in md
    assert "Missing output files" in md
    assert (tmp_path / "plan.html").read_text().startswith("<!DOCTYPE html>")
    # the rule graph: every rule of the run a box, those with jobs to run filled; in the page
    import xml.etree.ElementTree as ET

    svg = (tmp_path / "rulegraph.svg").read_text()
    tree = ET.fromstring(svg)
    ns = "{http://www.w3.org/2000/svg}"
    groups = list(tree.iter(f"{ns}g"))
    boxes = {g.find(f"{ns}title").text: g.find(f"{ns}rect").get("fill") for g in groups}
    assert {"all", "derive", "fit", "polar", "report_page"} <= set(boxes)
    assert boxes["derive"] != "#ffffff" and boxes["fit"] != "#ffffff"  # all of it would run
    assert len(list(tree.iter(f"{ns}line"))) >= len(boxes) - 1  # connected
    assert svg in (tmp_path / "plan.html").read_text() and "rulegraph.svg" in md


def test_the_rule_graph_puts_each_rule_below_what_it_reads():
    """A rule sits in the row of its longest chain of inputs, the ones with jobs filled."""
    import xml.etree.ElementTree as ET

    names = {0: "all", 1: "fit", 2: "polar", 3: "figure"}
    edges = [(2, 1), (1, 3), (2, 3), (3, 0), (1, 0)]  # polar → fit → figure → all
    svg = plan_report.rule_graph_svg(names, edges, running={"figure", "all"})
    ns = "{http://www.w3.org/2000/svg}"
    y = {}
    for g in ET.fromstring(svg).iter(f"{ns}g"):
        rect = g.find(f"{ns}rect")
        y[g.find(f"{ns}title").text] = (float(rect.get("y")), rect.get("fill"))
    assert y["polar"][0] < y["fit"][0] < y["figure"][0] < y["all"][0]
    assert [y[n][1] == "#ffffff" for n in ("polar", "fit", "figure", "all")] == [
        True, True, False, False,
    ]  # fmt: skip


@pytest.mark.parametrize("level", ["coarse", "medium"])
def test_a_finer_mesh_costs_more_in_proportion_to_its_cells(level):
    from cfd_cases.mesh import LEVELS, cell_count

    model = fit_cost_model(ROOT / "cfd_cases/reference")
    ratio = model.plunging(level, 430, 8, 10) / model.plunging("tiny", 430, 8, 10)
    assert ratio == pytest.approx(cell_count(LEVELS[level]) / cell_count(LEVELS["tiny"]))


def test_the_plan_names_each_config_key_changed_since_the_last_build(tmp_path):
    """A successful run records the configuration it was given beside its results (the
    workflow's onsuccess); the plan compares the configuration the workflow is given now (its
    dry run writes it) with it, key by key, both values shown; without a record it says so."""
    import yaml

    from rom.config_files import BUILD_CONFIG, config_changes, record_build_config

    assert config_changes({"a": {"b": 1, "c": 2}}, {"a": {"b": 1, "c": 3}, "d": 4}) == [
        ("a.c", 2, 3),
        ("d", None, 4),
    ]
    results = tmp_path / "results"
    args = ["--configfile", ".test/config/config.yaml", "--config", f"results_dir={results}"]

    def plan(*extra):
        proc = subprocess.run(
            [sys.executable, str(ROOT / "workflow/plan_report.py"), "--out", str(tmp_path), *args]
            + list(extra),
            cwd=ROOT,
            capture_output=True,
            text=True,
        )
        assert proc.returncode == 0, proc.stderr[-2000:]
        return (tmp_path / "plan.md").read_text()

    assert "No build recorded" in plan()
    given = yaml.safe_load((tmp_path / "given_config.json").read_text())
    assert given["results_dir"] == str(results) and given["kinematics"]["k"] == 0.5
    record_build_config(given, results)
    assert (results / BUILD_CONFIG).is_file()
    assert "No config key changed." in plan()
    section = plan("kinematics={k: 1.0, a_eff_deg: 5.0}").split("## Config since")[1]
    assert "| `kinematics.k` | 0.5 | 1.0 |" in section
    assert section.split("## Rule graph")[0].count("| `") == 1
