"""The workflow's library side: prediction tables, Theodorsen's function, LESP."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from records import plunge_record

from rom.analysis.tables import plunge_table
from rom.analysis.theodorsen import lesp_table, theodorsen
from rom.polars.fits import load_fit
from rom.records import mean_lift_uncertainty

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((ROOT / "config/config.yaml").read_text())


def test_no_suction_thrust_parameter_is_minus_curvature_times_tan(config):
    # §5.4: with k_S = 0 the bracket of (5.14) is C''_L,s tan α*, so χ_T = −C''_L,s tan α*
    name = config["active_polar_sets"][0]
    spec = config["polar_sets"][name]
    fit = load_fit(ROOT / spec["path"], spec)
    t = plunge_table(fit, config)
    expected = -t["d2CL_dalpha2"] * np.tan(np.radians(t["alpha_deg"]))
    np.testing.assert_allclose(t["chi_T_no_suction"], expected, rtol=1e-10, atol=1e-10)
    # and the variants differ where suction matters
    assert np.abs(t["chi_T_full_suction"] - t["chi_T_no_suction"]).max() > 1.0


def test_theodorsen_function_against_tabulated_values():
    # Theodorsen (1935) / Bisplinghoff, Ashley & Halfman tables: C(0.5), C(1.0)
    assert theodorsen(0.5) == pytest.approx(0.5979 - 0.1507j, abs=1e-4)
    assert theodorsen(1.0) == pytest.approx(0.5394 - 0.1003j, abs=1e-4)
    assert abs(theodorsen(200.0) - 0.5) < 1e-3  # C(∞) = 1/2
    with pytest.raises(ValueError):
        theodorsen(0.0)


def test_lesp_oscillates_about_sin_alpha_star(config):
    t = lesp_table(config)
    for a, g in t.groupby("alpha_star_deg"):
        lesp = g["lesp"].to_numpy()[:-1]  # one period without the repeated end point
        assert lesp.mean() == pytest.approx(np.sin(np.radians(a)), abs=1e-12)
        k = config["kinematics"]["k"]
        H = np.tan(np.radians(config["kinematics"]["a_eff_deg"])) / k
        amp = 0.5 * (lesp.max() - lesp.min())
        assert amp == pytest.approx(H * k * abs(theodorsen(k)), rel=1e-3)


def test_the_model_ranking_scores_every_model_on_the_same_cases():
    """model_ranking: RMS and largest error of each model's ΔC̄_L against the URANS column of
    the same table, the sign count leaving out the cases too small to have one, sorted best
    first; nothing is fitted to the URANS but what FITTED names."""
    from rom.analysis.ranking import FITTED, RANKED, model_ranking

    urans = np.array([0.0, -0.015, -0.062, 0.44, 0.49])
    table = pd.DataFrame({"dCL_cfd": urans})
    rng = np.random.default_rng(7)
    for i, (col, _, _) in enumerate(RANKED):
        table[col] = urans + rng.normal(0.0, 0.05 * (i + 1), urans.size)
    table["dCL_theory"] = -urans  # every sign wrong
    ranking = model_ranking(table).set_index("column")
    for col, _, _ in RANKED:
        err = table[col] - urans
        assert ranking.loc[col, "rms_dCL"] == pytest.approx(np.sqrt((err**2).mean()), rel=1e-12)
        assert ranking.loc[col, "max_abs_dCL"] == pytest.approx(err.abs().max(), rel=1e-12)
    assert ranking.loc["dCL_theory", "sign_agreement"] == "0/3"  # 0 and -0.015: below 0.02
    assert list(ranking["rms_dCL"]) == sorted(ranking["rms_dCL"])
    # nothing fitted to the URANS, but the cross-validated lag, which the table names
    fitted = ranking["fitted_to_urans"] != "nothing"
    assert set(ranking.index[fitted]) == set(FITTED) and (ranking["cases"] == 5).all()
    assert all("other half" in ranking.loc[c, "fitted_to_urans"] for c in FITTED)


def test_the_paper_lift_claims_are_set_against_the_most_refined_case():
    """refined_lift_comparison: per claimed angle, the case with the most cells (then steps)
    whose static point is on its own mesh; a finer case without one is passed over, an angle
    without any case is "not run"."""
    from rom.analysis.claims import refined_lift_comparison

    convergence = pd.DataFrame(
        {
            "alpha_star_deg": [15.0, 15.0, 15.0],
            "cells": [14300, 34000, 102000],
            "steps_per_cycle": [430, 430, 430],
            "level": ["coarse", "medium", "fine"],
            "time_scheme": ["Euler"] * 3,
            "CL_s": [1.125, 1.247, np.nan],
            "dCL": [-0.125, -0.044, np.nan],  # the fine case's static point is not in yet
        }
    )
    out = refined_lift_comparison(convergence).set_index("claim")
    assert out.loc["lift_15", "urans"] == "medium mesh (34000 cells), T/430, Euler"
    assert out.loc["lift_15", "size_ratio"] == pytest.approx(100 * -0.044 / 1.247 / -5.0)
    assert out.loc["lift_15", "verdict"] == "agrees in sign"
    assert out.loc["lift_20", "verdict"] == "not run" and "lift_0" not in out.index
    # with the table's uncertainties and a stationary case: ± its standard uncertainty, named
    convergence["dCL_u"] = [0.017, 0.005, np.nan]
    convergence["response"] = ["periodic", "stationary", "periodic"]
    convergence["averaged_from_cycle"] = [7, 5, 7]
    out = refined_lift_comparison(convergence).set_index("claim")
    assert out.loc["lift_15", "ours"] == "-3.5 % (ΔC̄_L -0.044 ± 0.005)"
    assert out.loc["lift_15", "urans"].endswith("no period: a stationary mean from cycle 5")


def test_the_cross_validated_lag_of_a_case_is_fitted_on_the_other_fold():
    """Each case's τ̂₁ is the grid lag that fits the other fold best, whatever fits itself:
    fold A (alternate cases from the first) is best at the grid's third lag, fold B at its
    sixth, so A's cases are predicted at the sixth and B's at the third."""
    from rom.analysis.ranking import (
        CROSS_VALIDATED,
        SEPARATION_LAG_GRID,
        cross_validated_lag,
        cross_validation_folds,
    )

    urans = np.array([0.0, -0.02, -0.06, 0.44, 0.51, 0.27])
    table = pd.DataFrame({"dCL_cfd": urans})
    fold_a, fold_b = cross_validation_folds(urans.size)
    best = {**dict.fromkeys(fold_a.tolist(), 2), **dict.fromkeys(fold_b.tolist(), 5)}
    lagged = [
        [
            ({"CL_mean": 1.0 + u + 0.01 * abs(j - best[i]), "CL_s": 1.0, "CD_mean": None}, 1.0)
            for j in range(len(SEPARATION_LAG_GRID))
        ]
        for i, u in enumerate(urans)
    ]
    out = cross_validated_lag(table, lagged)
    assert list(out["tau1_hat_cv"].iloc[fold_a]) == [SEPARATION_LAG_GRID[5]] * fold_a.size
    assert list(out["tau1_hat_cv"].iloc[fold_b]) == [SEPARATION_LAG_GRID[2]] * fold_b.size
    # so every case is scored 0.03 off (three grid steps from its own best)
    np.testing.assert_allclose(out[f"dCL_{CROSS_VALIDATED}"] - urans, 0.03, atol=1e-12)


def test_the_model_ranking_scores_mean_lift_drag_and_cost_where_a_model_has_them():
    """model_ranking's C̄_L error (the model's own C_L,s(α*) included), its ΔC̄_D error and drag
    sign (cases with |ΔC̄_D,URANS| < 0.002 left out), from the companion columns of each ranked
    model; a model of lift alone has no drag columns: NaN, not 0.  CPU times go to model_cost
    (median and largest per model), and out of the reproducible table."""
    from rom.analysis.ranking import model_cost, model_ranking, reproducible

    urans_dcl = np.array([0.01, 0.2, -0.1, 0.4])
    urans_dcd = np.array([-0.008, 0.001, 0.05, 0.13])
    table = pd.DataFrame(
        {
            "dCL_cfd": urans_dcl,
            "CL_mean_cfd": 1.0 + urans_dcl,
            "dCD_cfd": urans_dcd,
            # the theory: right ΔC̄_L, its lift curve 0.1 high, drag signs all flipped
            "dCL_theory": urans_dcl,
            "CL_mean_theory": 1.1 + urans_dcl,
            "dCD_theory": -urans_dcd,
            "cpu_ms_theory": [1.0, 2.0, 3.0, 50.0],
            # Øye: lift only
            "dCL_oye": urans_dcl + 0.3,
            "CL_mean_oye": 1.0 + urans_dcl + 0.3,
            "dCD_oye": np.nan,
        }
    )
    ranking = model_ranking(table).set_index("column")
    theory, oye = ranking.loc["dCL_theory"], ranking.loc["dCL_oye"]
    assert theory["rms_dCL"] == 0.0 and theory["rms_CL_mean"] == pytest.approx(0.1, rel=1e-12)
    assert theory["rms_dCD"] == pytest.approx(2 * np.sqrt((urans_dcd**2).mean()), rel=1e-12)
    assert theory["max_abs_dCD"] == pytest.approx(0.26, rel=1e-12)
    assert theory["sign_agreement_dCD"] == "0/3"  # 0.001 is below 0.002
    assert oye["rms_CL_mean"] == pytest.approx(0.3, rel=1e-12)
    assert np.isnan(oye["rms_dCD"]) and "cpu_ms_per_case" not in ranking
    cost = model_cost(table).set_index("column")
    assert list(cost.index) == ["dCL_theory"]  # Øye has no time in this table
    assert cost.loc["dCL_theory", "cpu_ms_median"] == 2.5  # one slow case does not set it
    assert cost.loc["dCL_theory", "cpu_ms_max"] == 50.0
    assert "cpu_ms_theory" not in reproducible(table) and "dCD_theory" in reproducible(table)
    assert theory["urans_in_band"] == "" and oye["urans_in_band"] == ""  # no bands given
    banded = table.assign(dCL_theory_lo=urans_dcl - [0.1, 0.0, 0.1, -0.1], dCL_theory_hi=urans_dcl)
    assert model_ranking(banded).set_index("column").loc["dCL_theory", "urans_in_band"] == "3/4"
    assert list(ranking.index) == ["dCL_theory", "dCL_oye"]


def test_urans_validation_signs_and_the_paper_comparison(config):
    """χ_T by (6.2) is thrust-positive (the printed sign is an erratum), and every claim of the
    paper's URANS study is judged only on cases that ran."""
    from rom.analysis.claims import paper_comparison
    from rom.analysis.validation import plunge_validation
    from rom.polars import read_polar

    path = ROOT / "resources/polars/naca0012_re700000_sheldahl1981.csv"
    polar = read_polar(path)

    def static(a):
        return float(np.interp(a, polar.alpha_deg, polar.cl)), float(
            np.interp(a, polar.alpha_deg, polar.cd)
        )

    q = np.tan(np.radians(5.0)) ** 2 / 4  # H²k²/4 with Hk = tan A_eff
    plunges = []
    cases = [(0, 0.0, -0.2 * q), (14, -0.01, -q), (15, -0.05, 3 * q), (16, -0.02, 9 * q)]
    cases += [(17, 0.0, 5 * q), (18, 0.01, 2 * q), (20, 0.3, 2 * q)]
    for a, dcl, dcd in cases:
        cl, cd = static(a)
        plunges.append(plunge_record(float(a), cl + dcl, cd + dcd))
    no_bands = {k: v for k, v in config.items() if k != "uncertainty"}  # not what is tested here
    table, _, _ = plunge_validation(path, plunges, no_bands)
    t = table.set_index("alpha_star_deg")
    assert t.loc[0.0, "chi_T_cfd"] == pytest.approx(0.2, rel=1e-9)  # less drag: thrust, χ_T > 0
    assert t.loc[16.0, "chi_T_cfd"] == pytest.approx(-9.0, rel=1e-9)
    assert t.loc[20.0, "dCL_cfd"] == pytest.approx(0.3, abs=1e-12)
    # Øye's model at no amplitude of its own: the lift change is its, and finite
    assert np.isfinite(t["dCL_oye"]).all() and np.isfinite(t["dCL_oye_pchip"]).all()
    assert abs(t.loc[0.0, "dCL_oye"]) < 1e-6  # symmetric about α* = 0: no mean change
    verdict = paper_comparison(table, {20.0: True, 15.0: False}).set_index("claim")["verdict"]
    assert verdict["lift_20"] == "agrees in sign" and verdict["lift_15"] == "agrees in sign"
    assert verdict["lift_0"] == "agrees" and verdict["drag_peak"] == "agrees"
    assert verdict["thrust_pre_stall"] == "agrees" and verdict["lev"] == "agrees"
    assert verdict["thrust_18"] == "disagrees"  # χ_T(18°) = −2 here
    # every number names the mesh and step it was computed on
    urans = paper_comparison(table)["urans"]
    assert (urans == "coarse mesh (14300 cells), T/430, Euler").all()
    size = paper_comparison(table).set_index("claim")["size_ratio"]
    assert size["lift_20"] == pytest.approx(100 * 0.3 / static(20)[0] / 40.6, rel=1e-9)
    assert size["lift_15"] == pytest.approx(100 * -0.05 / static(15)[0] / -5.0, rel=1e-9)
    assert size.drop(["lift_20", "lift_15"]).isna().all()  # no size stated: none compared
    partial = table[table["alpha_star_deg"].isin([0.0, 15.0, 20.0])]
    verdict = paper_comparison(partial).set_index("claim")["verdict"]
    # claims whose cases did not run are never judged, let alone counted as agreeing
    assert (verdict[["drag_peak", "thrust_pre_stall", "thrust_18", "lev"]] == "not run").all()
    flipped = table.assign(dCL_cfd=-table["dCL_cfd"])
    verdict = paper_comparison(flipped).set_index("claim")["verdict"]
    assert verdict["lift_20"] == "disagrees" and verdict["lev"] == "not run"


