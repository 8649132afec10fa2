"""The regime validation (rom.analysis.regimes): models scored per regime of (k, A_eff), the
lag fitted on the other regimes, a case off the polar listed unscored with its reason."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

from rom.analysis.regimes import regime_validation
from rom.records import PlungeResult

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "cfd_cases/reference/coarse"


def _case(tmp_path: Path, alpha: float, k: float | None = None, a_eff: float | None = None):
    """A committed sweep case, re-labelled to another regime where asked (its URANS numbers
    stay: the test is about the bookkeeping, not the flow)."""
    d = json.loads((REFERENCE / f"plunge/a{alpha:g}.json").read_text())
    if k is not None:
        d["k"] = k
    if a_eff is not None:
        d["a_eff_deg"] = a_eff
    d["H"] = float(np.tan(np.radians(d["a_eff_deg"])) / d["k"])
    path = tmp_path / f"a{alpha:g}_k{d['k']:g}_aeff{d['a_eff_deg']:g}.json"
    path.write_text(json.dumps(d))
    return PlungeResult.from_json(path)


def test_each_regime_is_scored_apart_and_the_lag_comes_from_the_others(tmp_path):
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    plunges = [
        _case(tmp_path, 0),
        _case(tmp_path, 12),
        _case(tmp_path, 14, k=2.0),
        _case(tmp_path, 20, a_eff=10.0),  # 10..30°: past the polar's 25°
    ]
    table, ranking = regime_validation(REFERENCE / "polar.csv", plunges, config)
    scored = table[table["scored"]]
    assert sorted(scored["regime"].unique()) == ["k = 0.5, A_eff = 5°", "k = 2, A_eff = 5°"]
    off = table[~table["scored"]]
    assert len(off) == 1 and "leaves the polar" in off["not_scored_because"].iloc[0]
    assert set(ranking["regime"]) == {"all", *scored["regime"]}
    # the lag of the k = 2 case is the one fitted on the k = 0.5 cases, and the reverse
    row = ranking[(ranking["regime"] == "all") & ranking["column"].eq("dCL_kirchhoff_pchip_cv")]
    assert "leave-one-regime-out" in row["fitted_to_urans"].iloc[0]
    # recomputed here: the grid's lag that fits the k = 0.5 cases best is the k = 2 case's
    from rom.analysis.predict import Kinematics, ROMSettings, averaged
    from rom.analysis.ranking import SEPARATION_LAG_GRID
    from rom.polars import read_polar
    from rom.polars.fits import fit_polar, through_points

    points = through_points(fit_polar(read_polar(REFERENCE / "polar.csv", mirror=True)))
    polar = read_polar(REFERENCE / "polar.csv", mirror=True)
    others = [p for p in plunges[:2]]
    errors = []
    for tau in SEPARATION_LAG_GRID:
        e = []
        for p in others:
            kin = Kinematics(p.alpha_star_deg, H=p.H, k=p.k)
            r = averaged(
                points, kin, ROMSettings(stall_model="kirchhoff", tau1_hat=tau), method="finite"
            )
            cl_s = float(np.interp(p.alpha_star_deg, polar.alpha_deg, polar.cl))
            e.append((r["CL_mean"] - r["CL_s"]) - (p.CL_mean - cl_s))
        errors.append(np.sqrt(np.mean(np.square(e))))
    expected = SEPARATION_LAG_GRID[int(np.argmin(errors))]
    k2 = scored[scored["k"] == 2.0]
    assert k2["tau1_hat_cv"].iloc[0] == expected
