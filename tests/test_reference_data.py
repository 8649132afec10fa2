"""The committed URANS reference data (cfd_cases/reference/) against the product's own rules.

`make all` builds the validation figures from these files without running CFD, so they must
pass the checks a fresh campaign applies to its records: a summary that a rerun would refuse
must not stand in for one. The data predates some checks (the step-scale check came after the
bursts were found), which is what these tests are for.
"""

from __future__ import annotations

import inspect
import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from cfd_cases.acceptance import check_step_resolution
from cfd_cases.static import run_static
from rom.polars import read_polar
from rom.records import mean_lift_uncertainty

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "cfd_cases" / "reference" / "coarse"
PLUNGES = sorted((REFERENCE / "plunge").glob("a*.json"))
# the convergence study's cases on other meshes and steps
CONVERGENCE = ROOT / "cfd_cases" / "reference" / "convergence"
REFINED = sorted(CONVERGENCE.glob("*/plunge_a*.json"))
STATICS = sorted((REFERENCE / "static").glob("a*.json"))
# the campaign's static angles carried past 25 deg, each from the last (the regime sweep's
# A_eff = 10 deg cases leave the polar there)
EXTENDED = sorted((REFERENCE / "static_extended").glob("a*.json"))
REGIME = sorted((REFERENCE / "regime").glob("a*.json"))  # the regime sweep, as cases finish
REFUSED = sorted((REFERENCE / "regime/refused").glob("a*.json"))  # its cases refused
# the history check: a sweep case's plunge again, from the other static state at its α*
HISTORY = sorted((REFERENCE / "history").glob("a*.json"))
BRANCH_ANGLES = sorted((REFERENCE / "branches").glob("*/a*.json"))  # as they finish
BRANCH_POLARS = sorted((REFERENCE / "branches").glob("polar_*.csv"))  # a branch once complete
# the medium mesh's static polar, as its angles finish (its URANS windows ended by their error)
MEDIUM = ROOT / "cfd_cases/reference/medium"
MEDIUM_STATICS = sorted((MEDIUM / "static").glob("a*.json"))
MEDIUM_PLUNGES = sorted((MEDIUM / "plunge").glob("a*.json"))  # its own polar's cases
FINE = ROOT / "cfd_cases/reference/fine"
FINE_STATICS = sorted((FINE / "static").glob("a*.json"))  # the third level, as angles finish
SETTLING_TOL = inspect.signature(run_static).parameters["tol"].default  # the campaign's own


@pytest.fixture(scope="module")
def committed_study():
    """The convergence study of the committed manifest (its table and GCIs), read once for
    the tests that compare it with the summaries and the reference README."""
    from rom.analysis.convergence import convergence_study

    return convergence_study(CONVERGENCE / "cases.json")


@pytest.fixture(scope="module")
def gci_by_series(committed_study):
    return {(g["series"], g["quantity"]): g for g in committed_study[1]}


def _load(path: Path) -> dict:
    return json.loads(path.read_text())


def test_the_reference_holds_the_issue_7_sweep():
    alphas = {_load(p)["alpha_star_deg"] for p in PLUNGES}
    assert alphas == {0.0, 12.0, 14.0, 15.0, 16.0, 17.0, 18.0, 20.0}
    # 0..25 deg at 1 deg, finer where the curve needs it
    assert {_load(p)["alpha_deg"] for p in STATICS} >= set(map(float, range(26)))


@pytest.mark.parametrize(
    "path",
    PLUNGES + REFINED + MEDIUM_PLUNGES + REGIME + HISTORY,
    ids=lambda p: f"{p.parent.parent.name}/{p.parent.name}/{p.stem}",
)
def test_each_plunging_last_cycle_is_periodic_and_resolved_at_the_step_scale(path):
    d = _load(path)
    tol = d["periodicity_tolerance"]
    assert d["periodicity"] <= tol, f"{path}: not periodic"
    last = d["last_cycle"]
    period = 2 * np.pi * 0.5 / d["k"]
    df = pd.DataFrame({"Time": np.asarray(last["t_over_T"]) * period, "Cl": last["Cl"]})
    check_step_resolution(df, tol, str(path))  # raises UnresolvedLift on a burst
    # the mean over the averaged cycles lies inside the last cycle's range
    assert min(last["Cl"]) < d["CL_mean"] < max(last["Cl"])


