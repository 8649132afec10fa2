"""The reduced-order model (ROM) of Taha et al. (2021), eqs (4.17)–(4.19), built in sympy.

Every row is assembled from its physical definition, not transcribed from the printed (4.17):

* circulatory lift: linear dynamics (4.4) in observable canonical form (4.8), driven by the
  quasi-steady circulation Γ0 of (4.16), with unit DC gain (b0 = a0) and D = k_hf;
* non-circulatory lift: the lagged normal acceleration of the mid-chord (4.6)–(4.7); the row is
  obtained by differentiating the mid-chord normal velocity along the motion, so its sign and its
  input coefficients follow from (4.6) (the printed (4.17) has both wrong, see docs/errata.md);
* drag (4.10) with Garrick-type suction (4.13), k_S constant or a function of α_eff;
* separation: Goman–Khrabrov lag with the argument written in (4.17), x0(α_eff − τ2 α̇).

State ``x = [x_c (n), x_v, x_s, α, α̇, ḣ]`` (x_v is absent when τ_v = 0, the algebraic law
(4.5)); inputs ``u = (α̈, ḧ)``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np
import sympy as sp

from .numeric import numpy_function

__all__ = [
    "ROMOptions",
    "ROM",
    "SYM",
    "build_rom",
    "companion_realization",
    "transfer_function",
    "kirchhoff_lift",
    "kirchhoff_separation",
    "fully_separated_lift",
    "fully_separated_curve",
    "oye_lift",
    "stall_lift",
]

TAU_V_CHOICES = ("finite", "zero")
SUCTION_CHOICES = ("constant", "alpha")
# how the circulatory lift sees separation (a delayed stall): ``none`` the paper's,
# C_L,s(α_eff) of the static polar; ``kirchhoff`` through the ROM's own lagged separation
# state, Kirchhoff's (4.15) at x_s (as Beddoes–Leishman and Hansen–Gaunaa–Madsen do); ``oye``
# Øye's interpolation x_s C_L,att + (1 − x_s) C_L,fs between the attached and the fully
# separated lift.  Each is the paper's C_L,s(α_eff) where x_s sits at x0(α_eff).
STALL_MODEL_CHOICES = ("none", "kirchhoff", "oye")


def kirchhoff_lift(alpha: sp.Expr, x: sp.Expr) -> sp.Expr:
    """Kirchhoff's lift (4.15) at separation point x: 2π sin α ((1 + √x)/2)²."""
    return 2 * sp.pi * sp.sin(alpha) * ((1 + sp.sqrt(x)) / 2) ** 2


def kirchhoff_separation(alpha: sp.Expr, lift: sp.Expr) -> sp.Expr:
    """Kirchhoff's separation point x0 of (5.21): (4.15) solved for x at the lift ``lift``,
    x0 = (2√(C/(2π sin α)) − 1)², the inverse of :func:`kirchhoff_lift` on its branch
    √x ≥ 0 (C/(2π sin α) ≥ 1/4; below it the flow is fully separated, x0 = 0)."""
    return (2 * sp.sqrt(lift / (2 * sp.pi * sp.sin(alpha))) - 1) ** 2


def fully_separated_lift(alpha: sp.Expr, x0: sp.Expr) -> sp.Expr:
    """Øye's fully separated lift C_L,fs(α) on Kirchhoff's separation x0 = x0(α).

    Øye (and Hansen, Gaunaa & Madsen 2004, eq. 13) define it from the static curve by
    C_L,s = x0 C_L,att + (1 − x0) C_L,fs with the attached lift C_L,att = 2π sin α; with
    C_L,s = K(α, x0) of (4.15), (K − x0 C_L,att)/(1 − x0) is, without its 0/0 at x0 = 1,
    2π sin α (1 + 3√x0) / (4 (1 + √x0)): half the attached lift where the flow is attached.
    """
    r = sp.sqrt(x0)
    return 2 * sp.pi * sp.sin(alpha) * (1 + 3 * r) / (4 * (1 + r))


def oye_lift(alpha: sp.Expr, x: sp.Expr, separated: sp.Expr) -> sp.Expr:
    """Øye's lift at separation state x: x 2π sin α + (1 − x) C_L,fs(α), with ``separated`` the
    fully separated lift C_L,fs(α) (:func:`fully_separated_lift` on the static x0(α), where
    it equals (4.15) at x = x0)."""
    return x * 2 * sp.pi * sp.sin(alpha) + (1 - x) * separated


