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

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from ..engine.model import (
    SYM,
    NumericROM,
    ROMOptions,
    build_rom,
    fully_separated_curve,
    kirchhoff_lift,
)
from ..parameters import ROMConstants

__all__ = [
    "LiftDynamics",
    "JONES_WAGNER",
    "ModelParameters",
    "Case",
    "PeriodicResult",
    "simulate_periodic",
    "long_integration",
]

Curve = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class LiftDynamics:
    """Non-dimensional lift transfer function (4.9) with unit DC gain.

    Ĝ(p) = (k_hf p^n + b_{n−1} p^{n−1} + … + b_0) / (p^n + a_{n−1} p^{n−1} + … + a_0), b_0 = a_0.
    """

    a: tuple[float, ...]
    b: tuple[float, ...]
    k_hf: float

    def __post_init__(self) -> None:
        if len(self.a) != len(self.b) or not self.a:
            raise ValueError("lift dynamics need n >= 1 denominator and numerator coefficients")
        if not np.isclose(self.a[0], self.b[0]):
            raise ValueError("unit DC gain needs b_0 = a_0")

    @property
    def order(self) -> int:
        return len(self.a)

    def transfer(self, p: complex | np.ndarray) -> complex | np.ndarray:
        """Ĝ(p)."""
        n = self.order
        num = self.k_hf * p**n + sum(self.b[i] * p**i for i in range(n))
        den = p**n + sum(self.a[i] * p**i for i in range(n))
        return num / den

    def with_high_frequency_gain(self, k_hf: float) -> LiftDynamics:
        """Ĝ' = k_hf + (1 − k_hf)(Ĝ − Ĝ(∞))/(1 − Ĝ(∞)): same poles, G'(0) = 1, G'(∞) = k_hf."""
        if np.isclose(k_hf, self.k_hf):
            return self
        g = (1 - k_hf) / (1 - self.k_hf)
        b = tuple(
            k_hf * ai + g * (bi - self.k_hf * ai) for ai, bi in zip(self.a, self.b, strict=True)
        )
        return LiftDynamics(self.a, b, k_hf)


# R.T. Jones (1938): Wagner's function φ(s) ≈ 1 − 0.165 e^{−0.0455 s} − 0.335 e^{−0.3 s}, so
# Ĝ(p) = p L[φ](p) = 1 − 0.165 p/(p + 0.0455) − 0.335 p/(p + 0.3).
JONES_WAGNER = LiftDynamics(
    a=(0.0455 * 0.3, 0.0455 + 0.3),
    b=(0.0455 * 0.3, 0.0455 + 0.3 - 0.165 * 0.3 - 0.335 * 0.0455),
    k_hf=0.5,
)


def jones_wagner(k_hf: float) -> LiftDynamics:
    """R.T. Jones' Wagner approximation with the high-frequency gain ``k_hf`` (the ROM's lift
    dynamics unless another Ĝ is given)."""
    return JONES_WAGNER.with_high_frequency_gain(k_hf)


@dataclass(frozen=True, kw_only=True)
class ModelParameters(ROMConstants):
    """Numbers and curves of one ROM: its constants (:class:`rom.parameters.ROMConstants`, the
    paper's by default) with the steady curves, the suction and the lift transfer function.

    Parameters
    ----------
    lift_curve, separation_curve
        C_L,s(α) and x0(α), vectorised callables (α in radians).
    suction
        Constant k_S or a callable k_S(α_eff).
    lift_transfer
        Ĝ(p) of (4.9); ``None``: R.T. Jones' Wagner approximation with the high-frequency gain
        ``k_hf``.  Given, its own gain must be ``k_hf``.

    With a stall model (``kirchhoff``, ``oye``: the lift through the lagged x_s) the ROM is
    nonlinear in its states: its periodic orbit is found by Newton shooting.
    """

    lift_curve: Curve
    separation_curve: Curve
    suction: float | Curve = 2 * np.pi
    lift_transfer: LiftDynamics | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.lift_transfer is not None and not np.isclose(self.lift_transfer.k_hf, self.k_hf):
            raise ValueError(
                f"the lift transfer function's high-frequency gain {self.lift_transfer.k_hf:g} "
                f"is not k_hf = {self.k_hf:g}; give one of them"
            )

    @property
    def transfer(self) -> LiftDynamics:
        """Ĝ(p): the given one, else Jones' Wagner approximation with ``k_hf``."""
        if self.lift_transfer is not None:
            return self.lift_transfer
        return jones_wagner(self.k_hf)

    @property
    def options(self) -> ROMOptions:
        return ROMOptions(
            order=self.transfer.order,
            tau_v="zero" if self.tau_v_hat == 0 else "finite",
            suction="alpha" if callable(self.suction) else "constant",
            stall_model=self.stall_model,
        )


@dataclass(frozen=True)
class Case:
    """One motion (3.1): α = α* + A_α cos ωt, h = H b cos(ωt + φ), at speed U (k = ωb/U)."""

    alpha_star: float
    A_alpha: float = 0.0
    H: float = 0.0
    phase: float = 0.0
    k: float = 0.5
    U: float = 1.0