@pytest.mark.parametrize("path", REGIME, ids=lambda p: p.stem)
def test_each_regime_case_is_a_configured_case_with_the_sweeps_settings(path):
    """A regime case differs from the k = 0.5, A_eff = 5° sweep in k and A_eff only: the same
    mesh, step per cycle, PIMPLE iterations, scheme and Courant limit, and it is a case of
    cfd.regime named by its own α*, k and A_eff."""
    from rom.config import regime_case_name

    d = _load(path)
    spec = d["spec"]
    sweep = _load(PLUNGES[0])["spec"]
    for key in ("mesh", "steps_per_cycle", "outer_correctors", "time_scheme", "courant_limit"):
        assert spec[key] == sweep[key], key
    assert spec["flow"]["reynolds"] == sweep["flow"]["reynolds"]
    case = {"alpha_star_deg": d["alpha_star_deg"], "k": d["k"], "a_eff_deg": d["a_eff_deg"]}
    assert regime_case_name(case) == path.stem
    regime = yaml.safe_load((ROOT / "config/config.yaml").read_text())["cfd"]["regime"]
    assert path.stem in {regime_case_name(c) for c in regime}
    assert np.degrees(np.arctan(d["H"] * d["k"])) == pytest.approx(d["a_eff_deg"], rel=1e-12)


@pytest.mark.parametrize("path", REFUSED, ids=lambda p: p.stem)
def test_each_refused_regime_case_ran_to_the_limit_and_says_why(path):
    """A regime case refused as not periodic was run on to cfd.max_cycles, is a configured
    case, has no summary beside the accepted ones, and its cycle means show it still moving."""
    from rom.config import regime_case_name

    d = _load(path)
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())["cfd"]
    assert d["refused"] and not d["accepted"] and "run more cycles" in d["reason"]
    assert d["cycles_complete"] >= config["max_cycles"]
    assert path.stem in {regime_case_name(c) for c in config["regime"]}
    assert not (REFERENCE / "regime" / path.name).exists()
    # the refusal recomputed from its cycle means: over the response's period p, the means of
    # the last two blocks of p cycles differ by more than the periodicity tolerance
    period = int(re.search(r"period in cycles: (\d+)", d["reason"]).group(1))
    change = max(
        abs(np.mean(v[-period:]) - np.mean(v[-2 * period : -period]))
        for v in (np.asarray(d["cycle_means"][key]) for key in ("CL", "CD"))
    )
    stated = float(re.search(r"change by ([0-9.e+-]+)", d["reason"]).group(1))
    assert change > 5e-3 and change == pytest.approx(stated, rel=0.01)


@pytest.mark.parametrize(
    "path",
    STATICS + EXTENDED + MEDIUM_STATICS + FINE_STATICS,
    ids=lambda p: f"{p.parent.parent.name}/{p.parent.name}/{p.stem}",
)
def test_each_static_mean_settled(path):
    d = _load(path)
    tol = d.get("settling_tolerance") or SETTLING_TOL
    assert d["settling_change"] <= tol, f"{path}: unsettled mean"


@pytest.mark.parametrize(
    "path", MEDIUM_STATICS + FINE_STATICS, ids=lambda p: f"{p.parent.parent.name}/{p.stem}"
)
def test_each_medium_or_fine_angle_met_its_window_s_target(path):
    """A medium or fine URANS angle's summary names the target its window was run to
    (cfd_cases.static.UransWindow), which its standard error met, or its C_L's spread where
    the window spans too few correlation times for that error (its mesh level and cells:
    test_each_case_of_the_medium_and_fine_references_ran_on_its_mesh)."""
    from cfd_cases.static import MIN_CORRELATION_TIMES
    from rom.records import correlation_time, mean_standard_error

    d = _load(path)
    if "spectrum" not in d:
        assert d["method"] == "steady simpleFoam"
        return
    target = d["mean_uncertainty_target"]
    f, a = d["spectrum"]["frequency"], d["spectrum"]["amplitude"]
    length = d["window"][1] - d["window"][0]
    assert mean_standard_error(f, a, length) <= target
    assert length >= MIN_CORRELATION_TIMES * correlation_time(f, a) or d["CL_std"] <= target


