"""The symbolic engine: both derivation routes, specialisations, limits with known answers."""

import itertools

import pytest
import sympy as sp

from rom.engine.averaging import voc_average
from rom.engine.corrections import realify, substituted
from rom.engine.derive import DeriveOptions, derive, specialize, thrust_control_parameter
from rom.engine.model import SYM
from rom.engine.periodic_orbit import orbit_average
from rom.engine.scaling import LIFT_DYNAMICS, MOTIONS, TAU_V_SCALINGS, Scaling

s = SYM
C0, C1, C2 = (s.derivative("C_Ls", j) for j in range(3))
X2 = s.derivative("x_0", 2)
A, H, k, phi = s.A_alpha, s.H, s.k, s.phi


def same(a, b):
    return sp.simplify(sp.expand(a - b)) == 0


@pytest.mark.parametrize(
    "motion,lift_dynamics,tau_v,suction",
    list(itertools.product(MOTIONS, LIFT_DYNAMICS, TAU_V_SCALINGS, ("constant", "alpha"))),
)
def test_two_routes_agree(motion, lift_dynamics, tau_v, suction):
    sc = Scaling(lift_dynamics, tau_v)
    r1 = voc_average(motion, sc, suction)
    r2 = orbit_average(motion, sc, suction)
    for name in r1:
        assert same(r1[name].steady, r2[name].steady), name
        assert same(r1[name].correction, r2[name].correction), name


@pytest.mark.parametrize(
    "motion,suction", [("plunge", "constant"), ("pitch", "alpha"), ("pitch", "constant")]
)
@pytest.mark.parametrize("tau_v", ["finite", "zero"])
def test_specialisation_equals_direct_derivation(motion, suction, tau_v):
    opts = DeriveOptions(motion=motion, tau_v=tau_v, suction=suction)
    direct = voc_average(motion, Scaling("paper", tau_v), suction)
    special = derive(opts)
    for name in direct:
        assert same(direct[name].correction, special[name].correction), name


@pytest.mark.parametrize("order", [1, 3])
@pytest.mark.parametrize("lift_dynamics", LIFT_DYNAMICS)
def test_results_do_not_depend_on_the_order_of_the_lift_dynamics(order, lift_dynamics):
    ref = derive(DeriveOptions(lift_dynamics=lift_dynamics, order=2))
    other = voc_average("combined", Scaling(lift_dynamics), "alpha", order=order)
    for name in ref:
        assert same(ref[name].correction, other[name].correction)
        assert not (
            other[name].correction.free_symbols
            & {sp.Symbol(f"a_{i}", real=True) for i in range(order)}
        )


def test_working_order_does_not_change_the_result():
    a = voc_average("combined", Scaling("convective", "zero"), "alpha", work_order=4)
    b = voc_average("combined", Scaling("convective", "zero"), "alpha", work_order=5)
    for name in a:
        assert same(a[name].correction, b[name].correction)


def _linear_regime(expr, ks_constant=True):
    sub = {
        C2: 0,
        C1: 2 * sp.pi,
        s.k_S: 2 * sp.pi,
        s.derivative("k_S", 0): 2 * sp.pi,
        s.derivative("k_S", 1): 0,
        s.derivative("k_S", 2): 0,
    }
    return sp.simplify(expr.subs(sub))


@pytest.mark.parametrize("lift_dynamics", LIFT_DYNAMICS)
def test_linear_regime_gives_no_lift_change_and_garricks_thrust(lift_dynamics):
    res = derive(DeriveOptions("plunge", lift_dynamics, "finite", "constant"))
    assert _linear_regime(res["lift"].correction) == 0
    gain2 = s.k_hf**2 if lift_dynamics == "paper" else s.G_re**2 + s.G_im**2
    # Garrick (1937): C_T = π H² k² |C(k)|², i.e. a mean drag change of −C_T
    assert same(_linear_regime(res["drag"].correction), -sp.pi * H**2 * k**2 * gain2)
    pitch = derive(DeriveOptions("pitch", lift_dynamics, "finite", "constant"))
    assert _linear_regime(pitch["lift"].correction) == 0


def test_mean_lift_of_pure_motions_is_the_curvature_law():
    plunge = derive(DeriveOptions("plunge"))["lift"].correction
    pitch = derive(DeriveOptions("pitch"))["lift"].correction
    # second-order Taylor mean of C_L,s(α_eff) over a harmonic α_eff oscillation of amplitude
    # A_eff: C''·A_eff²/4, with A_eff = H k (plunge, tan⁻¹ Hk to this order) or A_α (pitch)
    assert same(plunge, C2 * H**2 * k**2 / 4)
    assert same(pitch, C2 * A**2 / 4)


