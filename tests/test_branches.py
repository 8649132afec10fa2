"""The two static branches past stall: a finished branch's polar from its sweep's
summaries (`python -m cfd_cases branch-polar`), the validation redone on each branch and the
hysteresis figure. Small made-up summaries and polars; the CFD itself is tests/test_cfd.py's."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from records import plunge_record, static_record

from cfd_cases.__main__ import main
from rom.polars import read_polar, write_csv

ROOT = Path(__file__).resolve().parents[1]
SHELDAHL = ROOT / "resources/polars/naca0012_re700000_sheldahl1981.csv"
BELOW = [a / 10 - 0.17 for a in range(8, 14)]  # the campaign's steady lift below the branch


def _write(directory: Path, summaries: list[dict]) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    for s in summaries:
        (directory / f"a{s['alpha_deg']:g}.json").write_text(json.dumps(s))
    return directory


@pytest.fixture
def sweeps(tmp_path):
    """A campaign (8–16°, each angle afresh: low lift 0.5 past 13°) and both branches: up
    14 → 16 from the campaign's 13° case, down 15 → 14 from its 16° case."""
    steady = "steady simpleFoam"
    campaign = [static_record(a, a / 10 - 0.17, steady, f"steady_a{a}") for a in range(8, 14)]
    campaign += [static_record(a, 0.5) for a in (14, 15, 16)]
    up = [static_record(14, 0.91, case="urans_a14", start="campaign/steady_a13")]
    up += [static_record(15, 0.92, case="urans_a15", start="cases_up/urans_a14")]
    up += [
        static_record(16, 0.93, case="urans_it10_a16", start="cases_up/urans_a15")
    ]  # a retried angle
    down = [static_record(15, 0.71, case="urans_a15", start="campaign/urans_a16")]
    down += [static_record(14, 0.72, case="urans_a14", start="cases_down/urans_a15")]
    start = tmp_path / "campaign_a16.json"
    start.write_text(json.dumps(campaign[-1]))
    return {
        "campaign": _write(tmp_path / "static", campaign),
        "up": _write(tmp_path / "up", up),
        "down": _write(tmp_path / "down", down),
        "start": start,
        "tmp": tmp_path,
    }


def _branch_polar(s, direction, alphas, to, start=None):
    argv = ["branch-polar", "--direction", direction, "--alphas-deg", *map(str, alphas)]
    argv += ["--summaries", str(s[direction]), "--campaign", str(s["campaign"]), "--to", str(to)]
    return main(argv + (["--start", str(start)] if start is not None else []))


def test_a_finished_branch_makes_its_polar_and_provenance(sweeps, capsys):
    """Below the branch the campaign's points, on it the branch's own; going down, the
    campaign's top angle it started from."""
    to = sweeps["tmp"] / "branches"
    assert _branch_polar(sweeps, "up", [14, 15, 16], to) == 0
    out = json.loads(capsys.readouterr().out)
    up = read_polar(to / "polar_up.csv")
    assert up.alpha_deg.tolist() == [*range(8, 17)]
    assert up.cl.tolist() == pytest.approx([*BELOW, 0.91, 0.92, 0.93], abs=1e-15)
    assert "upward static branch" in up.source
    prov = json.loads((to / "polar_up_provenance.json").read_text())
    assert prov["branch"] == "up" and prov["branch_angles_deg"] == [14, 15, 16]
    assert out["polar"] == str(to / "polar_up.csv") and out["angles_deg"] == [*range(8, 17)]
    assert _branch_polar(sweeps, "down", [15, 14], to, sweeps["start"]) == 0
    down = read_polar(to / "polar_down.csv")
    assert down.alpha_deg.tolist() == [*range(8, 17)]
    assert down.cl.tolist() == pytest.approx([*BELOW, 0.72, 0.71, 0.5], abs=1e-15)
    assert json.loads((to / "polar_down_provenance.json").read_text())["branch"] == "down"


