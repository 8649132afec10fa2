"""Brute-force simulation of the time-periodic ROM (4.17) and its periodic steady state.

The kinematics (3.1) are prescribed exactly, so the ROM is linear in its aerodynamic states
y = (x_c, x_v, x_s) with a constant matrix M:  ẏ = M y + r(t).  The periodic orbit therefore
follows from one period of integration from y = 0 (the particular solution y_p) and one linear
solve with the monodromy matrix Φ = exp(M T):  y(0) = (I − Φ)⁻¹ y_p(T)  (shooting).
:func:`long_integration` is the slow, independent check: integrate the full ROM (kinematic
states included) from rest until the cycle means settle.

Units: b = ρ = 1; U is the free-stream speed (U0/ε in the scaling (5.2)).  The lift dynamics
are given non-dimensionally, Ĝ(p) with p = s b/U_ref: ``convective`` takes U_ref = U (poles
scale with U/b), ``paper`` takes U_ref = 1 (poles fixed in dimensional time, as in the paper's
averaging).  Time constants are given as τ̂ = U τ / b; the paper's finite added-mass lag
(``tau_v_hat=None``) is τ_v = b/U_ref,paper = 1 in dimensional time.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from ..engine.model import SYM
from .compiled import _kinematics, _Model
from .problem import Case, ModelParameters, PeriodicResult

__all__ = ["simulate_periodic", "long_integration"]


def _rk4(fun, T: float, y0: np.ndarray, steps: int, samples: int):
    """Classical RK4 over [0, T] with ``steps`` steps (a multiple of ``samples``)."""
    if steps % samples:
        raise ValueError("steps must be a multiple of samples")
    h = T / steps
    y = y0.copy()
    out = np.empty((y0.size, samples))
    every = steps // samples
    for i in range(steps):
        if i % every == 0:
            out[:, i // every] = y
        t = i * h
        k1 = fun(t, y)
        k2 = fun(t + h / 2, y + h / 2 * k1)
        k3 = fun(t + h / 2, y + h / 2 * k2)
        k4 = fun(t + h, y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return y, out


def _integrate(model, y0, T, theta, rtol, atol, steps):
    """One period from y0: (end state, states on the θ grid)."""
    if steps is not None:
        return _rk4(model.dy_dtheta, T, y0, steps, theta.size)
    grid = np.append(theta, T)
    sol = solve_ivp(
        model.dy_dtheta, (0.0, T), y0, method="DOP853", rtol=rtol, atol=atol, t_eval=grid
    )
    if not sol.success:
        raise RuntimeError(f"integration failed: {sol.message}")
    return sol.y[:, -1], sol.y[:, :-1]


def simulate_periodic(
    params: ModelParameters,
    cases: Sequence[Case],
    samples: int = 256,
    rtol: float = 1e-11,
    steps: int | None = None,
) -> PeriodicResult:
    """Periodic orbit of the ROM for each case by shooting (one period + one linear solve;
    with a stall model, whose states enter nonlinearly, Newton shooting).

    Parameters
    ----------
    params
        Model numbers and curves.
    cases
        Motions; all are integrated together (vectorised).
    samples
        Points per period for the histories and the cycle means (uniform in θ; the rectangle
        rule is spectrally accurate for a smooth periodic signal).
    rtol
        Relative tolerance of the DOP853 integration.
    steps
        If given, classical RK4 with this many fixed steps per period instead (for
        step-refinement studies).
    """
    if params.stall_model != "none":
        if steps is not None:
            raise ValueError("fixed RK4 steps are for the linear shooting (stall_model 'none')")
        return _newton_periodic(params, cases, samples, rtol)
    model = _Model(params, cases)
    m, na = model.m, model.na
    atol = 1e-3 * rtol * model.scale()
    T = 2 * np.pi
    theta = np.linspace(0.0, T, samples, endpoint=False)
    # one period of the particular solution (from y = 0) on the grid, then the periodic
    # orbit y(θ) = y_p(θ) + Φ(θ) y0 with Φ(θ) = exp(M θ/ω) and y0 = (I − Φ(T))⁻¹ y_p(T)
    yp_end, yp = _integrate(model, np.zeros(na * m), T, theta, rtol, atol, steps)
    yp_end = yp_end.reshape(na, m)
    yp = yp.reshape(na, m, samples)
    y = np.empty((na, m, samples))
    for i in range(m):
        Phi = expm(model.M[i][None] * (np.append(theta, T) / model.omega[i])[:, None, None])
        y0 = np.linalg.solve(np.eye(na) - Phi[-1], yp_end[:, i])
        y[:, i, :] = yp[:, i, :] + np.einsum("tij,j->it", Phi[:-1], y0)
    CL, CD, xs = model.outputs(theta, y)
    cl_s, cd_s, x0 = model.steady()
    return PeriodicResult(list(cases), theta, CL, CD, xs, cl_s, cd_s, x0)


def _newton_periodic(
    params: ModelParameters,
    cases: Sequence[Case],
    samples: int,
    rtol: float,
    max_iterations: int = 12,
) -> PeriodicResult:
    """Periodic orbit of a ROM whose states enter nonlinearly (a stall model) by Newton
    shooting: the period map P(y0) integrated for y0 and its na perturbations together (one
    vectorised integration of (na + 1)·m cases per iteration, a finite-difference Jacobian),
    y0 ← y0 − (∂P − I)⁻¹ (P(y0) − y0) until the residual is at the integration's accuracy.
    The start puts x_s at x0 of the initial angle (√x_s needs x_s ≥ 0; the lag keeps it so)."""
    model = _Model(params, cases)
    m, na = model.m, model.na
    reps = _Model(params, list(cases) * (na + 1))
    scale = model.scale().reshape(na, m)
    atol = 1e-3 * rtol * reps.scale()
    T = 2 * np.pi
    theta = np.linspace(0.0, T, samples, endpoint=False)
    y0 = np.zeros((na, m))
    i_s = model.c.rom.aerodynamic_states.index(SYM.x_s)
    alpha0, _, hdot0, _, _ = (v[:, 0] for v in _kinematics(cases, 0.0))
    U = np.array([c.U for c in cases])
    y0[i_s] = params.separation_curve(alpha0 + np.arctan(hdot0 / U))
    h = 1e-7 * scale
    previous = np.inf
    for _ in range(max_iterations):
        stacked = np.concatenate([y0] + [y0 + np.eye(na)[:, j, None] * h[j] for j in range(na)], 1)
        end, _ = _integrate(reps, stacked.ravel(), T, theta[:1], rtol, atol, None)
        end = end.reshape(na, na + 1, m)
        residual = end[:, 0] - y0
        for i in range(m):
            jac = (end[:, 1:, i] - end[:, :1, i]) / h[:, i] - np.eye(na)
            y0[:, i] -= np.linalg.solve(jac, residual[:, i])
        size = float(np.max(np.abs(residual) / (scale + np.abs(y0))))
        # converged: at the tolerance, or no longer falling at the level of the integration's
        # own global error (~1e-9 of the state over a period with rtol 1e-11)
        if size <= rtol or (size <= 1e-7 and size > 0.1 * previous):
            break
        previous = size
    else:
        raise RuntimeError(
            f"Newton shooting of the periodic orbit did not converge in {max_iterations} "
            f"iterations (residual {np.max(np.abs(residual) / scale):.3g})"
        )
    # the replicas' tolerances are state-major over (na + 1)·m cases: the orbit's own are not
    # their first na·m entries
    _, y = _integrate(model, y0.ravel(), T, theta, rtol, 1e-3 * rtol * model.scale(), None)
    CL, CD, xs = model.outputs(theta, y.reshape(na, m, samples))
    cl_s, cd_s, x0 = model.steady()
    return PeriodicResult(list(cases), theta, CL, CD, xs, cl_s, cd_s, x0)


def long_integration(
    params: ModelParameters,
    case: Case,
    tol: float = 1e-9,
    max_periods: int = 2000,
    samples: int = 256,
    rtol: float = 1e-11,
) -> tuple[float, float, float, int]:
    """Cycle means by integrating the full ROM from rest until they settle (the slow check).

    The kinematic states are integrated too, from the initial values of (3.1); the aerodynamic
    states start at zero.  Stops when successive cycle means of C_L, C_D, x_s change by less
    than ``tol``.

    Returns
    -------
    CL_mean, CD_mean, xs_mean, periods
    """
    model = _Model(params, [case])
    c = model.c
    rom = c.rom
    nst = model.nstate
    omega = model.omega[0]

    def rhs(theta: float, x: np.ndarray) -> np.ndarray:
        _, _, _, ua, uh = (v[:, 0] for v in _kinematics([case], theta))
        return c.num.rhs(x[:, None], ua, uh, model.vals)[:, 0] / omega

    x = np.zeros(nst)
    al, ad, hd, _, _ = (v[0, 0] for v in _kinematics([case], 0.0))
    x[rom.index[SYM.alpha]], x[rom.index[SYM.alphadot]], x[rom.index[SYM.hdot]] = al, ad, hd
    theta = np.linspace(0.0, 2 * np.pi, samples + 1)
    atol = np.full(nst, 1e-3 * rtol)
    atol[c.aero] *= model.scale()
    prev = None
    for period in range(1, max_periods + 1):
        t0 = 2 * np.pi * (period - 1)
        sol = solve_ivp(
            rhs, (t0, t0 + 2 * np.pi), x, method="DOP853", rtol=rtol, atol=atol, t_eval=t0 + theta
        )
        if not sol.success:
            raise RuntimeError(f"integration failed: {sol.message}")
        x = sol.y[:, -1]
        # outputs from the integrated states (kinematics included), inputs from (3.1)
        _, _, _, ua, uh = _kinematics([case], theta[:-1])
        CL, CD, xs = model.outputs_full(sol.y[:, None, :-1], ua, uh)
        means = np.array([CL.mean(), CD.mean(), xs.mean()])
        if prev is not None and np.max(np.abs(means - prev)) < tol:
            return float(means[0]), float(means[1]), float(means[2]), period
        prev = means
    raise RuntimeError(f"cycle means did not settle within {max_periods} periods")