def stall_lift(stall_model: str, alpha: sp.Expr, x: sp.Expr) -> sp.Expr:
    """The circulatory lift curve of a stall model at α and the lagged separation x.  Øye's
    fully separated lift enters as the ROM's own curve C_L,fs(α) (``SYM.C_Lfs``), computed
    from x0(α) by :func:`fully_separated_lift`: a curve of α alone, as C_L,s is, so the lift is
    linear in x and the engine's series stay polynomial (the closed form's 1/(1 + √x0) took
    the real-part step tens of minutes)."""
    if stall_model == "kirchhoff":
        return kirchhoff_lift(alpha, x)
    if stall_model == "oye":
        return oye_lift(alpha, x, SYM.C_Lfs(alpha))
    raise ValueError(f"stall_model {stall_model!r} has no lift through x_s")


@lru_cache(maxsize=1)
def _fully_separated_numeric() -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    a, x = sp.symbols("a x", real=True)
    return numpy_function((a, x), fully_separated_lift(a, x))


def fully_separated_curve(separation_curve: Callable[[np.ndarray], np.ndarray]):
    """C_L,fs(α) of :func:`fully_separated_lift` on a numeric separation curve x0(α) (α in
    radians): the curve the Øye form of the ROM takes beside C_L,s and x0."""
    closed = _fully_separated_numeric()

    def curve(alpha: np.ndarray) -> np.ndarray:
        return closed(alpha, separation_curve(alpha))

    return curve


def check_stall_model(value: str) -> str:
    """``value`` if it names a stall model, else the error that lists them."""
    if value not in STALL_MODEL_CHOICES:
        raise ValueError(f"stall_model must be one of {STALL_MODEL_CHOICES}, got {value!r}")
    return value


class _Symbols:
    """Symbols shared by the model, the derivations and the paper's reference formulas."""

    def __init__(self) -> None:
        r = {"real": True}
        p = {"real": True, "positive": True}
        self.U = sp.Symbol("U", **p)  # free-stream speed
        self.b = sp.Symbol("b", **p)  # half chord
        self.rho = sp.Symbol("rho", **p)
        self.k_ad = sp.Symbol("k_alphadot", **r)  # rotational-circulation coefficient (4.3)
        self.a = sp.Symbol("a", **r)  # hinge: a·b behind mid-chord (4.6)
        self.m_v = sp.Symbol("m_v", **r)  # virtual mass (4.5)
        self.mu_v = sp.Symbol("mu_v", **r)  # m_v / (π ρ b²)
        self.tau_v = sp.Symbol("tau_v", **p)  # added-mass lag (4.7)
        self.tau_1 = sp.Symbol("tau_1", **p)  # Goman–Khrabrov lag (4.14)
        self.tau_2 = sp.Symbol("tau_2", **r)  # Goman–Khrabrov delay (4.14)
        self.k_hf = sp.Symbol("k_hf", **r)  # high-frequency gain D = b_n (4.8)
        self.k_S = sp.Symbol("k_S", **r)  # constant suction coefficient (4.13)
        # states
        self.x_v = sp.Symbol("x_v", **r)
        self.x_s = sp.Symbol("x_s", **r)
        self.alpha = sp.Symbol("alpha", **r)
        self.alphadot = sp.Symbol("alphadot", **r)
        self.hdot = sp.Symbol("hdot", **r)
        # inputs
        self.u_alpha = sp.Symbol("u_alpha", **r)
        self.u_h = sp.Symbol("u_h", **r)
        # operating point and kinematics
        self.alpha_star = sp.Symbol("alpha_star", **r)
        self.A_alpha = sp.Symbol("A_alpha", **r)  # pitch amplitude (3.1a)
        self.H = sp.Symbol("H", **r)  # plunge amplitude / b (3.1b)
        self.k = sp.Symbol("k", **p)  # reduced frequency ω b / U
        self.omega = sp.Symbol("omega", **p)
        self.phi = sp.Symbol("phi", **r)  # plunge phase lead (3.1b)
        self.eps = sp.Symbol("epsilon", **p)
        # non-dimensional time constants τ̂ = U τ / b
        self.tau_v_hat = sp.Symbol("tauhat_v", **p)
        self.tau_1_hat = sp.Symbol("tauhat_1", **p)
        self.tau_2_hat = sp.Symbol("tauhat_2", **r)
        # transfer function of the lift dynamics at the reduced frequency, G(ik) = G_re + i G_im
        self.G_re = sp.Symbol("G_re", **r)
        self.G_im = sp.Symbol("G_im", **r)
        # undefined functions of the ROM
        self.C_Ls = sp.Function("C_Ls", real=True)  # steady lift curve
        self.x_0 = sp.Function("x_0", real=True)  # steady separation point (Kirchhoff)
        self.k_S_fn = sp.Function("k_S", real=True)  # suction parameter k_S(α_eff)
        self.C_Lfs = sp.Function("C_Lfs", real=True)  # Øye's fully separated lift C_L,fs(α)

    def lift_coefficients(self, n: int) -> tuple[list[sp.Symbol], list[sp.Symbol]]:
        """Denominator a_0..a_{n-1} and numerator b_0..b_{n-1} coefficients of (4.9)."""
        a = [sp.Symbol(f"a_{i}", real=True) for i in range(n)]
        bb = [sp.Symbol(f"b_{i}", real=True) for i in range(n)]
        return a, bb

    def x_c(self, n: int) -> list[sp.Symbol]:
        return [sp.Symbol(f"x_c{i + 1}", real=True) for i in range(n)]

    def derivative(self, name: str, k: int) -> sp.Symbol:
        """Symbol for d^k(name)/dα^k at α* (``C_Ls_2`` is C''_L,s(α*))."""
        return sp.Symbol(f"{name}_{k}", real=True)


