"""The acceptance of a plunging case: cycle means, the periodic state (the last cycles repeat, of
period one or more forcing cycles) or, when asked, a stationary mean of cycles that never repeat
with its standard errors; the lift resolved at the step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .acceptance import NotPeriodic, check_step_resolution, steps

__all__ = ["PlungeSummary", "StationaryMean", "cycle_means", "plunge_summary", "stationary_mean"]


@dataclass
class PlungeSummary:
    CL_mean: float
    CD_mean: float
    cycles_run: int
    cycles_averaged: int
    cycle_means: pd.DataFrame
    periodicity: float
    last_cycle: pd.DataFrame
    response_period: int = 1  # in cycles: > 1 for a subharmonic (period-m) response
    # extremes of C_L over the averaged cycles: flags a burst that the mean hides
    CL_range: tuple[float, float] = (float("nan"), float("nan"))
    # "periodic", or "stationary": no period repeats, but the cycle means scatter about a
    # steady mean, which is then the mean of the cycles from ``averaged_from_cycle`` on, with
    # the standard errors below (NaN for a periodic response: its means repeat within tol)
    response: str = "periodic"
    averaged_from_cycle: int = 0  # the first cycle of the mean (1-based)
    CL_mean_se: float = float("nan")
    CD_mean_se: float = float("nan")


@dataclass
class StationaryMean:
    """The mean of a stationary, aperiodic sequence of cycle means (:func:`stationary_mean`)."""

    mean: float
    standard_error: float
    drift: float  # the fitted linear trend's change over the kept cycles
    drift_error: float  # its standard error


# a mean is refused as drifting when its linear trend is more than this many standard errors
DRIFT_SIGMAS = 3.0


def _correlation_factor(d: np.ndarray) -> float:
    """√((1 + ρ)/(1 − ρ)): how much the lag-1 autocorrelation ρ of residuals ``d`` inflates the
    standard error of their mean (AR(1)).  ρ is the sample value plus its small-sample bias
    (1 + 3ρ)/n (Kendall 1954), taken within [0, 0.9]: a negative one would shrink the error on a
    few samples' say."""
    n, dd = len(d), float(d @ d)
    rho = float(d[1:] @ d[:-1]) / dd if dd > 0 else 0.0
    rho = min(max(rho + (1 + 3 * rho) / n, 0.0), 0.9)
    return float(np.sqrt((1 + rho) / (1 - rho)))


