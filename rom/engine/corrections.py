"""From output series to the O(ε²) cycle-mean corrections (shared by both derivation routes)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import symengine as se
import sympy as sp

from .harmonics import TrigSeries, _to_se, to_sympy
from .identities import is_zero
from .model import SYM

__all__ = ["OUTPUTS", "MeanResult", "normalize", "mean_result", "realify", "substituted"]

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
    re, im = _real_imag(_to_se(expr))
    if not is_zero(im):
        raise ArithmeticError(f"cycle mean is not real: imaginary part {im}")
    stray = re.free_symbols & {SYM.b, SYM.rho, SYM.U, SYM.eps}
    if stray:
        raise ArithmeticError(f"non-dimensional result still depends on {sorted(map(str, stray))}")
    return re


def _terms(e: se.Basic) -> tuple[se.Basic, ...]:
    return e.args if isinstance(e, se.Add) else (e,)


def _factors(term: se.Basic) -> tuple[se.Basic, ...]:
    return term.args if isinstance(term, se.Mul) else (term,)


def _real_imag(e: se.Basic) -> tuple[sp.Expr, sp.Expr]:
    """Real and imaginary parts of a coefficient (sympy), all its symbols real.

    Its hundreds of terms share a few complex factors (I, e^{±iφ}, the harmonic gains of the
    lags): each term of the expanded sum is split into its real factors and its complex ones,
    sympy takes the real and imaginary parts of each distinct complex product once, and
    symengine multiplies them back in (the hot path of a derivation).
    """
    # the steady separation point x0(α*) is positive (a stall model expands √x_s about it):
    # say so while taking real parts, then give the symbol back
    x00 = SYM.derivative("x_0", 0)
    x00_pos = sp.Symbol(x00.name, positive=True)

    def sympy_form(f: se.Basic) -> sp.Expr:
        return to_sympy(f).xreplace({x00: x00_pos})

    complex_factor: dict[se.Basic, bool] = {}
    groups: dict[se.Basic, list[se.Basic]] = {}
    for term in _terms(se.expand(e)):
        real, cplx = [], []
        for f in _factors(term):
            if f not in complex_factor:
                g = sympy_form(f)
                complex_factor[f] = g.has(sp.I) or not g.is_extended_real
            (cplx if complex_factor[f] else real).append(f)
        groups.setdefault(se.Mul(*cplx), []).append(se.Mul(*real))
    re, im = [], []
    for c, reals in groups.items():
        parts = sp.expand(sp.expand_complex(sympy_form(c))).as_real_imag()
        c_re, c_im = (_to_se(p.xreplace({x00_pos: x00})) for p in parts)
        r = se.Add(*reals)
        re.append(r * c_re)
        im.append(r * c_im)
    return _expanded(se.Add(*re)), _expanded(se.Add(*im))


def substituted(expr: sp.Expr, subs: Mapping[sp.Symbol, sp.Expr]) -> sp.Expr:
    """``expr.subs(subs)`` expanded, in symengine (a specialisation of a derived result)."""
    return _expanded(_to_se(expr).subs({_to_se(k): _to_se(v) for k, v in subs.items()}))


def _expanded(e: se.Basic) -> sp.Expr:
    """``sympy.expand`` of a sum, done in symengine: numerators multiplied out and each term's
    denominator expanded into one polynomial (so that terms over equal denominators combine)."""
    denominators: dict[se.Basic, se.Basic] = {}
    terms = []
    for term in _terms(se.expand(e)):
        num, den = [], []
        for f in _factors(term):
            if isinstance(f, se.Pow) and f.args[1].is_Number and f.args[1] < 0:
                den.append(f.args[0] ** -f.args[1])
            else:
                num.append(f)
        if not den:
            terms.append(term)
            continue
        d = se.Mul(*den)
        if d not in denominators:
            denominators[d] = se.expand(d)
        terms.append(se.Mul(*num) / denominators[d])
    return to_sympy(se.Add(*terms))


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