def test_the_quasi_steady_lift_change_of_a_polar():
    """On C_L = 2πα + cα² (α in rad, points every 1°) the quasi-steady mean over
    α_eff = α* − arctan(Hk sin θ) exceeds C_L(α*) by c⟨arctan²(Hk sin θ)⟩ (the linear part
    averages out), up to the error of the chords between the points, at most max|C″|h²/8 =
    |c|h²/4 (h = 1°)."""
    from scipy.integrate import quad

    from rom.analysis.validation import quasi_steady_lift_change
    from rom.polars import Polar, PolarError

    c = -4.0
    deg = np.arange(0.0, 26.0)
    a = np.radians(deg)
    polar = Polar(deg, 2 * np.pi * a + c * a**2, 0.01 + 0 * a, source="quadratic")
    H, k = np.tan(np.radians(5.0)) / 0.5, 0.5
    mean_sq = quad(lambda t: np.arctan(H * k * np.sin(t)) ** 2, 0, 2 * np.pi)[0] / (2 * np.pi)
    got = quasi_steady_lift_change(polar, 12.0, H, k)
    assert got == pytest.approx(c * mean_sq, abs=abs(c) * np.radians(1.0) ** 2 / 4)
    with pytest.raises(PolarError, match="beyond the polar"):
        quasi_steady_lift_change(polar, 22.0, H, k)


