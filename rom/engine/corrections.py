"""From output series to the O(ε²) cycle-mean corrections (shared by both derivation routes)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import sympy as sp

from .harmonics import TrigSeries, to_sympy
from .identities import is_zero
from .model import SYM

__all__ = ["OUTPUTS", "MeanResult", "normalize", "mean_result", "realify"]

OUTPUTS = ("lift", "drag", "separation")


@dataclass(frozen=True)
class MeanResult:
    """Cycle mean of one output to O(ε²).

    ``steady`` is the ε⁰ term (the steady value at α*), ``correction`` the ε² term written in the
    physical amplitudes (ε absorbed: A_α, H are the real amplitudes).
    """

    output: str
    steady: sp.Expr
    correction: sp.Expr


def normalize(name: str, series: TrigSeries) -> TrigSeries:
    """Lift and drag as coefficients (3.2): divide by ρ U² b = ε⁻² in the units ρ = U0 = b = 1."""
    if name in ("lift", "drag"):
        return series.shift(2)
    return series


def realify(expr: sp.Expr) -> sp.Expr:
    """Write a cycle-mean coefficient with real trigonometric functions of φ; check it is real."""
    e = sp.expand(to_sympy(expr))
    # the steady separation point x0(α*) is positive (a stall model expands √x_s about it):
    # say so while taking real parts, then give the symbol back
    x00 = SYM.derivative("x_0", 0)
    x00_pos = sp.Symbol(x00.name, positive=True)
    e = sp.expand(sp.expand_complex(e.subs(x00, x00_pos)))
    re, im = e.as_real_imag()
    re, im = re.subs(x00_pos, x00), im.subs(x00_pos, x00)
    if not is_zero(im):
        raise ArithmeticError(f"cycle mean is not real: imaginary part {im}")
    out = sp.expand(re)
    stray = out.free_symbols & {SYM.b, SYM.rho, SYM.U, SYM.eps}
    if stray:
        raise ArithmeticError(f"non-dimensional result still depends on {sorted(map(str, stray))}")
    return out


def mean_result(name: str, series: TrigSeries) -> MeanResult:
    """Cycle mean of a normalized output series: steady ε⁰ part and the ε² correction."""
    s = normalize(name, series)
    if s.order < 2:
        raise ArithmeticError(f"{name}: series known only to ε^{s.order}; raise the working order")
    m = s.mean()
    for p, c in m.items():
        if p < 0 and not is_zero(realify(c)):
            raise ArithmeticError(f"{name}: unbounded cycle mean at ε^{p}")
    if 1 in m and realify(m[1]) != 0:
        raise ArithmeticError(f"{name}: unexpected O(ε) mean correction {m[1]}")
    return MeanResult(name, realify(m.get(0, sp.Integer(0))), realify(m.get(2, sp.Integer(0))))


def from_means(means: Mapping[str, TrigSeries]) -> dict[str, MeanResult]:
    return {name: mean_result(name, ser) for name, ser in means.items()}
