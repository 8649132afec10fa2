"""The ROM (4.17) compiled for numbers: one compilation (:func:`rom.engine.numeric.numpy_function`)
per structure and constants (the curves are call-time arguments, so a new polar costs no new
compilation), and the aerodynamic block ẏ = M y + r(θ) of a set of cases, vectorised over them.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import sympy as sp

from ..engine.model import ROM, SYM, build_rom, fully_separated_curve, kirchhoff_lift
from ..engine.numeric import numpy_function
from .problem import Case, ModelParameters

__all__ = ["NumericROM"]


@dataclass
class NumericROM:
    """Lambdified right-hand side and outputs of a ROM.

    Parameters
    ----------
    rom
        The symbolic model.
    functions
        Vectorised callables for ``C_Ls``, ``x_0`` and (with α-dependent suction) ``k_S``.
    parameters
        Fixed values substituted before lambdifying.
    free
        Parameter symbols left as call-time arguments (arrays broadcast against the states), so
        one compiled model serves many cases at once.
    """

    rom: ROM
    functions: Mapping[str, Callable[[np.ndarray], np.ndarray]]
    parameters: Mapping[sp.Symbol, float] = field(default_factory=dict)
    free: tuple[sp.Symbol, ...] = ()

    def __post_init__(self) -> None:
        # the curves are arguments of the compiled code, not names baked into it, so that one
        # compilation serves every polar (:meth:`with_functions`): a parameter named like the
        # undefined function shadows it in the generated source
        self._names = tuple(sorted(self.functions))
        curves = [sp.Symbol(name) for name in self._names]
        args = [*self.rom.states, SYM.u_alpha, SYM.u_h, *self.free, *curves]
        subs = {k: sp.Float(v) for k, v in self.parameters.items()}
        rhs = (self.rom.f + self.rom.g_alpha * SYM.u_alpha + self.rom.g_h * SYM.u_h).subs(subs)
        outs = {name: expr.subs(subs) for name, expr in self.rom.outputs.items()}
        missing = (rhs.free_symbols | set().union(*(e.free_symbols for e in outs.values()))) - set(
            args
        )
        if missing:
            raise ValueError(f"missing parameter values: {sorted(map(str, missing))}")
        self._rhs = numpy_function(args, list(rhs), cse=True)
        self._out = {name: numpy_function(args, expr, cse=True) for name, expr in outs.items()}

    def with_functions(self, functions: Mapping[str, Callable[[np.ndarray], np.ndarray]]):
        """The same compiled model on other curves (the same names): no new compilation."""
        if set(functions) != set(self._names):
            raise ValueError(f"curves {sorted(functions)}: this model takes {list(self._names)}")
        other = copy.copy(self)  # shares the compiled code; __post_init__ does not run again
        other.functions = dict(functions)
        return other

    def _args(self, x, u_alpha, u_h, values: Mapping[sp.Symbol, object] | None):
        values = values or {}
        curves = (self.functions[name] for name in self._names)
        return (*x, u_alpha, u_h, *(values[p] for p in self.free), *curves)

    def rhs(
        self,
        x: np.ndarray,
        u_alpha: float | np.ndarray,
        u_h: float | np.ndarray,
        values: Mapping[sp.Symbol, object] | None = None,
    ) -> np.ndarray:
        """ẋ for state(s) ``x`` of shape (n_states,) or (n_states, m)."""
        vals = self._rhs(*self._args(x, u_alpha, u_h, values))
        return np.array(np.broadcast_arrays(*vals), dtype=float)

    def output(
        self,
        name: str,
        x: np.ndarray,
        u_alpha: float | np.ndarray = 0.0,
        u_h: float | np.ndarray = 0.0,
        values: Mapping[sp.Symbol, object] | None = None,
    ) -> np.ndarray:
        """Output ``name`` (``lift``, ``drag``, ``separation``) for state(s) ``x``."""
        return np.asarray(self._out[name](*self._args(x, u_alpha, u_h, values)), dtype=float)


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


def _repeated(curve: Callable[[np.ndarray], np.ndarray], size: int = 8):
    """``curve`` remembering its values at the last ``size`` argument arrays (by value)."""
    seen: dict[tuple, np.ndarray] = {}

    def remembered(a):
        a = np.asarray(a, dtype=float)
        key = (a.shape, a.tobytes())
        hit = seen.get(key)
        if hit is None:
            if len(seen) >= size:
                seen.pop(next(iter(seen)))
            hit = seen[key] = np.asarray(curve(a))
        return hit

    return remembered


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
        self.num = self.c.num  # the compiled ROM on the params' curves
        self._on_grid: tuple[bytes, tuple] | None = None

    def with_repeated_curves(self) -> None:
        """Evaluate each curve once per argument array it is called with again (a harmonic
        balance's sweeps call them at the same motion every sweep): a small cache by value."""
        self.num = self.num.with_functions(
            {name: _repeated(f) for name, f in self.num.functions.items()}
        )

    def full_state(self, y: np.ndarray, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`states_on_grid` at one phase θ: the full states (n_states, m), u_α, u_h (m,)."""
        x, ua, uh = self.states_on_grid(np.atleast_1d(float(theta)), y[..., None])
        return x[..., 0], ua[:, 0], uh[:, 0]

    def dy_dtheta(self, theta: float, yflat: np.ndarray) -> np.ndarray:
        y = yflat.reshape(self.na, self.m)
        x, ua, uh = self.full_state(y, theta)
        dx = self.num.rhs(x, ua, uh, self.vals)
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
        key = theta.tobytes()
        if self._on_grid is None or self._on_grid[0] != key:  # the same grid every sweep
            self._on_grid = (key, _kinematics(self.cases, theta))
        alpha, alphadot, hdot, ua, uh = self._on_grid[1]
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
        CL = self.num.output("lift", x, ua, uh, vals) / q
        CD = self.num.output("drag", x, ua, uh, vals) / q
        xs = np.broadcast_to(self.num.output("separation", x, ua, uh, vals), CL.shape)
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


_KIRCHHOFF_LIFT = numpy_function((SYM.alpha, SYM.x_s), kirchhoff_lift(SYM.alpha, SYM.x_s))


_CACHE: dict[int, _Compiled] = {}


_TEMPLATES: dict[tuple, NumericROM] = {}  # compiled models by structure and fixed constants


def _compiled(params: ModelParameters) -> _Compiled:
    key = id(params)
    hit = _CACHE.get(key)
    if hit is None or hit.params is not params:
        hit = _Compiled(params)
        _CACHE[key] = hit
    return hit
