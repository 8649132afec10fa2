"""A ROM expression evaluated on truncated ε-series (:class:`~rom.engine.harmonics.TrigSeries`):
sums, products and powers exactly, smooth functions (the elementary ones, and the polar's curves
C_L,s, x0, k_S at α*) by their Taylor expansions about the series' mean, the curves' derivatives
as symbols.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import cache

import sympy as sp

from .harmonics import EXACT, TrigSeries, constant, taylor_compose
from .identities import is_zero

__all__ = ["SeriesEvaluator"]


_ELEMENTARY = (sp.sin, sp.cos, sp.tan, sp.atan, sp.exp, sp.log, sp.cot, sp.sec, sp.csc)


@cache
def _elementary_derivative(func: type, a0: sp.Expr, k: int) -> sp.Expr:
    """F^(k)(a0) of an elementary function, simplified; shared by every derivation of a
    process (the same functions are expanded about the same points in each)."""
    x = sp.Dummy("x")
    return sp.simplify(sp.diff(func(x), x, k).subs(x, a0))


class SeriesEvaluator:
    """Evaluate a sympy expression on :class:`TrigSeries` arguments.

    Parameters
    ----------
    env
        Series substituted for symbols.  Symbols not in ``env`` are constants.
    order
        Working truncation order in ε.
    operating_point
        The symbol α*; undefined functions (C_L,s, x0, k_S) may only be expanded about it, and
        their k-th derivative there becomes the symbol returned by ``derivative_symbol``.
    derivative_symbol
        ``(function name, k) -> symbol`` for the k-th derivative of an undefined function at α*.
    """

    def __init__(
        self,
        env: Mapping[sp.Symbol, TrigSeries],
        order: int,
        operating_point: sp.Symbol,
        derivative_symbol: Callable[[str, int], sp.Symbol],
    ) -> None:
        self.env = dict(env)
        self.order = order
        self.op = operating_point
        self.derivative_symbol = derivative_symbol
        self._memo: dict[sp.Basic, TrigSeries] = {}

    def __call__(self, expr: sp.Basic) -> TrigSeries:
        expr = sp.sympify(expr)
        hit = self._memo.get(expr)
        if hit is not None:
            return hit
        out = self._eval(expr)
        self._memo[expr] = out
        return out

    # -- helpers ------------------------------------------------------------------------------
    def _undefined(self, name: str, m: int, arg: TrigSeries) -> TrigSeries:
        a0, _ = arg.split_constant()
        if not is_zero(a0 - self.op):
            raise ValueError(f"{name} must be expanded about {self.op}, got {a0}")
        return taylor_compose(lambda k: self.derivative_symbol(name, m + k), arg, self.order)

    def _eval(self, e: sp.Basic) -> TrigSeries:
        order = self.order
        if isinstance(e, sp.Symbol):
            if e in self.env:
                return self.env[e]
            return constant(e, EXACT)
        if e.is_Number or isinstance(e, sp.NumberSymbol) or e == sp.I:
            return constant(e, EXACT)
        if not e.free_symbols & set(self.env) and not e.atoms(sp.core.function.AppliedUndef):
            return constant(e, EXACT)
        if isinstance(e, sp.Add):
            total = constant(0, EXACT)
            for a in e.args:
                total = total + self(a)
            return total
        if isinstance(e, sp.Mul):
            prod = constant(1, EXACT)
            for a in e.args:
                prod = prod * self(a)
            return prod
        if isinstance(e, sp.Pow):
            base, ex = e.args
            if ex.is_Integer:
                b = self(base)
                n = int(ex)
                if n < 0:
                    b = b.inverse(order)
                    n = -n
                out = constant(1, EXACT)
                for _ in range(n):
                    out = out * b
                return out
            if ex.is_Rational:
                b = self(base)
                c0, _ = b.split_constant()
                return taylor_compose(lambda k: sp.ff(ex, k) * c0 ** (ex - k), b, order)
            raise NotImplementedError(f"power with exponent {ex}")
        if isinstance(e, _ELEMENTARY):
            arg = self(e.args[0])
            a0, _ = arg.split_constant()
            func = type(e)
            return taylor_compose(lambda k: _elementary_derivative(func, a0, k), arg, order)
        if isinstance(e, sp.core.function.AppliedUndef):
            return self._undefined(type(e).__name__, 0, self(e.args[0]))
        if isinstance(e, sp.Derivative):
            fexpr = e.expr
            if not isinstance(fexpr, sp.core.function.AppliedUndef) or len(e.variables) == 0:
                raise NotImplementedError(f"derivative {e}")
            var = fexpr.args[0]
            if any(v != var for v in e.variables):
                raise NotImplementedError(f"derivative {e}")
            return self._undefined(type(fexpr).__name__, len(e.variables), self(var))
        if isinstance(e, sp.Subs):
            inner, variables, points = e.args
            if (
                isinstance(inner, sp.Derivative)
                and isinstance(inner.expr, sp.core.function.AppliedUndef)
                and len(variables) == 1
                and inner.expr.args[0] == variables[0]
            ):
                return self._undefined(
                    type(inner.expr).__name__, len(inner.variables), self(points[0])
                )
            raise NotImplementedError(f"substitution {e}")
        raise NotImplementedError(f"cannot expand {type(e).__name__}: {e}")