def test_cycles_to_periodicity():
    from rom.analysis.urans_cases import cycles_to_periodicity

    means = {"CL": [1.0, 0.5, 0.51, 0.511, 0.5111], "CD": [0.02] * 5}
    assert cycles_to_periodicity(means, 0.02) == 3  # cycle 3 is within 0.01 of 2, and so on
    assert cycles_to_periodicity(means, 1e-3) == 5
    alternating = {"CL": [0.0, 0.1, 0.0, 0.1], "CD": [0.0] * 4}
    assert cycles_to_periodicity(alternating, 0.05) is None
    assert cycles_to_periodicity(alternating, 0.05, period=2) == 3  # a period-2 response


def test_a_missing_reference_directory_is_a_config_error(config):
    from rom.config import ConfigError, check_config

    bad = {**config, "cfd": {**config["cfd"], "enabled": False, "reference": "no/such/dir"}}
    with pytest.raises(ConfigError, match="cfd.reference: .*no/such/dir is not a directory"):
        check_config(bad, ROOT)
    check_config({**config, "cfd": {**config["cfd"], "reference": None}}, ROOT)  # none: fine


def test_a_missing_mesh_reference_is_a_config_error(config):
    from rom.config import ConfigError, check_config

    meshes = {"coarse": "cfd_cases/reference/coarse", "medium": "no/such/medium"}
    bad = {**config, "cfd": {**config["cfd"], "mesh_references": meshes}}
    with pytest.raises(ConfigError, match="cfd.mesh_references.medium: .*no/such/medium is not"):
        check_config(bad, ROOT)


def test_a_lesp_angle_off_an_active_polar_names_the_set_and_the_fix(config):
    from rom.config import ConfigError, check_config

    bad = {**config, "lesp": {**config["lesp"], "alpha_star_deg": [15.0, 40.0]}}
    with pytest.raises(ConfigError, match=r"40 deg lies outside polar set .*leave .* out of"):
        check_config(bad, ROOT)


def test_a_run_on_limit_below_the_cycles_is_a_config_error(config):
    from rom.config import ConfigError, check_config

    bad = {**config, "cfd": {**config["cfd"], "cycles": 8, "max_cycles": 6}}
    with pytest.raises(ConfigError, match="cfd.max_cycles = 6 is below cfd.cycles = 8"):
        check_config(bad, ROOT)


def test_a_longest_static_run_below_the_first_is_a_config_error(config):
    """The static URANS window runs from urans_time to urans_max_time: a maximum below the
    first run cannot be met, said before a case is written (run_static would refuse it only
    when the job starts)."""
    from rom.config import ConfigError, check_config

    bad = {**config, "cfd": {**config["cfd"], "urans_max_time": 60.0}}
    with pytest.raises(ConfigError, match="cfd.urans_max_time = 60 is below cfd.urans_time = 120"):
        check_config(bad, ROOT)
    for longest in (None, 120.0, 240.0):
        check_config({**config, "cfd": {**config["cfd"], "urans_max_time": longest}}, ROOT)


@pytest.mark.parametrize(
    "study,needle",
    [
        ({"level": "coarse", "alpha_deg": [2]}, "needs a second level"),
        ({"level": "medium", "alpha_deg": [2, 2.5]}, r"\[2.5\] deg not in cfd.static_alpha_deg"),
    ],
)
def test_a_mesh_study_without_a_comparison_is_a_config_error(config, study, needle):
    from rom.config import ConfigError, check_config

    cfd = {**config["cfd"], "level": "coarse", "static_alpha_deg": [0, 2, 4], "mesh_study": study}
    with pytest.raises(ConfigError, match=needle):
        check_config({**config, "cfd": cfd}, ROOT)