@dataclass
class PeriodicResult:
    """Cycle means (and one period of history) of the periodic orbit, per case."""

    cases: list[Case]
    theta: np.ndarray
    CL: np.ndarray  # (m, N) over one period, θ = ωt
    CD: np.ndarray
    xs: np.ndarray
    CL_s: np.ndarray
    CD_s: np.ndarray
    xs_0: np.ndarray

    @property
    def CL_mean(self) -> np.ndarray:
        return self.CL.mean(axis=1)

    @property
    def CD_mean(self) -> np.ndarray:
        return self.CD.mean(axis=1)

    @property
    def xs_mean(self) -> np.ndarray:
        return self.xs.mean(axis=1)


@dataclass
class _Compiled:
    params: ModelParameters
    rom: object = field(init=False)
    num: NumericROM = field(init=False)

    def __post_init__(self) -> None:
        p = self.params
        n = p.transfer.order
        a_syms = [sp.Symbol(f"a_{i}", real=True) for i in range(n)]
        b_syms = [sp.Symbol(f"b_{i}", real=True) for i in range(1, n)]
        self.free = (SYM.U, SYM.tau_1, SYM.tau_2, SYM.tau_v, *a_syms, *b_syms)
        fixed = {
            SYM.b: 1.0,
            SYM.rho: 1.0,
            SYM.k_ad: p.k_ad,
            SYM.a: p.hinge_a,
            SYM.m_v: p.mu_v * np.pi,
            SYM.k_hf: p.transfer.k_hf,
        }
        funcs = {"C_Ls": p.lift_curve, "x_0": p.separation_curve}
        if p.stall_model == "oye":  # Øye's C_L,fs, from x0 as the polar defines it
            funcs["C_Lfs"] = fully_separated_curve(p.separation_curve)
        if callable(p.suction):
            funcs["k_S"] = p.suction
        else:
            fixed[SYM.k_S] = float(p.suction)
        # one compilation per structure and constants; the curves are call-time arguments, so
        # a new polar (an ensemble of fits has dozens) costs no new lambdify
        key = (p.options, n, tuple((str(k), float(v)) for k, v in fixed.items()), tuple(funcs))
        template = _TEMPLATES.get(key)
        if template is None:
            template = NumericROM(build_rom(p.options), funcs, fixed, self.free)
            _TEMPLATES[key] = template
        self.rom = template.rom
        self.num = template.with_functions(funcs)
        self.aero = [self.rom.index[s] for s in self.rom.aerodynamic_states]

    def values(self, U: np.ndarray) -> dict[sp.Symbol, np.ndarray]:
        p = self.params
        n = p.transfer.order
        u_ref = U if p.lift_dynamics == "convective" else np.ones_like(U)
        tau_v = (
            np.ones_like(U) if p.tau_v_hat is None else (p.tau_v_hat or 1.0) / U
        )  # unused when tau_v_hat == 0 (no x_v state)
        vals = {SYM.U: U, SYM.tau_1: p.tau1_hat / U, SYM.tau_2: p.tau2_hat / U, SYM.tau_v: tau_v}
        for i in range(n):
            vals[sp.Symbol(f"a_{i}", real=True)] = p.transfer.a[i] * u_ref ** (n - i)
            if i >= 1:
                vals[sp.Symbol(f"b_{i}", real=True)] = p.transfer.b[i] * u_ref ** (n - i)
        return vals


def _kinematics(cases: Sequence[Case], theta: np.ndarray):
    """α, α̇, ḣ, α̈, ḧ at phase θ = ωt for every case (arrays of shape (m, len θ))."""
    al0 = np.array([c.alpha_star for c in cases])[:, None]
    A = np.array([c.A_alpha for c in cases])[:, None]
    H = np.array([c.H for c in cases])[:, None]
    ph = np.array([c.phase for c in cases])[:, None]
    om = np.array([c.k * c.U for c in cases])[:, None]  # b = 1
    th = np.atleast_1d(theta)[None, :]
    alpha = al0 + A * np.cos(th)
    alphadot = -A * om * np.sin(th)
    hdot = -H * om * np.sin(th + ph)
    u_alpha = -A * om**2 * np.cos(th)
    u_h = -H * om**2 * np.cos(th + ph)
    return alpha, alphadot, hdot, u_alpha, u_h


def _validate(cases: Sequence[Case]) -> None:
    for c in cases:
        for name in ("alpha_star", "A_alpha", "H", "phase", "k", "U"):
            v = getattr(c, name)
            if not np.isfinite(v):
                raise ValueError(f"case {c}: {name} = {v} is not finite")
        if c.k <= 0 or c.U <= 0:
            raise ValueError(f"case {c}: reduced frequency k and speed U must be > 0")


