"""Numbers from symbolic expressions: a derived formula evaluated for given inputs.

The derived corrections are expressions in the kinematics (A_α, H, k, φ), the ROM's constants
(k_hf, k_α̇, a, μ_v, τ̂'s, G(ik)) and the derivatives at α* of the steady curves (symbols
``C_Ls_j``, ``x_0_j``, ``k_S_j``; Øye's fully separated lift ``C_Lfs_j``, a curve of x0, from
those of x0 unless given).  :func:`evaluate` substitutes numbers (arrays broadcast) via a
cached ``lambdify``.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache

import numpy as np
import sympy as sp

from ..engine.stall import fully_separated_derivatives

__all__ = ["evaluate"]


@lru_cache(maxsize=512)
def _compiled(expr: sp.Expr, names: tuple[str, ...]):
    if any(x.name.startswith("C_Lfs_") and x.name not in names for x in expr.free_symbols):
        # Øye's fully separated lift is a curve of the polar's x0: its derivatives from x0's
        expr = expr.xreplace(fully_separated_derivatives())
    syms = sorted(expr.free_symbols, key=lambda x: x.name)
    missing = [x.name for x in syms if x.name not in names]
    if missing:
        raise ValueError(f"no value for {missing} in the derived formula")
    return sp.lambdify(
        [sp.Symbol(n) for n in names],
        expr.xreplace({x: sp.Symbol(x.name) for x in syms}),
        modules="numpy",
    ), tuple(names)


def evaluate(expr: sp.Expr, values: Mapping[sp.Symbol | str, object]) -> np.ndarray | float:
    """Value of ``expr`` with ``values`` keyed by symbols or symbol names."""
    named = {(k.name if isinstance(k, sp.Symbol) else k): v for k, v in values.items()}
    names = tuple(sorted(named))
    fn, order = _compiled(sp.sympify(expr), names)
    out = fn(*(named[n] for n in order))
    return out if np.ndim(out) else float(out)
