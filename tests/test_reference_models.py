"""Øye's dynamic-stall model (rom.numerics.reference_models): the limits such a model must
have, and its periodic state against brute-force time marching of its own equation."""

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
