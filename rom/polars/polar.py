"""Static airfoil polars: the :class:`Polar` record and the checks every polar passes, whatever
file it came from (:func:`finalize`: angles, the lift slope near zero lift against 2π, negative
drag, …).  Every problem stops with a :class:`PolarError` that names the file, the row/column or
value, and the fix; nothing partial is returned.  The file formats are :mod:`.formats`'.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

__all__ = ["Polar", "PolarError", "MIN_POINTS", "finalize", "zero_lift_slope"]

MIN_POINTS = 8  # a smoothing cubic spline with a meaningful curvature needs this many angles


class PolarError(ValueError):
    """A polar that cannot be used, with what is wrong and how to fix it."""


@dataclass(frozen=True)
class Polar:
    """A static polar: angle of attack (degrees), C_L, C_D, optional C_m, and provenance.

    ``confidence`` (NeuralFoil's analysis confidence) and ``converged`` (XFOIL, per requested
    angle) are kept when the source provides them.
    """

    alpha_deg: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray | None = None
    airfoil: str = ""
    reynolds: float | None = None
    mach: float | None = None
    source: str = ""
    confidence: np.ndarray | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)
    missing_deg: tuple[float, ...] = ()  # requested angles a solver did not converge at
    cl_std: np.ndarray | None = None  # each point's standard uncertainty of C_L, if known

    @property
    def alpha(self) -> np.ndarray:
        """Angle of attack in radians."""
        return np.radians(self.alpha_deg)

    @property
    def alpha_range_deg(self) -> tuple[float, float]:
        return float(self.alpha_deg[0]), float(self.alpha_deg[-1])

    def mirrored(self) -> Polar:
        """Extend a symmetric airfoil's polar by symmetry, C_L(−α) = −C_L(α), C_D(−α) = C_D(α),
        to the angles it lacks: the positive side's mirror image below its lowest angle and the
        negative side's above its highest (a sweep from −4° to 26° gains −26°…−5°; measured
        rows are kept as they are)."""
        a = self.alpha_deg
        if a[0] > 1e-9 or a[-1] < -1e-9:
            raise PolarError(
                f"{self.source}: mirroring needs data at α = 0 deg or on both sides of it "
                f"(the angles span {a[0]:g}..{a[-1]:g} deg); add α = 0 or set mirror: false"
            )
        below = a > -a[0] + 1e-9  # positive angles whose mirror image lies below the data
        above = a < -a[-1] - 1e-9  # negative angles whose mirror image lies above it

        def extend(v, sign):
            if v is None:
                return None
            return np.concatenate([sign * v[below][::-1], v, sign * v[above][::-1]])

        if not below.any() and not above.any():
            return self
        return replace(
            self,
            alpha_deg=extend(a, -1),
            cl=extend(self.cl, -1),
            cd=extend(self.cd, 1),
            cm=extend(self.cm, -1),
            confidence=extend(self.confidence, 1),
            cl_std=extend(self.cl_std, 1),
            notes=(*self.notes, "mirrored to the angles it lacks (symmetric airfoil)"),
        )

    def window(self, lo_deg: float, hi_deg: float) -> Polar:
        """The rows with lo ≤ α ≤ hi (degrees)."""
        m = (self.alpha_deg >= lo_deg) & (self.alpha_deg <= hi_deg)
        pick = lambda v: None if v is None else v[m]  # noqa: E731
        return replace(
            self,
            alpha_deg=self.alpha_deg[m],
            cl=self.cl[m],
            cd=self.cd[m],
            cm=pick(self.cm),
            confidence=pick(self.confidence),
            cl_std=pick(self.cl_std),
        )


# the lift slope near zero lift that thin-airfoil theory gives is 2π per radian; a polar whose
# slope there is beyond this factor of it either way has its angles in the other unit (the
# factor is 180/π ≈ 57 then; measured airfoils lie within 0.6–1.2 of 2π)
LIFT_SLOPE_FACTOR = 3.0


def zero_lift_slope(alpha_deg: np.ndarray, cl: np.ndarray) -> float | None:
    """The lift slope dC_L/dα (per radian) near zero lift: a least-squares line through the run
    of consecutive points with |C_L| < 0.5 around the zero-lift crossing of positive slope
    nearest α = 0 (at least the two points bracketing it).  ``None`` when C_L does not cross
    zero with a positive slope (a polar of only positive lift, say)."""
    a, c = np.asarray(alpha_deg, float), np.asarray(cl, float)
    up = np.flatnonzero((c[:-1] <= 0) & (c[1:] > 0) | (c[:-1] < 0) & (c[1:] >= 0))
    if up.size == 0:
        return None
    i = int(up[np.argmin(np.abs(a[up]))])
    lo, hi = i, i + 1
    while lo > 0 and abs(c[lo - 1]) < 0.5:
        lo -= 1
    while hi < a.size - 1 and abs(c[hi + 1]) < 0.5:
        hi += 1
    run = slice(lo, hi + 1)
    slope_per_deg = np.polyfit(a[run], c[run], 1)[0]
    return float(np.degrees(1.0) * slope_per_deg)


def _check_angles(path: Path, alpha_deg: np.ndarray, cl: np.ndarray, column: str) -> None:
    """Catch radians in a degree column (and the reverse) by the lift slope near zero lift
    against 2π per radian (every format), and by the range where no zero lift is crossed."""
    if column == "alpha_rad" and np.abs(alpha_deg).max() > 180 + 1e-6:
        raise PolarError(
            f"{path}: column alpha_rad looks like degrees (|α| up to "
            f"{np.radians(np.abs(alpha_deg).max()):g}, beyond π); name the column alpha_deg"
        )
    slope = zero_lift_slope(alpha_deg, cl)
    if slope is not None:
        ratio = slope / (2 * np.pi)
        if ratio > LIFT_SLOPE_FACTOR:
            raise PolarError(
                f"{path}: the angles in {column} look like radians: the lift slope near zero "
                f"lift is {slope:.3g} per radian taking them as degrees, {ratio:.3g}× the 2π of "
                "thin-airfoil theory (an airfoil's lies within 3× either way); convert the "
                "angles to degrees"
                + (" or name the column alpha_rad" if column == "alpha_deg" else "")
                + " (or, if the angles are degrees, C_L is not a coefficient: scale it)"
            )
        if ratio < 1 / LIFT_SLOPE_FACTOR:
            raise PolarError(
                f"{path}: the angles in {column} look like degrees: the lift slope near zero "
                f"lift is {slope:.3g} per radian taking them as radians, {ratio:.3g}× the 2π of "
                "thin-airfoil theory (an airfoil's lies within 3× either way); "
                + (
                    "name the column alpha_deg"
                    if column == "alpha_rad"
                    else "check the angles' unit"
                )
            )
    elif column != "alpha_rad" and alpha_deg.size >= MIN_POINTS and np.abs(alpha_deg).max() < 1.6:
        raise PolarError(
            f"{path}: all angles lie within ±1.6 in a degree column; if they are radians, "
            "convert them to degrees or name the column alpha_rad"
        )


def finalize(
    path: Path,
    alpha_deg,
    cl,
    cd,
    cm=None,
    min_points: int = MIN_POINTS,
    cl_std=None,
    angle_column: str = "alpha (degrees)",
    **meta,
) -> Polar:
    alpha_deg = np.asarray(alpha_deg, dtype=float)
    cols = {"alpha": alpha_deg, "cl": np.asarray(cl, float), "cd": np.asarray(cd, float)}
    if cm is not None:
        cols["cm"] = np.asarray(cm, float)
    if cl_std is not None:
        cols["cl_std"] = np.asarray(cl_std, float)
        bad = ~(cols["cl_std"] > 0)
        if bad.any():
            i = int(np.argmax(bad))
            raise PolarError(
                f"{path}: cl_std is {cols['cl_std'][i]} at data row {i + 1}; a point's "
                "uncertainty must be > 0 (fill it, or drop the cl_std column)"
            )
    for name, v in cols.items():
        bad = ~np.isfinite(v)
        if bad.any():
            i = int(np.argmax(bad))
            raise PolarError(
                f"{path}: {name} is {v[i]} at data row {i + 1}; remove or fill the row"
            )
    if alpha_deg.size < min_points:
        raise PolarError(
            f"{path}: {alpha_deg.size} angles; the smoothing spline needs at least {min_points}"
        )
    notes: list[str] = list(meta.pop("notes", ()))
    order = np.argsort(alpha_deg, kind="stable")
    if np.any(np.diff(alpha_deg) < 0):
        warnings.warn(f"{path}: angles were not sorted; sorted them", stacklevel=3)
        notes.append("rows sorted by angle")
        cols = {k: v[order] for k, v in cols.items()}
        alpha_deg = cols["alpha"]
    dup = np.isclose(np.diff(alpha_deg), 0.0)
    if dup.any():
        keep = np.ones(alpha_deg.size, bool)
        for i in np.flatnonzero(dup):
            same = all(np.isclose(cols[k][i], cols[k][i + 1]) for k in cols)
            if not same:
                raise PolarError(
                    f"{path}: angle {alpha_deg[i]:g} deg appears twice with different values "
                    f"(cl {cols['cl'][i]:g} vs {cols['cl'][i + 1]:g}); keep one row per angle"
                )
            keep[i + 1] = False
        warnings.warn(f"{path}: dropped {int((~keep).sum())} repeated identical rows", stacklevel=3)
        notes.append("repeated identical rows dropped")
        cols = {k: v[keep] for k, v in cols.items()}
        alpha_deg = cols["alpha"]
    negative = cols["cd"] < 0
    if negative.any():
        i = int(np.argmax(negative))
        raise PolarError(
            f"{path}: cd = {cols['cd'][i]:g} at α = {alpha_deg[i]:g} deg is negative; a static "
            "polar's drag (pressure and friction) is positive, and k_S (5.17) and the thrust "
            "parameter χ_T take it as it is: fix the row (or drop it)"
        )
    _check_angles(path, alpha_deg, cols["cl"], angle_column)
    origin = meta.pop("source", None)  # a '# source:' line names where the data came from
    if origin:
        notes.append(f"read from {path}")
    return Polar(
        alpha_deg,
        cols["cl"],
        cols["cd"],
        cols.get("cm"),
        cl_std=cols.get("cl_std"),
        source=str(origin or path),
        notes=tuple(notes),
        **meta,
    )
