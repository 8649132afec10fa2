"""What a stall model adds to the averaged results: the delayed-stall terms.

With a stall model (:class:`rom.engine.model.ROMOptions`) the circulatory lift depends on the
ROM's own lagged separation x_s instead of on α_eff alone: Kirchhoff's (4.15) K(α_eff, x_s),
or Øye's x_s C_L,att + (1 − x_s) C_L,fs(α_eff).  At rest x_s = x0(α), where both are
K(α, x0(α)): the steady lift curve of either model is C_L,s(α) = K(α, x0(α)).  Writing the
paper's averaged results with this C_L,s (its derivatives at α* composed from those of the
model's own curves: x0, and for Øye C_L,fs) and subtracting them from the stall model's own
results leaves exactly what the lag of x_s behind x0(α_eff) does to the cycle means: the
analytic delayed-stall effect.
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

import sympy as sp

from .model import SYM, fully_separated_lift, stall_lift

__all__ = [
    "fully_separated_derivatives",
    "steady_lift_derivatives",
    "delayed_stall_terms",
]


def _composite_derivatives(curve, name: str, upto: int) -> dict[sp.Symbol, sp.Expr]:
    """``name_j`` ↦ d^j/dα^j curve(α, x0(α)) at α*, written in x_0_0 … x_0_j and α* (and
    C_Lfs_i where the curve holds Øye's fully separated lift C_L,fs(α))."""
    a = sp.Symbol("a", real=True)
    x = sp.Function("x0_of")(a)
    expr = curve(a, x)
    curves = {"x_0": x}
    if expr.has(SYM.C_Lfs):
        curves["C_Lfs"] = SYM.C_Lfs(a)
    out = {}
    for j in range(upto + 1):
        d = sp.diff(expr, a, j)
        for i in range(j, 0, -1):  # highest derivative first, so lower ones stay intact
            for fname, f in curves.items():
                d = d.subs(sp.Derivative(f, (a, i)), SYM.derivative(fname, i))
        for fname, f in curves.items():
            d = d.subs(f, SYM.derivative(fname, 0))
        out[SYM.derivative(name, j)] = d.subs(a, SYM.alpha_star)
    return out


def steady_lift_derivatives(stall_model: str, upto: int = 4) -> dict[sp.Symbol, sp.Expr]:
    """C_Ls_j ↦ d^j/dα^j of a stall model's steady lift L(α, x0(α)) at α*, in its own curves:
    Kirchhoff's K(α, x0(α)) of (4.15) in x0, Øye's x0 2π sin α + (1 − x0) C_L,fs(α) in x0 and
    C_L,fs (which is K(α, x0(α)) by the definition of C_L,fs)."""
    return _composite_derivatives(lambda a, x: stall_lift(stall_model, a, x), "C_Ls", upto)


@lru_cache(maxsize=1)
def fully_separated_derivatives(upto: int = 4) -> dict[sp.Symbol, sp.Expr]:
    """C_Lfs_j ↦ d^j/dα^j C_L,fs(α) at α*, Øye's fully separated lift
    (:func:`rom.engine.model.fully_separated_lift`) on x0(α), written in x_0_j and α*: how a
    result in C_L,fs is evaluated on the curves C_L,s, x0 (:func:`rom.numerics.evaluate`)."""
    return _composite_derivatives(fully_separated_lift, "C_Lfs", upto)


def delayed_stall_terms(opts, simplify: bool = True) -> dict[str, sp.Expr]:
    """Per output, the stall model's O(ε²) change of the mean minus the paper's ROM's on the
    same steady curves (C_L,s = K(α, x0(α))): zero when x_s follows x0(α_eff) (no lag τ̂₁, no
    delay τ̂₂).

    Parameters
    ----------
    opts
        A :class:`rom.engine.derive.DeriveOptions` with a stall model.
    simplify
        Simplify the differences (seconds for the plunge with constant k_S, much longer for
        the richer cases); otherwise they are returned expanded, to be evaluated numerically.
    """
    from .derive import derive

    if opts.stall_model == "none":
        raise ValueError("delayed-stall terms are of a stall model; opts.stall_model is 'none'")
    stall = derive(opts)
    paper = derive(replace(opts, stall_model="none"))
    subs = steady_lift_derivatives(opts.stall_model)
    tidy = sp.simplify if simplify else sp.expand
    return {
        name: tidy(stall[name].correction - paper[name].correction.subs(subs)) for name in stall
    }
