"""Polar readers, the fits of §5 and the `rom averaged` / `rom fit` contract, with bad inputs."""

import json
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from rom.polars import Polar, PolarError, read_polar
from rom.polars.fits import fit_polar
from rom.polars.kirchhoff import kirchhoff_derivatives

FIX = Path(__file__).parent / "fixtures" / "polars"
ROOT = Path(__file__).resolve().parents[1]
SHIPPED = Path(__file__).resolve().parents[1] / "resources" / "polars"
DEFAULT = SHIPPED / "naca0012_re700000_sheldahl1981.csv"


def cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "rom.cli", *map(str, args)], capture_output=True, text=True
    )


@pytest.mark.parametrize("name", ["good.csv", "xfoil.pol", "aerodyn.dat"])
def test_readers_agree_on_the_same_table(name):
    ref = read_polar(FIX / "good.csv")
    p = read_polar(FIX / name)
    np.testing.assert_allclose(p.alpha_deg, ref.alpha_deg)
    np.testing.assert_allclose(p.cl, ref.cl, atol=1e-4)
    np.testing.assert_allclose(p.cd, ref.cd, atol=1e-5)
    assert p.reynolds == pytest.approx(5e5)


def test_metadata_and_shipped_polars():
    assert read_polar(FIX / "good.csv").airfoil == "TEST 0012"
    for path in SHIPPED.glob("*.csv"):
        p = read_polar(path)
        assert p.airfoil.startswith("NACA") and p.reynolds in (3.6e5, 7e5)
        assert (path.with_suffix(".md")).exists()  # provenance next to the data


def test_mirror_of_a_symmetric_airfoil():
    p = read_polar(DEFAULT, mirror=True)
    i = np.flatnonzero(p.alpha_deg == -10)[0]
    j = np.flatnonzero(p.alpha_deg == 10)[0]
    assert p.cl[i] == -p.cl[j] and p.cd[i] == p.cd[j]


def test_mirror_completes_a_sweep_that_starts_below_zero():
    """A sweep from −4° to 26° with mirror: the measured rows are kept, −26°…−5° are added
    by symmetry (C_L odd, C_D even), and the angles ascend once."""
    a = np.arange(-4.0, 27.0)
    measured = Polar(a, 0.1 * a + 0.001 * a**2, 0.01 + 0.001 * a**2 + 0.0001 * a)
    p = measured.mirrored()
    assert np.array_equal(p.alpha_deg, np.arange(-26.0, 27.0))
    kept = p.alpha_deg >= -4
    assert np.array_equal(p.cl[kept], measured.cl) and np.array_equal(p.cd[kept], measured.cd)
    added = p.alpha_deg < -4
    assert np.array_equal(p.cl[added], -measured.cl[measured.alpha_deg > 4][::-1])
    assert np.array_equal(p.cd[added], measured.cd[measured.alpha_deg > 4][::-1])
    b = np.arange(-20.0, 5.0)  # the other way round: negative data mirrored upwards
    up = Polar(b, 0.1 * b, 0.01 + 0.001 * b**2).mirrored()
    assert np.array_equal(up.alpha_deg, np.arange(-20.0, 21.0))
    with pytest.raises(PolarError, match="mirroring needs data at"):
        Polar(a + 10, a, a).mirrored()


def test_a_file_of_several_aerodyn_tables_is_refused():
    with pytest.raises(PolarError, match=r"aerodyn_two_tables.dat: 2 tables.*NumTabs 1"):
        read_polar(FIX / "aerodyn_two_tables.dat")


def test_unsorted_rows_are_sorted_and_announced():
    with pytest.warns(UserWarning, match="sorted"):
        p = read_polar(FIX / "unsorted.csv")
    assert np.all(np.diff(p.alpha_deg) > 0)


