"""Numbers from symbolic expressions: a derived formula evaluated for given inputs.

The derived corrections are expressions in the kinematics (A_α, H, k, φ), the ROM's constants
(k_hf, k_α̇, a, μ_v, τ̂'s, G(ik)) and the derivatives at α* of the steady curves (symbols
``C_Ls_j``, ``x_0_j``, ``k_S_j``; Øye's fully separated lift ``C_Lfs_j``, a curve of x0, from
those of x0 unless given).  :func:`evaluate` substitutes numbers (arrays broadcast) through a
cached :func:`rom.engine.numeric.numpy_function`; :func:`formula_values` is the one place where a
motion, the ROM's constants and a polar's derivatives are bound to the engine's symbols
(``SYM``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache

import numpy as np
import sympy as sp

from ..engine.model import SYM
from ..engine.numeric import numpy_function
from ..engine.stall import fully_separated_derivatives

__all__ = ["evaluate", "formula_values"]


def formula_values(
    *,
    alpha_star,
    A_alpha: float,
    H: float,
    k: float,
    phi: float,
    k_hf: float,
    k_alphadot: float,
    hinge_a: float,
    mu_v: float,
    tau1_hat: float,
    tau2_hat: float,
    tau_v_hat: float,
    transfer: complex,
    k_S,
    derivatives: Mapping[str, Sequence],
) -> dict[sp.Symbol, object]:
    """The inputs of a derived formula, keyed by the engine's symbols: the motion (3.1) (α*,
    A_α, H, k, φ in radians), the ROM's constants, the lift transfer function at the reduced
    frequency G(ik) = ``transfer``, the constant suction coefficient, and ``derivatives``: for
    each steady curve (``C_Ls``, ``x_0``, ``k_S``) its value and derivatives at α*, in order."""
    values: dict[sp.Symbol, object] = {
        SYM.alpha_star: alpha_star,
        SYM.A_alpha: A_alpha,
        SYM.H: H,
        SYM.k: k,
        SYM.phi: phi,
        SYM.k_hf: k_hf,
        SYM.k_ad: k_alphadot,
        SYM.a: hinge_a,
        SYM.mu_v: mu_v,
        SYM.tau_1_hat: tau1_hat,
        SYM.tau_2_hat: tau2_hat,
        SYM.tau_v_hat: tau_v_hat,
        SYM.G_re: transfer.real,
        SYM.G_im: transfer.imag,
        SYM.k_S: k_S,
    }
    for curve, values_at in derivatives.items():
        for j, value in enumerate(values_at):
            values[SYM.derivative(curve, j)] = value
    return values


@lru_cache(maxsize=512)
def _compiled(expr: sp.Expr, names: tuple[str, ...]):
    if any(x.name.startswith("C_Lfs_") and x.name not in names for x in expr.free_symbols):
        # Øye's fully separated lift is a curve of the polar's x0: its derivatives from x0's
        expr = expr.xreplace(fully_separated_derivatives())
    syms = sorted(expr.free_symbols, key=lambda x: x.name)
    missing = [x.name for x in syms if x.name not in names]
    if missing:
        raise ValueError(f"no value for {missing} in the derived formula")
    return numpy_function(
        [sp.Symbol(n) for n in names],
        expr.xreplace({x: sp.Symbol(x.name) for x in syms}),
    ), tuple(names)


def evaluate(expr: sp.Expr, values: Mapping[sp.Symbol | str, object]) -> np.ndarray | float:
    """Value of ``expr`` with ``values`` keyed by symbols or symbol names."""
    named = {(k.name if isinstance(k, sp.Symbol) else k): v for k, v in values.items()}
    names = tuple(sorted(named))
    fn, order = _compiled(sp.sympify(expr), names)
    out = fn(*(named[n] for n in order))
    return out if np.ndim(out) else float(out)
