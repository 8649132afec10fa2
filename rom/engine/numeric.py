"""Symbols to numbers: the one place where an engine expression becomes a NumPy function.

Every numeric use of a derived or model expression (the compiled ROM, a derived formula's
value, Kirchhoff's x0 and its derivatives, Øye's fully separated lift, the verification's
analytic curves) goes through :func:`numpy_function`, so that how SymPy's code is generated
(NumPy's functions, common subexpressions) is decided once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import sympy as sp

__all__ = ["numpy_function"]


def numpy_function(args: sp.Symbol | Sequence, expr, cse: bool = False) -> Callable:
    """``expr`` (an expression or a list of them) as a function of ``args`` on NumPy arrays;
    ``cse`` shares the common subexpressions (worth it for the ROM's right-hand side)."""
    return sp.lambdify(args, expr, modules="numpy", cse=cse)