@pytest.mark.parametrize("mesh", [REFERENCE, MEDIUM], ids=lambda p: p.name)
def test_the_polar_is_the_static_summaries(mesh):
    """Its means, and each point's uncertainty (cl_std) as the summary gives it: every summary
    of the mesh's static/ and nothing else."""
    polar = read_polar(mesh / "polar.csv")
    statics = sorted((mesh / "static").glob("a*.json"))
    means = {
        d["alpha_deg"]: (d["CL"], d["CD"], mean_lift_uncertainty(d)) for d in map(_load, statics)
    }
    assert len(polar.alpha_deg) == len(means)
    for a, *point in zip(polar.alpha_deg, polar.cl, polar.cd, polar.cl_std, strict=True):
        assert tuple(point) == pytest.approx(means[round(float(a), 6)], rel=1e-7, abs=1e-9)


# the campaign's polar, and where its static angles were carried past 25 deg (for the regime
# sweep's A_eff = 10 deg cases) the polar extended by them
CAMPAIGN_POLARS = [("polar", ("static",))]
if (REFERENCE / "polar_extended.csv").exists():
    CAMPAIGN_POLARS.append(("polar_extended", ("static", "static_extended")))


@pytest.mark.parametrize("name,sources", CAMPAIGN_POLARS, ids=[n for n, _ in CAMPAIGN_POLARS])
def test_each_campaign_polar_is_made_from_its_committed_summaries(name, sources, tmp_path):
    """`campaign-polar` on the committed static summaries writes the committed polar and its
    provenance byte for byte: no point edited, none left out."""
    from cfd_cases.reference_data import campaign_polar_file

    campaign_polar_file([REFERENCE / s for s in sources], tmp_path / f"{name}.csv")
    for end in (".csv", "_provenance.json"):
        assert (tmp_path / f"{name}{end}").read_bytes() == (REFERENCE / f"{name}{end}").read_bytes()


def test_a_static_angle_summarised_twice_is_refused(tmp_path):
    from cfd_cases.reference_data import campaign_polar_file

    twice = tmp_path / "twice"
    twice.mkdir()
    (twice / "a25.json").write_bytes((REFERENCE / "static/a25.json").read_bytes())
    with pytest.raises(ValueError, match="both summarise 25 deg; keep one"):
        campaign_polar_file([REFERENCE / "static", twice], tmp_path / "p.csv")


@pytest.mark.parametrize("polar", BRANCH_POLARS, ids=lambda p: p.stem)
def test_each_committed_branch_polar_is_made_from_its_committed_summaries(polar, tmp_path):
    """`branch-polar` run again on the committed summaries (the branch's angles of
    `cfd.branches`, in its sweep's order) writes the committed polar: no point edited."""
    from cfd_cases.reference_data import branch_polar_files

    direction = polar.stem.removeprefix("polar_")
    branches = REFERENCE / "branches"
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    angles = sorted(config["cfd"]["branches"]["alpha_deg"])
    start = None
    if direction == "down":  # it began from the campaign's solution at the top angle
        angles, start = angles[::-1][1:], branches / f"campaign_a{max(angles):g}.json"
    branch_polar_files(
        direction, angles, branches / direction, REFERENCE / "static", tmp_path, start
    )
    assert (tmp_path / polar.name).read_text() == polar.read_text()


def test_the_convergence_study_names_committed_summaries_of_each_case(committed_study):
    """Every case of the manifest is there; the cases of one α* are the same flow (k, A_eff) on
    different meshes or steps, and a refinement series stays within one α*: a convergence
    study of each flow (20°, 15° and 0°). A static-only case (``"plunge": null``) is a static
    point at its α*."""
    table, gcis = committed_study
    spec = json.loads((CONVERGENCE / "cases.json").read_text())
    plunges = [_load(CONVERGENCE / c["plunge"]) for c in spec["cases"] if c["plunge"]]
    assert len({(p["k"], p["a_eff_deg"]) for p in plunges}) == 1
    for _, flow in table.groupby("alpha_star_deg"):
        labels = [(r.level, r.steps_per_cycle, r.time_scheme) for r in flow.itertuples()]
        assert len(set(labels)) == len(labels), "two cases of one flow on the same mesh and step"
    alpha = table.set_index("case")["alpha_star_deg"]
    for series in spec["series"]:
        assert alpha[series["labels"]].nunique() == 1, series["name"]
    for g in gcis:  # a series of committed solutions has its GCI (or says why not)
        assert ("gci" in g) != ("error" in g)


