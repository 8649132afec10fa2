"""How far a prediction can be trusted, from the mathematics alone (no URANS): the verdict that
every prediction of :func:`rom.analysis.predict.averaged` carries (:func:`assess`).

The paper's O(ε²) series (5.13)–(5.23) is the leading term of an expansion in the scaling
(5.2): it drops the higher orders in the amplitude, which grow with how much C_L,s, k_S and x0
bend over the oscillation α* ± A_eff, and, with the paper's lift dynamics, the lag of the lift
at the actual frequency (G(ik) → k_hf).  The same ROM averaged at the actual motion
(``method="finite"``, :mod:`rom.numerics.finite_amplitude`) drops neither, so the difference of
the two changes of a mean,

    Δ_series − Δ_finite,

*is* the series' error against the model it approximates (to the finite route's solver
tolerance, far below it).  Each mean (lift ``CL``, drag ``CD``, separation ``xs``) gets a
verdict, and the prediction the worst of them:

``valid``
    the error is within :data:`REL_TOL` of the change (plus a floor below which a change is no
    change: :data:`FLOORS`), and the oscillation crosses neither a peak or trough of C_L,s nor
    a change of sign of C″_L,s that matters (both signs bend enough to move the mean by more
    than the floor);
``caution``
    the error is beyond :data:`REL_TOL` but within the change itself (the series has its size
    and sign, not its value), or the oscillation crosses such a peak, trough or change of
    curvature (the expansion about α* then holds, if at all, by a balance of terms: another
    polar of the same airfoil may break it), or the error could not be estimated (the finite
    route refused, say Kirchhoff's x0 undefined on part of the oscillation);
``invalid``
    the error exceeds the change itself (:data:`REL_TOL_INVALID`), or x̄_s leaves the chord
    [0, 1], which x_s cannot by its definition.

A finite-amplitude prediction has no truncation: it is ``valid`` unless its x̄_s leaves the
chord (which a lag of x_s towards x0 ∈ [0, 1] cannot do; the check guards the solver).
Neither verdict says whether the ROM describes the flow: that is the URANS ranking's question
(``model_ranking.csv``).  The mean drag has no bound: plunging makes thrust.
"""

from __future__ import annotations

import numpy as np

from .predict import averaged_each

__all__ = [
    "VALIDITY_LEVELS",
    "REL_TOL",
    "REL_TOL_INVALID",
    "FLOORS",
    "series_validity",
    "finite_validity",
    "assess",
]

VALIDITY_LEVELS = ("valid", "caution", "invalid")
# the series' truncation error allowed, as a fraction of the change it predicts: beyond a
# quarter the O(ε⁴) terms are no longer small beside the O(ε²) ones (ε ≈ 1/2 of the series'
# own scale), and the leading term stops being a prediction
REL_TOL = 0.25
# beyond the change itself the series no longer gives even its size or sign
REL_TOL_INVALID = 1.0
# below these a change of a mean is no change: a lift count (0.01), a drag count (1e-4), a
# hundredth of the chord; published polars give C_L to two decimals, so a lift change below a
# count is below what the polar itself can say
FLOORS = {"dCL": 1e-2, "dCD": 1e-4, "dxs": 1e-2}
_CHANGES = {"dCL": ("CL_mean", "CL_s"), "dCD": ("CD_mean", "CD_s"), "dxs": ("xs_mean", "xs_0")}
_OUTPUTS = {"dCL": "CL", "dCD": "CD", "dxs": "xs"}  # change -> the suffix of its verdict
_NAMES = {"dCL": "ΔC̄_L", "dCD": "ΔC̄_D", "dxs": "Δx̄_s"}


def _change(record, key: str) -> np.ndarray:
    mean, steady = _CHANGES[key]
    return np.atleast_1d(np.asarray(record[mean], float) - np.asarray(record[steady], float))


def _crossings(fit, lo: np.ndarray, hi: np.ndarray) -> list[list[str]]:
    """Per oscillation [lo, hi] (degrees): the peaks and troughs of C_L,s and the changes of
    sign of C″_L,s that matter inside it, as reasons."""
    ext = fit.extrema()
    changes = fit.curvature_sign_changes()
    out = []
    for a, b in zip(lo, hi, strict=True):
        reasons = [
            f"the oscillation {a:.3g}..{b:.3g} deg crosses the polar's {kind} at {x:.3g} deg"
            for kind, key in (("peak", "peaks_deg"), ("trough", "troughs_deg"))
            for x in ext[key]
            if a < x < b
        ]
        inside = [x for x in changes if a < x < b]
        if inside:
            # both signs must be able to move the mean by more than the floor: the quadratic
            # term of either, C″ A²/4, against FLOORS["dCL"]
            grid = np.radians(np.linspace(a, b, 41))
            d2 = fit.cl(grid, 2)
            amp2 = np.radians((b - a) / 2) ** 2 / 4
            if min(d2.max(), -d2.min()) * amp2 > FLOORS["dCL"]:
                where = ", ".join(f"{x:.3g}" for x in inside)
                reasons.append(f"C″_L,s changes sign at {where} deg within the oscillation")
        out.append(reasons)
    return out


def _outside_chord(record) -> np.ndarray:
    xs = np.atleast_1d(np.asarray(record["xs_mean"], float))
    return (xs < -FLOORS["dxs"]) | (xs > 1 + FLOORS["dxs"])


