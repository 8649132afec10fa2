"""The ensemble of admissible fits behind the uncertainty bands: the smoothing
GCV chose is recovered, a member is the central fit plus the linear smoother's response to its
wild-bootstrap perturbation, the band is the stated percentiles, PCHIP only where no C″ is
needed, and a band of no perturbation collapses onto the central prediction."""

import copy
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.interpolate import make_smoothing_spline

from rom.polars import Polar, PolarError, read_polar
from rom.polars.ensemble import admissible_fits, band_limits, fit_ensemble
from rom.polars.fits import fit_polar
from rom.polars.smoothing import recovered_smoothing

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "resources" / "polars"


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((ROOT / "config/config.yaml").read_text())


def _noisy_polar(cl_std=None) -> Polar:
    """A thin-airfoil lift with a stall-like drop and a fixed, deterministic scatter."""
    deg = np.arange(-20.0, 20.5, 1.0)
    a = np.radians(deg)
    clean = 2 * np.pi * np.sin(a) / (1 + (np.abs(deg) / 16.0) ** 8)
    scatter = 0.03 * np.sin(7.3 * deg)  # not smooth at the spacing: the smoother leaves it
    cd = 0.01 + 0.5 * np.sin(a) ** 2
    return Polar(deg, clean + scatter, cd, source="noisy test polar", cl_std=cl_std)


@pytest.mark.parametrize("name", ["naca0012_re700000_sheldahl1981.csv", "noisy"])
def test_the_smoothing_gcv_chose_is_recovered(name):
    """SciPy does not return the λ its GCV chose; the recovered λ reproduces the GCV spline on
    the points to 1e-6 of the data's range (the search's stated tolerance)."""
    polar = _noisy_polar() if name == "noisy" else read_polar(SHIPPED / name, mirror=True)
    fit = fit_polar(polar)
    lam = recovered_smoothing(polar.alpha, polar.cl, fit.cl_spline)
    assert lam is not None and lam > 0
    again = make_smoothing_spline(polar.alpha, polar.cl, lam=lam)
    assert np.abs(again(polar.alpha) - fit.cl(polar.alpha)).max() <= 1e-6 * np.ptp(polar.cl)


def test_a_member_is_the_central_fit_plus_the_smoothers_response_to_its_perturbation():
    """Wild bootstrap on the points: member data c + r∘v with v = ±1 and r the central fit's
    residuals; at the central λ the smoother S is linear, so member − central = S(r∘v) at every
    point, to the 1e-6 (of the data's range) to which the recovered λ reproduces the central GCV
    spline.  C_D,f is held; k_S follows the member's lift."""
    polar = _noisy_polar()
    central = fit_polar(polar)
    ens = fit_ensemble(central, n_bootstrap=5, seed=3)
    assert ens.choices == ("gcv",) and len(ens.members) == 5
    lam = recovered_smoothing(polar.alpha, polar.cl, central.cl_spline)
    r = polar.cl - central.cl(polar.alpha)
    x = polar.alpha
    signs = []
    for m in ens.members:
        v = (m.polar.cl - polar.cl) / r
        np.testing.assert_allclose(np.abs(v), 1.0, rtol=1e-12)
        signs.append(np.sign(v))
        response = make_smoothing_spline(polar.alpha, r * np.sign(v), lam=lam)(x)
        np.testing.assert_allclose(m.cl(x) - central.cl(x), response, atol=1e-6 * np.ptp(polar.cl))
        assert m.cd_friction == central.cd_friction
        assert not np.allclose(m.ks(x), central.ks(x))  # k_S (5.17) follows the member's C_L
    assert len({tuple(s) for s in signs}) == 5  # five different draws
    again = fit_ensemble(central, n_bootstrap=5, seed=3)
    assert all(
        np.array_equal(a.polar.cl, b.polar.cl)
        for a, b in zip(again.members, ens.members, strict=True)
    )


def test_the_band_is_the_central_percentiles_of_the_members():
    values = np.arange(101.0)[:, None] * np.array([1.0, -2.0])  # 101 members, 2 predictions
    lo, hi = band_limits(values, level=0.9)
    np.testing.assert_allclose(lo, [5.0, -190.0])
    np.testing.assert_allclose(hi, [95.0, -10.0])
    with pytest.raises(ValueError, match="level"):
        fit_ensemble(fit_polar(_noisy_polar()), 2, level=1.0)


