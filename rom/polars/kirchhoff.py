"""Kirchhoff's separation point of a fit and its derivatives at α*, x0, x0′, x0″ of (5.21): what the
separation formulas (5.20) and the stall models' series are evaluated on.
"""

from __future__ import annotations

import numpy as np

from .fits import PolarFit

__all__ = ["kirchhoff_derivatives"]


def _kirchhoff_derivative_functions():
    """x0, x0′, x0″ of (5.21) in terms of α, C, C′, C″ (chain rule, derived once by sympy)."""
    import sympy as sp

    from ..engine.model import kirchhoff_separation
    from ..engine.numeric import numpy_function

    al = sp.Symbol("alpha")
    C = sp.Function("C")(al)
    x0 = kirchhoff_separation(al, C)
    c0, c1, c2 = sp.symbols("c0 c1 c2")
    sub = {sp.Derivative(C, (al, 2)): c2, sp.Derivative(C, al): c1}
    exprs = [x0, sp.diff(x0, al), sp.diff(x0, al, 2)]
    exprs = [e.subs(sub).subs(C, c0) for e in exprs]
    return numpy_function((al, c0, c1, c2), exprs)


_KIRCHHOFF_D = None


def kirchhoff_derivatives(fit: PolarFit, alpha: np.ndarray | float) -> np.ndarray:
    """x0, x0′, x0″ (per radian) at α, shape (3, …); zero slope and curvature where x0 is clipped.

    Within 1° of α = 0 (where (5.21) is 0/0) central differences of the clipped curve are used.
    """
    global _KIRCHHOFF_D
    if _KIRCHHOFF_D is None:
        _KIRCHHOFF_D = _kirchhoff_derivative_functions()
    a = np.atleast_1d(np.asarray(alpha, float))
    with np.errstate(divide="ignore", invalid="ignore"):  # α = 0 is handled below
        vals = _KIRCHHOFF_D(a, fit.cl(a), fit.cl(a, 1), fit.cl(a, 2))
    out = np.array(np.broadcast_arrays(*vals), dtype=float)
    clipped = fit.x0_flags(a)
    out[0] = fit.x0(a)
    out[1:, clipped] = 0.0
    small = np.abs(a) < np.radians(1.0)
    if small.any():
        h = np.radians(0.5)
        for i in np.flatnonzero(small):
            v = fit.x0(np.array([a[i] - h, a[i], a[i] + h]), strict=False)
            out[:, i] = v[1], (v[2] - v[0]) / (2 * h), (v[2] - 2 * v[1] + v[0]) / h**2
    return out