class _Model:
    """The aerodynamic block ẏ = M y + r(θ), vectorised over cases."""

    def __init__(self, params: ModelParameters, cases: Sequence[Case]) -> None:
        _validate(cases)
        self.c = _compiled(params)
        self.cases = list(cases)
        self.m = len(cases)
        self.na = len(self.c.aero)
        self.U = np.array([cs.U for cs in cases], dtype=float)
        self.omega = np.array([cs.k * cs.U for cs in cases], dtype=float)
        self.vals = self.c.values(self.U)
        self.nstate = len(self.c.rom.states)

    def full_state(self, y: np.ndarray, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        alpha, alphadot, hdot, ua, uh = (v[:, 0] for v in _kinematics(self.cases, theta))
        x = np.zeros((self.nstate, self.m))
        x[self.c.aero] = y
        rom = self.c.rom
        x[rom.index[SYM.alpha]] = alpha
        x[rom.index[SYM.alphadot]] = alphadot
        x[rom.index[SYM.hdot]] = hdot
        return x, ua, uh

    def dy_dtheta(self, theta: float, yflat: np.ndarray) -> np.ndarray:
        y = yflat.reshape(self.na, self.m)
        x, ua, uh = self.full_state(y, theta)
        dx = self.c.num.rhs(x, ua, uh, self.vals)
        return (dx[self.c.aero] / self.omega).ravel()

    @cached_property
    def M(self) -> np.ndarray:
        """Constant aerodynamic matrix per case, (m, na, na), from the (linear) right-hand side."""
        base = self.dy_dtheta(0.0, np.zeros(self.na * self.m)).reshape(self.na, self.m)
        out = np.empty((self.m, self.na, self.na))
        for j in range(self.na):
            e = np.zeros((self.na, self.m))
            e[j] = 1.0
            col = self.dy_dtheta(0.0, e.ravel()).reshape(self.na, self.m) - base
            out[:, :, j] = col.T * self.omega[:, None]
        return out

    def scale(self) -> np.ndarray:
        """Typical magnitude of each state (for absolute tolerances)."""
        s = np.ones((self.na, self.m))
        rom = self.c.rom
        for i, st in enumerate(rom.aerodynamic_states):
            if st != SYM.x_s:
                s[i] = self.U**2
        return s.ravel()

    @cached_property
    def grid_values(self) -> dict[sp.Symbol, np.ndarray]:
        """The per-case parameter values shaped (m, 1), to broadcast over a θ grid."""
        return {key: np.asarray(v)[:, None] for key, v in self.vals.items()}

    def states_on_grid(self, theta: np.ndarray, y: np.ndarray):
        """The full states (n_states, m, N) on a θ grid from the aerodynamic states y, shape
        (na, m, N), with the prescribed kinematics, and the inputs u_α, u_h (m, N)."""
        alpha, alphadot, hdot, ua, uh = _kinematics(self.cases, theta)
        x = np.zeros((self.nstate, self.m, theta.size))
        x[self.c.aero] = y
        rom = self.c.rom
        x[rom.index[SYM.alpha]] = alpha
        x[rom.index[SYM.alphadot]] = alphadot
        x[rom.index[SYM.hdot]] = hdot
        return x, ua, uh

    def outputs(self, theta: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, ...]:
        """C_L, C_D, x_s on a θ grid from the aerodynamic states y, shape (na, m, N)."""
        return self.outputs_full(*self.states_on_grid(theta, y))

    def outputs_full(self, x: np.ndarray, ua: np.ndarray, uh: np.ndarray) -> tuple[np.ndarray, ...]:
        """C_L, C_D, x_s from full states x, shape (n_states, m, N), and inputs (m, N)."""
        vals = self.grid_values
        q = (self.U**2)[:, None]
        CL = self.c.num.output("lift", x, ua, uh, vals) / q
        CD = self.c.num.output("drag", x, ua, uh, vals) / q
        xs = np.broadcast_to(self.c.num.output("separation", x, ua, uh, vals), CL.shape)
        return CL, CD, np.array(xs)

    def steady(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """C_L, C_D (without friction) and x_s at rest at α*: the model's own equilibrium,
        which for the Kirchhoff stall model is (4.15) at x0(α*) (C_L,s where x0 is unclipped)."""
        p = self.c.params
        al = np.array([c.alpha_star for c in self.cases])
        x0 = np.asarray(p.separation_curve(al), dtype=float)
        if p.stall_model != "none":  # every stall model's lift is (4.15) where x_s = x0
            cl = _KIRCHHOFF_LIFT(al, x0)
        else:
            cl = np.asarray(p.lift_curve(al), dtype=float)
        ks = p.suction(al) if callable(p.suction) else p.suction
        cd = cl * np.tan(al) - ks * cl**2 / (4 * np.pi**2)
        return cl, cd, x0


_KIRCHHOFF_LIFT = sp.lambdify(
    (SYM.alpha, SYM.x_s), kirchhoff_lift(SYM.alpha, SYM.x_s), modules="numpy"
)
_CACHE: dict[int, _Compiled] = {}
_TEMPLATES: dict[tuple, NumericROM] = {}  # compiled models by structure and fixed constants


def _compiled(params: ModelParameters) -> _Compiled:
    key = id(params)
    hit = _CACHE.get(key)
    if hit is None or hit.params is not params:
        hit = _Compiled(params)
        _CACHE[key] = hit
    return hit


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
