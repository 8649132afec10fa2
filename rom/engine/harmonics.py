"""Exact cycle means: truncated ε-series whose coefficients are trigonometric polynomials.

A periodic signal of the small-amplitude, high-frequency limit (5.2) is written as

    s(θ; ε) = Σ_{p ≤ P} Σ_n c[p, n] ε^p e^{i n θ},      θ = ω t,  ω = ω0/ε,

with symbolic coefficients ``c[p, n]``.  Products, Taylor expansions of smooth functions
(sin, tan, arctan, the steady lift curve C_L,s, ...), time derivatives and zero-mean
antiderivatives are exact operations on these coefficients, so the cycle mean of any
polynomial expression is the coefficient of e^{i0θ}: no numerical or symbolic integration is
ever done.  Both derivation routes (:mod:`rom.averaging`, :mod:`rom.periodic_orbit`) use this
algebra; neither uses ``sympy.integrate``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from math import factorial

import symengine as se
import sympy as sp

__all__ = [
    "TrigSeries",
    "constant",
    "cos_wave",
    "sin_wave",
]

_ZERO = se.Integer(0)
EXACT = 10**6  # truncation order of a series that is exact (a finite trigonometric polynomial)


_SYMBOLS: dict[str, sp.Symbol] = {}  # sympy symbols (with assumptions) seen, by name


def _to_se(expr: sp.Expr | se.Basic | int | float) -> se.Basic:
    if isinstance(expr, sp.Basic):
        for sym in expr.free_symbols:
            _SYMBOLS.setdefault(sym.name, sym)
    return se.sympify(expr)


def _clean(expr: sp.Expr | se.Basic) -> se.Basic:
    # Coefficients live in symengine: expanding products of the many-symbol polynomials that
    # arise here is the hot path, and symengine's expand is an order of magnitude faster.
    return se.expand(_to_se(expr))


def to_sympy(expr: se.Basic | sp.Expr) -> sp.Expr:
    """A coefficient as a sympy expression, with the original symbols (and assumptions)."""
    out = sp.sympify(expr)
    return out.xreplace({s: _SYMBOLS[s.name] for s in out.free_symbols if s.name in _SYMBOLS})


@dataclass(frozen=True)
class TrigSeries:
    """Truncated Laurent series in ε with trigonometric-polynomial coefficients.

    Parameters
    ----------
    terms
        Mapping ``(p, n) -> coefficient`` of ``ε^p e^{i n θ}``; zero coefficients are dropped.
    order
        Highest power of ε that is kept; everything above is truncated.
    """

    terms: Mapping[tuple[int, int], sp.Expr]
    order: int

    # -- construction -------------------------------------------------------------------------
    @staticmethod
    def make(terms: Mapping[tuple[int, int], sp.Expr], order: int) -> TrigSeries:
        clean: dict[tuple[int, int], sp.Expr] = {}
        for key, val in terms.items():
            if key[0] > order:
                continue
            val = _clean(val)
            if val != 0:
                clean[key] = val
        return TrigSeries(clean, order)

    # -- inspection ---------------------------------------------------------------------------
    def min_order(self) -> int | None:
        """Lowest power of ε present (``None`` for the zero series)."""
        return min((p for p, _ in self.terms), default=None)

    def leading_order(self) -> int:
        """Lowest power of ε that may be non-zero (order + 1 for a series known to vanish)."""
        mo = self.min_order()
        return self.order + 1 if mo is None else mo

    def coeff(self, p: int, n: int = 0) -> sp.Expr:
        return self.terms.get((p, n), _ZERO)

    def mean(self) -> dict[int, sp.Expr]:
        """Cycle mean, as ``{p: coefficient of ε^p}`` (the e^{i0θ} coefficients)."""
        return {p: c for (p, n), c in self.terms.items() if n == 0}

    def harmonic_part(self, n: int) -> TrigSeries:
        return TrigSeries({k: v for k, v in self.terms.items() if k[1] == n}, self.order)

    def is_zero(self) -> bool:
        return not self.terms

    def split_constant(self) -> tuple[sp.Expr, TrigSeries]:
        """Return ``(c00, rest)`` where ``c00`` (sympy) is the ε^0 e^{i0θ} coefficient."""
        mo = self.min_order()
        if mo is not None and mo < 0:
            raise ValueError("series with negative powers of ε has no finite constant part")
        c0 = to_sympy(self.coeff(0, 0))
        rest = {k: v for k, v in self.terms.items() if k != (0, 0)}
        return c0, TrigSeries(rest, self.order)

    # -- arithmetic ---------------------------------------------------------------------------
    def __add__(self, other: TrigSeries | sp.Expr | int | float) -> TrigSeries:
        other = _as_series(other, self.order)
        order = min(self.order, other.order)
        # both operands' coefficients are expanded polynomials, and the sum of two is one (like
        # monomials combine as it is built): nothing is expanded again, the hot path of a sum
        terms = {k: v for k, v in self.terms.items() if k[0] <= order}
        for k, v in other.terms.items():
            if k[0] > order:
                continue
            total = terms.get(k, _ZERO) + v
            if total == 0:
                terms.pop(k, None)
            else:
                terms[k] = total
        return TrigSeries(terms, order)

    __radd__ = __add__

    def __neg__(self) -> TrigSeries:
        return TrigSeries({k: -v for k, v in self.terms.items()}, self.order)

    def __sub__(self, other: TrigSeries | sp.Expr | int | float) -> TrigSeries:
        return self + (-_as_series(other, self.order))

    def __rsub__(self, other: TrigSeries | sp.Expr | int | float) -> TrigSeries:
        return _as_series(other, self.order) - self

    def __mul__(self, other: TrigSeries | sp.Expr | int | float) -> TrigSeries:
        if not isinstance(other, TrigSeries):
            c = _to_se(other)
            return TrigSeries.make({k: v * c for k, v in self.terms.items()}, self.order)
        # a product is known to the order of its least-known factor times the other's leading term
        order = min(self.order + other.leading_order(), other.order + self.leading_order(), EXACT)
        terms: dict[tuple[int, int], sp.Expr] = {}
        for (p1, n1), v1 in self.terms.items():
            for (p2, n2), v2 in other.terms.items():
                p = p1 + p2
                if p > order:
                    continue
                key = (p, n1 + n2)
                terms[key] = terms.get(key, _ZERO) + v1 * v2
        return TrigSeries.make(terms, order)

    __rmul__ = __mul__

    def shift(self, p: int) -> TrigSeries:
        """Multiply by ε^p (exact)."""
        return TrigSeries(
            {(q + p, n): v for (q, n), v in self.terms.items() if q + p <= self.order}, self.order
        )

    def map_harmonics(self, fn: Callable[[int], sp.Expr]) -> TrigSeries:
        """Multiply the e^{inθ} coefficients by ``fn(n)`` (a linear time-invariant filter)."""
        gains = {n: _to_se(fn(n)) for n in {m for (_, m) in self.terms}}
        return TrigSeries.make(
            {(p, n): v * gains[n] for (p, n), v in self.terms.items()}, self.order
        )

    def inverse(self, work_order: int = EXACT) -> TrigSeries:
        """1/s for a series whose leading ε-power is a pure constant.

        With s = c ε^p0 (1 + δ) known to ε^P, 1/s = c⁻¹ ε^-p0 Σ (−δ)^k is known to ε^(P − 2 p0).
        """
        p0 = self.min_order()
        if p0 is None:
            raise ZeroDivisionError("inverse of the zero series")
        lead = {n: v for (p, n), v in self.terms.items() if p == p0}
        if set(lead) != {0}:
            raise ValueError("inverse needs a constant leading term")
        c = lead[0]
        if len(self.terms) == 1:  # a monomial: exact inverse
            order = EXACT if self.order >= EXACT else self.order - 2 * p0
            return TrigSeries.make({(-p0, 0): 1 / c}, order)
        known = min(self.order, work_order) - p0  # order to which δ is known
        delta = TrigSeries.make(
            {(p - p0, n): v / c for (p, n), v in self.terms.items() if (p, n) != (p0, 0)},
            known,
        )
        total = constant(1, known)
        power = constant(1, known)
        for _ in range(_taylor_terms(delta)):
            power = power * (-delta)
            total = total + power
        return TrigSeries.make(
            {(p - p0, n): v / c for (p, n), v in total.terms.items()}, known - p0
        )

    def time_derivative(self, omega0: sp.Expr) -> TrigSeries:
        """d/dt with θ = ω0 t / ε: multiplies e^{inθ} by i n ω0 / ε."""
        return TrigSeries.make(
            {(p - 1, n): v * sp.I * n * omega0 for (p, n), v in self.terms.items() if n != 0},
            self.order - 1,
        )

    def antiderivative(self, omega0: sp.Expr) -> TrigSeries:
        """The zero-mean antiderivative in t (θ = ω0 t / ε); the series must have zero mean."""
        if any(n == 0 for (_, n) in self.terms):
            raise ValueError("a signal with non-zero cycle mean has no periodic antiderivative")
        return TrigSeries.make(
            {(p + 1, n): v / (sp.I * n * omega0) for (p, n), v in self.terms.items()},
            self.order + 1,
        )

    def truncate(self, order: int) -> TrigSeries:
        order = min(order, self.order)
        return TrigSeries({k: v for k, v in self.terms.items() if k[0] <= order}, order)


def _taylor_terms(delta: TrigSeries) -> int:
    mo = delta.min_order()
    if mo is None:
        return 0
    if mo <= 0:
        raise ValueError("Taylor expansion needs an argument perturbation of positive ε-order")
    return delta.order // mo


def _as_series(x: TrigSeries | sp.Expr | int | float, order: int) -> TrigSeries:
    if isinstance(x, TrigSeries):
        return x
    return constant(x, EXACT)


def constant(value: sp.Expr | int | float, order: int, p: int = 0) -> TrigSeries:
    """The series ``value · ε^p``."""
    return TrigSeries.make({(p, 0): sp.sympify(value)}, order)


def cos_wave(amplitude: sp.Expr, order: int, p: int = 0, phase: sp.Expr = 0) -> TrigSeries:
    """``amplitude ε^p cos(θ + phase)``."""
    e = sp.exp(sp.I * phase)
    return TrigSeries.make({(p, 1): amplitude * e / 2, (p, -1): amplitude / e / 2}, order)


def sin_wave(amplitude: sp.Expr, order: int, p: int = 0, phase: sp.Expr = 0) -> TrigSeries:
    """``amplitude ε^p sin(θ + phase)``."""
    e = sp.exp(sp.I * phase)
    return TrigSeries.make(
        {(p, 1): amplitude * e / (2 * sp.I), (p, -1): -amplitude / e / (2 * sp.I)}, order
    )


def taylor_compose(
    derivative: Callable[[int], sp.Expr], arg: TrigSeries, work_order: int
) -> TrigSeries:
    """F(a0 + δ) = Σ_k F^(k)(a0) δ^k / k!, with ``derivative(k) = F^(k)(a0)``.

    The result is known to the order of ``arg`` (at most ``work_order``).
    """
    _, delta = arg.split_constant()
    order = min(arg.order, work_order)
    delta = delta.truncate(order)
    total = constant(derivative(0), order)
    power = constant(1, EXACT)
    for k in range(1, _taylor_terms(delta) + 1):
        power = power * delta
        dk = derivative(k)
        if dk != 0:
            total = total + power * (dk / factorial(k))
    return total.truncate(order)
