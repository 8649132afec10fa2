"""Fits of a static polar: C_L,s and derivatives, C_D,f, C_S (5.16), k_S (5.17), x0 (5.21).

* C_L,s: a smoothing cubic spline in α (radians), as the paper smooths its URANS curve "by cubic
  splines" (§6.2).  The smoothing parameter is chosen from the data by generalised
  cross-validation (GCV, ``scipy.interpolate.make_smoothing_spline``) unless given.  Where the
  polar carries each point's standard uncertainty σ (``cl_std``), the ``weighted`` fit weights
  each point by 1/σ² and, σ being known, chooses λ by Reinsch's criterion (1967) instead: the
  smoothest spline whose residuals are as large as the points' uncertainties, Σ((C_L − g)/σ)² = n.
  Derivatives are per radian.
* C_D,f, the skin-friction drag of (5.16): by default the drag at zero lift (the interpolated C_D
  where C_L,s = 0), so that the suction C_S of (5.16) vanishes with the lift as (5.17) requires;
  overridable.
* k_S(α) = 4π² C_S / C_L² (5.17) is 0/0 where C_L → 0: below |C_L| < ``ks_min_cl`` it is held at
  its value at the nearest angle where |C_L| ≥ ``ks_min_cl`` (flagged); the held k_S is then
  smoothed like C_L,s for its derivatives k_S′, k_S″ (5.18).
* x0(α) from Kirchhoff (5.21), √x0 = 2√(C_L/(2π sin α)) − 1, clipped to [0, 1] and flagged where
  it falls outside.  Near α = 0 the ratio C_L/(2π sin α) is taken from the slope C′(0)/2π.
  A ratio far above 1 (the lift exceeds potential flow) stops with an error there.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from scipy.interpolate import BSpline, make_interp_spline

from ..parameters import FIT_CHOICES  # the vocabulary, below the fits
from .formats import read_polar
from .polar import MIN_POINTS, Polar, PolarError
from .smoothing import lift_weights, reinsch_smoothing, smoothing_spline

__all__ = [
    "PolarFit",
    "PchipCurve",
    "through_points",
    "fit_polar",
    "load_fit",
    "KIRCHHOFF_RATIO_MAX",
    "FIT_CHOICES",
    "suction_data",
]

KIRCHHOFF_RATIO_MAX = 1.25  # C_L/(2π sin α) above this is not a separated-flow lift: refuse x0


class _OnThePolar:
    """The range of angles a lift curve of ``self.polar`` may be evaluated on (radians)."""

    polar: Polar

    @property
    def alpha_min(self) -> float:
        return float(self.polar.alpha[0])

    @property
    def alpha_max(self) -> float:
        return float(self.polar.alpha[-1])

    def check_range(self, lo: float, hi: float, what: str = "requested angles") -> None:
        """Refuse angles outside the data (no silent extrapolation); radians.  The fix named
        is the one that applies: a wider fit window where the polar has more angles than
        were fitted (``data_range_deg``, set by :func:`load_fit`), ``--mirror`` where the
        polar was not mirrored, else another polar or a smaller amplitude."""
        if lo >= self.alpha_min - 1e-12 and hi <= self.alpha_max + 1e-12:
            return
        a0, a1 = np.degrees(self.alpha_min), np.degrees(self.alpha_max)
        fixes = []
        data = getattr(self, "data_range_deg", None)
        if data is not None and (data[0] < a0 - 1e-9 or data[1] > a1 + 1e-9):
            fixes.append(
                f"widen the fit range ({self.range_name}: the polar has {data[0]:.3g}.."
                f"{data[1]:.3g} deg)"
            )
        else:
            fixes.append("use a polar that covers them")
        mirrored = any("mirrored" in n for n in self.polar.notes)
        if not mirrored and (a0 > -1e-9 or a1 < 1e-9):
            fixes.append("add --mirror (mirror: true) for a symmetric airfoil")
        fixes.append("reduce the amplitude")
        raise PolarError(
            f"{self.polar.source}: {what} ({np.degrees(lo):.3g}..{np.degrees(hi):.3g} deg) "
            f"reach outside the fitted angles {a0:.3g}..{a1:.3g} deg; " + ", or ".join(fixes)
        )


@dataclass(frozen=True)
class PchipCurve(_OnThePolar):
    """The static lift curve as a shape-preserving cubic (PCHIP) through the polar's own points:
    no smoothing, no overshoot, a continuous slope but no second derivative to speak of; for
    the routes that need none (time-domain models), in place of the smoothing spline's
    :meth:`PolarFit.cl`.  Angles in radians."""

    polar: Polar

    @property
    def interpolant(self):
        """The PCHIP itself (callable as ``(alpha, nu)``, like the spline it stands in for)."""
        from scipy.interpolate import PchipInterpolator

        return PchipInterpolator(self.polar.alpha, self.polar.cl)

    def cl(self, alpha: np.ndarray | float, nu: int = 0) -> np.ndarray:
        if nu > 1:
            raise ValueError("a PCHIP lift curve has no second derivative; use the spline fit")
        return self.interpolant(alpha, nu)


@dataclass
class PolarFit(_OnThePolar):
    """Fitted curves of one polar (α in radians)."""

    polar: Polar
    cl_spline: BSpline
    cd_spline: BSpline
    ks_spline: BSpline
    cd_friction: float
    lam_cl: float
    ks_held: np.ndarray = field(repr=False)  # on the polar's angles: k_S held (|C_L| small)
    cd_friction_source: str = "zero-lift drag"
    curve: str = "gcv"  # how C_L,s was fitted (FIT_CHOICES)
    # the polar's whole range before the fit window, and how the window is named (the config
    # key or the CLI flag): what a range error names as its fix (set by load_fit)
    data_range_deg: tuple[float, float] | None = None
    range_name: str = "fit_range_deg"

    @property
    def has_curvature(self) -> bool:
        """Whether C″_L,s means anything (not for PCHIP, whose second derivative jumps)."""
        return self.curve != "pchip"

    def cl(self, alpha: np.ndarray | float, nu: int = 0) -> np.ndarray:
        """C_L,s and its ν-th derivative (per radian^ν; for PCHIP piecewise, jumping at the
        polar's angles from ν = 2 on)."""
        return self.cl_spline(alpha, nu)

    def check_curvature(self) -> None:
        """Refuse a route that needs C″_L,s (the O(ε²) series) on a lift curve without one."""
        if not self.has_curvature:
            raise PolarError(
                f"{self.polar.source}: the lift curve is PCHIP through the points (--fit pchip), "
                "whose second derivative jumps at every point; the O(ε²) series needs C″_L,s "
                "at α*: use --method finite, or --fit gcv|weighted"
            )

    def cd(self, alpha: np.ndarray | float) -> np.ndarray:
        return self.cd_spline(alpha)

    def suction(self, alpha: np.ndarray | float) -> np.ndarray:
        """C_S = C_L tan α − (C_D − C_D,f), (5.16)."""
        a = np.asarray(alpha, float)
        return self.cl(a) * np.tan(a) - (self.cd(a) - self.cd_friction)

    def ks(self, alpha: np.ndarray | float, nu: int = 0) -> np.ndarray:
        """k_S(α) of (5.17) (held where C_L → 0, then smoothed) and its derivatives."""
        return self.ks_spline(alpha, nu)

    def kirchhoff_ratio(self, alpha: np.ndarray | float) -> np.ndarray:
        """C_L,s/(2π sin α), with its limit C′(0)/2π within 1° of α = 0."""
        a = np.atleast_1d(np.asarray(alpha, float))
        ratio = np.empty_like(a)
        small = np.abs(a) < np.radians(1.0)
        ratio[~small] = self.cl(a[~small]) / (2 * np.pi * np.sin(a[~small]))
        ratio[small] = self.cl(0.0, 1) / (2 * np.pi)
        if np.any(ratio < 0):
            i = int(np.argmax(ratio < 0))
            raise PolarError(
                f"{self.polar.source}: C_L/(2π sin α) is negative at {np.degrees(a[i]):.3g} deg; "
                "Kirchhoff's x0 needs lift of the sign of α (use angles of one sign, or mirror)"
            )
        return ratio

    def x0(self, alpha: np.ndarray | float, strict: bool = True) -> np.ndarray:
        """Kirchhoff separation point x0 ∈ [0, 1] (5.21), clipped (see :meth:`x0_flags`)."""
        a = np.atleast_1d(np.asarray(alpha, float))
        ratio = self.kirchhoff_ratio(a)
        if strict and np.any(ratio > KIRCHHOFF_RATIO_MAX):
            i = int(np.argmax(ratio))
            raise PolarError(
                f"{self.polar.source}: C_L/(2π sin α) = {ratio[i]:.2f} at "
                f"{np.degrees(a[i]):.3g} deg, "
                f"far above 1 (limit {KIRCHHOFF_RATIO_MAX}): Kirchhoff's x0 (5.21) is undefined; "
                "check the polar's units or leave this angle out of the separation analysis"
            )
        # (5.21), rom.engine.model.kirchhoff_separation, in terms of the ratio (its limit at 0)
        root = 2 * np.sqrt(ratio) - 1
        return np.clip(np.where(root < 0, 0.0, root**2), 0.0, 1.0)  # √x0 < 0: fully separated

    def x0_flags(self, alpha: np.ndarray | float) -> np.ndarray:
        """True where Kirchhoff's x0 was clipped to [0, 1]."""
        root = 2 * np.sqrt(self.kirchhoff_ratio(alpha)) - 1
        return (root < 0) | (root > 1)

    def extrema(self) -> dict[str, list[float]]:
        """Peaks and troughs of C_L,s (degrees): sign changes of C′ with C″ < 0 / > 0."""
        a = np.linspace(self.alpha_min, self.alpha_max, 2001)
        d1 = self.cl(a, 1)
        d2 = self.cl(a, 2)
        idx = np.flatnonzero(np.sign(d1[:-1]) != np.sign(d1[1:]))
        peaks, troughs = [], []
        for i in idx:
            root = a[i] - d1[i] * (a[i + 1] - a[i]) / (d1[i + 1] - d1[i])
            (peaks if d2[i] < 0 else troughs).append(float(np.degrees(root)))
        return {"peaks_deg": peaks, "troughs_deg": troughs}

    def curvature_sign_changes(self) -> list[float]:
        """Angles (degrees) where C″_L,s changes sign (the edges of the shaded bands of Fig. 4)."""
        a = np.linspace(self.alpha_min, self.alpha_max, 2001)
        d2 = self.cl(a, 2)
        idx = np.flatnonzero(np.sign(d2[:-1]) != np.sign(d2[1:]))
        return [
            float(np.degrees(a[i] - d2[i] * (a[i + 1] - a[i]) / (d2[i + 1] - d2[i]))) for i in idx
        ]


def through_points(fit: PolarFit) -> PolarFit:
    """``fit`` with its lift curve (and with it Kirchhoff's x0) PCHIP through the polar's own
    points, its C_D and k_S splines kept: the fit of the routes that need no C″_L,s (the
    finite-amplitude averaging, the time-domain models), which the URANS ranking scores best
    (no smoothing across the stall drop)."""
    return replace(fit, cl_spline=PchipCurve(fit.polar).interpolant, curve="pchip")


def suction_data(polar: Polar, cd_friction: float, ks_min_cl: float = 0.1):
    """k_S of (5.17) at the polar's angles, held where |C_L| < ``ks_min_cl`` (0/0) at its value
    at the nearest angle where it is not, and the mask of the held angles."""
    cs = polar.cl * np.tan(polar.alpha) - (polar.cd - cd_friction)
    with np.errstate(divide="ignore", invalid="ignore"):
        ks = 4 * np.pi**2 * cs / polar.cl**2
    held = np.abs(polar.cl) < ks_min_cl
    if held.all():
        raise PolarError(f"{polar.source}: |C_L| < {ks_min_cl} everywhere; k_S (5.17) is undefined")
    ok = np.flatnonzero(~held)
    for i in np.flatnonzero(held):
        ks[i] = ks[ok[np.argmin(np.abs(ok - i))]]
    return ks, held


def fit_polar(
    polar: Polar,
    lam: float | None = None,
    cd_friction: float | None = None,
    ks_min_cl: float = 0.1,
    fit: str = "gcv",
    ks_lam: float | None = None,
) -> PolarFit:
    """Fit the curves of a polar.

    Parameters
    ----------
    polar
        The static polar.
    lam
        Smoothing parameter of the C_L,s spline (``None``: chosen by GCV).
    cd_friction
        Skin-friction drag C_D,f of (5.16) (``None``: the drag at zero lift).
    ks_min_cl
        Below this |C_L| the suction parameter is held (0/0 in (5.17)).
    fit
        The lift curve: ``gcv`` (smoothing spline, λ by generalised cross-validation unless
        ``lam``), ``weighted`` (each point weighted by 1/σ² with σ the polar's ``cl_std``: a
        point known to ±0.01 pulls the curve harder than one known to ±0.1; λ by Reinsch's
        criterion, :func:`reinsch_smoothing`, unless ``lam``) or
        ``pchip`` (shape-preserving cubic through the points; no C″_L,s).  C_D and k_S are
        fitted as for ``gcv`` in every case.
    ks_lam
        Smoothing parameter of the k_S spline (``None``: chosen by GCV).
    """
    if fit not in FIT_CHOICES:
        raise ValueError(f"fit must be one of {FIT_CHOICES}, got {fit!r}")
    a = polar.alpha
    if fit == "pchip":
        cl_spline, lam_used = PchipCurve(polar).interpolant, float("nan")
    elif fit == "weighted":
        w = lift_weights(polar)
        lam = reinsch_smoothing(a, polar.cl, polar.cl_std) if lam is None else lam
        cl_spline, lam_used = smoothing_spline(a, polar.cl, lam, w)
    else:
        cl_spline, lam_used = smoothing_spline(a, polar.cl, lam)
    cd_spline = make_interp_spline(a, polar.cd, k=1)  # drag enters only through its value
    source = "given"
    if cd_friction is None:
        source = "zero-lift drag"
        zero = np.flatnonzero(np.sign(polar.cl[:-1]) != np.sign(polar.cl[1:]))
        if np.any(np.isclose(polar.cl, 0.0)):
            cd_friction = float(polar.cd[np.isclose(polar.cl, 0.0)][0])
        elif zero.size:
            i = zero[0]
            t = polar.cl[i] / (polar.cl[i] - polar.cl[i + 1])
            cd_friction = float(polar.cd[i] + t * (polar.cd[i + 1] - polar.cd[i]))
        else:
            cd_friction = float(polar.cd[np.argmin(np.abs(polar.cl))])
            source = "drag at the smallest |C_L| (no zero-lift angle in the polar)"
    ks, held = suction_data(polar, cd_friction, ks_min_cl)
    ks_spline, _ = smoothing_spline(a, ks, ks_lam)
    return PolarFit(
        polar, cl_spline, cd_spline, ks_spline, float(cd_friction), lam_used, held, source, fit
    )


def load_fit(
    path: Path | str,
    spec: dict,
    range_name: str = "fit_range_deg",
) -> PolarFit:
    """Read a polar and fit it as a polar set configures it: ``spec`` holds ``mirror``,
    ``fit_range_deg`` (the window fitted), ``smoothing`` and ``cd_friction`` (the keys of a
    polar set in ``config/config.yaml``, and of the CLI's polar flags).  ``range_name`` is how
    the error names the window (the config key or the CLI flag)."""
    lo, hi = spec["fit_range_deg"]
    if not lo < hi:
        raise PolarError(
            f"{range_name} {lo:g} {hi:g}: the low angle must come first and be below the high "
            f"one, e.g. {range_name} {min(lo, hi):g} {max(lo, hi):g}"
        )
    whole = read_polar(path, mirror=spec["mirror"])
    polar = whole.window(lo, hi)
    if polar.alpha_deg.size < MIN_POINTS:
        a0, a1 = whole.alpha_range_deg
        raise PolarError(
            f"{path}: only {polar.alpha_deg.size} of the polar's angles ({a0:g}..{a1:g} deg) lie "
            f"in {range_name} {lo:g} {hi:g} (the fit needs {MIN_POINTS}); widen the range"
        )
    fit = fit_polar(
        polar,
        lam=spec["smoothing"],
        cd_friction=spec["cd_friction"],
        fit=spec.get("fit", "gcv"),
    )
    fit.data_range_deg = whole.alpha_range_deg
    fit.range_name = range_name
    return fit