@pytest.mark.parametrize(
    "name,needles",
    [
        ("misnamed_column.csv", ["alpha_deg", "missing", "alpha, cl, cd"]),
        ("non_numeric.csv", ["line 6", "column cl", "'abc'"]),
        ("nan_cell.csv", ["cl is nan", "row 7"]),
        ("duplicate_angle.csv", ["7 deg", "twice"]),
        ("radians_as_degrees.csv", ["radians", "alpha_rad"]),
        ("degrees_as_radians.csv", ["looks like degrees", "alpha_deg"]),
        ("too_few.csv", ["5 angles", "at least 8"]),
        ("empty.csv", ["empty"]),
        ("binary.csv", ["binary"]),
        ("does_not_exist.csv", ["no such file"]),
    ],
)
def test_bad_polars_stop_with_a_message_naming_file_and_fix(name, needles):
    with pytest.raises(PolarError) as err, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        read_polar(FIX / name)
    msg = str(err.value)
    assert name in msg
    for n in needles:
        assert n in msg
    proc = cli("averaged", "--polar", FIX / name, "--alpha-deg", 5, "--plunge-H", 0.1)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and name in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_oscillation_outside_the_polar_and_lift_above_potential_flow_are_refused():
    proc = cli("averaged", "--polar", FIX / "good.csv", "--alpha-deg", 18, "--plunge-aeff-deg", 5)
    assert (
        proc.returncode == 2
        and "outside the fitted angles" in proc.stderr
        and "13..23" in proc.stderr
    )
    proc = cli(
        "averaged",
        "--polar",
        FIX / "above_potential.csv",
        "--alpha-deg",
        10,
        "--plunge-aeff-deg",
        3,
    )
    assert proc.returncode == 2 and "far above 1" in proc.stderr


def test_bad_numbers_on_the_command_line():
    for args in (["--k", "-1"], ["--k", "fast"], ["--plunge-H", "nan"], ["--alpha-deg", "x"]):
        base = ["averaged", "--polar", FIX / "good.csv", "--alpha-deg", "5"]
        proc = cli(*base, *args)
        assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
        assert args[0] in proc.stderr


def test_smoothing_spline_curvature_of_an_analytic_curve():
    a = np.arange(0, 30.01, 0.25)
    r = np.radians(a)
    cl = 1.2 * np.sin(2 * r) + 0.3 * r**2 - 2.0 * r**3
    exact2 = -4.8 * np.sin(2 * r) + 0.6 - 12 * r
    fit = fit_polar(Polar(a, cl, 0.01 + 0.5 * r**2))
    inner = (a > 5) & (a < 25)  # natural-spline end conditions (C'' = 0) act near the ends
    rel = np.abs(fit.cl(r[inner], 2) - exact2[inner]) / np.abs(exact2[inner])
    assert rel.max() < 0.01


def test_suction_parameter_and_kirchhoff_separation_of_a_constructed_polar():
    # a polar built from known x0(α) (Kirchhoff (4.15)) and k_S(α) ((5.16)–(5.17), C_D,f = 0.01)
    a = np.arange(0, 25.01, 0.25)
    r = np.radians(a)
    x0 = 1 / (1 + np.exp((r - 0.25) / 0.04))
    cl = 2 * np.pi * np.sin(r) * ((1 + np.sqrt(x0)) / 2) ** 2
    ks = 2 * np.pi * (1 + 0.5 * np.sin(3 * r))
    cd = cl * np.tan(r) - ks * cl**2 / (4 * np.pi**2) + 0.01
    fit = fit_polar(Polar(a, cl, cd))
    assert fit.cd_friction == pytest.approx(0.01, abs=1e-12)  # zero-lift drag
    inner = (a > 5) & (a < 20)
    np.testing.assert_allclose(fit.ks(r[inner]), ks[inner], rtol=2e-3)
    np.testing.assert_allclose(fit.x0(r[inner]), x0[inner], atol=2e-3)
    # the chain rule of (5.21), apart from smoothing: an (almost) interpolating spline
    d = kirchhoff_derivatives(fit_polar(Polar(a, cl, cd), lam=1e-10), np.radians(14.0))
    h = 1e-4
    x0f = lambda t: 1 / (1 + np.exp((t - 0.25) / 0.04))  # noqa: E731
    t = np.radians(14.0)
    assert d[1, 0] == pytest.approx((x0f(t + h) - x0f(t - h)) / (2 * h), rel=1e-2)
    assert d[2, 0] == pytest.approx((x0f(t + h) - 2 * x0f(t) + x0f(t - h)) / h**2, rel=3e-2)


def test_x0_outside_unit_interval_is_clipped_and_flagged():
    fit = fit_polar(read_polar(FIX / "good.csv"))
    # this polar's lift slope is 0.95 × 2π: x0 would be (2√0.95 − 1)² < 1 — inside; a lift
    # slope above 2π makes the raw x0 exceed 1, which must be clipped and flagged
    steep = fit_polar(Polar(fit.polar.alpha_deg, fit.polar.cl * 1.1, fit.polar.cd))
    r = np.radians(10.0)
    assert steep.x0_flags(r)[0] and steep.x0(r)[0] == 1.0
    assert not fit.x0_flags(r)[0]