def test_mesh_sensitivity_pairs_angles_and_refuses_a_missing_base():
    from rom.analysis.urans_cases import mesh_sensitivity

    def summary(a, cl, cd, level, cells):
        prov = {"solver": "v", "turbulence_model": "SST", "mesh_level": level, "cells": cells}
        return {"alpha_deg": a, "CL": cl, "CD": cd, "method": "steady", "provenance": prov}

    base = [summary(a, cl, 0.01, "coarse", 10) for a, cl in ((0, 0.0), (4, 0.4), (8, 0.8))]
    study = [summary(8, 0.84, 0.011, "medium", 30), summary(0, 0.01, 0.0105, "medium", 30)]
    table, levels = mesh_sensitivity(base, study)
    assert table["alpha_deg"].tolist() == [0, 8]
    assert table["dCL_pct"].iloc[1] == pytest.approx(5.0)  # (0.84 - 0.8)/0.8
    assert np.isnan(table["dCL_pct"].iloc[0])  # |C_L| < 0.05: no relative change
    assert table["dCL"].iloc[0] == pytest.approx(0.01)
    assert table["dCD_pct"].tolist() == pytest.approx([5.0, 10.0])
    assert (levels["base"]["cells"], levels["study"]["cells"]) == (10, 30)
    with pytest.raises(ValueError, match=r"no base-level summary at \[6\]"):
        mesh_sensitivity(base, [summary(6, 0.6, 0.01, "medium", 30)])


def test_campaign_cost_totals_and_an_unknown_time():
    from rom.analysis.urans_cases import campaign_cost

    def prov(cpu, wall):
        return {"cells": 100, "wall_time_s": wall, **({} if cpu is None else {"cpu_time_s": cpu})}

    statics = [
        {"alpha_deg": 2, "method": "steady", "provenance": prov(60.0, 61.0)},
        {"alpha_deg": 20, "method": "URANS", "provenance": prov(1000.0, 1100.0)},
    ]
    plunges = [{"alpha_star_deg": 15, "cycles_run": 8, "provenance": prov(700.0, 750.0)}]
    t = campaign_cost(statics, plunges).set_index("case")
    assert t.loc["total static", "cpu_time_s"] == 1060.0
    assert t.loc["total", ["cpu_time_s", "wall_time_s"]].tolist() == [1760.0, 1911.0]
    statics[0]["provenance"] = prov(None, 61.0)  # a summary without its CPU time
    t = campaign_cost(statics, plunges).set_index("case")
    assert np.isnan(t.loc["total", "cpu_time_s"]) and t.loc["total", "wall_time_s"] == 1911.0


def test_the_mean_angles_of_a_narrower_polar_follow_it(config, tmp_path):
    """A polar to 25 deg cannot carry α* up to 25 deg with A_eff = 5 deg: without a grid of
    its own the set keeps the global grid's α* whose oscillation stays on it (0..20 deg, the
    global lattice); a grid of its own that leaves the polar is refused with the remedy; the
    other set keeps the whole grid."""
    from rom.config import ConfigError, alpha_grid, check_config, polar_set_config

    a = np.arange(0.0, 26.0)
    pd.DataFrame({"alpha_deg": a, "cl": 0.1 * a, "cd": 0.01 + 0.001 * a**2}).to_csv(
        tmp_path / "p.csv", index=False
    )
    spec = {**config["polar_sets"]["naca0012_re7e5_sheldahl"], "path": str(tmp_path / "p.csv")}
    cfg = {
        **config,
        "polar_sets": {**config["polar_sets"], "narrow": spec},
        "active_polar_sets": ["naca0012_re7e5_sheldahl", "narrow"],
        "alpha_grid": {"start_deg": -0.3, "stop_deg": 25.0, "step_deg": 0.7},
        "kinematics": {**config["kinematics"], "a_eff_deg": 5.0},
        "lesp": {**config["lesp"], "alpha_star_deg": [15.0]},
    }
    ranges = check_config(cfg, ROOT)
    assert ranges["narrow"] == (-25.0, 25.0)  # mirrored
    grid = alpha_grid(polar_set_config(cfg, "narrow", ranges["narrow"]))
    lattice = np.arange(-0.3, 25.0 + 1e-9, 0.7)
    assert np.allclose(grid, lattice[lattice <= 20.0 + 1e-9])
    wide = alpha_grid(
        polar_set_config(cfg, "naca0012_re7e5_sheldahl", ranges["naca0012_re7e5_sheldahl"])
    )
    assert np.allclose(wide, lattice)
    # without mirror the low end follows too: α* from 5 deg
    cfg["polar_sets"]["narrow"] = {**spec, "mirror": False}
    ranges = check_config(cfg, ROOT)
    low = alpha_grid(polar_set_config(cfg, "narrow", ranges["narrow"]))
    assert low[0] >= 5.0 - 1e-9 and low[0] - 0.7 < 5.0
    # a grid of its own is the user's word: refused when it leaves the polar
    cfg["polar_sets"]["narrow"] = {**spec, "alpha_grid": {"start_deg": 0.0, "stop_deg": 22.0}}
    with pytest.raises(ConfigError, match=r"polar_sets.narrow.alpha_grid.*drop it") as err:
        check_config(cfg, ROOT)
    assert "mirror: true" not in str(err.value)  # already set: not suggested
    # nothing left: the message names the polar's range and the amplitude
    cfg["polar_sets"]["narrow"] = spec
    cfg["kinematics"]["a_eff_deg"] = 26.0
    with pytest.raises(ConfigError, match=r"'narrow' covers -25..25 deg: no mean angle"):
        check_config(cfg, ROOT)


def test_a_file_polar_set_needs_no_tool_keys_and_a_missing_tool_is_refused(config, monkeypatch):
    from rom import config as rc

    spec = config["polar_sets"]["naca0012_re7e5_sheldahl"]
    assert not {"mach", "n_crit", "alpha_deg"} & set(spec)  # the shipped file sets omit them
    rc.check_config(config, ROOT)
    tool = {**spec, "source": "xfoil"}
    del tool["path"]
    cfg = {**config, "polar_sets": {"x": tool}, "active_polar_sets": ["x"]}
    # a tool needs its flow conditions and angles: the schema says so, naming the set
    import yaml

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    problem = rc.schema_problem(cfg, schema)
    assert problem.startswith("polar_sets.x:") and "'mach' is a required property" in problem
    assert rc.schema_problem({**config}, schema) is None  # the file sets need none of them
    monkeypatch.setattr(rc.shutil, "which", lambda name: None)
    with pytest.raises(rc.ConfigError, match=r"polar_sets.x.source: xfoil is not installed.*apt"):
        rc.check_config(cfg, ROOT)
    cfg["polar_sets"]["x"] = {**tool, "source": "neuralfoil"}
    monkeypatch.setattr(rc.importlib.util, "find_spec", lambda name: None)
    with pytest.raises(rc.ConfigError, match=r"neuralfoil is not installed.*\[sources\]"):
        rc.check_config(cfg, ROOT)