def test_the_mesh_uncertainty_table_of_the_reference_readme_is_the_study_s(gci_by_series):
    """The tables "The mesh's uncertainty at each α*" and "On like histories …" of
    cfd_cases/reference/README.md, row by row, are what the convergence study gives from the
    committed summaries, to the digits they print (values to 3 decimals, GCIs to 2 significant
    figures)."""
    by = gci_by_series
    text = (ROOT / "cfd_cases" / "reference" / "README.md").read_text()
    section = text.split("**The mesh's uncertainty at each α*")[1].split("\n\n")[1]
    rows = [line for line in section.splitlines() if re.match(r"\| \d+° \|", line)]
    assert len(rows) == 4
    number = r"([+−-]?[\d.]+)"
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        alpha = int(cells[0].rstrip("°"))
        name = "mesh (T/430, Euler)" if alpha == 20 else f"mesh (T/430, Euler, {alpha} deg)"
        for pair, gci, quantity in zip(
            cells[1::2], cells[2::2], ("CL_s", "CL_mean", "dCL"), strict=True
        ):
            g = by[name, quantity]
            printed = [float(v.replace("−", "-")) for v in re.findall(number, pair)]
            assert printed == pytest.approx(g["values"], abs=5e-4), (alpha, quantity)
            percent = float(gci.rstrip(" %"))
            assert percent == pytest.approx(100 * g["gci"], rel=0.05), (alpha, quantity)
            assert not g["within_noise"]
    # the static lift on like histories: the coarse up branch against the medium up sweep
    section = text.split("**On like histories the meshes agree past stall")[1].split("\n\n")[1]
    rows = [line for line in section.splitlines() if re.match(r"\| \d+° \|", line)]
    assert len(rows) == 5
    for row in rows:
        alpha, pair, gci = [c.strip() for c in row.strip("|").split("|")]
        g = by[f"static lift, mesh, upward sweeps ({alpha.rstrip('°')} deg)", "CL_s"]
        printed = [float(v) for v in re.findall(number, pair)]
        assert printed == pytest.approx(g["values"], abs=5e-4), alpha
        assert float(gci.rstrip(" %")) == pytest.approx(100 * g["gci"], rel=0.05), alpha


def test_the_three_level_table_of_the_reference_readme_is_the_study_s(gci_by_series):
    """The table "Three levels at 12° …" of cfd_cases/reference/README.md, row by row, is
    what the convergence study gives from the committed summaries: the solutions (3
    decimals), the observed order (1 decimal), the order used and its factor, and the fine
    solution's GCI (2 significant figures)."""
    by = gci_by_series
    text = (ROOT / "cfd_cases" / "reference" / "README.md").read_text()
    section = text.split("**Three levels at 12°, where the flow is steady")[1]
    table = next(block for block in section.split("\n\n") if block.startswith("| α |"))
    rows = [line for line in table.splitlines() if re.match(r"\| \d+° \|", line)]
    assert rows, "no row"
    for row in rows:
        alpha, values, observed, used, gci = (c.strip() for c in row.strip("|").split("|"))
        g = by[f"static lift, mesh, three levels ({alpha.rstrip('°')} deg)", "CL_s"]
        printed = [float(v) for v in re.findall(r"[\d.]+", values)]
        assert printed == pytest.approx(g["values"], abs=5e-4), alpha
        assert float(observed) == pytest.approx(g["observed_p"], abs=0.05), alpha
        order, factor = re.fullmatch(r"([\d.]+) \(factor ([\d.]+)\)", used).groups()
        assert (float(order), float(factor)) == (g["order"], g["safety_factor"]), alpha
        assert float(gci.rstrip(" %")) == pytest.approx(100 * g["gci"], rel=0.05), alpha
        assert not g["within_noise"]


