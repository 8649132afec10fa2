"""Whether a record is a result: a static run must have settled, a plunging run must be
periodic (:mod:`cfd_cases.periodicity`), and the lift must be resolved at the solver's step;
otherwise it is refused."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .spectra import dominant_frequency


class NotSettled(RuntimeError):
    """A static case whose coefficients did not settle."""


class NotPeriodic(RuntimeError):
    """A plunging case whose cycle means still drift."""


class UnresolvedLift(RuntimeError):
    """A transient case whose lift jumps from one solver step to the next: the signature of
    PIMPLE iterations that did not converge (spurious bursts), not of a resolved flow."""


@dataclass
class StaticSummary:
    CL: float
    CD: float
    CL_std: float
    CD_std: float
    window: tuple[float, float]
    samples: int
    settled_change: float
    settling_tolerance: float = float("nan")  # the change allowed (tol, or the noise's)


def steps(t: np.ndarray) -> np.ndarray:
    """Length of the solver step each sample closes (steps adapt to a Courant limit, so samples
    are not uniform in time); the first sample gets the length of the next step."""
    return np.diff(t, prepend=2 * t[0] - t[1]) if len(t) > 1 else np.ones(len(t))


def _time_mean(t: np.ndarray, v: np.ndarray) -> float:
    """Mean over time, each sample weighted by its step."""
    w = steps(t)
    return float(np.sum(w * v) / np.sum(w))


# A sinusoid of N steps per period changes by at most 2·sin(π/N)·√2 ≈ 2π√2/N standard deviations
# in one step: more than 2 needs N < π√2 ≈ 4.4 steps per period, which no URANS step is chosen
# to resolve.  A burst of unconverged PIMPLE iterations (C_L −8 … +3 within ≈ 0.05 c/U) jumps
# by 4–15 standard deviations; the resolved records of the campaign stay below 0.7.
STEP_JUMP_LIMIT = 2.0


def step_jump(cl: np.ndarray) -> tuple[float, float]:
    """Largest change of C_L in one solver step in standard deviations of C_L, and that
    standard deviation."""
    std = float(np.std(cl))
    if len(cl) < 3 or std == 0:
        return 0.0, std
    return float(np.max(np.abs(np.diff(cl)))) / std, std


def check_step_resolution(df: pd.DataFrame, tol: float, case: str = "") -> None:
    """Refuse a transient record whose lift (where it fluctuates by more than ``tol``) jumps
    between solver steps by more than :data:`STEP_JUMP_LIMIT` standard deviations."""
    t, cl = df["Time"].to_numpy(), df["Cl"].to_numpy()
    jump, std = step_jump(cl)
    if std > tol and jump > STEP_JUMP_LIMIT:
        i = int(np.argmax(np.abs(np.diff(cl)) > STEP_JUMP_LIMIT * std))  # the first such
        raise UnresolvedLift(
            f"{case}: the lift jumps by up to {jump * std:.3g} ({jump:.1f} standard deviations "
            f"of {std:.3g}) in one solver step, first at t = {t[i + 1]:.4g} c/U (over t = "
            f"{t[0]:.4g}..{t[-1]:.4g}; a resolved oscillation: at most {STEP_JUMP_LIMIT:g}); "
            "the PIMPLE iterations did not converge (a spurious burst). Fix: more PIMPLE outer "
            "correctors (10 removed such bursts here; cfd.plunge_outer_correctors for plunging "
            "cases, static angles rerun with 10 by themselves)"
        )


def static_summary(
    df: pd.DataFrame,
    window_fraction: float = 0.25,
    tol: float = 2e-3,
    case: str = "",
    oscillating: bool = False,
    blocks: int = 8,
) -> StaticSummary:
    """Mean of C_L, C_D over the last ``window_fraction`` of the history; refuse if unsettled.

    Settling test: the means of the two halves of the window differ by less than ``tol``
    (absolute, in C_L and C_D).

    With ``oscillating`` (transient URANS past stall) the flow fluctuates and may change state:
    * the window is trimmed to whole periods of the dominant C_L oscillation;
    * where it holds at least ``blocks`` periods, the allowed change is the larger of ``tol``
      and three standard errors of the difference of the half means, estimated from ``blocks``
      block means (each of whole periods) from the median of their second differences, which
      a drift or a jump between states does not inflate as it inflates the plain spread: noise
      is allowed for, a trend is not;
    * where the last ``window_fraction`` of the record fails (the flow changed state in it, as
      post-stall URANS can after a hundred chords), shorter trailing windows, one block at a
      time down to half that length, are tried and the longest that passes is averaged;
    * a lift that jumps at the solver-step scale is refused first (:class:`UnresolvedLift`).
    """
    n = len(df)
    if n < 20:
        raise NotSettled(f"{case}: only {n} force samples; run longer")
    if not oscillating:
        w = df.iloc[int(n * (1 - window_fraction)) :]
        change, allowed = _half_change(w, tol)
        return _static(w, change, allowed, case)
    t_end = float(df["Time"].iloc[-1])
    length = window_fraction * t_end
    check_step_resolution(df[df["Time"] > t_end - length], tol, case)
    failed = None
    for j in range(blocks // 2 + 1):  # the window shortened by one block at a time
        w = df[df["Time"] > t_end - length * (1 - j / blocks)]
        f = dominant_frequency(w)
        t = w["Time"].to_numpy()
        periods = int(np.floor((t[-1] - t[0]) * f))
        b = None  # no noise allowance unless blocks can hold whole periods
        if periods >= blocks:  # fewer blocks would let one jump pass for noise
            b = blocks
            w = w[w["Time"] >= t[-1] - b * (periods // b) / f]  # b blocks of whole periods
        elif periods >= 2:
            w = w[w["Time"] >= t[-1] - (periods - periods % 2) / f]  # even whole periods
        change, allowed = _half_change(w, tol, b)
        if change <= allowed:
            return _static(w, change, allowed, case)
        failed = failed or (change, allowed)
    return _static(None, *failed, case)  # refused with the full window's figures


def _half_change(w: pd.DataFrame, tol: float, blocks: int | None = None) -> tuple[float, float]:
    """Largest change of the C_L, C_D means between the window's halves (in time), and the
    change allowed: ``tol``, or with ``blocks`` three noise standard errors if larger."""
    tw = w["Time"].to_numpy()
    first = tw <= 0.5 * (tw[0] + tw[-1])
    worst = None  # (change, allowed) of the coefficient nearest to, or furthest past, its limit
    for col in ("Cl", "Cd"):
        v = w[col].to_numpy()
        d = abs(_time_mean(tw[first], v[first]) - _time_mean(tw[~first], v[~first]))
        a = tol
        if blocks:
            edges = np.linspace(tw[0], tw[-1], blocks + 1)
            idx = np.clip(np.searchsorted(edges, tw, side="right") - 1, 0, blocks - 1)
            if np.bincount(idx, minlength=blocks).min() >= 2:  # every block sampled
                means = np.array([_time_mean(tw[idx == i], v[idx == i]) for i in range(blocks)])
                # from second differences, which a linear drift does not enter, by their
                # median, which one jump between states (two large ones) barely moves; for
                # independent normal block means |b₊ - 2b + b₋| has median 0.6745·√6·σ
                sigma = np.median(np.abs(np.diff(means, 2))) / (0.6745 * np.sqrt(6))
                a = max(tol, 3 * sigma * np.sqrt(4 / blocks))  # SE of a half-mean difference
        if worst is None or d / a > worst[0] / worst[1]:
            worst = (float(d), float(a))
    return worst


def _static(w, change: float, allowed: float, case: str = "") -> StaticSummary:
    if w is None or change > allowed:
        raise NotSettled(
            f"{case}: C_L/C_D means still change by {change:.2e} (> {allowed:.2g}) "
            "across the averaging window; run longer or use transient URANS"
        )
    tw = w["Time"].to_numpy()
    return StaticSummary(
        _time_mean(tw, w["Cl"].to_numpy()),
        _time_mean(tw, w["Cd"].to_numpy()),
        float(w["Cl"].std()),
        float(w["Cd"].std()),
        (float(tw[0]), float(tw[-1])),
        len(w),
        change,
        allowed,
    )


def urans_static_summary(df, tol: float = 2e-3, case: str = ""):
    """The settled mean of a static URANS record: over its last half, whole periods of its
    dominant oscillation, with the noise allowance (:func:`static_summary`, ``oscillating``)."""
    return static_summary(df, window_fraction=0.5, tol=tol, case=case, oscillating=True)
