"""Exact zero tests for the engine's checks of identities.

The engine checks identities as it derives: the input fields commute (5.8), the lift block's
forcing lies along B, a cycle mean is real and bounded.  sympy's ``simplify`` decides such a
zero, but on the expressions of a stall model it takes seconds each.  ``expand`` and
``cancel`` are exact rewritings (polynomial arithmetic over the expression's generators) that
show most of these zeros in a fraction of that time; trigonometric functions written as
exponentials show the rest (sin² φ + cos² φ = 1 becomes polynomial arithmetic in e^{iφ}).
Where they all leave something nonzero, ``simplify`` decides as before.  So a check accepts
only what is zero (a rewriting is exact) or what ``simplify`` accepted, and refuses only
what ``simplify`` refuses.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["is_zero"]


def is_zero(expr: sp.Expr | sp.MatrixBase) -> bool:
    """Whether ``expr`` (an expression, or every entry of a matrix) is identically zero."""
    if isinstance(expr, sp.MatrixBase):
        return all(is_zero(entry) for entry in expr)
    e = sp.sympify(expr)
    for rewrite in (sp.expand, sp.cancel, _exponential):
        e = rewrite(e)
        if e == 0:
            return True
    return sp.simplify(expr) == 0  # the expression as given, as the checks had it


def _exponential(e: sp.Expr) -> sp.Expr:
    return sp.cancel(sp.expand(e.rewrite(sp.exp)))
