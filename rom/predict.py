"""Numbers from the derived formulas: evaluate a cycle-mean correction for given inputs.

The derived corrections are expressions in the kinematics (A_α, H, k, φ), the ROM's constants
(k_hf, k_α̇, a, μ_v, τ̂'s, G(ik)) and the derivatives at α* of the steady curves (symbols
``C_Ls_j``, ``x_0_j``, ``k_S_j``).  :func:`evaluate` substitutes numbers (arrays broadcast) via a
cached ``lambdify``.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache

import numpy as np
import sympy as sp

from .model import SYM

__all__ = ["evaluate", "symbol_values", "derivative_values"]


@lru_cache(maxsize=512)
def _compiled(expr: sp.Expr, names: tuple[str, ...]):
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


def derivative_values(name: str, derivatives: list[float] | np.ndarray) -> dict[str, object]:
    """``{"C_Ls_0": d0, "C_Ls_1": d1, …}`` from a list of derivatives at α*."""
    return {f"{name}_{j}": d for j, d in enumerate(derivatives)}


def symbol_values(**kw: object) -> dict[str, object]:
    """Map friendly keyword names to the engine's symbols (unknown keys pass through)."""
    table = {
        "alpha_star": SYM.alpha_star,
        "A_alpha": SYM.A_alpha,
        "H": SYM.H,
        "k": SYM.k,
        "phase": SYM.phi,
        "k_hf": SYM.k_hf,
        "k_alphadot": SYM.k_ad,
        "hinge_a": SYM.a,
        "mu_v": SYM.mu_v,
        "tau2_hat": SYM.tau_2_hat,
        "tau_v_hat": SYM.tau_v_hat,
        "G_re": SYM.G_re,
        "G_im": SYM.G_im,
        "k_S": SYM.k_S,
    }
    return {(table[k].name if k in table else k): v for k, v in kw.items()}
