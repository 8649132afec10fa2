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


# The band of the spectrum whose mean power estimates its value at f = 0: up to f = c/τ with τ
# the record's integrated correlation time.  A first-order (Lorentzian) spectrum is down by
# 1/(1 + (2πf τ)²) there, so its band mean is low by at most (2πc)²/3 ≈ 13 % in power, 7 % in
# the standard error, for c = 0.1.
SE_BANDWIDTH = 0.1
SE_MIN_BINS = 2


def mean_standard_error(
    frequency, amplitude, duration: float, bandwidth: float = SE_BANDWIDTH
) -> float:
    """Standard error of a record's time mean over ``duration`` from its amplitude spectrum
    (:func:`lift_spectrum`: the lowest bins, ``frequency[0] = 0``, may be truncated above).

    The spectral estimate of simulation output analysis (Heidelberger & Welch 1981): the
    variance of a time mean over T of a stationary record is S(0)/T, S the two-sided spectral
    density, and one bin of the one-sided amplitude spectrum of a record of length T_s has
    E[a²] = 4 S(f)/T_s.  S(0) is the mean of 4 T_s a² over the lowest bins, as many as lie
    below ``bandwidth``/τ (τ = S(0)/(2σ²) the integrated correlation time, σ² the broadband
    variance below the dominant peak, so that a shedding frequency does not shorten it) and at
    least :data:`SE_MIN_BINS`, found by fixed-point iteration.  Unlike block means, it does not
    assume blocks longer than the correlation time; like any estimate from one record, it needs
    the record to span many correlation times (at 12, a first-order process's standard error
    comes out about 20 % low).  Periodic shedding adds only its leakage into the lowest bins:
    the error of averaging over a window that is not a whole number of its periods.
    """
    f = np.asarray(frequency, float)[1:]
    power = np.asarray(amplitude, float)[1:] ** 2
    if f.size < SE_MIN_BINS or not f[0] > 0 or not duration > 0:
        raise ValueError("a spectrum of at least two bins above f = 0, and a duration > 0")
    record = 1.0 / f[0]  # the spectrum's own record length T_s
    peak = f[int(np.argmax(power))]
    below = max(SE_MIN_BINS, int(np.sum(f <= peak / 2)))
    broadband = 0.5 * float(np.sum(power[:below]))
    bins = below
    for _ in range(50):
        s0 = record * float(np.mean(power[:bins])) / 4
        tau = s0 / (2 * broadband) if broadband > 0 else 0.0
        inside = int(np.sum(f <= bandwidth / tau)) if tau > 0 else below
        new = int(np.clip(inside, SE_MIN_BINS, below))
        if new == bins:
            break
        bins = new
    return float(np.sqrt(s0 / duration))