def _pack(levels: dict, reasons, extra: dict, scalar: bool) -> dict:
    """``levels``: name -> rank per angle (0, 1, 2); the record's keys, scalar or per angle."""
    named = {k: [VALIDITY_LEVELS[int(r)] for r in v] for k, v in levels.items()}
    if scalar:
        first = {k: float(v[0]) for k, v in extra.items()}
        return {
            **{k: v[0] for k, v in named.items()},
            "validity_reasons": reasons[0],
            **{k: (v if np.isfinite(v) else None) for k, v in first.items()},
        }
    return {
        **{k: np.array(v, dtype=object) for k, v in named.items()},
        "validity_reasons": np.array(["; ".join(r) for r in reasons], dtype=object),
        **extra,
    }


def series_validity(fit, kin, series, finite=None) -> dict:
    """The verdict on an O(ε²) series prediction ``series`` (a record of
    :func:`rom.analysis.predict.averaged`, ``method="series"``) against ``finite``, the same
    ROM and motion averaged at finite amplitude (``None``, or ``NaN`` means at an angle: it
    could not be computed there).

    Returns
    -------
    dict
        ``validity`` (the worst of the three below), ``validity_CL``, ``validity_CD``,
        ``validity_xs`` (each one of :data:`VALIDITY_LEVELS`, for the mean lift, drag and
        separation), ``validity_reasons`` (a list for one α*; a ``"; "``-joined string per
        angle for an array) and ``series_truncation_dCL``, ``_dCD``, ``_dxs`` (Δ_series −
        Δ_finite: the series' error against the ROM at the actual motion; ``None``/``NaN``
        where not estimated).
    """
    scalar = np.ndim(kin.alpha_deg) == 0
    alpha = np.atleast_1d(np.asarray(kin.alpha_deg, float))
    a_eff = float(np.degrees(kin.a_eff))
    reasons = [list(r) for r in _crossings(fit, alpha - a_eff, alpha + a_eff)]
    crossing = np.array([bool(r) for r in reasons])
    rank = {}  # per output: 0 valid, 1 caution, 2 invalid
    truncation = {}
    for key, out in _OUTPUTS.items():
        s = _change(series, key)
        f = np.full(alpha.shape, np.nan) if finite is None else _change(finite, key)
        err = s - f
        truncation[f"series_truncation_{key}"] = err
        level = crossing.astype(int)
        known = np.isfinite(err)
        level[~known] = 1
        for i in np.flatnonzero(~known if key == "dCL" else np.zeros(alpha.shape, bool)):
            reasons[i].append("series error not estimated (the finite-amplitude route refused)")
        for tol, lv in ((REL_TOL, 1), (REL_TOL_INVALID, 2)):
            beyond = known & (np.abs(err) > tol * np.abs(f) + FLOORS[key])
            level[beyond] = np.maximum(level[beyond], lv)
        for i in np.flatnonzero(known & (level > crossing)):
            reasons[i].append(
                f"{_NAMES[key]}: series {s[i]:+.3g} against {f[i]:+.3g} at finite amplitude "
                f"(error {abs(err[i]) / max(abs(f[i]), FLOORS[key]):.0%} of the change)"
            )
        rank[out] = level
    outside = _outside_chord(series)
    for i in np.flatnonzero(outside):
        x = np.atleast_1d(series["xs_mean"])[i]
        reasons[i].append(f"x̄_s = {x:.3g} lies outside the chord [0, 1]")
    rank["xs"] = np.where(outside, 2, rank["xs"])
    worst = np.maximum.reduce(list(rank.values()))
    levels = {"validity": worst, **{f"validity_{k}": v for k, v in rank.items()}}
    return _pack(levels, reasons, truncation, scalar)


def finite_validity(kin, finite) -> dict:
    """The verdict on a finite-amplitude prediction (no truncation: ``valid`` unless x̄_s
    leaves the chord); the keys of :func:`series_validity`, the truncation ``None`` (``NaN``
    per angle): there is no series to truncate."""
    scalar = np.ndim(kin.alpha_deg) == 0
    alpha = np.atleast_1d(np.asarray(kin.alpha_deg, float))
    out = np.broadcast_to(_outside_chord(finite), alpha.shape)
    xs = np.broadcast_to(np.atleast_1d(np.asarray(finite["xs_mean"], float)), alpha.shape)
    reasons = [
        [f"x̄_s = {x:.3g} lies outside the chord [0, 1]"] if o else []
        for x, o in zip(xs, out, strict=True)
    ]
    zero = np.zeros(alpha.shape, int)
    rank = {"CL": zero, "CD": zero, "xs": np.where(out, 2, 0)}
    levels = {"validity": rank["xs"], **{f"validity_{k}": v for k, v in rank.items()}}
    none = {f"series_truncation_{key}": np.full(alpha.shape, np.nan) for key in _CHANGES}
    return _pack(levels, reasons, none, scalar)


def assess(fit, kin, settings, record: dict, method: str = "series") -> dict:
    """The verdict on ``record``, a prediction of :func:`rom.analysis.predict.averaged` with
    ``method`` for ``fit``, ``kin`` and ``settings``: for the series, the same ROM is averaged
    at finite amplitude to estimate its error (an angle the finite route refuses is left
    unestimated, :func:`rom.analysis.predict.averaged_each`)."""
    if method == "finite":
        return finite_validity(kin, record)
    finite, _ = averaged_each(fit, kin, settings, method="finite")
    return series_validity(fit, kin, record, finite)