def test_averaged_json_contract_and_the_signs_of_the_lift_change():
    fit = fit_polar(read_polar(DEFAULT, mirror=True).window(-40, 40))
    ext = fit.extrema()
    peak = min(ext["peaks_deg"], key=lambda x: abs(x - 11))
    trough = min(ext["troughs_deg"], key=lambda x: abs(x - 16))
    out = {}
    for name, a in (("zero", 0.0), ("peak", peak), ("trough", trough)):
        proc = cli(
            "averaged",
            "--polar",
            DEFAULT,
            "--mirror",
            "--alpha-deg",
            a,
            "--plunge-aeff-deg",
            5,
            "--k",
            0.5,
            "--json",
        )
        assert proc.returncode == 0, proc.stderr
        out[name] = json.loads(proc.stdout)
    keys = {
        "CL_s",
        "CL_mean",
        "CD_s",
        "CD_mean",
        "chi_T",
        "xs_0",
        "xs_mean",
        "dCL_dalpha",
        "d2CL_dalpha2",
        "k_S",
    }
    assert keys <= set(out["zero"])
    assert out["zero"]["CL_mean"] == pytest.approx(out["zero"]["CL_s"], abs=1e-9)
    assert out["peak"]["CL_mean"] < out["peak"]["CL_s"]
    assert out["trough"]["CL_mean"] > out["trough"]["CL_s"]
    proc = cli(
        "averaged", "--polar", DEFAULT, "--alpha-deg", 8, "--pitch-amplitude-deg", 2, "--json"
    )
    assert json.loads(proc.stdout)["chi_T"] is None  # χ_T is for plunging only


def test_fit_cli_writes_curves(tmp_path):
    out = tmp_path / "fit.csv"
    proc = cli("fit", "--polar", DEFAULT, "--csv", out)
    assert proc.returncode == 0, proc.stderr
    import pandas as pd

    df = pd.read_csv(out)
    assert {"alpha_deg", "CL_s", "d2CL_dalpha2", "k_S", "x0", "x0_clipped"} <= set(df.columns)


def test_a_saved_fit_reads_back_as_the_same_curves(tmp_path):
    """fit.npz is the workflow's fit: every later job must evaluate exactly the fitted curves."""
    from rom.polars.fit_file import read_fit, save_fit

    polar = read_polar(ROOT / "resources/polars/naca0012_re700000_sheldahl1981.csv", mirror=True)
    fit = fit_polar(polar.window(-30, 30))
    back = read_fit(save_fit(fit, tmp_path / "fit.npz"))
    a = np.radians(np.linspace(-29.5, 29.5, 301))
    for nu in range(4):
        assert np.array_equal(back.cl(a, nu), fit.cl(a, nu))
    for nu in range(3):
        assert np.array_equal(back.ks(a, nu), fit.ks(a, nu))
    assert np.array_equal(back.cd(a), fit.cd(a))
    assert np.array_equal(back.x0(a, strict=False), fit.x0(a, strict=False))
    assert np.array_equal(kirchhoff_derivatives(back, a), kirchhoff_derivatives(fit, a))
    assert (back.cd_friction, back.cd_friction_source) == (fit.cd_friction, fit.cd_friction_source)
    assert back.polar.source == fit.polar.source and back.polar.notes == fit.polar.notes
    assert back.extrema() == fit.extrema()


def test_a_file_that_is_not_a_fit_is_refused_naming_it(tmp_path):
    from rom.polars.fit_file import read_fit

    bad = tmp_path / "fit.npz"
    np.savez(bad, alpha_deg=np.arange(3.0))
    with pytest.raises(PolarError, match=r"fit\.npz.*not a fit written by rom.*rebuild"):
        read_fit(bad)


# --- fit choices: gcv, weighted by each point's cl_std, PCHIP --------------


def _noisy_polar(tmp_path, outlier_std=0.5):
    """A smooth lift curve sampled every 1°, one point pushed 0.3 off and marked uncertain."""
    a = np.arange(0.0, 20.01, 1.0)
    cl = 1.2 * np.sin(np.radians(a) * 4.5)
    std = np.full(a.size, 0.01)
    cl[12] += 0.3
    std[12] = outlier_std
    cd = 0.01 + 0.3 * np.radians(a) ** 2
    path = tmp_path / "noisy.csv"
    rows = ["alpha_deg,cl,cd,cl_std"] + [
        f"{x:g},{y:.8g},{d:.8g},{s:g}" for x, y, d, s in zip(a, cl, cd, std, strict=True)
    ]
    path.write_text("\n".join(rows) + "\n")
    return path, np.radians(a[12]), 1.2 * np.sin(np.radians(a[12]) * 4.5)