def test_the_cluster_runtimes_cover_the_measured_case_costs():
    """The SLURM profile's limits come from the committed cases' wall times: a job killed at
    its limit loses hours. Margin 1.5 over the slowest case; a plunging case may run on to
    max_cycles, so its limit scales by max_cycles / cycles of the campaign config."""
    from rom.analysis.urans_cases import campaign_cost

    cost = campaign_cost([_load(p) for p in STATICS], [_load(p) for p in PLUNGES])
    slowest = cost[cost["case"].isin(["static", "plunge"])].groupby("case")["wall_time_s"].max()
    profile = yaml.safe_load((ROOT / "workflow/profiles/slurm/config.yaml").read_text())
    limits = profile["set-resources"]
    cfd = yaml.safe_load((ROOT / "config/config.yaml").read_text())["cfd"]
    cfd.update(yaml.safe_load((ROOT / "config/cfd_campaign.yaml").read_text())["cfd"])
    run_on = cfd["max_cycles"] / cfd["cycles"]
    assert limits["cfd_static"]["runtime"] >= 1.5 * slowest["static"] / 60
    assert limits["cfd_plunge"]["runtime"] >= 1.5 * run_on * slowest["plunge"] / 60
    # a static branch is one job of all its angles, one after another, each at the slowest
    # angle measured afresh or on a branch (started from a neighbour's shedding state, a
    # branch angle can need the 10-iteration retry the campaign's fresh start did not)
    on_branches = [_load(p)["provenance"]["wall_time_s"] for p in BRANCH_ANGLES]
    slowest_angle = max([slowest["static"], *on_branches])
    n_branch = len(cfd["branches"]["alpha_deg"])
    assert limits["cfd_branch"]["runtime"] >= 1.5 * n_branch * slowest_angle / 60


def test_the_wall_resolution_names_each_mesh_level_as_the_code_builds_it():
    """The committed y⁺ measurements are of the mesh levels that ``cfd_cases.mesh``
    builds today: the first-cell heights they name are the levels' own."""
    from cfd_cases.mesh import LEVELS

    data = json.loads((CONVERGENCE / "wall_resolution.json").read_text())
    assert data["cases"], "no measurement"
    for row in data["cases"]:
        assert row["first_cell"] == LEVELS[row["level"]].first_cell, row["case"]
        assert 0 < row["y_plus_min"] <= row["y_plus_average"] <= row["y_plus_max"], row["case"]


@pytest.mark.parametrize(
    "path",
    MEDIUM_STATICS + MEDIUM_PLUNGES + FINE_STATICS,
    ids=lambda p: f"{p.parent.parent.name}/{p.parent.name}/{p.stem}",
)
def test_each_case_of_the_medium_and_fine_references_ran_on_its_mesh(path):
    """The ranking per mesh scores the medium ones against the medium polar, and the mesh
    series take their refinement ratios from the cell counts: a case of another level here
    would be scored against another mesh's static lift, or refine by the wrong ratio."""
    from cfd_cases.mesh import LEVELS, cell_count

    level = path.parent.parent.name
    provenance = _load(path)["provenance"]
    assert provenance["mesh_level"] == level
    assert provenance["cells"] == cell_count(LEVELS[level])  # the level as the code builds it


@pytest.mark.parametrize(
    "name",
    [
        n
        for n, s in yaml.safe_load((ROOT / "config/config.yaml").read_text())["polar_sets"].items()
        if s["source"] == "file"
    ],
)
def test_every_shipped_polar_set_reads_and_fits_as_configured(name):
    """Active or not, a shipped set is one config line from a user's analysis: its file must
    read and fit with its own keys, over the whole of its polar within its fit range."""
    from rom.polars.fits import load_fit

    spec = yaml.safe_load((ROOT / "config/config.yaml").read_text())["polar_sets"][name]
    fit = load_fit(ROOT / spec["path"], spec)
    lo, hi = read_polar(ROOT / spec["path"], mirror=spec["mirror"]).alpha_range_deg
    lo, hi = max(lo, spec["fit_range_deg"][0]), min(hi, spec["fit_range_deg"][1])
    assert (np.degrees(fit.alpha_min), np.degrees(fit.alpha_max)) == pytest.approx((lo, hi))
    assert np.isfinite(fit.cl(np.radians(np.linspace(lo, hi, 50)))).all()