def test_a_config_error_is_one_line_naming_the_key_and_its_nearest_valid_spelling(config):
    import copy

    import yaml

    from rom.config import schema_problem

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    assert schema_problem(config, schema) is None
    bad = copy.deepcopy(config)
    bad["kinematics"]["a_eff_degs"] = 5.0
    msg = schema_problem(bad, schema)
    assert msg.startswith("unknown key kinematics.a_eff_degs; did you mean kinematics.a_eff_deg?")
    assert "\n" not in msg
    bad = copy.deepcopy(config)
    bad["polar_sets"]["naca0012_re7e5_sheldahl"]["smoothingg"] = 1.0
    assert "did you mean polar_sets.naca0012_re7e5_sheldahl.smoothing?" in schema_problem(
        bad, schema
    )
    bad = copy.deepcopy(config)
    bad["kinematics"]["k"] = -1
    assert schema_problem(bad, schema).startswith("kinematics.k = -1:")


def test_command_line_overrides_arrive_typed(config):
    """Snakemake reads nested --config values as text; numbers come back where the schema
    wants numbers, and text stays text."""
    import copy

    import yaml

    from rom.config import typed_overrides

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    cfg = copy.deepcopy(config)
    cfg["kinematics"]["k"] = "1.0"
    cfg["lesp"]["alpha_star_deg"] = ["15", "18.5"]
    cfg["rom"]["k_alphadot"] = "null"
    cfg["polar_sets"]["naca0012_re7e5_sheldahl"]["airfoil"] = "0012"
    cfg["verification"]["quick"] = "true"
    typed_overrides(cfg, schema)
    assert cfg["kinematics"]["k"] == 1.0 and cfg["lesp"]["alpha_star_deg"] == [15, 18.5]
    assert cfg["rom"]["k_alphadot"] is None and cfg["verification"]["quick"] is True
    assert cfg["polar_sets"]["naca0012_re7e5_sheldahl"]["airfoil"] == "0012"


def test_grid_convergence_index_of_solutions_in_the_asymptotic_range():
    """f(h) = f* + C h^p exactly: Richardson's error of the finest solution is its true error,
    the observed order is p, and the GCI is the safety factor times that error (Roache)."""
    from rom.analysis.gci import grid_convergence_index

    exact, c, p, r = 2.0, 0.3, 2.0, 2.0
    f = [exact + c * h**p for h in (1.0, 1 / r, 1 / r**2)]
    three = grid_convergence_index(f, r)
    assert three["order"] == pytest.approx(p, rel=1e-12) and three["observed"] == 1.0
    assert three["extrapolated"] == pytest.approx(exact, rel=1e-12)
    assert three["gci"] == pytest.approx(1.25 * (f[-1] - exact) / f[-1], rel=1e-12)
    two = grid_convergence_index(f[1:], r, order=p)  # two solutions: the formal order, factor 3
    assert two["error_fine"] == pytest.approx(exact - f[-1], rel=1e-12)
    assert two["gci"] == pytest.approx(3 * (f[-1] - exact) / f[-1], rel=1e-12)
    with pytest.raises(ValueError, match="monotonically"):
        grid_convergence_index([1.0, 1.2, 1.1], r)
    with pytest.raises(ValueError, match="formal order"):
        grid_convergence_index(f[1:], r)


def test_three_solutions_with_a_formal_order_take_the_observed_one_only_where_they_agree():
    """Oberkampf & Roy's rule: with the scheme's formal order p_f given, an observed order
    within 10 % of it is taken as p_f with the factor 1.25; any other is bounded to
    [0.5, p_f] with the factor 3. Made as f* + C hᵖ, the solutions' observed order is p, and
    the fine solution's GCI is the factor times |f₁ − f₂| / (r^p_used − 1) / |f₁|."""
    from rom.analysis.gci import grid_convergence_index

    exact, c, r, formal = 1.12, -0.05, 1.5, 2.0
    for p, used, factor in ((2.1, 2.0, 1.25), (5.4, 2.0, 3.0), (1.2, 1.2, 3.0), (0.3, 0.5, 3.0)):
        f = [exact + c * h**p for h in (r**2, r, 1.0)]
        g = grid_convergence_index(f, r, order=formal)
        assert g["observed_p"] == pytest.approx(p, rel=1e-10), p
        assert (g["order"], g["safety_factor"]) == pytest.approx((used, factor)), p
        assert g["observed"] == float(used == p)
        error = (f[2] - f[1]) / (r**used - 1)
        assert g["gci"] == pytest.approx(factor * abs(error) / abs(f[2]), rel=1e-12), p
        assert g["extrapolated"] == pytest.approx(f[2] + error, rel=1e-12), p
        assert g["gci_coarser"] == pytest.approx(factor * abs(error) * r**used / abs(f[1]))
    # without a formal order the observed one is taken as it is (Roache: factor 1.25)
    f = [exact + c * h**5.4 for h in (r**2, r, 1.0)]
    g = grid_convergence_index(f, r)
    assert (g["order"], g["safety_factor"], g["observed"]) == pytest.approx((5.4, 1.25, 1.0))
    assert g["extrapolated"] == pytest.approx(exact, rel=1e-10)
    # two solutions have no observed order
    assert np.isnan(grid_convergence_index(f[1:], r, order=formal)["observed_p"])


def test_the_observed_order_of_meshes_refined_by_unequal_ratios():
    """The coarse, medium and fine levels refine by √(34000/14300) and then √(77056/34000):
    with f(h) = f* + C hᵖ exactly, the order solved from the two changes is p and the
    extrapolation f* for any p (Celik et al. 2008), to the root finder's tolerance; a constant
    ratio's closed form, ln(ε₃₂/ε₂₁)/ln r, is the same root."""
    from cfd_cases.mesh import LEVELS, cell_count
    from rom.analysis.gci import grid_convergence_index, observed_order

    cells = [cell_count(LEVELS[n]) for n in ("coarse", "medium", "fine")]
    ratios = [np.sqrt(cells[1] / cells[0]), np.sqrt(cells[2] / cells[1])]
    assert ratios[0] != pytest.approx(ratios[1], rel=1e-3)  # unequal: the case solved here
    h = [ratios[0] * ratios[1], ratios[1], 1.0]  # coarse → fine, the finest 1
    exact, c = 1.2, -0.4
    for p in (0.6, 1.0, 2.0, 3.5):
        f = [exact + c * x**p for x in h]
        g = grid_convergence_index(f, ratios)
        assert g["order"] == pytest.approx(p, rel=1e-10) and g["observed"] == 1.0
        assert g["extrapolated"] == pytest.approx(exact, rel=1e-10)
        # the medium solution's GCI from the same extrapolation: its error C h₂ᵖ
        assert g["gci_coarser"] == pytest.approx(1.25 * abs(c * h[1] ** p / f[1]), rel=1e-9)
        equal = [exact + c * x**p for x in (4.0, 2.0, 1.0)]
        assert observed_order(equal, [2.0, 2.0]) == pytest.approx(p, rel=1e-12)
    # a change that grows with refinement (for unequal ratios: grows more than the ratios
    # allow at p → 0) is not convergence: refused, not a negative or vanishing order
    for f, r in (([1.0, 1.1, 1.3], [2.0, 2.0]), ([1.0, 1.1, 1.2], ratios)):
        with pytest.raises(ValueError, match="no positive observed order"):
            grid_convergence_index(f, r)
    with pytest.raises(ValueError, match="for each refinement"):
        grid_convergence_index([1.0, 1.1, 1.15], [1.5])
    # a coarse change 1e14 times the fine one (an order near 80) is no order: refused
    with pytest.raises(ValueError, match="observed order above 64"):
        grid_convergence_index([0.0, 1.0, 1.0 + 1e-14], ratios)


