"""The verdict on a prediction (rom.analysis.validity): its rules as documented, and what it
says on the shipped polar where the series is known to fail (across the stall) or to hold."""

from __future__ import annotations

import numpy as np
import pytest

from rom.analysis.predict import Kinematics, ROMSettings, averaged
from rom.analysis.validity import (
    FLOORS,
    REL_TOL,
    REL_TOL_INVALID,
    assess,
    finite_validity,
    series_validity,
)
from rom.parameters import plunge_amplitude
from rom.polars.fits import load_fit, through_points

SHIPPED = "resources/polars/naca0012_re700000_sheldahl1981.csv"
SPEC = {"mirror": True, "fit_range_deg": (-30.0, 30.0), "smoothing": None, "cd_friction": None}


@pytest.fixture(scope="module")
def fit():
    return load_fit(SHIPPED, SPEC)


def _record(dcl: float, dcd: float = 0.0, dxs: float = 0.0, xs0: float = 0.5) -> dict:
    return {
        "CL_s": 0.5,
        "CL_mean": 0.5 + dcl,
        "CD_s": 0.02,
        "CD_mean": 0.02 + dcd,
        "xs_0": xs0,
        "xs_mean": xs0 + dxs,
    }


class _Straight:
    """A fit with no peak, trough or change of curvature anywhere: only the errors decide."""

    def extrema(self):
        return {"peaks_deg": [], "troughs_deg": []}

    def curvature_sign_changes(self):
        return []


@pytest.mark.parametrize(
    "error_fraction,level",
    [(0.0, "valid"), (0.2, "valid"), (0.5, "caution"), (0.9, "caution"), (1.5, "invalid")],
)
def test_the_lift_verdict_follows_the_error_as_a_fraction_of_the_change(error_fraction, level):
    """A change of 0.2 in C̄_L at finite amplitude; the series off by a fraction of it: within
    REL_TOL valid, within REL_TOL_INVALID caution, beyond invalid (the floor is 0.01 of 0.2)."""
    assert REL_TOL < 0.5 < 0.9 < REL_TOL_INVALID < 1.5
    finite = _record(0.2)
    series = _record(0.2 * (1 + error_fraction) + (FLOORS["dCL"] if error_fraction > 0.25 else 0))
    kin = Kinematics(10.0, H=0.1, k=0.5)
    v = series_validity(_Straight(), kin, series, finite)
    assert v["validity_CL"] == level and v["validity"] == level
    assert v["validity_CD"] == v["validity_xs"] == "valid"
    assert v["series_truncation_dCL"] == pytest.approx(series["CL_mean"] - finite["CL_mean"])


def test_a_change_below_the_floor_is_no_change():
    """Both changes under a lift count: any relative error of the series is valid."""
    v = series_validity(_Straight(), Kinematics(3.0, H=0.1), _record(0.004), _record(-0.004))
    assert v["validity_CL"] == "valid"


def test_a_mean_separation_off_the_chord_is_invalid_whatever_the_error():
    series = _record(0.1, dxs=0.7, xs0=0.5)  # x̄_s = 1.2
    v = series_validity(_Straight(), Kinematics(3.0, H=0.1), series, series)
    assert v["validity_xs"] == "invalid" and v["validity"] == "invalid"
    assert any("outside the chord" in r for r in v["validity_reasons"])
    assert finite_validity(Kinematics(3.0, H=0.1), series)["validity"] == "invalid"


def test_an_unestimated_error_is_a_caution():
    v = series_validity(_Straight(), Kinematics(3.0, H=0.1), _record(0.1), None)
    assert v["validity"] == "caution" and v["series_truncation_dCL"] is None


def test_across_the_stall_the_series_is_invalid_and_names_the_peak(fit):
    """α* = 12°, A_eff = 5° on the Sheldahl polar: the oscillation 7..17° spans the peak
    (10.7°) and the trough (16.3°); the series' change differs from the finite-amplitude one
    by more than that change (computed here from the two routes directly)."""
    kin = Kinematics(12.0, H=plunge_amplitude(0.5, 5.0), k=0.5)
    settings = ROMSettings()
    series = averaged(fit, kin, settings)
    finite = averaged(fit, kin, settings, method="finite")
    d_s = series["CL_mean"] - series["CL_s"]
    d_f = finite["CL_mean"] - finite["CL_s"]
    assert abs(d_s - d_f) > REL_TOL_INVALID * abs(d_f) + FLOORS["dCL"]
    v = assess(fit, kin, settings, series)
    assert v["validity_CL"] == "invalid"
    peak = next(x for x in fit.extrema()["peaks_deg"] if 7 < x < 17)
    assert any(f"peak at {peak:.3g} deg" in r for r in v["validity_reasons"])


def test_in_the_attached_range_the_lift_series_is_valid(fit):
    """α* = 2°, A_eff = 2°: no peak within 0..4°, the lift change below a count both ways."""
    kin = Kinematics(2.0, H=plunge_amplitude(0.5, 2.0), k=0.5)
    v = assess(fit, kin, ROMSettings(), averaged(fit, kin, ROMSettings()))
    assert v["validity_CL"] == "valid"


def test_the_verdict_of_a_grid_is_the_verdict_of_each_angle(fit):
    grid = np.array([2.0, 8.0, 12.0, 18.0])
    kin = Kinematics(grid, H=plunge_amplitude(0.5, 5.0), k=0.5)
    s = ROMSettings()
    together = assess(fit, kin, s, averaged(fit, kin, s))
    for i, a in enumerate(grid):
        one = Kinematics(float(a), H=kin.H, k=kin.k)
        alone = assess(fit, one, s, averaged(fit, one, s))
        assert together["validity"][i] == alone["validity"]
        assert together["series_truncation_dCL"][i] == pytest.approx(
            alone["series_truncation_dCL"], abs=1e-12
        )


def test_the_finite_route_keeps_the_separation_in_the_chord(fit):
    """The lag of x_s towards x0 ∈ [0, 1] cannot leave the chord: valid at every α*."""
    grid = np.arange(-20.0, 20.01, 2.0)
    kin = Kinematics(grid, H=plunge_amplitude(0.5, 5.0), k=0.5)
    stall = ROMSettings(stall_model="kirchhoff")
    rec = averaged(through_points(fit), kin, stall, method="finite")
    v = finite_validity(kin, rec)
    assert set(v["validity"]) == {"valid"}
    assert np.all((rec["xs_mean"] >= 0) & (rec["xs_mean"] <= 1))
