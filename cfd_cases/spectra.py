"""Spectra of force histories (non-uniformly sampled: the time step adapts to a Courant limit)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .forces import ForceError


def _uniform(d: pd.DataFrame) -> tuple[np.ndarray, float]:
    """C_L resampled on a uniform grid of the median step (spectra need uniform samples)."""
    t = d["Time"].to_numpy()
    dt = float(np.median(np.diff(t)))
    grid = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    return np.interp(grid, t, d["Cl"].to_numpy()), dt


def dominant_frequency(d: pd.DataFrame, pad: int = 16) -> float:
    """Frequency of the largest C_L oscillation, from a zero-padded spectrum (a window may hold
    only a few periods, too few for the plain FFT's resolution)."""
    cl, dt = _uniform(d)
    cl = cl - cl.mean()
    n = pad * len(cl)
    amp = np.abs(np.fft.rfft(cl * np.hanning(len(cl)), n))
    f = np.fft.rfftfreq(n, dt)
    return float(f[1:][np.argmax(amp[1:])])


def lift_spectrum(df: pd.DataFrame, start: float = 0.0) -> pd.DataFrame:
    """One-sided amplitude spectrum of C_L after ``start`` (resampled on a uniform grid)."""
    d = df[df["Time"] >= start]
    if len(d) < 16:
        raise ForceError("too few samples for a spectrum")
    cl, dt = _uniform(d)
    cl = cl - cl.mean()
    amp = 2 * np.abs(np.fft.rfft(cl)) / len(cl)
    f = np.fft.rfftfreq(len(cl), dt)
    return pd.DataFrame({"frequency": f, "amplitude": amp})


# A record of length T resolves an oscillation as one only if it holds a few of its periods:
# below SHEDDING_MIN_PERIODS / T a bin carries the record's slow wander (a mean still drifting
# across the window), not a shedding cycle.
SHEDDING_MIN_PERIODS = 4


def shedding_frequency(spectrum: pd.DataFrame, min_periods: int = SHEDDING_MIN_PERIODS) -> float:
    """The frequency of the highest bin of a :func:`lift_spectrum` among those of which its
    record holds at least ``min_periods`` periods (bin index ≥ ``min_periods``).

    The lowest bins are left out because a URANS record past stall can wander over its whole
    length: the downward branch's 25° start (2026-12-19) had 0.089 in its lowest bin (1/90 c/U)
    against 0.082 at its shedding frequency, 0.400 c/U, so the highest bin of all named the
    record length, not the shedding."""
    f = spectrum["frequency"].to_numpy()
    amp = spectrum["amplitude"].to_numpy()
    if f.size <= min_periods:
        raise ForceError(
            f"a spectrum of {f.size} bins cannot hold {min_periods} periods of any frequency"
        )
    return float(f[min_periods:][np.argmax(amp[min_periods:])])
