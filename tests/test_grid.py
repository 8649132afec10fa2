"""Predictions over a grid of (α*, k, A_eff): each row is the one-at-a-time prediction of its
case, and the command line writes the grid as a table with its provenance."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from rom.analysis.grid import prediction_grid
from rom.analysis.predict import Kinematics, ROMSettings, averaged
from rom.cli import main
from rom.parameters import plunge_amplitude
from rom.polars.fits import load_fit

SHIPPED = "resources/polars/naca0012_re700000_sheldahl1981.csv"
SPEC = {"mirror": True, "fit_range_deg": (-30.0, 30.0), "smoothing": None, "cd_friction": None}


@pytest.fixture(scope="module")
def fit():
    return load_fit(SHIPPED, SPEC)


@pytest.mark.parametrize(
    "method,settings",
    [("series", ROMSettings()), ("finite", ROMSettings(stall_model="kirchhoff"))],
)
def test_every_row_is_the_prediction_of_its_case_alone(fit, method, settings):
    table = prediction_grid(fit, [2.0, 12.0, 18.0], [0.25, 2.0], [2.5, 5.0], settings, method)
    assert len(table) == 12
    for _, row in table.iterrows():
        kin = Kinematics(row.alpha_deg, H=plunge_amplitude(row.k, row.A_eff_deg), k=row.k)
        one = averaged(fit, kin, settings, method=method)
        for key in ("CL_mean", "CD_mean", "xs_mean", "chi_T"):
            assert row[key] == pytest.approx(one[key], rel=1e-12, abs=1e-12), key


def test_a_refused_case_is_a_row_with_its_reason_not_a_failed_grid(fit):
    """α* = 28° with A_eff = 5° leaves the fitted ±30°: that row only is refused."""
    table = prediction_grid(fit, [10.0, 28.0], [0.5], [5.0], method="finite")
    good, bad = table.iloc[0], table.iloc[1]
    assert np.isfinite(good.CL_mean) and good.refused == ""
    assert np.isnan(bad.CL_mean) and "reach outside the fitted angles" in bad.refused
    assert bad.validity == ""


def test_the_command_line_writes_a_grid_and_its_provenance(tmp_path, capsys):
    out = tmp_path / "grid.csv"
    argv = ["averaged", "--polar", SHIPPED, "--mirror", "--alpha-deg", "0:20:10", "--k"]
    argv += ["0.5,2", "--plunge-aeff-deg", "5", "--csv", str(out)]
    assert main(argv) == 0
    table = pd.read_csv(out)
    assert list(table["alpha_deg"]) == [0.0, 10.0, 20.0] * 2
    assert set(table["k"]) == {0.5, 2.0} and "validity" in table
    side = json.loads((tmp_path / "grid.csv.provenance.json").read_text())
    assert side["cases"] == 6 and side["method"] == "series" and side["polar_sha256"]
    assert "wrote" in capsys.readouterr().out
