"""Øye's dynamic-stall model (rom.numerics.reference_models): the limits such a model must
have, and its periodic state against brute-force time marching of its own equation."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rom.numerics.reference_models import oye_curves, oye_periodic, oye_plunge, separation_functions
from rom.parameters import plunge_amplitude
from rom.polars import Polar
from rom.polars.fits import fit_polar


@pytest.fixture(scope="module")
def stalling():
    """A symmetric lift curve of Kirchhoff's form that separates smoothly past 15°."""
    a = np.arange(-30.0, 30.01, 0.5)
    r = np.radians(a)
    f = 1.0 / (1.0 + np.exp((np.abs(a) - 15.0) / 2.0))
    cl = 2 * np.pi * np.sin(r) * ((1 + np.sqrt(f)) / 2) ** 2
    return fit_polar(Polar(a, cl, 0.01 + 0.5 * r**2))


def plunge_alpha(alpha_star_deg, k, a_eff_deg, n=4096):
    period = 2 * np.pi / k
    t = np.arange(n) * period / n
    H = plunge_amplitude(k, a_eff_deg)
    return t, period, np.radians(alpha_star_deg) + np.arctan(H * k * np.sin(k * t))


def test_the_static_limit_is_the_static_polar(stalling):
    """No motion: f = f_st, and C_L = f_st C_L,inv + (1 − f_st) C_L,fs is C_L,s by construction."""
    for a in (16.0, 18.0, 22.0):
        res = oye_plunge(stalling, a, 0.5, 0.0)
        assert abs(res["CL_mean"] - res["CL_s"]) < 1e-12


def test_without_lag_the_mean_is_the_quasi_steady_mean(stalling):
    t, period, alpha = plunge_alpha(18.0, 0.5, 4.0)
    res = oye_periodic(stalling, alpha, period, tau_hat=0.0)
    assert abs(res["cl"].mean() - stalling.cl(alpha).mean()) < 1e-12


def test_an_infinite_lag_freezes_the_separation_at_its_cycle_mean(stalling):
    t, period, alpha = plunge_alpha(18.0, 0.5, 4.0)
    res = oye_periodic(stalling, alpha, period, tau_hat=1e9)
    assert np.ptp(res["f"]) < 1e-6 and abs(res["f"].mean() - res["f_st"].mean()) < 1e-12


def test_attached_flow_has_no_mean_lift_change():
    """A linear polar is attached everywhere (f_st = 1): the mean lift is C_Lα α*."""
    a = np.arange(-30.0, 30.01, 0.5)
    linear = fit_polar(Polar(a, 0.1 * a, 0.01 + 1e-4 * a**2))
    res = oye_plunge(linear, 8.0, 0.5, 5.0)
    assert abs(res["dCL"]) < 1e-10 and res["f_mean"] == pytest.approx(1.0)


def test_the_periodic_state_is_that_of_time_marching(stalling):
    """The Fourier-space periodic solution against solve_ivp of df/dt = (f_st − f)/τ from
    f = f_st(α*) over 12 cycles (the transient decays by e^(−T/τ) ≈ 0.12 a cycle)."""
    k, tau, a_star, a_eff = 0.5, 6.0, 18.0, 5.0
    t, period, alpha = plunge_alpha(a_star, k, a_eff)
    res = oye_periodic(stalling, alpha, period, tau)
    H = plunge_amplitude(k, a_eff)
    curves = oye_curves(stalling)

    def f_st(time):
        al = np.radians(a_star) + np.arctan(H * k * np.sin(k * time))
        return separation_functions(stalling, curves, np.atleast_1d(al))[1][0]

    start = separation_functions(stalling, curves, np.atleast_1d(np.radians(a_star)))[1]
    sol = solve_ivp(
        lambda time, f: (f_st(time) - f) / tau,
        (0.0, 12 * period),
        start,
        t_eval=11 * period + t,
        rtol=1e-10,
        atol=1e-12,
        max_step=period / 400,
    )
    assert np.abs(sol.y[0] - res["f"]).max() < 1e-5


def test_the_command_line_prints_the_record():
    from pathlib import Path

    polar = Path(__file__).resolve().parents[1] / "cfd_cases/reference/coarse/polar.csv"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "rom.cli",
            "reference-model",
            "--polar",
            str(polar),
            "--mirror",
            "--alpha-deg",
            "17",
            "--plunge-aeff-deg",
            "5",
            "--json",
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    rec = json.loads(proc.stdout)
    assert rec["model"] == "oye" and rec["tau_hat"] == 6.0  # the published 3 c/U
    assert rec["CL_mean"] - rec["CL_s"] == pytest.approx(rec["dCL"])