def test_a_convergence_series_reads_its_ratios_from_the_summaries(tmp_path):
    """``"cells"``: three meshes of one step, h ∝ N^(-1/2); ``"steps"``: two steps of one
    mesh. Solutions made as f* + C hᵖ on those h give back p and f*; a "cells" series whose
    cases also differ in the step refines two things and is refused, naming the series."""
    import json

    from rom.analysis.convergence import convergence_study

    (tmp_path / "s").mkdir()
    cells, p, exact = [14300, 34000, 77056], 1.7, 1.0
    h = [(cells[-1] / n) ** 0.5 for n in cells]
    cases = []
    for n, x in zip(cells, h, strict=True):
        summary = _plunge_summary(exact + 0.2 * x**p, 0.4, 430, 10.0)
        summary["provenance"]["cells"] = n
        (tmp_path / "s" / f"m{n}.json").write_text(json.dumps(summary))
        cases.append({"label": f"N{n}", "plunge": f"s/m{n}.json", "static": "s/static.json"})
    (tmp_path / "s" / "t860.json").write_text(json.dumps(_plunge_summary(1.1, 0.4, 860, 20.0)))
    cases.append({"label": "T860", "plunge": "s/t860.json", "static": "s/static.json"})
    (tmp_path / "s" / "static.json").write_text(json.dumps(_static_summary(0.6, 0.25)))
    series = [
        {"name": "mesh", "labels": ["N14300", "N34000", "N77056"], "ratio": "cells"},
        {"name": "step", "labels": ["N14300", "T860"], "ratio": "steps", "order": 1},
    ]
    manifest = tmp_path / "cases.json"
    manifest.write_text(json.dumps({"cases": cases, "series": series}))
    _, gcis = convergence_study(manifest)
    mesh = next(g for g in gcis if g["series"] == "mesh" and g["quantity"] == "CL_mean")
    assert mesh["order"] == pytest.approx(p, rel=1e-10)
    assert mesh["extrapolated"] == pytest.approx(exact, rel=1e-10)
    step = next(g for g in gcis if g["series"] == "step" and g["quantity"] == "CL_mean")
    f430 = exact + 0.2 * h[0] ** p  # halved step (ratio 860/430 = 2), first order
    assert step["extrapolated"] == pytest.approx(1.1 + (1.1 - f430))
    series[0]["labels"] = ["N14300", "N34000", "T860"]
    manifest.write_text(json.dumps({"cases": cases, "series": series}))
    with pytest.raises(ValueError, match="'mesh': ratio 'cells' refines one thing"):
        convergence_study(manifest)


def test_a_static_point_on_a_finer_level_gives_the_static_lift_s_observed_order(tmp_path):
    """A fine level with only its static point (``"plunge": null``): its row has the static's
    mesh and C_L,s and NaN for every plunge column; a series of ``quantities`` ["CL_s"] over
    three meshes gives C_L,s's observed order and limit, made here as f* + C hᵖ on those h;
    the plunge's means of the same three levels say the fine one has no plunge yet; the paper
    comparison takes the most refined case with a plunge; a combination takes only what all
    its series refine (the time step refines no static point)."""
    import json

    from rom.analysis.claims import refined_lift_comparison
    from rom.analysis.convergence import convergence_study, gci_table

    (tmp_path / "s").mkdir()
    cells, p, exact = [14300, 34000, 77056], 1.6, 0.95
    h = [(cells[-1] / n) ** 0.5 for n in cells]
    cases = []
    for i, (n, x) in enumerate(zip(cells, h, strict=True)):
        static = _static_summary(exact - 0.3 * x**p, 0.25)
        static["provenance"]["cells"] = n
        (tmp_path / "s" / f"static{n}.json").write_text(json.dumps(static))
        case = {"label": f"N{n}", "plunge": None, "static": f"s/static{n}.json"}
        if i < 2:  # the fine level's plunge is still to run
            plunge = _plunge_summary(1.2 + 0.1 * i, 0.4, 430, 10.0)
            plunge["provenance"]["cells"] = n
            (tmp_path / "s" / f"plunge{n}.json").write_text(json.dumps(plunge))
            case["plunge"] = f"s/plunge{n}.json"
        cases.append(case)
    (tmp_path / "s" / "t860.json").write_text(json.dumps(_plunge_summary(1.1, 0.4, 860, 20.0)))
    cases.append({"label": "T860", "plunge": "s/t860.json", "static": "s/static14300.json"})
    labels = [f"N{n}" for n in cells]
    series = [
        {"name": "static", "labels": labels, "ratio": "cells", "quantities": ["CL_s"]},
        {"name": "plunge", "labels": labels, "ratio": "cells"},
        {
            "name": "mesh",
            "labels": labels[:2],
            "ratio": "cells",
            "order": 2,
            "quantities": ["CL_mean", "CD_mean", "dCL", "CL_s"],
        },
        {"name": "step", "labels": ["N14300", "T860"], "ratio": "steps", "order": 1},
    ]
    combined = [{"name": "both", "series": ["mesh", "step"]}]
    manifest = tmp_path / "cases.json"
    manifest.write_text(json.dumps({"cases": cases, "series": series, "combined": combined}))
    table, gcis = convergence_study(manifest)
    fine = table.set_index("case").loc["N77056"]
    assert (fine["level"], fine["cells"], fine["CL_s"]) == ("coarse", 77056, exact - 0.3)
    plunge_columns = ["CL_mean", "CD_mean", "dCL", "chi_T", "steps_per_cycle"]
    assert np.isnan(fine[plunge_columns].astype(float)).all()
    by = {(g["series"], g["quantity"]): g for g in gcis}
    static = by["static", "CL_s"]
    assert static["order"] == pytest.approx(p, rel=1e-10) and static["observed"] == 1.0
    assert static["extrapolated"] == pytest.approx(exact, rel=1e-10)
    assert [q for s, q in by if s == "static"] == ["CL_s"]
    assert "['N77056']: no plunge on that level yet" in by["plunge", "CL_mean"]["error"]
    assert "no plunge or no static" in by["plunge", "dCL"]["error"]
    assert by["mesh", "CL_s"]["values"] == pytest.approx([exact - 0.3 * x**p for x in h[:2]])
    assert [q for s, q in by if s == "both"] == ["CL_mean", "CD_mean", "dCL"]
    rows = gci_table(gcis).set_index(["series", "quantity"])  # the report's table of them
    assert len(rows) == len(gcis)
    row = rows.loc[("static", "CL_s")]
    assert row["observed_order"] and row["gci_percent"] == 100 * static["gci"]
    assert row["solutions"].count(" → ") == 2 and row["no_gci_because"] == ""
    assert "no plunge" in rows.loc[("plunge", "CL_mean"), "no_gci_because"]
    assert np.isnan(rows.loc[("plunge", "CL_mean"), "gci_percent"])
    assert rows.loc[("both", "CL_mean"), "combines"] == "mesh; step"
    urans = refined_lift_comparison(table)["urans"].tolist()  # the 20° and 15° claims
    assert "(34000 cells)" in urans[0] and urans[1] == ""  # not 77056: no plunge there
    series[3]["labels"] = ["N77056", "T860"]  # a step series through a static point
    manifest.write_text(json.dumps({"cases": cases, "series": series}))
    with pytest.raises(ValueError, match=r"'step': ratio 'steps', but \['N77056'\] have no "):
        convergence_study(manifest)
    series[0]["quantities"] = ["CL_static"]
    manifest.write_text(json.dumps({"cases": cases, "series": series}))
    with pytest.raises(ValueError, match=r"'static' refines unknown quantities \['CL_static'\]"):
        convergence_study(manifest)
    cases[2]["static"] = None
    manifest.write_text(json.dumps({"cases": cases, "series": series}))
    with pytest.raises(ValueError, match="'N77056' names neither a plunge nor a static"):
        convergence_study(manifest)


