"""Averaging at finite amplitude: the ROM's periodic response harmonic by
harmonic, against the time-marched periodic orbit and, as the amplitude shrinks, against the
derived O(ε²) series."""

import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from test_simulate import CASE, _params

from rom.analysis.predict import Kinematics, ROMSettings, averaged, simulated
from rom.numerics.finite_amplitude import NotConverged, finite_amplitude_periodic
from rom.numerics.simulate import long_integration, simulate_periodic
from rom.polars import read_polar
from rom.polars.fits import fit_polar

CASES = [
    CASE,
    dataclasses.replace(CASE, alpha_star=0.3, U=5.0),
    dataclasses.replace(CASE, H=0.0),
    dataclasses.replace(CASE, A_alpha=0.0, H=0.3),  # α_eff over ±9°: far past small amplitude
]


@pytest.mark.parametrize("lift_dynamics", ["paper", "convective"])
@pytest.mark.parametrize("tau_v_hat", [None, 0.0, 0.8])
def test_the_frequency_domain_orbit_is_the_time_marched_one(lift_dynamics, tau_v_hat):
    """Both are the periodic orbit of one linear system with the same forcing: they agree to
    the integrator's tolerance (rtol 1e-11), at every amplitude, history and means."""
    p = _params(lift_dynamics=lift_dynamics, tau_v_hat=tau_v_hat)
    marched = simulate_periodic(p, CASES, samples=64)
    fourier = finite_amplitude_periodic(p, CASES, samples=64)
    for name in ("CL", "CD", "xs"):
        a, b = getattr(marched, name), getattr(fourier, name)
        assert np.abs(a - b).max() <= 1e-8 * max(1.0, np.abs(a).max()), name


def _bent(p, coefficient):
    """The compiled model of ``p`` with a quadratic term in x_s added to its own equation:
    a ROM whose states enter nonlinearly (as a stall-aware lift would)."""
    from rom.engine.model import SYM
    from rom.numerics import compiled as compilation

    compiled = compilation._compiled(p)
    i = compiled.rom.index[SYM.x_s]
    linear = compiled.num.rhs

    def rhs(x, ua, uh, values=None):
        out = linear(x, ua, uh, values)
        out[i] = out[i] - coefficient * np.asarray(x[i]) ** 2
        return out

    compiled.num.rhs = rhs
    return p


def test_states_that_enter_nonlinearly_are_balanced_by_sweeps():
    """Against the slow, independent path: the full ROM integrated from rest until its cycle
    means settle (1e-10), with a quadratic x_s term the constant matrix does not carry."""
    p = _bent(_params(), 0.1)
    balanced = finite_amplitude_periodic(p, [CASE])
    cl, cd, xs, _ = long_integration(p, CASE, tol=1e-11)
    assert balanced.xs_mean[0] == pytest.approx(xs, abs=1e-8)
    assert balanced.CL_mean[0] == pytest.approx(cl, abs=1e-8)
    assert balanced.CD_mean[0] == pytest.approx(cd, abs=1e-8)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # the bent model overflows: the point
def test_a_balance_that_does_not_settle_is_refused():
    with pytest.raises(NotConverged, match="did not settle"):
        finite_amplitude_periodic(_bent(_params(), -30.0), [CASE], max_iterations=20)


@pytest.fixture(scope="module")
def urans_fit():
    return fit_polar(read_polar("cfd_cases/reference/coarse/polar.csv").mirrored())


@pytest.mark.parametrize("alpha_deg", [0.0, 12.0, 14.0, 15.0, 16.0, 17.0, 18.0, 20.0])
def test_on_the_urans_polar_it_is_the_full_roms_mean(urans_fit, alpha_deg):
    """The sweep's cases (k = 0.5, A_eff = 5°), where A_eff spans the stall drop: the
    finite-amplitude means are the shooting orbit's within the issue's 2 % of ΔC̄_L or 1e-3
    (here far closer: the same orbit)."""
    kin = Kinematics(alpha_deg, np.tan(np.radians(5.0)) / 0.5, 0.0, 0.0, 0.5)
    f = averaged(urans_fit, kin, method="finite")
    m = simulated(urans_fit, kin)
    assert set(f) >= set(m) - {"eps"}
    d_f, d_m = f["CL_mean"] - f["CL_s"], m["CL_mean"] - m["CL_s"]
    assert abs(d_f - d_m) <= max(0.02 * abs(d_m), 1e-3)
    assert abs(d_f - d_m) <= 1e-7
    assert f["CD_mean"] == pytest.approx(m["CD_mean"], abs=1e-7)
    # x0 clipped to [0, 1] has a kink: its sampled harmonics (N = 256) alias at O(N⁻²)
    assert f["xs_mean"] == pytest.approx(m["xs_mean"], abs=256.0**-2)


@pytest.mark.parametrize(
    "lift_dynamics,stall_model", [("paper", "none"), ("convective", "none"), ("paper", "kirchhoff")]
)
def test_as_the_amplitude_shrinks_it_becomes_the_averaged_series(lift_dynamics, stall_model):
    """The series keeps the terms to O(ε²); what it neglects is O(ε³), so finite − series
    shrinks at order 3 as A_eff halves (observed order above 2.5: more than the kept order 2).
    The Kirchhoff stall model's series likewise, from the same steady value."""
    fit = fit_polar(read_polar("resources/polars/naca0012_re700000_sheldahl1981.csv").mirrored())
    settings = ROMSettings(lift_dynamics=lift_dynamics, stall_model=stall_model)
    gaps = []
    for a_eff in (1.0, 0.5, 0.25):
        kin = Kinematics(12.0, np.tan(np.radians(a_eff)) / 0.5, 0.0, 0.0, 0.5)
        s = averaged(fit, kin, settings)
        f = averaged(fit, kin, settings, method="finite")
        assert s["CL_s"] == pytest.approx(f["CL_s"], abs=1e-12)
        gaps.append([f[k] - s[k] for k in ("CL_mean", "CD_mean", "xs_mean")])
    gaps = np.abs(np.array(gaps))
    orders = np.log2(gaps[:-1] / gaps[1:])
    assert (orders > 2.5).all(), orders