SYM = _Symbols()


@dataclass(frozen=True)
class ROMOptions:
    """Structural options of the ROM.

    Parameters
    ----------
    order
        Order n ≥ 1 of the circulatory lift dynamics (4.4).
    tau_v
        ``"finite"``: the lagged added-mass state x_v of (4.7); ``"zero"``: the algebraic law
        (4.5), x_v = a_1/2, so the lift output depends on the inputs directly.
    suction
        ``"constant"``: k_S is a constant; ``"alpha"``: k_S = k_S(α_eff).
    stall_model
        ``"none"``: the quasi-steady circulation Γ0 (4.16) of the static lift curve C_L,s(α_eff)
        (the paper's); ``"kirchhoff"``: of Kirchhoff's lift (4.15) with the lagged separation
        x_s of the Goman–Khrabrov equation in place of x0; ``"oye"``: of Øye's
        x_s C_L,att + (1 − x_s) C_L,fs (:func:`oye_lift`). Each agrees with the paper's where
        x_s = x0(α_eff).
    """

    order: int = 2
    tau_v: str = "finite"
    suction: str = "constant"
    stall_model: str = "none"

    def __post_init__(self) -> None:
        if not isinstance(self.order, int) or isinstance(self.order, bool) or self.order < 1:
            raise ValueError(
                f"order n of the lift dynamics must be an integer >= 1, got {self.order!r}"
            )
        if self.tau_v not in TAU_V_CHOICES:
            raise ValueError(f"tau_v must be one of {TAU_V_CHOICES}, got {self.tau_v!r}")
        if self.suction not in SUCTION_CHOICES:
            raise ValueError(f"suction must be one of {SUCTION_CHOICES}, got {self.suction!r}")
        check_stall_model(self.stall_model)


def companion_realization(n: int) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Expr]:
    """Observable canonical form (4.8) with unit DC gain (b0 = a0) and D = k_hf.

    Returns
    -------
    A, B, C, D
        ``A`` n×n, ``B`` n×1, ``C`` 1×n and the scalar ``D``.
    """
    a, bb = SYM.lift_coefficients(n)
    bb = [a[0]] + bb[1:]  # b0 = a0: unit steady-state gain, (4.9)
    A = sp.zeros(n, n)
    for i in range(n):
        A[i, n - 1] = -a[i]
        if i >= 1:
            A[i, i - 1] = 1
    B = sp.Matrix([bb[i] - SYM.k_hf * a[i] for i in range(n)])
    C = sp.zeros(1, n)
    C[0, n - 1] = 1
    return A, B, C, SYM.k_hf


def transfer_function(s: sp.Expr, n: int) -> sp.Expr:
    """G(s) = C (sI − A)⁻¹ B + D of the realization (4.8); equals (4.9)."""
    A, B, C, D = companion_realization(n)
    return sp.simplify((C * (s * sp.eye(n) - A).LUsolve(B))[0, 0] + D)


@dataclass(frozen=True)
class ROM:
    """The ROM ẋ = f(x) + g_α(x) u_α + g_h(x) u_h, y = Ψ(x[, u]) of (4.17)–(4.19)."""

    options: ROMOptions
    states: tuple[sp.Symbol, ...]
    f: sp.Matrix
    g_alpha: sp.Matrix
    g_h: sp.Matrix
    outputs: Mapping[str, sp.Expr]
    gamma0: sp.Expr
    a_half: sp.Expr
    lift_block: tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Expr] = field(repr=False)

    @property
    def inputs(self) -> tuple[sp.Symbol, sp.Symbol]:
        return (SYM.u_alpha, SYM.u_h)

    @cached_property
    def index(self) -> dict[sp.Symbol, int]:
        return {s: i for i, s in enumerate(self.states)}

    @property
    def kinematic_states(self) -> tuple[sp.Symbol, sp.Symbol, sp.Symbol]:
        return (SYM.alpha, SYM.alphadot, SYM.hdot)

    @property
    def aerodynamic_states(self) -> tuple[sp.Symbol, ...]:
        """States in which the ROM is linear once the kinematics are given."""
        return tuple(s for s in self.states if s not in self.kinematic_states)

    @property
    def lift_states(self) -> tuple[sp.Symbol, ...]:
        return tuple(SYM.x_c(self.options.order))


