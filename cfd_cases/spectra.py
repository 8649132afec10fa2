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
