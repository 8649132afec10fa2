"""The averaged theory of the stall models, derived by the engine: each
model is the paper's ROM where x_s sits at x0, both routes agree, the delayed-stall terms have
the closed form of a first-order lag, and the series is verified against the brute-force
periodic orbit at observed order ≥ 3."""

import itertools

import numpy as np
import pytest
import sympy as sp

from rom.analysis.verification import QUICK_STALL_STUDY, StudyConfig, run_study, summary
from rom.engine.averaging import voc_average
from rom.engine.derive import DeriveOptions
from rom.engine.model import (
    SYM,
    ROMOptions,
    build_rom,
    fully_separated_lift,
    kirchhoff_lift,
    stall_lift,
)
from rom.engine.periodic_orbit import orbit_average
from rom.engine.scaling import Scaling
from rom.engine.stall import (
    delayed_stall_terms,
    fully_separated_derivatives,
    steady_lift_derivatives,
)

s = SYM
X0, X1 = s.derivative("x_0", 0), s.derivative("x_0", 1)


def _on_x0(e: sp.Expr) -> sp.Expr:
    """Øye's fully separated lift C_L,fs(α), a curve of the ROM, written as the polar defines
    it from x0(α) (:func:`fully_separated_lift`)."""
    a = sp.Symbol("a", real=True)
    return e.replace(s.C_Lfs, sp.Lambda(a, fully_separated_lift(a, s.x_0(a))))


def _agree(a: sp.Expr, b: sp.Expr, points: int = 3, seed: int = 0) -> bool:
    """Whether two expressions are one function: equal at random points of all their symbols
    (to the ~1e-12 of evaluating each; a simplify of the drag difference takes minutes)."""
    rng = np.random.default_rng(seed)
    syms = sorted((a - b).free_symbols | a.free_symbols, key=str)
    for _ in range(points):
        at = {x: sp.Float(rng.uniform(0.2, 0.8), 30) for x in syms}
        va, vb = complex(a.evalf(30, subs=at)), complex(b.evalf(30, subs=at))
        if not abs(va - vb) <= 1e-12 * (1 + abs(va)):
            return False
    return True


@pytest.mark.parametrize("model", ["kirchhoff", "oye"])
def test_each_stall_model_is_the_papers_rom_where_x_s_sits_at_x0(model):
    """With x_s = x0(α_eff) a stall model's ROM is the paper's on the steady
    lift curve K(α, x0(α)) of (4.15), row for row and output for output."""
    a = sp.Symbol("a", real=True)
    x0 = s.x_0(a)
    assert sp.simplify(_on_x0(stall_lift(model, a, x0)) - kirchhoff_lift(a, x0)) == 0
    stall = build_rom(ROMOptions(order=2, suction="alpha", stall_model=model))
    paper = build_rom(ROMOptions(order=2, suction="alpha"))
    alpha_eff = s.alpha + sp.atan(s.hdot / s.U)
    at_x0 = {s.x_s: s.x_0(alpha_eff)}

    def on_kirchhoffs_curve(e):
        return e.replace(s.C_Ls, sp.Lambda(a, kirchhoff_lift(a, s.x_0(a))))

    lift_rows = slice(0, 2)  # the circulatory states: the rows Γ0 drives
    for mine, theirs in zip(stall.f[lift_rows, 0], paper.f[lift_rows, 0], strict=True):
        assert sp.simplify(_on_x0(mine.subs(at_x0)) - on_kirchhoffs_curve(theirs)) == 0
    assert list(stall.f[2:, 0]) == list(paper.f[2:, 0])  # lags and kinematics: the paper's
    for name in ("lift", "drag"):
        diff = _on_x0(stall.outputs[name].subs(at_x0)) - on_kirchhoffs_curve(paper.outputs[name])
        assert sp.simplify(diff) == 0, name
    assert stall.outputs["separation"] == paper.outputs["separation"] == s.x_s


def test_oyes_separated_lift_is_the_polars_where_that_is_defined():
    """C_L,fs of Øye/HGM is (C_L,s − x0 C_L,att)/(1 − x0) on the static curve; the closed form
    has no 0/0 at x0 = 1, where it is half the attached lift."""
    a, x = sp.Rational(3, 10), sp.Rational(49, 100)
    att = 2 * sp.pi * sp.sin(a)
    from_polar = (kirchhoff_lift(a, x) - x * att) / (1 - x)
    assert sp.simplify(fully_separated_lift(a, x) - from_polar) == 0
    assert sp.simplify(fully_separated_lift(a, 1) - att / 2) == 0