def start_up_cycles(cycles: int) -> int:
    """The start-up cycles cut from a response that does not repeat: the first quarter, at
    least two (the impulsive start from the static state and the cycle that follows).  A fixed
    share, not one chosen from the data: a cut that minimises the kept scatter (MSER) makes the
    standard error of the kept mean too small on a dozen cycles (coverage of ±2 SE 0.79 against
    0.90 on AR(1) sequences with ρ = 0.3)."""
    return max(2, cycles // 4)


def stationary_mean(x: np.ndarray, cut: int) -> StationaryMean:
    """The steady mean of cycle means ``x`` (cycle 1 first) after the first ``cut`` with its
    standard error (AR(1)-corrected), and the linear trend of the kept cycles: its change over
    them and that change's standard error (least squares, AR(1)-corrected residuals)."""
    kept = np.asarray(x, float)[cut:]
    n = len(kept)
    d = kept - kept.mean()
    c = np.arange(n) - (n - 1) / 2
    slope = float(c @ d / (c @ c))
    residual = d - slope * c
    slope_error = float(
        np.sqrt(residual @ residual / (n - 2) / (c @ c)) * _correlation_factor(residual)
    )
    return StationaryMean(
        float(kept.mean()),
        float(np.sqrt(d @ d / (n - 1) / n) * _correlation_factor(d)),
        slope * (n - 1),
        slope_error * (n - 1),
    )


def _cycle_windows(df: pd.DataFrame, period: float):
    """The samples of cycles first..last (1-based) of a plunging record, and their step-weighted
    mean C_L and C_D (the steps adapt to a Courant limit, so samples are not equally long)."""
    t = df["Time"].to_numpy()
    cl, cd = df["Cl"].to_numpy(), df["Cd"].to_numpy()
    w = steps(t)

    def cycles(first: int, last: int) -> np.ndarray:
        return (t > (first - 1) * period + 1e-12) & (t <= last * period + 1e-12)

    def mean(first: int, last: int) -> tuple[float, float]:
        m = cycles(first, last)
        return float(np.sum(w[m] * cl[m]) / np.sum(w[m])), float(
            np.sum(w[m] * cd[m]) / np.sum(w[m])
        )

    return cycles, mean


def cycle_means(df: pd.DataFrame, period: float) -> pd.DataFrame:
    """Mean C_L and C_D of each complete cycle of a plunging record (columns ``cycle`` from 1,
    ``CL``, ``CD``, ``samples``): what the periodicity and stationarity tests compare."""
    t = df["Time"].to_numpy()
    cycles, mean = _cycle_windows(df, period)
    rows = []
    for c in range(1, int(np.floor(t[-1] / period + 1e-9)) + 1):
        m_cl, m_cd = mean(c, c)
        rows.append({"cycle": c, "CL": m_cl, "CD": m_cd, "samples": int(cycles(c, c).sum())})
    return pd.DataFrame(rows, columns=["cycle", "CL", "CD", "samples"])


def plunge_summary(
    df: pd.DataFrame,
    period: float,
    average_cycles: int = 2,
    tol: float = 5e-3,
    case: str = "",
    max_subharmonic: int = 3,
    stationary_tol: float | None = None,
    min_stationary_cycles: int = 8,
) -> PlungeSummary:
    """Cycle means over the last complete cycles; refuse a non-periodic history.

    Periodicity test: the C_L and C_D means over the last m cycles and over the m before them
    differ by less than ``tol``, for the smallest m ≤ ``max_subharmonic``.  m = 1 is a response
    with the forcing period; m > 1 a subharmonic one (near stall a plunging airfoil can lock in
    to every m-th cycle), whose mean is over whole superperiods.  The mean is over the last
    ``average_cycles`` periods of the response (or the last one, if fewer ran).  A lift that
    jumps at the solver-step scale in the compared cycles is refused (:class:`UnresolvedLift`).

    A response that repeats with no period ≤ ``max_subharmonic`` is refused unless
    ``stationary_tol`` is given.  Then it is accepted as *stationary* when, after the start-up
    cycles that :func:`start_up_cycles` cuts, at least ``min_stationary_cycles`` cycles remain,
    the linear trends of their C_L and C_D are within ``DRIFT_SIGMAS`` standard errors of none
    (no drift), and the standard errors of both means are ≤ ``stationary_tol``.  Its mean is
    that of those cycles, with its standard errors (``CL_mean_se``, ``CD_mean_se``): the mean of
    an aperiodic response is a statistic, and says so.
    """
    t = df["Time"].to_numpy()
    ncyc = int(np.floor(t[-1] / period + 1e-9))
    if ncyc < average_cycles + 1:
        raise NotPeriodic(f"{case}: {ncyc} complete cycle(s); need at least {average_cycles + 1}")
    cycles, mean = _cycle_windows(df, period)
    cm = cycle_means(df, period)
    # the response period m: the smallest m whose cycle means repeat (every one of the last m
    # cycles against the cycle m before it) within tol, else the best-repeating m.  Where a
    # response with no period may be taken as stationary, the last 2m cycles must repeat: a
    # chaotic sequence whose cycle means scatter by σ has two successive ones within tol with
    # probability ≈ tol/σ (0.05 at σ = 0.1), and its mean is then that of two cycles
    repeats = 1 if stationary_tol is None else 2
    mismatch = {
        m: max(
            float(np.abs(x[-repeats * m :] - x[-(repeats + 1) * m : -m]).max())
            for x in (cm["CL"].to_numpy(), cm["CD"].to_numpy())
        )
        for m in range(1, max_subharmonic + 1)
        if (repeats + 1) * m + 1 <= ncyc  # the periods compared, after the start-up cycle
    }
    if not mismatch:
        raise NotPeriodic(
            f"{case}: {ncyc} complete cycle(s); need at least {repeats + 2} to compare periods"
        )
    m = min(mismatch, key=lambda k: (mismatch[k] > tol, mismatch[k] if mismatch[k] > tol else k))
    check_step_resolution(df[cycles(ncyc - 2 * m + 1, ncyc)], tol, case)
    a, b = mean(ncyc - 2 * m + 1, ncyc - m), mean(ncyc - m + 1, ncyc)
    change = max(abs(a[0] - b[0]), abs(a[1] - b[1]))
    if stationary_tol is not None:
        change = max(change, mismatch[m])  # every one of the last 2m cycles repeats
    if change > tol:
        why = (
            f"{case}: C_L/C_D means still change by {change:.2e} (> {tol:g}) between the "
            f"last {repeats + 1} periods of the response (period in cycles: {m}); run more cycles"
        )
        if stationary_tol is None:
            raise NotPeriodic(why)
        cut, means = _stationary_means(cm, stationary_tol, min_stationary_cycles, why)
        first, shown = cut + 1, 1  # the mean of the kept cycles; the last one drawn
        check_step_resolution(df[cycles(first, ncyc)], tol, case)
        CL, CD = (x.mean for x in means)
        se, response = tuple(x.standard_error for x in means), "stationary"
    else:
        blocks = min(average_cycles, (ncyc - 1) // m)
        first, shown = ncyc - blocks * m + 1, m  # whole periods of the response
        CL, CD = mean(first, ncyc)
        se, response = (float("nan"),) * 2, "periodic"
    averaged = df["Cl"].to_numpy()[cycles(first, ncyc)]
    lc = df[cycles(ncyc - shown + 1, ncyc)][["Time", "Cl", "Cd"]].copy()
    lc["t_over_T"] = (lc["Time"] - (ncyc - shown) * period) / period
    return PlungeSummary(
        CL,
        CD,
        ncyc,
        ncyc - first + 1,
        cm,
        change,
        lc.reset_index(drop=True),
        response_period=m,
        CL_range=(float(averaged.min()), float(averaged.max())),
        response=response,
        averaged_from_cycle=first,
        CL_mean_se=se[0],
        CD_mean_se=se[1],
    )


def _stationary_means(
    cm: pd.DataFrame, stationary_tol: float, min_kept: int, why: str
) -> tuple[int, tuple[StationaryMean, StationaryMean]]:
    """The start-up cut and the stationary means of C_L and C_D of cycle means ``cm`` that do
    not repeat (:func:`plunge_summary`), or :class:`NotPeriodic` with the periodicity test's
    reason ``why`` and the stationarity test's."""
    n = len(cm)
    cut = start_up_cycles(n)
    if n - cut < min_kept:
        raise NotPeriodic(
            f"{why}; nor is it shown stationary: {n} cycles, and a stationary mean needs "
            f"{min_kept} after the {cut} start-up cycles"
        )
    means = tuple(stationary_mean(cm[q].to_numpy(), cut) for q in ("CL", "CD"))
    first = cut + 1
    for name, x in zip(("C_L", "C_D"), means, strict=True):
        if abs(x.drift) > DRIFT_SIGMAS * x.drift_error:
            raise NotPeriodic(
                f"{why}; nor is it stationary: the {name} mean of cycles {first}..{n} drifts "
                f"by {x.drift:+.3g} over them (> {DRIFT_SIGMAS:g} standard errors, "
                f"{x.drift_error:.2g}); run more cycles"
            )
        if x.standard_error > stationary_tol:
            raise NotPeriodic(
                f"{why}; as a stationary response its {name} mean over cycles {first}..{n} has "
                f"a standard error {x.standard_error:.2g} (> {stationary_tol:g}); run more cycles"
            )
    return cut, means