def test_every_angle_at_once_equals_one_at_a_time(urans_fit):
    kin = Kinematics(np.array([2.0, 9.0, 17.0]), 0.1, 0.0, 0.0, 0.5)
    together = averaged(urans_fit, kin, method="finite")
    for i, a in enumerate(kin.alpha_deg):
        alone = averaged(urans_fit, dataclasses.replace(kin, alpha_deg=a), method="finite")
        assert together["CL_mean"][i] == pytest.approx(alone["CL_mean"], abs=1e-12)
        assert together["chi_T"][i] == pytest.approx(alone["chi_T"], abs=1e-9)


def test_the_command_line_takes_the_method_and_keeps_its_keys():
    """`rom averaged --method series|finite` (the CLI's contract): the same JSON keys."""
    import json

    base = [sys.executable, "-m", "rom.cli", "averaged", "--json", "--alpha-deg", "16"]
    base += ["--polar", "cfd_cases/reference/coarse/polar.csv", "--mirror"]
    base += ["--plunge-aeff-deg", "5"]
    out = {}
    for method in ("series", "finite"):
        proc = subprocess.run([*base, "--method", method], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        out[method] = json.loads(proc.stdout)
    assert list(out["series"]) == list(out["finite"])
    assert out["series"]["CL_s"] == out["finite"]["CL_s"]
    assert out["series"]["CL_mean"] != out["finite"]["CL_mean"]  # A_eff spans the stall
    proc = subprocess.run([*base, "--method", "exact"], capture_output=True, text=True)
    assert proc.returncode == 2 and "--method" in proc.stderr


# --- the stall-aware ROM ---------------------------------------------------


@pytest.fixture(scope="module")
def kirchhoff_polar_fit():
    """A polar of Kirchhoff's form whose x0 stays inside (0, 1): no clipping anywhere."""
    from rom.polars import Polar

    a = np.arange(-30.0, 30.01, 0.5)
    r = np.radians(a)
    f = 0.02 + 0.96 / (1.0 + np.exp((np.abs(a) - 15.0) / 2.0))
    cl = 2 * np.pi * np.sin(r) * ((1 + np.sqrt(f)) / 2) ** 2
    return fit_polar(Polar(a, cl, 0.01 + 0.5 * r**2), lam=0.0)


@pytest.mark.parametrize("stall_model", ["kirchhoff", "oye"])
def test_each_stall_model_is_the_papers_rom_where_x_s_sits_at_x0(kirchhoff_polar_fit, stall_model):
    """Kirchhoff's lift and Øye's form at the lagged x_s are C_L,s(α_eff) once x_s = x0(α_eff):
    at rest, and as the lag τ̂₁ → 0 the ROMs' mean-lift changes close at first order in τ̂₁."""
    fit = kirchhoff_polar_fit
    still = Kinematics(16.0, 0.0, 0.0, 0.0, 0.5)
    for model in ("none", stall_model):
        r = averaged(fit, still, ROMSettings(stall_model=model), method="finite")
        assert r["CL_mean"] == pytest.approx(float(fit.cl(np.radians(16.0))), abs=1e-6)
    kin = Kinematics(16.0, np.tan(np.radians(5.0)) / 0.5, 0.0, 0.0, 0.5)
    gaps = []
    for tau in (0.04, 0.02, 0.01):
        d = [
            averaged(fit, kin, ROMSettings(stall_model=m, tau1_hat=tau), method="finite")
            for m in ("none", stall_model)
        ]
        gaps.append(abs(d[1]["CL_mean"] - d[0]["CL_mean"]))
    orders = np.log2(np.array(gaps[:-1]) / np.array(gaps[1:]))
    assert (orders > 0.8).all() and gaps[-1] < 1e-2, (gaps, orders)


@pytest.mark.parametrize("stall_model", ["kirchhoff", "oye"])
def test_the_stall_models_balance_is_its_time_marched_orbit(kirchhoff_polar_fit, stall_model):
    """Nonlinear in x_s: balanced by sweeps, against the full ROM's periodic orbit (Newton
    shooting, itself checked against integration from rest in tests/test_simulate.py)."""
    kin = Kinematics(15.0, np.tan(np.radians(5.0)) / 0.5, 0.0, 0.0, 0.5)
    settings = ROMSettings(stall_model=stall_model)
    f = averaged(kirchhoff_polar_fit, kin, settings, method="finite")
    m = simulated(kirchhoff_polar_fit, kin, settings)
    assert f["CL_mean"] == pytest.approx(m["CL_mean"], abs=1e-7)
    assert f["CD_mean"] == pytest.approx(m["CD_mean"], abs=1e-7)
    assert f["xs_mean"] == pytest.approx(m["xs_mean"], abs=1e-7)
    assert f["stall_model"] == stall_model


def test_a_stall_model_is_named_or_refused():
    with pytest.raises(ValueError, match="stall_model must be one of"):
        ROMSettings(stall_model="beddoes")