@pytest.mark.parametrize(
    "direction, alphas, edit, start, needles",
    [
        ("up", [14, 15, 16, 17], None, None, ["up: no summary of 17 deg", "not finished"]),
        ("up", [16, 15, 14], None, None, ["upward branch runs its angles rising"]),
        ("up", [14, 16], None, None, ["a16.json: started from urans_a15", "not one branch"]),
        # a summary of another run in the middle of the branch
        ("up", [14, 15, 16], ("a15.json", "cases_up/urans_a99"), None, ["a15.json", "urans_a99"]),
        ("down", [15, 14], None, None, ["downward branch 15..14 deg needs the summary"]),
        # the first angle did not start from the summary given as its start
        ("down", [15, 14], None, "static/a15.json", ["a15.json: started from urans_a16"]),
    ],
)
def test_an_unfinished_or_mixed_branch_is_refused_and_nothing_written(
    sweeps, capsys, direction, alphas, edit, start, needles
):
    if edit is not None:
        path = sweeps[direction] / edit[0]
        d = json.loads(path.read_text())
        d["sweep"]["start"] = edit[1]
        path.write_text(json.dumps(d))
    to = sweeps["tmp"] / "branches"
    first = sweeps["tmp"] / start if start is not None else None
    assert _branch_polar(sweeps, direction, alphas, to, first) == 2
    err = capsys.readouterr().err
    for needle in needles:
        assert needle in err, err
    assert not to.exists() or not list(to.iterdir())  # no partial polar passed on


def _shifted(polar, above_deg, by):
    """``polar`` with its lift raised by ``by`` at and above ``above_deg`` (another state)."""
    from dataclasses import replace

    return replace(polar, cl=np.where(polar.alpha_deg >= above_deg, polar.cl + by, polar.cl))


def test_the_validation_is_redone_on_each_branch(tmp_path):
    """Each plunging case is set against each polar's own C_L,s(α*): a branch with 0.2 more
    lift past 16° moves ΔC̄_L at 20° by exactly −0.2 and leaves 0° alone; each polar gets its
    own model ranking."""
    from rom.analysis.validation import branch_validation

    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    config = {k: v for k, v in config.items() if k != "uncertainty"}  # bands: not tested here
    campaign = read_polar(SHELDAHL).window(0, 40)
    polars = {"campaign": tmp_path / "campaign.csv", "up": tmp_path / "up.csv"}
    polars["down"] = tmp_path / "down.csv"
    write_csv(campaign, polars["campaign"])
    write_csv(_shifted(campaign, 16, 0.2), polars["up"])
    write_csv(_shifted(campaign, 16, -0.1), polars["down"])
    cl_s = {a: float(np.interp(a, campaign.alpha_deg, campaign.cl)) for a in (0, 20)}
    plunges = [plunge_record(0.0, cl_s[0], 0.01), plunge_record(20.0, cl_s[20] + 0.3, 0.3)]
    table, ranking = branch_validation(polars, plunges, config)
    t = table.set_index(["polar", "alpha_star_deg"])
    assert len(t) == 6 and t.index.is_unique
    assert t.loc[("campaign", 20.0), "dCL_cfd"] == pytest.approx(0.3, abs=1e-12)
    assert t.loc[("up", 20.0), "CL_s_cfd"] == pytest.approx(cl_s[20] + 0.2, abs=1e-12)
    assert t.loc[("up", 20.0), "dCL_cfd"] == pytest.approx(0.1, abs=1e-12)
    assert t.loc[("down", 20.0), "dCL_cfd"] == pytest.approx(0.4, abs=1e-12)
    for name in ("up", "down"):  # the polars agree below 16°: so does the URANS side at 0°
        assert t.loc[(name, 0.0), "dCL_cfd"] == t.loc[("campaign", 0.0), "dCL_cfd"]
        # the models see the branch: its theory at 20° is not the campaign's
        assert t.loc[(name, 20.0), "dCL_theory"] != t.loc[("campaign", 20.0), "dCL_theory"]
    assert sorted(ranking["polar"].unique()) == ["campaign", "down", "up"]
    per_polar = ranking.groupby("polar")["column"].apply(sorted)
    assert per_polar["up"] == per_polar["campaign"] == per_polar["down"]


def test_the_hysteresis_figure_draws_both_branches_and_the_campaign():
    """Each panel: the campaign's points and both branches, from two degrees below the
    branch, with each polar's own values."""
    from rom.plots.urans import fig_static_hysteresis

    campaign = read_polar(SHELDAHL).window(0, 30)
    up, down = _shifted(campaign, 16, 0.2), _shifted(campaign, 16, -0.1)
    fig = fig_static_hysteresis(campaign, up, down, [16.0, 17.0, 18.0])
    for ax, coef in zip(fig.axes, ("cl", "cd"), strict=True):
        lines = ax.get_lines()
        assert len(lines) == 3
        for line, polar in zip(lines, (campaign, up, down), strict=True):
            keep = polar.alpha_deg >= 14.0
            assert np.array_equal(line.get_xdata(), polar.alpha_deg[keep])
            assert np.array_equal(line.get_ydata(), getattr(polar, coef)[keep])