@pytest.mark.parametrize(
    "model,motion,lift_dynamics,suction",
    [
        ("kirchhoff", "plunge", "paper", "constant"),
        ("kirchhoff", "plunge", "convective", "alpha"),
        ("kirchhoff", "pitch", "paper", "constant"),
        ("oye", "plunge", "convective", "alpha"),
        ("oye", "pitch", "paper", "constant"),
    ],
)
def test_two_routes_agree_for_the_stall_models(model, motion, lift_dynamics, suction):
    sc = Scaling(lift_dynamics, "finite")
    r1 = voc_average(motion, sc, suction, stall_model=model)
    r2 = orbit_average(motion, sc, suction, stall_model=model)
    for name in r1:
        assert sp.simplify(r1[name].steady - r2[name].steady) == 0, name
        assert sp.expand(r1[name].correction - r2[name].correction) == 0, name
    # at rest the stall model sits at x0(α*): its steady lift is (4.15) there
    steady = r1["lift"].steady.xreplace(fully_separated_derivatives())
    assert sp.simplify(steady - kirchhoff_lift(s.alpha_star, X0)) == 0


@pytest.mark.parametrize(
    "closed_form,derivatives",
    [
        (kirchhoff_lift, lambda: steady_lift_derivatives("kirchhoff")),
        (fully_separated_lift, fully_separated_derivatives),
    ],
)
def test_composite_derivatives_are_those_of_the_curve_on_x0(closed_form, derivatives):
    a = sp.Symbol("a", real=True)
    x0 = 0.6 + 0.2 * sp.sin(3 * a)  # any smooth separation curve
    curve = closed_form(a, x0)
    at = {
        s.alpha_star: 0.3,
        **{s.derivative("x_0", j): sp.diff(x0, a, j).subs(a, 0.3) for j in range(5)},
    }
    for sym, expr in derivatives().items():
        j = int(sym.name.rsplit("_", 1)[1])
        assert float(expr.subs(at)) == pytest.approx(
            float(sp.diff(curve, a, j).subs(a, 0.3)), rel=1e-12
        )


@pytest.mark.parametrize(
    "model,lift_dynamics",
    [("kirchhoff", "paper"), ("kirchhoff", "convective"), ("oye", "convective")],
)
def test_delayed_stall_lift_term_of_the_plunge_is_the_lag_of_x_s(model, lift_dynamics):
    """Written by hand: α_eff = α* + δ, δ = −kH sin θ to first order; x_s = x0 + x0′ G1 δ with
    G1 = 1/(1 + ik τ̂1) the Goman–Khrabrov lag at the reduced frequency. Expanding the model's
    lift L(α, x) to second order, the mean of L(α*+δ, x_s) − L(α*+δ, x0(α*+δ)) is
    −(k²H²/2) (1 − Re G1) x0′ (L_αx + ½ x0′ L_xx): a lag that raises the mean lift where
    x0′ < 0 and L_αx > 0, as past the stall onset (the delayed stall)."""
    opts = DeriveOptions("plunge", lift_dynamics, "finite", "constant", stall_model=model)
    terms = delayed_stall_terms(opts, simplify=False)  # compared at random points
    a, x = sp.symbols("a x", positive=True)
    x0 = sp.Function("x0_of")(a)
    L = stall_lift(model, a, x)
    fs = s.C_Lfs(a)  # Øye's: its own curve, as the engine writes it (C_Lfs_j at α*)
    at = {
        sp.Derivative(x0, a): X1,
        x0: X0,
        x: X0,
        sp.Derivative(fs, a): s.derivative("C_Lfs", 1),
        fs: s.derivative("C_Lfs", 0),
    }
    L_ax = sp.diff(L, a, x).subs(at).subs(a, s.alpha_star)
    L_xx = sp.diff(L, x, 2).subs(at).subs(a, s.alpha_star)
    ktau = s.k * s.tau_1_hat
    one_minus_re_g1 = ktau**2 / (1 + ktau**2)
    expected = -(s.k**2 * s.H**2 / 2) * one_minus_re_g1 * X1 * (L_ax + X1 * L_xx / 2)
    assert _agree(terms["lift"], expected)
    assert _agree(terms["separation"], sp.Integer(0))  # x_s obeys the same lag in both models
    for name, term in terms.items():  # no lag, no delayed stall
        assert _agree(term.subs(s.tau_1_hat, 0), sp.Integer(0)), name


def test_oyes_delayed_stall_term_in_its_own_curves():
    """Øye's lift is linear in x_s (L_xx = 0, L_αx = C′_L,att − C′_L,fs), so its plunge term is
    −(k²H²/2)(1 − Re G1) x0′ (2π cos α* − C′_L,fs(α*)): the lag raises the mean where x0′ < 0
    and the fully separated lift grows more slowly than the attached one."""
    opts = DeriveOptions("plunge", "convective", "finite", "constant", stall_model="oye")
    term = delayed_stall_terms(opts)["lift"]
    ktau = s.k * s.tau_1_hat
    expected = (
        -(s.k**2 * s.H**2 / 2)
        * (ktau**2 / (1 + ktau**2))
        * X1
        * (2 * sp.pi * sp.cos(s.alpha_star) - s.derivative("C_Lfs", 1))
    )
    assert sp.simplify(term - expected) == 0


