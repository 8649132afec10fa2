"""The standard error of a time mean from a record's lift spectrum (the ``cl_std`` of a URANS
polar's point), against the scatter of the means of many synthetic records."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy.signal import lfilter

from cfd_cases.forces import ForceError
from cfd_cases.spectra import SHEDDING_MIN_PERIODS, lift_spectrum, shedding_frequency
from rom.records import StaticResult, mean_lift_uncertainty, mean_standard_error

DT, LENGTH, KEPT = 0.02, 120.0, 200  # c/U; the summaries keep the spectrum's lowest 200 bins


def _record(rng, tau: float, sigma: float, shedding: float) -> pd.DataFrame:
    """First-order (red) noise of correlation time ``tau`` and standard deviation ``sigma``,
    plus a shedding sinusoid of amplitude ``shedding`` at 1.68 U/c of random phase."""
    t = np.arange(0.0, LENGTH, DT)
    phi = math.exp(-DT / tau)
    x = lfilter([1.0], [1.0, -phi], sigma * math.sqrt(1 - phi**2) * rng.standard_normal(t.size))
    x += shedding * np.sin(2 * np.pi * 1.68 * t + rng.uniform(0, 2 * np.pi))
    return pd.DataFrame({"Time": t, "Cl": 1.0 + x})


@pytest.mark.parametrize(
    "tau, shedding",
    [(0.3, 0.0), (1.6, 0.0), (1.6, 0.03), (1e-4, 0.03)],
    ids=["red 0.3", "red 1.6", "red 1.6 + shedding", "shedding + white"],
)
def test_the_standard_error_is_the_scatter_of_the_means(tau, shedding):
    """Over 200 records (the second half of each, as the campaign averages and keeps its
    spectrum), the root-mean-square estimate against the standard deviation of the means.
    Allowed: the band's bias, ≤ 7 % low for a first-order spectrum (the docstring's bound), and
    three standard errors of the comparison itself, 5 % for the scatter of 200 means and 2.5 %
    for the mean of 200 squared estimates (each of ≥ 2 bins, χ² of ≥ 4 degrees of freedom)."""
    rng = np.random.default_rng(11)
    estimates, means = [], []
    for _ in range(200):
        df = _record(rng, tau, 0.02, shedding)
        spectrum = lift_spectrum(df, start=LENGTH / 2).iloc[:KEPT]
        window = df[df["Time"] >= LENGTH / 2]
        estimates.append(
            mean_standard_error(spectrum["frequency"], spectrum["amplitude"], LENGTH / 2)
        )
        means.append(window["Cl"].mean())
    ratio = math.sqrt(np.mean(np.square(estimates))) / float(np.std(means, ddof=1))
    three_sigma = 3 * math.hypot(0.05, 0.025)
    assert 1 - 0.07 - three_sigma < ratio < 1 + three_sigma, ratio


def test_a_shorter_average_has_a_larger_error():
    """The variance of a mean is S(0)/T: a quarter of the duration doubles the standard error."""
    df = _record(np.random.default_rng(3), 1.0, 0.02, 0.0)
    s = lift_spectrum(df, start=LENGTH / 2)
    full = mean_standard_error(s["frequency"], s["amplitude"], 60.0)
    assert mean_standard_error(s["frequency"], s["amplitude"], 15.0) == pytest.approx(2 * full)


def test_a_point_is_as_uncertain_as_its_sampling_and_its_settling():
    """A steady run: its iteration wobble and its settling change in quadrature; a transient
    run: the standard error from its spectrum over the averaging window instead of the wobble."""
    steady = {"CL": 1.1, "CL_std": 3e-5, "settling_change": 4e-5, "window": [0.0, 1.0]}
    assert mean_lift_uncertainty(steady) == pytest.approx(5e-5, rel=1e-6)
    df = _record(np.random.default_rng(5), 1.0, 0.02, 0.0)
    s = lift_spectrum(df, start=LENGTH / 2)
    spectrum = {"frequency": s["frequency"].tolist(), "amplitude": s["amplitude"].tolist()}
    transient = {**steady, "CL_std": 0.02, "window": [70.0, 120.0], "spectrum": spectrum}
    se = mean_standard_error(s["frequency"], s["amplitude"], 50.0)
    assert mean_lift_uncertainty(transient) == pytest.approx(math.hypot(se, 4e-5), rel=1e-9)
    record = StaticResult.from_dict(
        {
            **transient,
            "alpha_deg": 19.0,
            "CD": 0.2,
            "CD_std": 0.01,
            "method": "transient",
            "samples": 2500,
            "provenance": {},
        }
    )
    assert record.CL_uncertainty == mean_lift_uncertainty(transient)


def test_a_spectrum_too_short_is_refused():
    with pytest.raises(ValueError, match="two bins"):
        mean_standard_error([0.0, 0.1], [0.0, 0.01], 10.0)


def test_the_shedding_frequency_is_not_the_record_wandering_over_its_length():
    """A record past stall whose mean still wanders across the window (one slow swing over its
    90 c/U, larger than the shedding) sheds at 0.4 U/c: the shedding frequency is that, within
    the spectrum's resolution, while the highest bin of all is the record's lowest."""
    t = np.arange(90.0, 180.0, 0.01)
    cl = 1.0 + 0.12 * np.sin(2 * np.pi * t / 90.0 + 0.3) + 0.08 * np.sin(2 * np.pi * 0.4 * t)
    spectrum = lift_spectrum(pd.DataFrame({"Time": t, "Cl": cl}), start=90.0)
    resolution = spectrum["frequency"][1]  # 1/T of the record
    assert spectrum["amplitude"][1:].idxmax() == 1  # what the highest bin of all would name
    assert abs(shedding_frequency(spectrum) - 0.4) <= resolution / 2
    # a shedding cycle the record holds only a few periods of is not one it can name
    with pytest.raises(ForceError, match="cannot hold"):
        shedding_frequency(spectrum.iloc[:SHEDDING_MIN_PERIODS])
