"""The small-amplitude, high-frequency limit (5.2) as explicit ε bookkeeping.

    U = U0/ε,  ω = ω0/ε,  A_α = ε A,  H = ε H,  k = ω b / U = ω0 b / U0 = O(1).

Convective time constants keep their non-dimensional value τ̂ = U τ / b, so τ = τ̂ b ε / U0
(the Goman–Khrabrov delay τ2 enters (5.20) this way).  Two choices are the user's:

* the lift dynamics (4.4): ``"paper"`` — poles fixed in dimensional time, so the lift transfer
  function is seen only at ω → ∞ (its high-frequency gain k_hf); ``"convective"`` — poles scale
  with U/b (e.g. R.T. Jones' approximation of Wagner's function), so it is seen at the reduced
  frequency, G(ik);
* the added-mass lag (4.7): ``"finite"`` — the paper's τ_v fixed in dimensional time (added mass
  drops out at O(ε²)); ``"convective"`` — τ̂_v fixed; ``"zero"`` — the algebraic law (4.5).

This module also holds the periodic response of the ROM's linear blocks to periodic forcing,
harmonic by harmonic, which both derivation routes need.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .harmonics import EXACT, TrigSeries, constant, cos_wave
from .model import SYM

__all__ = [
    "MOTIONS",
    "LIFT_DYNAMICS",
    "TAU_V_SCALINGS",
    "Scaling",
    "U0",
    "OMEGA0",
    "parameter_map",
    "kinematics",
    "lag_response",
    "matrix_response",
    "lift_gain",
]

MOTIONS = ("plunge", "pitch", "combined")
LIFT_DYNAMICS = ("paper", "convective")
TAU_V_SCALINGS = ("finite", "zero", "convective")

# Units: b = U0 = ρ = 1 (the results are non-dimensional); ω0 = k U0 / b then makes k = ω b/U.
U0 = sp.Integer(1)
OMEGA0 = SYM.k * U0


@dataclass(frozen=True)
class Scaling:
    """How the model's time scales behave in the limit ε → 0 (see module docstring)."""

    lift_dynamics: str = "paper"
    tau_v: str = "finite"

    def __post_init__(self) -> None:
        if self.lift_dynamics not in LIFT_DYNAMICS:
            raise ValueError(
                f"lift dynamics must be one of {LIFT_DYNAMICS}, got {self.lift_dynamics!r}"
            )
        if self.tau_v not in TAU_V_SCALINGS:
            raise ValueError(f"tau_v must be one of {TAU_V_SCALINGS}, got {self.tau_v!r}")

    @property
    def model_tau_v(self) -> str:
        """The ROM structure this scaling needs (``ROMOptions.tau_v``)."""
        return "zero" if self.tau_v == "zero" else "finite"


def parameter_map(scaling: Scaling) -> dict[sp.Symbol, sp.Expr]:
    """Substitutions that put the ROM's parameters in the scaling (5.2)."""
    s, eps = SYM, SYM.eps
    out: dict[sp.Symbol, sp.Expr] = {
        s.U: U0 / eps,
        s.tau_2: s.tau_2_hat * s.b * eps / U0,
        s.tau_1: s.tau_1_hat * s.b * eps / U0,
        s.m_v: s.mu_v * sp.pi * s.rho * s.b**2,
    }
    if scaling.tau_v == "convective":
        out[s.tau_v] = s.tau_v_hat * s.b * eps / U0
    out = {key: val.subs({s.b: 1, s.rho: 1}) for key, val in out.items()}
    out.update({s.b: sp.Integer(1), s.rho: sp.Integer(1)})
    return out