def _plunge_summary(cl, cd, steps, cpu):
    """A plunging summary as cfd_cases.campaign writes it (the keys the tables read)."""
    return {
        "alpha_star_deg": 20.0,
        "k": 0.5,
        "H": 0.2,
        "CL_mean": cl,
        "CD_mean": cd,
        "cycles_run": 4,
        "periodicity": 1e-3,
        "periodicity_tolerance": 5e-3,
        "response_period_cycles": 1,
        "cycle_means": {"CL": [1.5, 1.2, 1.1, 1.1], "CD": [0.3, 0.4, 0.4, 0.4]},
        "last_cycle": {"t_over_T": [0.0, 0.5], "CL": [cl, cl], "CD": [cd, cd]},
        "provenance": {
            "mesh_level": "coarse",
            "cells": 14300,
            "first_cell": 1e-4,
            "steps_per_cycle": steps,
            "cpu_time_s": cpu,
        },
        "spec": {"time_scheme": "Euler"},
    }


def _static_summary(cl, cd):
    """A static summary as cfd_cases.campaign writes it (the keys its record requires)."""
    return {
        "alpha_deg": 20.0,
        "CL": cl,
        "CD": cd,
        "CL_std": 0.01,
        "CD_std": 0.005,
        "method": "transient pimpleFoam URANS",
        "window": [60.0, 120.0],
        "samples": 6000,
        "settling_change": 1e-4,
        "provenance": {"mesh_level": "coarse", "cells": 14300},
    }


def test_plunge_convergence_rows_follow_the_definitions():
    """χ_T by (6.2) and ΔC̄_L from the summaries' own numbers, computed here by hand."""
    from rom.analysis.convergence import plunge_convergence

    plunge = _plunge_summary
    static = _static_summary(0.6, 0.25)
    t = plunge_convergence(
        {
            "T/430": (plunge(1.1, 0.4, 430, 10.0), static),
            "T/860": (plunge(1.0, 0.38, 860, 20.0), static),
        }
    )
    q = 0.2**2 * 0.5**2 / 4
    assert list(t["case"]) == ["T/430", "T/860"]
    assert t["chi_T"].tolist() == pytest.approx([-(0.4 - 0.25) / q, -(0.38 - 0.25) / q])
    assert t["dCL"].tolist() == pytest.approx([0.5, 0.4])
    assert t["periodic_from_cycle"].tolist() == [4, 4]  # cycle 4 first repeats the one before
    # a periodic mean is uncertain by its last change; ΔC̄_L adds the static mean's
    assert t["CL_mean_u"].tolist() == [1e-3, 1e-3]
    assert t["dCL_u"].tolist() == pytest.approx([np.hypot(1e-3, mean_lift_uncertainty(static))] * 2)
    # a stationary response: its standard errors, no period and no cycle it repeats from
    stationary = plunge(1.2, 0.45, 430, 30.0) | {
        "response": "stationary",
        "averaged_from_cycle": 5,
        "CL_mean_se": 0.02,
        "CD_mean_se": 0.01,
    }
    row = plunge_convergence({"medium": (stationary, static)}).iloc[0]
    assert (row["response"], row["averaged_from_cycle"]) == ("stationary", 5)
    assert np.isnan(row["response_period_cycles"]) and np.isnan(row["periodic_from_cycle"])
    assert (row["CL_mean_u"], row["CD_mean_u"]) == (0.02, 0.01)