def test_first_order_truncation_reproduces_the_printed_results():
    """The printed (5.13), (5.19), (5.20) are what first-order averaging gives."""
    from rom.analysis.paper import PRINTED

    first = derive(DeriveOptions("combined", truncation="first", suction="constant"))
    lift, sep = first["lift"].correction, first["separation"].correction
    # pure motions: (5.13) and (5.20) exactly (the printed forms carry no cross term)
    for pure in ({A: 0}, {H: 0}):
        assert same(lift.subs(pure), PRINTED["5.13"].expr.subs(pure))
        assert same(sep.subs(pure), PRINTED["5.20"].expr.subs(pure))
    # (5.19) once its two transcription slips are mended (C_L,s² → C'², k_S → k_S'')
    pitch_first = derive(DeriveOptions("pitch", truncation="first"))["drag"].correction
    assert same(pitch_first, _mend_519(PRINTED["5.19"].expr))


def _mend_519(expr):
    """(5.19) with C_L,s² → C'_L,s² in the k_hf² term and k_S → k_S'' in the last term."""
    K0, K2 = s.derivative("k_S", 0), s.derivative("k_S", 2)
    e = sp.expand(expr)
    e = e + sp.expand(A**2 / 4 * (-K0 / (2 * sp.pi**2)) * s.k_hf**2 * (C1**2 - C0**2))
    e = e + sp.expand(A**2 / 4 * (-C0 / sp.pi**2) * (K2 - K0) * C0 / 4)
    return e


def test_added_mass_terms_have_cos_phi_under_the_motion_3_1():
    from rom.analysis.paper import PRINTED

    res = derive(DeriveOptions("combined", tau_v="zero"))
    for out, eq in (("lift", "5.22"), ("drag", "5.23")):
        added = sp.expand(res[out].correction).coeff(s.mu_v) * s.mu_v
        printed_mended = PRINTED[eq].expr.subs(sp.sin(phi), sp.cos(phi))
        assert same(added, printed_mended), eq
        assert not same(added, PRINTED[eq].expr), eq


def test_thrust_control_parameter_of_the_plunge():
    drag = derive(DeriveOptions("plunge", suction="constant"))["drag"].correction
    chi = thrust_control_parameter(drag, "plunge")
    expected = s.k_S / (2 * sp.pi**2) * (C0 * C2 + s.k_hf**2 * C1**2) - C2 * sp.tan(s.alpha_star)
    assert same(chi, expected)
    with pytest.raises(ValueError):
        thrust_control_parameter(drag, "combined")


def test_specialize_is_identity_for_the_general_case():
    res = derive(DeriveOptions())
    assert specialize(res, DeriveOptions()) is res


def test_derived_json_holds_the_engine_formulas_exactly(tmp_path):
    """The workflow's predictions read derived.json only: it must give the derive() results."""
    from rom.analysis.formulas import read_derived, write_all

    chosen = [DeriveOptions("plunge", "paper", "finite", "alpha"), DeriveOptions("pitch")]
    path, n = write_all(tmp_path, options=chosen)  # one general case: the cache has it
    formulas = read_derived(path)
    assert n == 3 * len(chosen)
    for opts in chosen:
        got, want = formulas(opts), derive(opts)
        for name in want:
            assert got[name].steady == want[name].steady
            assert got[name].correction == want[name].correction
    with pytest.raises(KeyError, match="derived.json.*route='orbit'"):
        formulas(DeriveOptions("plunge", route="orbit"))


def test_realify_takes_real_parts_through_the_harmonic_gains():
    """The mean of a first-order lag's response to H cos(θ+φ) times cos θ: by hand,
    Re[H e^{iφ} / (1 + i k τ)] / 2 = H (cos φ + k τ sin φ) / (2 (1 + k² τ²))."""
    tau = s.tau_1_hat
    e = sp.exp(sp.I * phi)
    coefficient = H / 4 * (e / (1 + sp.I * k * tau) + (1 / e) / (1 - sp.I * k * tau))
    expected = H * (sp.cos(phi) + k * tau * sp.sin(phi)) / (2 * (1 + k**2 * tau**2))
    got = realify(coefficient)
    assert not got.has(sp.I, sp.re, sp.im, sp.exp)
    assert same(got, expected)


def test_realify_knows_the_steady_separation_point_is_positive():
    x00 = s.derivative("x_0", 0)
    got = realify(sp.sqrt(x00) * (sp.exp(sp.I * phi) + sp.exp(-sp.I * phi)))
    assert not got.has(sp.re, sp.im) and same(got, 2 * sp.sqrt(x00) * sp.cos(phi))


def test_realify_refuses_a_complex_mean():
    with pytest.raises(ArithmeticError, match="not real"):
        realify(H * sp.exp(sp.I * phi))


def test_substituted_equals_subs():
    res = derive(DeriveOptions())["drag"].correction
    subs = {A: 0, s.derivative("k_S", 1): 0}
    got = substituted(res, subs)
    assert same(got, res.subs(subs)) and not got.has(A)