def test_pchip_members_only_for_the_routes_that_need_no_curvature():
    plain, with_std = _noisy_polar(), _noisy_polar(cl_std=np.full(41, 0.02))
    assert admissible_fits(plain, needs_curvature=True) == ("gcv",)
    assert admissible_fits(plain, needs_curvature=False) == ("gcv", "pchip")
    assert admissible_fits(with_std, needs_curvature=True) == ("gcv", "weighted")
    central = fit_polar(with_std)
    ens = fit_ensemble(central, n_bootstrap=2, needs_curvature=False)
    assert [m.curve for m in ens.members] == ["gcv", "weighted", "pchip"] * 2
    assert [m.curve for m in ens.with_curvature()] == ["gcv", "weighted"] * 2
    pchip = ens.members[2]
    np.testing.assert_allclose(pchip.cl(pchip.polar.alpha), pchip.polar.cl, atol=1e-12)
    with pytest.raises(PolarError, match="PCHIP"):
        fit_ensemble(central, 2, needs_curvature=True, choices=("gcv", "pchip"))


def test_a_band_of_no_perturbation_and_one_fit_is_the_central_prediction(config):
    """bootstrap 0 on a polar without cl_std: the series' one member is the central GCV spline
    again (at its recovered λ), so every band of the plunge table closes on its column; with
    bootstrap > 0 the band opens, and it holds the central value where the fit is smooth."""
    from rom.analysis.tables import plunge_table

    polar = read_polar(SHIPPED / "naca0012_re700000_sheldahl1981.csv", mirror=True)
    fit = fit_polar(polar.window(-30, 30))
    cfg = copy.deepcopy(config)
    cfg["uncertainty"] = {"bootstrap": 0, "level": 0.9, "seed": 0}
    closed = plunge_table(fit, cfg)
    for col in ("CL_s", "k_S", "CL_mean", "dCL", "xs_mean", "chi_T_total"):
        scale = np.abs(closed[col]).max()
        np.testing.assert_allclose(closed[f"{col}_lo"], closed[col], atol=1e-5 * scale)
        np.testing.assert_allclose(closed[f"{col}_hi"], closed[col], atol=1e-5 * scale)
    cfg["uncertainty"]["bootstrap"] = 8
    open_ = plunge_table(fit, cfg)
    assert (open_["CL_s_hi"] - open_["CL_s_lo"]).max() > 1e-3
    attached = open_["alpha_deg"] <= 8.0  # well below stall: a smooth, well-sampled curve
    inside = (open_["CL_s_lo"] <= open_["CL_s"] + 1e-12) & (
        open_["CL_s"] <= open_["CL_s_hi"] + 1e-12
    )
    assert inside[attached].all()
    without = plunge_table(fit, {k: v for k, v in cfg.items() if k != "uncertainty"})
    assert not any(c.endswith(("_lo", "_hi")) for c in without)


def test_the_members_fit_the_same_window_as_the_central_fit():
    polar = replace(_noisy_polar(), notes=("kept",))
    ens = fit_ensemble(fit_polar(polar), 1)
    m = ens.members[0]
    np.testing.assert_array_equal(m.polar.alpha_deg, polar.alpha_deg)
    np.testing.assert_array_equal(m.polar.cd, polar.cd)
    assert m.polar.notes == ("kept",) and m.polar.source == polar.source


def _averaged(*extra):
    import subprocess
    import sys

    cmd = [sys.executable, "-m", "rom.cli", "averaged", "--json", "--mirror", "--alpha-deg", "12"]
    cmd += ["--polar", str(SHIPPED / "naca0012_re700000_sheldahl1981.csv"), "--plunge-aeff-deg"]
    return subprocess.run([*cmd, "3", *extra], capture_output=True, text=True, cwd=ROOT)


def test_the_command_line_adds_bands_only_when_asked_and_keeps_its_keys():
    """`rom averaged --bootstrap N` adds <key>_lo/_hi beside today's keys (which keep their
    values); without it the record is as before; `--bootstrap 0` on the series is its one
    spline member, the central fit again, so every band closes on its value."""
    import json

    plain = _averaged()
    assert plain.returncode == 0, plain.stderr
    base = json.loads(plain.stdout)
    assert not any(k.endswith(("_lo", "_hi")) for k in base)
    banded = json.loads(_averaged("--bootstrap", "3").stdout)
    assert {k: banded[k] for k in base} == base
    for key in ("CL_s", "CL_mean", "dCL", "CD_mean", "chi_T", "xs_mean", "k_S"):
        assert banded[f"{key}_lo"] <= banded[f"{key}_hi"]
    closed = json.loads(_averaged("--bootstrap", "0").stdout)
    for key in ("CL_mean", "chi_T", "xs_mean"):
        assert closed[f"{key}_lo"] == pytest.approx(base[key], rel=1e-5, abs=1e-9)
        assert closed[f"{key}_hi"] == pytest.approx(base[key], rel=1e-5, abs=1e-9)
    bad = _averaged("--bootstrap", "3", "--band-level", "1")
    assert bad.returncode == 2 and "between 0 and 1" in bad.stderr
