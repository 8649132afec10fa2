"""Polar sources that run real tools: XFOIL (Debian) and NeuralFoil (PyPI)."""

import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from records import static_record

from rom.polars.fits import fit_polar
from rom.polars.sources import SourceError, neuralfoil_polar, parse_naca, xfoil_polar

HAVE_XFOIL = shutil.which("xfoil") and shutil.which("xvfb-run")
if not HAVE_XFOIL and os.environ.get("CI") == "true":
    raise RuntimeError("CI needs XFOIL: `make test` installs Debian's xfoil and xvfb as root")
needs_xfoil = pytest.mark.skipif(
    not HAVE_XFOIL, reason="XFOIL not installed (apt-get install xfoil xvfb)"
)


# thin-airfoil theory: C_L ≈ 2π α before stall; a real 12 % section at Re 5e5 lies within
# ±20 % of it at small angles (viscous decambering, thickness)
def _thin_airfoil_check(polar):
    m = (polar.alpha_deg > 1) & (polar.alpha_deg <= 6)
    ratio = polar.cl[m] / (2 * np.pi * np.radians(polar.alpha_deg[m]))
    assert np.all((ratio > 0.8) & (ratio < 1.2)), ratio


def test_naca_designations():
    assert parse_naca("NACA 0012") == "0012" and parse_naca("naca23012") == "23012"
    for bad in ("NACA 12", "clark-y", "NACA 0000"):
        with pytest.raises(SourceError, match="NACA"):
            parse_naca(bad)


@needs_xfoil
def test_xfoil_polar_of_naca0012_at_re_5e5():
    p = xfoil_polar("NACA 0012", 5e5, np.arange(0, 20.01, 1.0))
    assert p.alpha_deg.size + len(p.missing_deg) == 21
    _thin_airfoil_check(p)
    assert p.reynolds == 5e5 and "xfoil" in p.source


@needs_xfoil
def test_xfoil_failures_are_reported():
    with pytest.raises(SourceError, match="converged at only"):
        xfoil_polar("NACA 0012", 2e3, np.arange(30, 60.01, 3), iterations=20)
    with pytest.raises(SourceError, match="ran past"):
        xfoil_polar("NACA 0012", 5e5, np.arange(0, 20.01, 0.5), timeout=0.01)
    with pytest.raises(SourceError, match="Reynolds"):
        xfoil_polar("NACA 0012", -1.0, np.arange(0, 20.01, 1.0))


def test_neuralfoil_polar_keeps_confidence():
    p = neuralfoil_polar("NACA 0012", 5e5, np.arange(0, 25.01, 0.5))
    assert p.confidence is not None and p.confidence.shape == p.alpha_deg.shape
    assert np.all((p.confidence >= 0) & (p.confidence <= 1))
    _thin_airfoil_check(p)
    ext = fit_polar(p).extrema()
    # NACA 0012 at Re 5e5 stalls in the low-to-mid teens (the paper's URANS: peak near 15°)
    assert any(10 < x < 18 for x in ext["peaks_deg"])
    with pytest.raises(SourceError, match="incompressible"):
        neuralfoil_polar("NACA 0012", 5e5, np.arange(0, 10.01, 1.0), mach=0.3)


def test_a_file_polar_takes_its_airfoil_and_reynolds_from_the_polar_set(tmp_path):
    """The polar set's airfoil and Re are the user's word: a file named otherwise (here after
    another Reynolds number) is noted, not obeyed."""
    from rom.polars.sources import make_polar

    root = Path(__file__).resolve().parents[1]
    path = tmp_path / "naca0015_re360000_copy.csv"
    shutil.copy(root / "resources/polars/naca0012_re700000_sheldahl1981.csv", path)
    spec = {"source": "file", "path": str(path), "airfoil": "NACA 0012", "reynolds": 700000}
    polar = make_polar(spec)
    assert (polar.airfoil, polar.reynolds) == ("NACA 0012", 700000.0)
    assert any("the file gives reynolds 360000" in n for n in polar.notes)
    assert any("the file gives airfoil NACA 0015" in n for n in polar.notes)


def test_a_branch_polar_holds_one_flow_state():
    """Below the branch the campaign's angles, on it the branch's own (never the
    campaign's value at a branch angle), and going down the campaign's top angle it began at."""
    from cfd_cases.branch import branch_order
    from rom.polars.urans import branch_polar

    campaign = [static_record(a, 1.0 + a / 100, "steady simpleFoam") for a in (12, 13)]
    campaign += [static_record(a, 0.5) for a in (14, 15, 15.5, 16)]  # low-lift, each afresh
    assert branch_order([16, 14, 15], "up") == [14.0, 15.0, 16.0]
    assert branch_order([16, 14, 15], "down") == [15.0, 14.0]  # 16: the campaign's, the start
    up = [static_record(a, 0.9) for a in (14, 15, 16)]
    polar, prov = branch_polar(campaign, up, "up", campaign[1])
    assert polar.alpha_deg.tolist() == [12, 13, 14, 15, 16]  # 15.5 is not on the branch
    assert polar.cl.tolist() == [1.12, 1.13, 0.9, 0.9, 0.9]
    assert prov["branch"] == "up" and prov["branch_angles_deg"] == [14, 15, 16]
    assert "upward static branch" in polar.source
    down = [static_record(a, 0.7) for a in (15, 14)]
    polar, prov = branch_polar(campaign, down, "down", campaign[-1])
    assert polar.alpha_deg.tolist() == [12, 13, 14, 15, 16]
    assert polar.cl.tolist() == [1.12, 1.13, 0.7, 0.7, 0.5]  # 16: the campaign's start
    with pytest.raises(SourceError, match="starts at 13 deg, not above it"):
        branch_polar(campaign, down, "down", campaign[1])