def test_a_cl_std_column_is_read_mirrored_windowed_and_written(tmp_path):
    from rom.polars.formats import write_csv

    path, _, _ = _noisy_polar(tmp_path)
    p = read_polar(path, mirror=True)
    assert p.cl_std is not None and p.cl_std.size == p.alpha_deg.size
    assert p.cl_std[p.alpha_deg == -8.0] == p.cl_std[p.alpha_deg == 8.0]  # mirrored as is
    w = p.window(0, 10)
    assert w.cl_std.size == w.alpha_deg.size == 11
    write_csv(w, tmp_path / "again.csv")
    np.testing.assert_array_equal(read_polar(tmp_path / "again.csv").cl_std, w.cl_std)


@pytest.mark.parametrize("value", ["0", "-0.1", "nan"])
def test_a_cl_std_that_is_not_positive_is_refused_naming_the_row(tmp_path, value):
    path, _, _ = _noisy_polar(tmp_path)
    lines = path.read_text().splitlines()
    lines[4] = ",".join(lines[4].split(",")[:3] + [value])
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(PolarError, match=r"noisy.csv: cl_std is .* at data row 4.*> 0"):
        read_polar(path)


def test_the_weighted_fit_trusts_the_certain_points(tmp_path):
    """A point known to ±0.5 pulls the weighted spline far less than the GCV spline, which
    takes every point as equally certain."""
    path, a_out, truth = _noisy_polar(tmp_path)
    polar = read_polar(path)
    gcv = fit_polar(polar)
    weighted = fit_polar(polar, fit="weighted")
    assert weighted.curve == "weighted" and gcv.curve == "gcv"
    off_gcv = abs(float(gcv.cl(a_out)) - truth)
    off_weighted = abs(float(weighted.cl(a_out)) - truth)
    # the uncertain point has 1/2500 of the weight: the weighted curve passes within a tenth of
    # its 0.3 displacement, at most half as far off as the unweighted one
    assert off_weighted < 0.03 and off_weighted < 0.5 * off_gcv, (off_weighted, off_gcv)


def test_the_weighted_fit_smooths_each_point_by_its_own_uncertainty():
    """Points scattered about a smooth curve by their own σ (alternately 0.002 and 0.05): the
    weighted spline, λ by Reinsch's criterion, leaves residuals as large as the σ (χ² = n, the
    criterion) and is nearer the curve than the GCV spline, which takes one noise level for all,
    at the precise points (over 20 draws: within the order of their σ, GCV at a fraction of the
    others' 0.05)."""
    from rom.polars.smoothing import lift_weights

    a = np.arange(0.0, 20.01, 0.5)
    truth = 1.2 * np.sin(np.radians(a) * 4.5)
    std = np.where(np.arange(a.size) % 2 == 0, 0.002, 0.05)
    precise = std == 0.002
    rng = np.random.default_rng(7)
    off_weighted, off_gcv = [], []
    for _ in range(20):
        cl = truth + std * rng.standard_normal(a.size)
        polar = Polar(a, cl, 0.01 + 0 * a, cl_std=std)
        weighted = fit_polar(polar, fit="weighted")
        g = weighted.cl(polar.alpha)
        chi2 = float(np.sum(lift_weights(polar) * (cl - g) ** 2))
        assert chi2 == pytest.approx(a.size, rel=1e-4)
        off_weighted.append(np.sqrt(np.mean((g - truth)[precise] ** 2)))
        off_gcv.append(np.sqrt(np.mean((fit_polar(polar).cl(polar.alpha) - truth)[precise] ** 2)))
    assert np.mean(off_weighted) < 0.5 * np.mean(off_gcv), (off_weighted, off_gcv)
    # the residuals are of the points' σ (χ² = n), and so, at most, is the error at a point
    assert np.mean(off_weighted) < 2 * 0.002


def test_a_polar_set_chooses_its_fit_and_the_fit_records_it(tmp_path):
    """``polar_sets.<ps>.fit`` (the workflow's load_fit): absent is the GCV spline, ``weighted``
    the spline weighted by cl_std, and the fit's metadata names the choice."""
    from rom.polars.fit_file import fit_table
    from rom.polars.fits import load_fit

    path, a_out, _ = _noisy_polar(tmp_path)
    spec = {"mirror": False, "fit_range_deg": [0.0, 20.0], "smoothing": None, "cd_friction": None}
    default = load_fit(path, spec)
    weighted = load_fit(path, {**spec, "fit": "weighted"})
    assert default.curve == "gcv" and weighted.curve == "weighted"
    assert fit_table(weighted)[1]["fit"] == "weighted"
    direct = fit_polar(read_polar(path), fit="weighted")
    assert float(weighted.cl(a_out)) == pytest.approx(float(direct.cl(a_out)), abs=1e-12)