# --- Hansen, Gaunaa & Madsen (2004) --------------------------------------------------------


def test_hgm_static_limit_is_the_static_polar(stalling):
    """At a constant angle every lag has settled: the lift is the static curve's."""
    from rom.numerics.reference_models import hgm_periodic

    for a_deg in (5.0, 14.0, 18.0, 25.0):
        res = hgm_periodic(stalling, np.full(64, np.radians(a_deg)), 10.0)
        assert res["cl"] == pytest.approx(float(stalling.cl(np.radians(a_deg))), abs=1e-12)


def test_hgm_without_circulation_or_pressure_lag_is_oyes_model(stalling):
    """A1 = A2 = 0 and T_p = 0 leave the separation lag alone: Øye's model with τ = T_f."""
    from rom.numerics.reference_models import HGM_CONSTANTS, hgm_periodic

    t, period, alpha = plunge_alpha(16.0, 0.5, 5.0)
    bare = dataclasses.replace(HGM_CONSTANTS, A1=0.0, A2=0.0, tau_p_hat=0.0)
    hgm = hgm_periodic(stalling, alpha, period, bare)
    oye = oye_periodic(stalling, alpha, period, HGM_CONSTANTS.tau_f_hat)
    assert np.abs(hgm["cl"] - oye["cl"]).max() < 1e-12


@pytest.mark.parametrize("k", [0.1, 0.3, 0.5, 1.0])
def test_hgm_attached_flow_lags_as_jones_approximation_of_theodorsen(k):
    """On a linear lift curve (f_st = 1) the lift follows α_E: its first harmonic over the
    quasi-steady one is Jones' two-term C(k) = 1 − Σ A_i ik/(ik + b_i) exactly, which stands
    for Theodorsen's function within its published accuracy (≈ 1 %; here |ΔC| < 0.02)."""
    from scipy.special import hankel2

    from rom.numerics.reference_models import HGM_CONSTANTS, hgm_periodic

    a = np.arange(-30.0, 30.01, 0.5)
    linear = fit_polar(Polar(a, 2 * np.pi * np.radians(a), 0.01 + 0 * a), lam=0.0)
    c = HGM_CONSTANTS
    n, amp = 1024, np.radians(0.5)
    period = 2 * np.pi / k
    t = np.arange(n) * period / n
    alpha = amp * np.sin(k * t)
    res = hgm_periodic(linear, alpha, period)
    first = np.fft.rfft(res["alpha_e"])[1] / np.fft.rfft(alpha)[1]
    jones = 1 - sum(A * 1j * k / (1j * k + b) for A, b in ((c.A1, c.b1), (c.A2, c.b2)))
    assert first == pytest.approx(jones, abs=1e-10)
    theodorsen = hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))
    assert abs(jones - theodorsen) < 0.02
    assert np.abs(res["cl"] - 2 * np.pi * res["alpha_e"]).max() < 1e-9  # attached: f = 1


def test_hgm_periodic_state_is_that_of_time_marching(stalling):
    """The four state equations marched from rest for many cycles end on the Fourier state."""
    from rom.numerics.reference_models import HGM_CONSTANTS, hgm_periodic, separation_functions

    c = HGM_CONSTANTS
    k, a_star, a_eff = 0.5, 16.0, 5.0
    t, period, alpha = plunge_alpha(a_star, k, a_eff, n=512)
    res = hgm_periodic(stalling, alpha, period)
    curves = oye_curves(stalling)
    H = plunge_amplitude(k, a_eff)

    def rhs(time, x):
        al = np.radians(a_star) + np.arctan(H * k * np.sin(k * time))
        alpha_e = al * (1 - c.A1 - c.A2) + x[0] + x[1]
        cl_p = curves.inviscid(alpha_e)
        _, f_st, _ = separation_functions(stalling, curves, x[2] / curves.slope + curves.alpha0)
        return [
            -c.b1 * x[0] + c.b1 * c.A1 * al,
            -c.b2 * x[1] + c.b2 * c.A2 * al,
            (cl_p - x[2]) / c.tau_p_hat,
            (float(f_st) - x[3]) / c.tau_f_hat,
        ]

    cycles = 60  # the slowest lag, 1/b1 = 22 half-chord times, has long died out
    sol = solve_ivp(
        rhs,
        (0, cycles * period),
        [0, 0, 0, 1],
        t_eval=(cycles - 1) * period + t,
        rtol=1e-10,
        atol=1e-12,
    )
    assert np.abs(sol.y[3] - res["f"]).max() < 1e-5
    alpha_e = alpha * (1 - c.A1 - c.A2) + sol.y[0] + sol.y[1]
    assert np.abs(alpha_e - res["alpha_e"]).max() < 1e-7
