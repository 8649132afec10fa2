"""A fast subset of the ε → 0 verification study (the full study is `rom verify`)."""

import numpy as np
import pytest

from rom.analysis.verification import observed_orders, run_study, summary


@pytest.fixture(scope="module")
def table():
    return run_study(
        curves=("peak", "trough"),
        motions=(("plunge", 0.0), ("pitch", 0.0), ("combined", np.pi / 2)),
        suctions=("alpha",),
        tau_vs=("zero", "finite"),
        lifts=("convective", "paper"),
        eps=(0.1, 0.05, 0.025, 0.0125),
    )


def test_derived_formulas_leave_an_error_of_order_three(table):
    s = summary(table)
    coef = np.maximum(1.0, s["derived_coefficient"].abs())
    # a correct O(ε²) coefficient: the fitted ε² part of the error is only the leakage of the
    # ε⁵ term through the three-point fit, ~ε³ ≈ 1e-4 at ε = 0.05; a wrong one is O(1)
    assert (s["c2_derived"].abs() / coef).max() < 1e-3
    # the error is O(ε³) or smaller: p = 3 up to the O(ε) contamination of the next term; the
    # decision level 2.5 sits midway between a correct (3) and a wrong (2) coefficient.  Where
    # the error changes sign near the pair (ε³ and ε⁴ terms cancelling), a two-point order says
    # nothing and the c2 fit above decides.
    steady_sign = ~s["crossing_derived"]
    assert steady_sign.sum() > 0.8 * len(s)
    assert s.loc[steady_sign, "verdict_order_derived"].min() > 2.5


def test_printed_formulas_that_differ_leave_an_error_of_order_two(table):
    s = summary(table)
    disc = s["derived_coefficient"] - s["printed_coefficient"]
    wrong = disc.abs() > 1e-6 * np.maximum(1.0, s["derived_coefficient"].abs())
    assert wrong.sum() > 10  # the subset does exercise printed formulas that differ
    w = s[wrong]
    assert w["verdict_order_printed"].between(1.5, 2.5).all()
    # and the simulation measures exactly the predicted discrepancy as its ε² error
    np.testing.assert_allclose(w["c2_printed"], disc[wrong], atol=1e-3)


def test_orders_of_an_exact_power_law():
    import pandas as pd

    eps = np.array([0.2, 0.1, 0.05, 0.025, 0.0125])
    rows = [
        {
            "curve": "c",
            "motion": "m",
            "phase_deg": 0,
            "suction": "s",
            "tau_v": "t",
            "lift_dynamics": "l",
            "stall_model": "none",
            "output": "o",
            "eps": e,
            "err_derived": 3 * e**3,
            "err_printed": -2 * e**2,
        }
        for e in eps
    ]
    df = observed_orders(pd.DataFrame(rows))
    assert df["verdict_order_derived"].iloc[0] == pytest.approx(3.0)
    assert df["verdict_order_printed"].iloc[0] == pytest.approx(2.0)
    assert df["c2_printed"].iloc[0] == pytest.approx(-2.0)
    assert df["c2_derived"].iloc[0] == pytest.approx(0.0, abs=1e-12)