def test_a_weighted_fit_without_uncertainties_says_what_is_missing():
    polar = read_polar("resources/polars/naca0012_re700000_sheldahl1981.csv")
    with pytest.raises(PolarError, match="cl_std column.*--fit gcv"):
        fit_polar(polar, fit="weighted")
    with pytest.raises(ValueError, match="fit must be one of"):
        fit_polar(polar, fit="spline")


def test_pchip_goes_through_the_points_and_refuses_the_series(tmp_path):
    from rom.analysis.predict import Kinematics, averaged
    from rom.polars.fit_file import read_fit, save_fit

    path, _, _ = _noisy_polar(tmp_path)
    polar = read_polar(path, mirror=True)
    pchip = fit_polar(polar, fit="pchip")
    np.testing.assert_allclose(pchip.cl(polar.alpha), polar.cl, atol=1e-12)
    kin = Kinematics(6.0, 0.05, 0.0, 0.0, 0.5)
    with pytest.raises(PolarError, match="PCHIP.*--method finite"):
        averaged(pchip, kin)
    assert np.isfinite(averaged(pchip, kin, method="finite")["CL_mean"])
    with pytest.raises(PolarError, match="not a B-spline"):
        save_fit(pchip, tmp_path / "pchip.npz")
    weighted = fit_polar(polar, fit="weighted")
    back = read_fit(save_fit(weighted, tmp_path / "weighted.npz"))
    assert back.curve == "weighted"
    np.testing.assert_array_equal(back.polar.cl_std, polar.cl_std)


def test_the_fit_flag_of_the_command_line(tmp_path):
    """`--fit gcv|weighted|pchip` (the CLI's contract): pchip with the series is exit 2 with
    the reason and the way out; weighted on a polar without cl_std likewise."""
    path, _, _ = _noisy_polar(tmp_path)
    base = [sys.executable, "-m", "rom.cli", "averaged", "--json", "--alpha-deg", "6"]
    base += ["--mirror", "--plunge-aeff-deg", "2"]
    ok = subprocess.run(
        [*base, "--polar", str(path), "--fit", "weighted"], capture_output=True, text=True
    )
    assert ok.returncode == 0, ok.stderr
    bad = subprocess.run(
        [*base, "--polar", str(path), "--fit", "pchip"], capture_output=True, text=True
    )
    assert bad.returncode == 2 and "--method finite" in bad.stderr
    sheldahl = "resources/polars/naca0012_re700000_sheldahl1981.csv"
    bad = subprocess.run(
        [*base, "--polar", sheldahl, "--fit", "weighted"], capture_output=True, text=True
    )
    assert bad.returncode == 2 and "cl_std" in bad.stderr


@pytest.mark.parametrize("alpha0", [0.0, -2.0])
def test_the_zero_lift_slope_is_the_slope_of_the_linear_range(alpha0):
    """C_L = 0.1 (α − α0) per degree up to 8°, then flat: 0.1·180/π per radian at zero lift,
    however the curve bends past the linear range."""
    from rom.polars.polar import zero_lift_slope

    a = np.arange(-10.0, 21.0)
    cl = np.clip(0.1 * (a - alpha0), -0.8, 0.8)
    assert zero_lift_slope(a, cl) == pytest.approx(0.1 * 180 / np.pi, rel=1e-12)
    assert zero_lift_slope(a, np.abs(cl) + 0.1) is None  # no zero lift: nothing to judge


@pytest.mark.parametrize(
    "factor,ok", [(1 / 3.2, False), (1 / 2.8, True), (2.8, True), (3.2, False)]
)
def test_a_lift_slope_beyond_three_times_two_pi_either_way_is_refused(tmp_path, factor, ok):
    a = np.arange(0.0, 16.0)
    slope = factor * 2 * np.pi * np.pi / 180  # per degree
    path = tmp_path / "p.csv"
    path.write_text("alpha_deg,cl,cd\n" + "".join(f"{x:g},{slope * x:.6f},0.01\n" for x in a))
    if ok:
        read_polar(path)
    else:
        with pytest.raises(PolarError, match="look like (radians|degrees)"):
            read_polar(path)
