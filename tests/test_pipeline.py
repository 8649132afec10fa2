"""The workflow's library side: prediction tables, Theodorsen's function, LESP."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from rom.pipeline import lesp_table, load_fit, plunge_table
from rom.theodorsen import theodorsen

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((ROOT / "config/config.yaml").read_text())


def test_no_suction_thrust_parameter_is_minus_curvature_times_tan(config):
    # §5.4: with k_S = 0 the bracket of (5.14) is C''_L,s tan α*, so χ_T = −C''_L,s tan α*
    name = config["active_polar_sets"][0]
    spec = config["polar_sets"][name]
    fit = load_fit(ROOT / spec["path"], spec)
    t = plunge_table(fit, config)
    expected = -t["d2CL_dalpha2"] * np.tan(np.radians(t["alpha_deg"]))
    np.testing.assert_allclose(t["chi_T_no_suction"], expected, rtol=1e-10, atol=1e-10)
    # and the variants differ where suction matters
    assert np.abs(t["chi_T_full_suction"] - t["chi_T_no_suction"]).max() > 1.0


def test_theodorsen_function_against_tabulated_values():
    # Theodorsen (1935) / Bisplinghoff, Ashley & Halfman tables: C(0.5), C(1.0)
    assert theodorsen(0.5) == pytest.approx(0.5979 - 0.1507j, abs=1e-4)
    assert theodorsen(1.0) == pytest.approx(0.5394 - 0.1003j, abs=1e-4)
    assert abs(theodorsen(200.0) - 0.5) < 1e-3  # C(∞) = 1/2
    with pytest.raises(ValueError):
        theodorsen(0.0)


def test_lesp_oscillates_about_sin_alpha_star(config):
    t = lesp_table(config)
    for a, g in t.groupby("alpha_star_deg"):
        lesp = g["lesp"].to_numpy()[:-1]  # one period without the repeated end point
        assert lesp.mean() == pytest.approx(np.sin(np.radians(a)), abs=1e-12)
        k = config["kinematics"]["k"]
        H = np.tan(np.radians(config["kinematics"]["a_eff_deg"])) / k
        amp = 0.5 * (lesp.max() - lesp.min())
        assert amp == pytest.approx(H * k * abs(theodorsen(k)), rel=1e-3)
