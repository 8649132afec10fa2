"""Brute-force simulation: the fast periodic-orbit path against the slow one, and convergence."""

import dataclasses

import numpy as np
import pytest

from rom.numerics.problem import JONES_WAGNER, Case, LiftDynamics, ModelParameters
from rom.numerics.simulate import long_integration, simulate_periodic


def _params(**kw):
    base = ModelParameters(
        lift_curve=lambda a: 1.25 * np.sin(np.pi * a / 0.52),
        separation_curve=lambda a: 1 / (1 + np.exp((a - 0.28) / 0.04)),
        suction=lambda a: 2 * np.pi * (1 + 0.6 * np.sin(4 * a)),
        lift_dynamics="convective",  # the poles move with U: the harder case for shooting
        tau2_hat=0.5,
    )
    return dataclasses.replace(base, **kw)


CASE = Case(0.24, A_alpha=0.03, H=0.05, phase=0.7, k=0.5, U=2.0)


@pytest.mark.parametrize("tau_v_hat", [None, 0.0, 0.8])
def test_shooting_matches_long_integration(tau_v_hat):
    p = _params(tau_v_hat=tau_v_hat)
    fast = simulate_periodic(p, [CASE])
    cl, cd, xs, periods = long_integration(p, CASE, tol=1e-10)
    assert periods > 5  # the slow path really had a transient to wait out
    assert fast.CL_mean[0] == pytest.approx(cl, abs=1e-8)
    assert fast.CD_mean[0] == pytest.approx(cd, abs=1e-8)
    assert fast.xs_mean[0] == pytest.approx(xs, abs=1e-8)


@pytest.mark.parametrize(
    "tau_v_hat,stall_model", [(None, "kirchhoff"), (0.0, "kirchhoff"), (None, "oye")]
)
def test_newton_shooting_of_the_stall_model_matches_long_integration(tau_v_hat, stall_model):
    """The stall models are nonlinear in x_s: Newton shooting finds their periodic orbit, the
    same as integrating the full ROM from rest until the means settle; cases at once equal
    cases alone; fixed RK4 steps (the linear shooting's refinement study) are refused."""
    p = _params(tau_v_hat=tau_v_hat, stall_model=stall_model)
    other = dataclasses.replace(CASE, alpha_star=0.3, H=0.1)
    fast = simulate_periodic(p, [CASE, other])
    cl, cd, xs, periods = long_integration(p, CASE, tol=1e-10)
    assert periods > 5
    assert fast.CL_mean[0] == pytest.approx(cl, abs=1e-8)
    assert fast.CD_mean[0] == pytest.approx(cd, abs=1e-8)
    assert fast.xs_mean[0] == pytest.approx(xs, abs=1e-8)
    alone = simulate_periodic(p, [other])
    assert fast.CL_mean[1] == pytest.approx(alone.CL_mean[0], abs=1e-9)
    with pytest.raises(ValueError, match="RK4"):
        simulate_periodic(p, [CASE], steps=256)


def test_orbit_is_periodic_and_vectorised_cases_match_single_ones():
    p = _params()
    cases = [
        CASE,
        dataclasses.replace(CASE, alpha_star=0.3, U=5.0),
        dataclasses.replace(CASE, H=0.0),
    ]
    together = simulate_periodic(p, cases)
    for i, c in enumerate(cases):
        alone = simulate_periodic(p, [c])
        assert together.CL_mean[i] == pytest.approx(alone.CL_mean[0], abs=1e-10)
        assert together.CD_mean[i] == pytest.approx(alone.CD_mean[0], abs=1e-10)


def test_rk4_step_refinement_converges_at_fourth_order():
    p = _params(tau_v_hat=0.0)
    ref = simulate_periodic(p, [CASE]).CL_mean[0]
    errs = [
        abs(simulate_periodic(p, [CASE], samples=64, steps=n).CL_mean[0] - ref)
        for n in (128, 256, 512)
    ]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    # classical RK4: error ∝ h⁴, so halving h divides it by 16 (order 4, up to higher-order terms)
    assert np.all((orders > 3.5) & (orders < 4.5)), orders


def test_steady_airfoil_gives_the_polar():
    p = _params()
    r = simulate_periodic(p, [Case(0.2, 0.0, 0.0, 0.0, 0.5, 3.0)])
    assert r.CL_mean[0] == pytest.approx(float(p.lift_curve(0.2)), abs=1e-12)
    assert r.xs_mean[0] == pytest.approx(float(p.separation_curve(0.2)), abs=1e-12)


def test_lift_dynamics_gains():
    assert JONES_WAGNER.transfer(0.0) == pytest.approx(1.0)
    assert JONES_WAGNER.transfer(1e9) == pytest.approx(0.5, abs=1e-8)
    g = JONES_WAGNER.with_high_frequency_gain(0.3)
    assert g.transfer(0.0) == pytest.approx(1.0) and g.transfer(1e9) == pytest.approx(0.3, abs=1e-8)
    with pytest.raises(ValueError, match="b_0 = a_0"):
        LiftDynamics((1.0,), (2.0,), 0.5)


def test_bad_cases_are_refused():
    with pytest.raises(ValueError, match="k and speed U"):
        simulate_periodic(_params(), [Case(0.1, k=-1.0)])
    with pytest.raises(ValueError, match="not finite"):
        simulate_periodic(_params(), [Case(float("nan"))])