@pytest.fixture(scope="module")
def stall_table():
    return run_study(**QUICK_STALL_STUDY)


def test_stall_series_leave_an_error_of_order_three(stall_table):
    s_ = summary(stall_table)
    assert len(s_) == 24 and set(s_["stall_model"]) == {"kirchhoff", "oye"}
    coef = np.maximum(1.0, s_["derived_coefficient"].abs())
    # as for the paper's ROM (tests/test_verify.py): the fitted ε² part of the error is the
    # leakage of higher orders, ~ε³ ≈ 1e-4, against an O(1) coefficient
    assert (s_["c2_derived"].abs() / coef).max() < 1e-3
    steady_sign = ~s_["crossing_derived"]
    assert steady_sign.sum() >= 0.8 * len(s_)
    assert s_.loc[steady_sign, "verdict_order_derived"].min() > 2.5
    assert s_["printed_coefficient"].isna().all()  # the paper prints no stall-model formula


def test_the_simulation_sees_the_delayed_stall_term(stall_table):
    """Without the delayed-stall terms (the paper's series on the models' steady curve) the error of
    the lift would be O(ε²): its ε² coefficient is the term itself, far above the fit residual."""
    from rom.analysis.verification import CURVES, _parameters, _values, study_case
    from rom.numerics.evaluate import evaluate

    cfg = StudyConfig()
    s_ = summary(stall_table).set_index(["stall_model", "curve", "motion", "output"])
    checked = []
    for model, curve, (motion, phase) in itertools.product(
        QUICK_STALL_STUDY["stall_models"], QUICK_STALL_STUDY["curves"], QUICK_STALL_STUDY["motions"]
    ):
        opts = DeriveOptions(motion, "convective", "finite", "alpha", stall_model=model)
        params = _parameters(CURVES[curve], "alpha", "finite", "convective", cfg, model)
        case = study_case(CURVES[curve].alpha_star, motion, phase, 1.0, cfg)
        vals = _values(CURVES[curve], "alpha", case, cfg, params)
        lift_term = delayed_stall_terms(opts, simplify=False)["lift"]
        term = float(evaluate(lift_term, vals))
        row = s_.loc[(model, curve, motion, "lift")]
        if abs(CURVES[curve].derivatives("x_0", 1)[1]) < 1e-12:
            # the trough's x0 is flat at α*: the lag of x_s then moves nothing at O(ε²);
            # what is left is the Goman–Khrabrov delay τ̂₂ (x_s follows x0(α − τ₂α̇),
            # whose mean differs from that of x0(α) by ½ x0″ τ₂² ⟨α̇²⟩ when pitching)
            undelayed = float(evaluate(lift_term, {**vals, "tauhat_2": 0.0}))
            assert undelayed == pytest.approx(0.0, abs=1e-12), (model, curve, motion)
            assert (abs(term) > 1e-10) == (motion == "pitch"), (model, curve, motion, term)
        else:
            assert abs(term) > 100 * abs(row["c2_derived"]), (model, curve, motion, term)
            checked.append((model, curve, motion))
    assert len(checked) == 4  # each model on the peak curve, plunging and pitching


def test_kirchhoff_separation_inverts_kirchhoff_lift_and_is_what_the_fits_evaluate():
    """x0 of (5.21) is (4.15) solved for x: the lift at x0(C) is C wherever the flow is not
    fully separated (√x0 ≥ 0), and a fit's numeric x0 is that expression at its C_L,s."""
    from pathlib import Path

    from rom.engine.model import kirchhoff_separation
    from rom.polars.fits import fit_polar
    from rom.polars.formats import read_polar

    a, c = sp.symbols("alpha C", positive=True)
    x0 = kirchhoff_separation(a, c)
    for av, cv in ((0.1, 0.5), (0.2, 1.2), (0.3, 0.9)):  # C/(2π sin α) from 0.48 to 1.0
        assert abs(float(kirchhoff_lift(a, x0).subs({a: av, c: cv})) - cv) < 1e-14
    shipped = Path(__file__).resolve().parents[1] / "resources/polars"
    fit = fit_polar(read_polar(shipped / "naca0012_re700000_sheldahl1981.csv", mirror=True))
    angles = np.radians(np.linspace(3.0, 20.0, 18))
    inside = ~fit.x0_flags(angles)
    numeric = sp.lambdify((a, c), x0, modules="numpy")(angles, fit.cl(angles))
    assert inside.sum() > 5
    assert np.allclose(fit.x0(angles)[inside], numeric[inside], rtol=1e-13, atol=0)