def test_a_refinement_within_the_noise_and_two_directions_combined(tmp_path):
    """A mesh pair whose finer solution is a stationary mean (standard error 0.03) moves C̄_L
    by 0.04: within 2 standard errors, so the GCI is flagged as measuring noise; it moves C̄_D
    by 0.05 against 0.01, outside. Mesh (order 2, r = 1.5) and time step (order 1, r = 2)
    combine in quadrature: √(GCI_mesh² + GCI_time²) (ASME V&V 20, independent sources)."""
    import json

    from rom.analysis.convergence import convergence_study

    (tmp_path / "s").mkdir()
    medium = _plunge_summary(1.14, 0.45, 430, 30.0) | {
        "response": "stationary",
        "averaged_from_cycle": 5,
        "CL_mean_se": 0.03,
        "CD_mean_se": 0.01,
    }
    for name, d in {
        "c430": _plunge_summary(1.1, 0.4, 430, 10.0),
        "c860": _plunge_summary(1.0, 0.38, 860, 20.0),
        "m430": medium,
        "static": _static_summary(0.6, 0.25),
    }.items():
        (tmp_path / "s" / f"{name}.json").write_text(json.dumps(d))
    cases = [
        {"label": label, "plunge": f"s/{label}.json", "static": "s/static.json"}
        for label in ("c430", "c860", "m430")
    ]
    series = [
        {"name": "step", "labels": ["c430", "c860"], "ratio": 2, "order": 1},
        {"name": "mesh", "labels": ["c430", "m430"], "ratio": 1.5, "order": 2},
    ]
    combined = [{"name": "both", "series": ["mesh", "step"]}]
    manifest = tmp_path / "cases.json"
    manifest.write_text(json.dumps({"cases": cases, "series": series, "combined": combined}))
    _, gcis = convergence_study(manifest)
    by = {(g["series"], g["quantity"]): g for g in gcis}
    mesh_cl, mesh_cd = by["mesh", "CL_mean"], by["mesh", "CD_mean"]
    assert mesh_cl["gci"] == pytest.approx(3 * 0.04 / (1.5**2 - 1) / 1.14)
    assert mesh_cl["within_noise"] and not mesh_cd["within_noise"]
    assert mesh_cl["standard_uncertainties"] == [1e-3, 0.03]
    assert not by["step", "CL_mean"]["within_noise"]  # 0.1 against periodic changes of 1e-3
    both = by["both", "CL_mean"]
    assert both["gci"] == pytest.approx(np.hypot(mesh_cl["gci"], by["step", "CL_mean"]["gci"]))
    assert both["within_noise"]  # a part that measures noise leaves the sum in question
    # the medium case is at T/430, the coarser step of the step series: its step error is the
    # T/430 one, r^p = 2 times the T/860 one, relative to the T/430 value (Richardson)
    combined.append({"name": "m430", "series": ["mesh", {"name": "step", "solution": "coarser"}]})
    manifest.write_text(json.dumps({"cases": cases, "series": series, "combined": combined}))
    _, gcis = convergence_study(manifest)
    by = {(g["series"], g["quantity"]): g for g in gcis}
    step_430 = 3 * abs(1.0 - 1.1) * 2 / (2 - 1) / 1.1
    assert by["m430", "CL_mean"]["gci"] == pytest.approx(np.hypot(mesh_cl["gci"], step_430))
    combined.pop()
    series.pop()  # no mesh series: the combination says what it lacks
    manifest.write_text(json.dumps({"cases": cases, "series": series, "combined": combined}))
    _, gcis = convergence_study(manifest)
    assert all("['mesh']" in g["error"] for g in gcis if g["series"] == "both")


def test_a_convergence_manifest_gives_its_table_and_gci(tmp_path):
    """Two steps of a first-order scheme, halved: GCI = 3 |f₂ − f₁| / (2 − 1) / |f₂| (Roache)."""
    import json

    from rom.analysis.convergence import convergence_study

    (tmp_path / "s").mkdir()
    for name, d in {
        "p430": _plunge_summary(1.1, 0.4, 430, 10.0),
        "p860": _plunge_summary(1.0, 0.38, 860, 20.0),
        "static": _static_summary(0.6, 0.25),
    }.items():
        (tmp_path / "s" / f"{name}.json").write_text(json.dumps(d))
    manifest = tmp_path / "cases.json"
    cases = [
        {"label": f"T/{n}", "plunge": f"s/p{n}.json", "static": "s/static.json"} for n in (430, 860)
    ]
    series = [{"name": "step", "labels": ["T/430", "T/860"], "ratio": 2, "order": 1}]
    manifest.write_text(json.dumps({"cases": cases, "series": series}))
    table, gcis = convergence_study(manifest)
    assert list(table["case"]) == ["T/430", "T/860"]
    cl = next(g for g in gcis if g["quantity"] == "CL_mean")
    assert cl["gci"] == pytest.approx(3 * 0.1 / 1.0) and cl["extrapolated"] == pytest.approx(0.9)
    # a finer level whose static case still runs: its C̄_L and C̄_D count, its ΔC̄_L waits
    cases[1]["static"] = None
    manifest.write_text(json.dumps({"cases": cases, "series": series}))
    table, gcis = convergence_study(manifest)
    assert np.isnan(table["dCL"].iloc[1]) and np.isnan(table["chi_T"].iloc[1])
    by = {g["quantity"]: g for g in gcis}
    assert by["CL_mean"]["gci"] == pytest.approx(3 * 0.1 / 1.0)
    assert "no static C_L,s" in by["dCL"]["error"] and "gci" not in by["dCL"]
    cases[1]["plunge"] = "s/missing.json"
    manifest.write_text(json.dumps({"cases": cases, "series": series}))
    with pytest.raises(FileNotFoundError, match="missing.json.*not there"):
        convergence_study(manifest)


def test_a_wide_or_long_table_on_the_front_page_is_cut_and_says_where_the_rest_is(tmp_path):
    from rom.analysis.report_page import _table_html

    wide = pd.DataFrame({f"c{i}": [float(i)] * 3 for i in range(40)})
    wide.to_csv(tmp_path / "wide.csv", index=False)
    html = _table_html(tmp_path / "wide.csv", max_rows=2, max_columns=30)
    assert "<th>c29</th>" in html and "<th>c30</th>" not in html
    assert "first 2 of 3 rows; first 30 of 40 columns; all in wide.csv" in html
    small = wide.iloc[:2, :5]
    small.to_csv(tmp_path / "small.csv", index=False)
    assert "all in" not in _table_html(tmp_path / "small.csv")


def test_a_convergence_manifest_refuses_a_summary_that_is_not_one(tmp_path):
    """The study reads its summaries through the campaign's result records: a truncated one
    stops with its file and the missing key, not with a KeyError deep in the table."""
    import json

    from rom.analysis.convergence import convergence_study
    from rom.records import ResultError

    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "p.json").write_text(json.dumps(_plunge_summary(1.1, 0.4, 430, 10.0)))
    broken = _static_summary(0.6, 0.25)
    del broken["CD"]
    (tmp_path / "s" / "static.json").write_text(json.dumps(broken))
    manifest = tmp_path / "cases.json"
    cases = [{"label": "T/430", "plunge": "s/p.json", "static": "s/static.json"}]
    manifest.write_text(json.dumps({"cases": cases, "series": []}))
    with pytest.raises(ResultError, match=r"static\.json: no 'CD' in this static summary"):
        convergence_study(manifest)
