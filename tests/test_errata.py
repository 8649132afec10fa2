"""docs/errata.md is in step with the derivation: a printed formula is 'confirmed' there exactly
when the engine proves it equal to its own result, and every printed formula has a row."""

import re
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from rom.analysis.paper import PRINTED
from rom.engine.derive import DeriveOptions, derive
from rom.engine.model import SYM

s = SYM
ERRATA = Path(__file__).resolve().parents[1] / "docs" / "errata.md"


def _verdicts() -> dict[str, str]:
    rows = {}
    for line in ERRATA.read_text().splitlines():
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]
        if len(cells) == 5 and re.match(r"^\d+\.\d+", cells[0]):
            rows[cells[0]] = cells[3].replace("*", "").strip()
    return rows


def _derived_counterpart(eq: str) -> sp.Expr:
    """The engine's result for what the printed formula ``eq`` claims."""
    K1, K2 = s.derivative("k_S", 1), s.derivative("k_S", 2)
    C1, C2 = s.derivative("C_Ls", 1), s.derivative("C_Ls", 2)
    if eq == "5.13":
        return derive(DeriveOptions("combined", suction="constant"))["lift"].correction
    if eq == "5.14":
        return derive(DeriveOptions("plunge", suction="alpha"))["drag"].correction.subs(
            {K1: 0, K2: 0}
        )
    if eq == "5.15":
        d = derive(DeriveOptions("plunge", "convective", suction="constant"))["drag"].correction
        return d.subs({C2: 0, C1: 2 * sp.pi, s.k_S: 2 * sp.pi})
    if eq == "5.18":
        d = derive(DeriveOptions("plunge", suction="alpha"))["drag"].correction
        return sp.expand(d - d.subs({K1: 0, K2: 0}))
    if eq == "5.19":
        return derive(DeriveOptions("pitch", suction="alpha"))["drag"].correction
    if eq == "5.20":
        return derive(DeriveOptions("combined"))["separation"].correction
    if eq in ("5.22", "5.23"):
        out = "lift" if eq == "5.22" else "drag"
        d = sp.expand(derive(DeriveOptions("combined", tau_v="zero"))[out].correction)
        return d.coeff(s.mu_v) * s.mu_v
    raise KeyError(eq)


@pytest.mark.parametrize("eq", sorted(PRINTED))
def test_every_printed_formula_is_proven_or_listed(eq):
    verdicts = _verdicts()
    assert eq in verdicts, f"(eq. {eq}) has no row in docs/errata.md"
    printed = PRINTED[eq].expr
    equal = sp.simplify(sp.expand(_derived_counterpart(eq) - printed)) == 0
    assert verdicts[eq].startswith("confirmed") == equal, (eq, verdicts[eq])


def test_model_rows_are_listed():
    verdicts = _verdicts()
    for eq in ("4.17 (x_v row)", "4.17 (g_α, x_v entry)", "5.1", "5.12"):
        assert eq in verdicts
        assert not verdicts[eq].startswith("confirmed")


def test_kirchhoff_inversion():
    # (5.21) inverts (4.15) on the branch √x0 = 2√(C/(2π sin α)) − 1 >= 0
    x0 = np.linspace(0.0, 1.0, 11)
    alpha = np.linspace(0.05, 0.5, 11)
    cl = 2 * np.pi * np.sin(alpha) * ((1 + np.sqrt(x0)) / 2) ** 2  # (4.15)
    back = (2 * np.sqrt(cl / (2 * np.pi * np.sin(alpha))) - 1) ** 2  # (5.21)
    np.testing.assert_allclose(back, x0, atol=1e-12)


def test_no_added_mass_effect_of_pure_plunging():
    res = derive(DeriveOptions("plunge", tau_v="zero"))
    for out in ("lift", "drag"):
        assert s.mu_v not in res[out].correction.free_symbols


def _first_upward_crossing(theta, values, level):
    i = np.flatnonzero((values[:-1] < level) & (values[1:] >= level))[0]
    return theta[i] + (level - values[i]) / (values[i + 1] - values[i]) * (theta[i + 1] - theta[i])


def test_the_lesp_crossing_of_fig_12_has_another_time_origin():
    """§6.2 reads the LESP (6.1) of α* = 20°, k = 0.5, A_eff = 5° passing 0.35 at t/T ≈ 0.31.
    Under the motion (3.1) with φ = 0 it passes at another phase; with φ = 90° (h = −Hb sin ωt)
    at the printed one, to the two digits printed. (6.1) is Hk|C(k)| cos(θ + φ + arg C + π/2)
    on sin α*: a phase φ moves the crossing by exactly −φ/2π in t/T."""
    from rom.analysis.theodorsen import LESP_CRITICAL_NACA0012_RE5E5 as critical
    from rom.analysis.theodorsen import lesp_plunge

    k = 0.5
    H = np.tan(np.radians(5.0)) / k
    theta = np.linspace(0.0, 4 * np.pi, 40001)  # two cycles: a crossing late in the first
    at = {
        phi: _first_upward_crossing(
            theta, lesp_plunge(theta, np.radians(20.0), H, k, np.radians(phi)), critical
        )
        / (2 * np.pi)
        % 1.0
        for phi in (0.0, 90.0)
    }
    assert at[90.0] == pytest.approx(0.31, abs=0.005)
    assert abs(at[0.0] - 0.31) > 0.2
    assert (at[0.0] - at[90.0]) % 1.0 == pytest.approx(0.25, abs=1e-4)
