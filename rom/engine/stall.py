"""What a stall model adds to the averaged results: the delayed-stall terms.

With a stall model (:class:`rom.engine.model.ROMOptions`) the circulatory lift depends on the
ROM's own lagged separation x_s instead of on α_eff alone: Kirchhoff's (4.15) K(α_eff, x_s),
or Øye's x_s C_L,att + (1 − x_s) C_L,fs(α_eff).  At rest x_s = x0(α), where both are
K(α, x0(α)): the steady lift curve of either model is C_L,s(α) = K(α, x0(α)).  Writing the
paper's averaged results with this C_L,s (its derivatives at α* composed from those of K and
x0) and subtracting them from the stall model's own results leaves exactly what the lag of x_s
behind x0(α_eff) does to the cycle means: the analytic delayed-stall effect.
"""

from __future__ import annotations

from dataclasses import replace

import sympy as sp

from .model import SYM, kirchhoff_lift

__all__ = ["composite_lift_derivatives", "delayed_stall_terms"]


def composite_lift_derivatives(upto: int = 4) -> dict[sp.Symbol, sp.Expr]:
    """C_Ls_j ↦ d^j/dα^j K(α, x0(α)) at α*, written in x_0_0 … x_0_j and α*: the steady
    lift curve of every stall model (their lifts are (4.15) where x_s = x0(α))."""
    a = sp.Symbol("a", real=True)
    x = sp.Function("x0_of")(a)
    curve = kirchhoff_lift(a, x)
    out = {}
    for j in range(upto + 1):
        d = sp.diff(curve, a, j)
        for i in range(j, 0, -1):  # highest derivative first, so lower ones stay intact
            d = d.subs(sp.Derivative(x, (a, i)), SYM.derivative("x_0", i))
        out[SYM.derivative("C_Ls", j)] = d.subs(x, SYM.derivative("x_0", 0)).subs(a, SYM.alpha_star)
    return out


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
    subs = composite_lift_derivatives()
    tidy = sp.simplify if simplify else sp.expand
    return {
        name: tidy(stall[name].correction - paper[name].correction.subs(subs)) for name in stall
    }