def _time_derivative(expr: sp.Expr) -> sp.Expr:
    """d/dt along the kinematic chain α̇ = α̇, d(α̇)/dt = u_α, d(ḣ)/dt = u_h."""
    return (
        sp.diff(expr, SYM.alpha) * SYM.alphadot
        + sp.diff(expr, SYM.alphadot) * SYM.u_alpha
        + sp.diff(expr, SYM.hdot) * SYM.u_h
    )


def build_rom(options: ROMOptions | None = None) -> ROM:
    """Assemble the ROM (4.17)–(4.19) from its definitions.

    Parameters
    ----------
    options
        Order of the lift dynamics, added-mass law and suction model.

    Returns
    -------
    ROM
        Drift ``f``, input fields ``g_alpha``, ``g_h`` (4.18) and outputs ``L``, ``D``, ``x_s``
        (4.19); with ``tau_v="zero"`` the lift depends on the inputs ``u_alpha``, ``u_h``.
    """
    opts = options or ROMOptions()
    s = SYM
    n = opts.order
    A, B, C, D = companion_realization(n)
    xc = sp.Matrix(s.x_c(n))
    alpha, q, w = s.alpha, s.alphadot, s.hdot
    alpha_eff = alpha + sp.atan(w / s.U)  # effective angle of attack, §4.4
    if opts.stall_model == "none":
        lift_curve = s.C_Ls(alpha_eff)
    else:  # the lift through the lagged separation, C_L,s(α_eff) where x_s = x0(α_eff)
        lift_curve = stall_lift(opts.stall_model, alpha_eff, s.x_s)
    gamma0 = s.U * s.b * lift_curve + s.b**2 * s.k_ad * q  # (4.16)
    # normal velocity of the mid-chord and its rate (4.6), differentiated along the motion
    v_half = s.U * sp.sin(alpha) + w * sp.cos(alpha) - s.a * s.b * q
    a_half = sp.expand(_time_derivative(v_half))
    a_drift = a_half.subs({s.u_alpha: 0, s.u_h: 0})
    a_ua = a_half.coeff(s.u_alpha)
    a_uh = a_half.coeff(s.u_h)

    rows_f: list[sp.Expr] = list(A * xc + B * gamma0)
    rows_ga: list[sp.Expr] = [0] * n
    rows_gh: list[sp.Expr] = [0] * n
    states: list[sp.Symbol] = list(xc)
    if opts.tau_v == "finite":
        # τ_v ẋ_v + x_v = a_1/2   (4.7)
        rows_f.append((-s.x_v + a_drift) / s.tau_v)
        rows_ga.append(a_ua / s.tau_v)
        rows_gh.append(a_uh / s.tau_v)
        states.append(s.x_v)
        x_v_value = s.x_v
    else:
        x_v_value = a_half  # algebraic law (4.5): output depends on the inputs
    # Goman–Khrabrov with the argument of (4.17)
    rows_f.append(-(s.x_s - s.x_0(alpha_eff - s.tau_2 * q)) / s.tau_1)
    rows_ga.append(0)
    rows_gh.append(0)
    states.append(s.x_s)
    # kinematic chain
    rows_f += [q, 0, 0]
    rows_ga += [0, 1, 0]
    rows_gh += [0, 0, 1]
    states += [alpha, q, w]

    circ = (C * xc)[0, 0] + D * gamma0  # unsteady circulation, output of (4.4)
    lift = s.rho * s.U * circ + s.m_v * x_v_value * sp.cos(alpha)  # (4.19a)
    k_s = s.k_S if opts.suction == "constant" else s.k_S_fn(alpha_eff)
    suction = k_s * s.rho * s.b * (circ / (2 * sp.pi * s.b) - s.b * q / 2) ** 2  # (4.13)
    drag = lift * sp.tan(alpha) - suction  # (4.10)
    outputs = {"lift": lift, "drag": drag, "separation": s.x_s}
    return ROM(
        options=opts,
        states=tuple(states),
        f=sp.Matrix(rows_f),
        g_alpha=sp.Matrix(rows_ga),
        g_h=sp.Matrix(rows_gh),
        outputs=outputs,
        gamma0=gamma0,
        a_half=a_half,
        lift_block=(A, B, C, D),
    )