def kinematics(motion: str) -> dict[sp.Symbol, TrigSeries]:
    """Prescribed motion (3.1) and its derivatives as exact series.

    α = α* + ε A_α cos θ and h = ε H b cos(θ + φ), θ = ω t.  The velocities α̇, ḣ are the
    derivatives of these (zero cycle mean) and the inputs u = (α̈, ḧ) their second
    derivatives; note that (5.1) prints u with the opposite sign (docs/errata.md).

    Returns
    -------
    dict
        Series for ``alpha``, ``alphadot``, ``hdot``, ``u_alpha``, ``u_h`` keyed by the ROM's
        symbols.
    """
    if motion not in MOTIONS:
        raise ValueError(f"motion must be one of {MOTIONS}, got {motion!r}")
    s = SYM
    pitch = motion in ("pitch", "combined")
    plunge = motion in ("plunge", "combined")
    dalpha = cos_wave(s.A_alpha, EXACT, p=1) if pitch else constant(0, EXACT)
    h = cos_wave(s.H, EXACT, p=1, phase=s.phi) if plunge else constant(0, EXACT)  # b = 1
    alphadot = dalpha.time_derivative(OMEGA0)
    hdot = h.time_derivative(OMEGA0)
    return {
        s.alpha: dalpha + s.alpha_star,
        s.alphadot: alphadot,
        s.hdot: hdot,
        s.u_alpha: alphadot.time_derivative(OMEGA0),
        s.u_h: hdot.time_derivative(OMEGA0),
    }


def _harmonics(r: TrigSeries) -> set[int]:
    return {n for (_, n) in r.terms}


def lag_response(r: TrigSeries, rate: sp.Expr, work_order: int) -> TrigSeries:
    """Periodic solution of ż = −rate·z + r(t).

    ``rate`` is λ0 (fixed as ε → 0, the paper's dimensional lag) or λ0/ε (a convective lag):
    harmonic n of z is r_n / (i n ω0/ε + rate), expanded in ε to ``work_order``.
    """
    eps = SYM.eps
    lam = sp.expand(rate)
    m = -sp.degree(sp.denom(sp.together(lam)), eps) if lam.has(eps) else 0
    lam0 = sp.simplify(lam * eps ** (-m))
    if lam0.has(eps):
        raise ValueError(f"rate {rate} is not a monomial in ε")
    out = constant(0, EXACT)
    for n in _harmonics(r):
        part = r.harmonic_part(n)
        if m == -1:  # rate = λ0/ε: exact
            filt = constant(1 / (sp.I * n * OMEGA0 + lam0), EXACT, p=1)
        elif m == 0:
            if n == 0:
                filt = constant(1 / lam0, EXACT)
            else:
                s0 = sp.I * n * OMEGA0
                terms = {(j + 1, 0): (-lam0) ** j / s0 ** (j + 1) for j in range(work_order + 4)}
                filt = TrigSeries.make(terms, work_order + 4)
        else:
            raise ValueError(f"unsupported ε-scaling of the rate {rate}")
        out = out + part * filt
    return out.truncate(work_order)


def matrix_response(M: sp.Matrix, r: list[TrigSeries], work_order: int) -> list[TrigSeries]:
    """Periodic solution of ż = M z + r(t) for a constant matrix M fixed as ε → 0.

    Harmonic 0: z̄ = −M⁻¹ r̄ (the averaged equilibrium); harmonic n ≠ 0:
    (i n ω0/ε − M)⁻¹ r_n = Σ_j ε^{j+1} M^j r_n / (i n ω0)^{j+1}.
    """
    size = M.shape[0]
    out = [constant(0, EXACT) for _ in range(size)]
    harmonics = set().union(*(_harmonics(ri) for ri in r))
    Minv = M.inv()
    for n in harmonics:
        parts = [ri.harmonic_part(n) for ri in r]
        if n == 0:
            for i in range(size):
                for j in range(size):
                    if Minv[i, j] != 0:
                        out[i] = out[i] - parts[j] * Minv[i, j]
            continue
        s0 = sp.I * n * OMEGA0
        Mpow = sp.eye(size)
        for jpow in range(work_order + 4):
            coef = Mpow / s0 ** (jpow + 1)
            for i in range(size):
                for j in range(size):
                    if coef[i, j] != 0:
                        out[i] = out[i] + parts[j].shift(jpow + 1) * coef[i, j]
            Mpow = Mpow * M
    return [o.truncate(work_order) for o in out]


def lift_gain(n: int, scaling: Scaling) -> sp.Expr:
    """G(i n k) in the convective scaling, as symbols (G(0) = 1 is derived elsewhere)."""
    if scaling.lift_dynamics != "convective":
        raise ValueError("lift_gain is for the convective scaling")
    if n == 0:
        return sp.Integer(1)
    if abs(n) == 1:
        return SYM.G_re + sp.sign(n) * sp.I * SYM.G_im
    re = sp.Symbol(f"G{abs(n)}_re", real=True)
    im = sp.Symbol(f"G{abs(n)}_im", real=True)
    return re + sp.sign(n) * sp.I * im
