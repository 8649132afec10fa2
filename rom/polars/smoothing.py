"""How smooth a fitted curve is: the smoothing cubic spline by generalised cross-validation (GCV)
or, where each point's uncertainty is known, by Reinsch's criterion (1967), its weights, and the
smoothing parameter recovered from a spline read back from a file.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import BSpline, make_smoothing_spline

from .polar import Polar, PolarError

__all__ = ["smoothing_spline", "recovered_smoothing", "lift_weights", "reinsch_smoothing"]


def smoothing_spline(
    x: np.ndarray, y: np.ndarray, lam: float | None, w: np.ndarray | None = None
) -> tuple[BSpline, float]:
    spl = make_smoothing_spline(x, y, w=w, lam=lam)
    if lam is None:
        lam = float("nan")  # chosen by GCV inside SciPy (not exposed)
    return spl, lam


def recovered_smoothing(x: np.ndarray, y: np.ndarray, spline, rtol: float = 1e-6) -> float | None:
    """The smoothing parameter λ of ``make_smoothing_spline(x, y)`` that reproduces
    ``spline`` on ``x`` (SciPy chooses λ by GCV and does not return it): the λ whose fit is
    nearest ``spline``, searched on log λ, and ``None`` if none reproduces it to ``rtol`` of
    the data's range.  The fit of a fixed λ is linear in the data, which the bootstrap of an
    ensemble of fits needs (:mod:`rom.polars.ensemble`)."""
    from scipy.optimize import minimize_scalar

    target = spline(x)
    scale = float(np.ptp(y)) or 1.0

    def misfit(log_lam: float) -> float:
        fit = make_smoothing_spline(x, y, lam=10.0**log_lam)
        return float(np.max(np.abs(fit(x) - target)))

    grid = np.arange(-14.0, 6.01, 1.0)  # a coarse scan first: the misfit need not be unimodal
    best = grid[int(np.argmin([misfit(g) for g in grid]))]
    res = minimize_scalar(
        misfit, bounds=(best - 1.0, best + 1.0), method="bounded", options={"xatol": 1e-6}
    )
    return float(10.0**res.x) if res.fun <= rtol * scale else None


def lift_weights(polar: Polar) -> np.ndarray:
    """The weights 1/σ² of the weighted fit, σ the polar's ``cl_std``."""
    if polar.cl_std is None:
        raise PolarError(
            f"{polar.source}: the weighted fit needs each point's uncertainty, a cl_std "
            "column, and this polar has none; add it or use --fit gcv (or pchip)"
        )
    return 1.0 / polar.cl_std**2


def reinsch_smoothing(x: np.ndarray, y: np.ndarray, sigma: np.ndarray) -> float:
    """The smoothing parameter λ of ``make_smoothing_spline(x, y, w=1/σ²)`` by Reinsch's
    criterion (Numer. Math. 10, 1967): the weighted residual sum χ²(λ) = Σ((y − g)/σ)² equals
    the number of points n, its expectation for data scattered by their σ about a smooth curve.
    GCV, which estimates the noise from the data, is not for points whose noise is known (with
    uncertainties spanning decades it picks the straight line).  χ² rises with λ from 0 (the
    interpolating spline): the root is bracketed on log λ and found by Brent's method; if even the
    straight line fits within the uncertainties, λ is the bracket's top (that line)."""
    from scipy.optimize import brentq

    w = 1.0 / np.asarray(sigma, float) ** 2
    n = len(x)

    def excess(log_lam: float) -> float:
        g = make_smoothing_spline(x, y, w=w, lam=10.0**log_lam)
        return float(np.log(np.sum(w * (y - g(x)) ** 2) / n + 1e-300))

    lo, hi = -2.0, 2.0  # λ in units of the weights: widen until the sign changes
    while excess(lo) > 0 and lo > -60:
        lo -= 4.0
    while excess(hi) < 0 and hi < 60:
        hi += 4.0
    if excess(hi) < 0:
        return 10.0**hi
    if excess(lo) > 0:  # pragma: no cover - the interpolating spline has χ² = 0
        return 10.0**lo
    return 10.0 ** brentq(excess, lo, hi, xtol=1e-6)
