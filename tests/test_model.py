"""The ROM (4.17)–(4.19) against its definitions (4.4)–(4.16)."""

import numpy as np
import pytest
import sympy as sp

from rom.analysis.paper import PRINTED_MODEL
from rom.engine.model import (
    SYM,
    ROMOptions,
    build_rom,
    companion_realization,
    transfer_function,
)
from rom.numerics.compiled import NumericROM

s = SYM


@pytest.mark.parametrize("n", [1, 2, 3])
def test_observable_canonical_form_realizes_4_9_with_unit_dc_gain(n):
    sv = sp.Symbol("s")
    a = [sp.Symbol(f"a_{i}", real=True) for i in range(n)]
    b = [a[0]] + [sp.Symbol(f"b_{i}", real=True) for i in range(1, n)] + [s.k_hf]
    num = sum(b[i] * sv**i for i in range(n + 1))
    den = sv**n + sum(a[i] * sv**i for i in range(n))
    assert sp.simplify(transfer_function(sv, n) - num / den) == 0
    A, B, C, D = companion_realization(n)
    assert sp.simplify(D - (C * A.inv() * B)[0, 0]) == 1  # DC gain
    assert D == s.k_hf  # high-frequency gain


def test_added_mass_row_follows_4_6_and_4_7():
    rom = build_rom(ROMOptions(order=1))
    i = rom.index[s.x_v]
    # τ_v ẋ_v + x_v = d/dt (U sin α + ḣ cos α − a b α̇) along α̇, α̈ = u_α, ḧ = u_h
    t = sp.Symbol("t")
    al, h = sp.Function("al")(t), sp.Function("h")(t)
    a_half = sp.diff(s.U * sp.sin(al) + sp.diff(h, t) * sp.cos(al) - s.a * s.b * sp.diff(al, t), t)
    a_half = (
        a_half.subs({sp.diff(al, t, 2): s.u_alpha, sp.diff(h, t, 2): s.u_h})
        .subs({sp.diff(al, t): s.alphadot, sp.diff(h, t): s.hdot})
        .subs(al, s.alpha)
    )
    row = rom.f[i] + rom.g_alpha[i] * s.u_alpha + rom.g_h[i] * s.u_h
    assert sp.simplify(row - (a_half - s.x_v) / s.tau_v) == 0
    # the printed (4.17) differs in the sign of the velocity term and of the pitch input
    assert sp.simplify(rom.f[i] - PRINTED_MODEL["4.17 x_v drift"]) != 0
    assert sp.simplify(rom.g_alpha[i] + PRINTED_MODEL["4.17 g_alpha x_v"]) == 0
    assert sp.simplify(rom.g_h[i] - PRINTED_MODEL["4.17 g_h x_v"]) == 0


def test_outputs_are_4_19_and_steady_state_is_the_polar():
    rom = build_rom(ROMOptions(order=2))
    A, B, C, D = rom.lift_block
    # steady state at α, α̇ = ḣ = 0: x_c = −A⁻¹ B Γ0, x_v = 0
    gam = s.U * s.b * s.C_Ls(s.alpha)
    xc = -A.inv() * B * gam
    subs = {**dict(zip(rom.lift_states, xc, strict=True)), s.x_v: 0, s.alphadot: 0, s.hdot: 0}
    lift = sp.simplify(rom.outputs["lift"].subs(subs) / (s.rho * s.U**2 * s.b))
    assert sp.simplify(lift - s.C_Ls(s.alpha)) == 0
    drag = sp.simplify(rom.outputs["drag"].subs(subs) / (s.rho * s.U**2 * s.b))
    assert (
        sp.simplify(
            drag
            - (s.C_Ls(s.alpha) * sp.tan(s.alpha) - s.k_S * s.C_Ls(s.alpha) ** 2 / (4 * sp.pi**2))
        )
        == 0
    )


def test_order_must_be_positive():
    with pytest.raises(ValueError, match="order n"):
        ROMOptions(order=0)
    with pytest.raises(ValueError, match="tau_v"):
        ROMOptions(tau_v="sometimes")


def test_numeric_counterpart_matches_symbolic():
    rom = build_rom(ROMOptions(order=2, suction="alpha"))
    params = {
        s.U: 2.0,
        s.b: 0.5,
        s.rho: 1.2,
        s.k_ad: 0.8,
        s.a: -0.5,
        s.m_v: 0.3,
        s.tau_v: 0.1,
        s.tau_1: 0.7,
        s.tau_2: 0.05,
        s.k_hf: 0.5,
        sp.Symbol("a_0", real=True): 0.3,
        sp.Symbol("a_1", real=True): 1.1,
        sp.Symbol("b_1", real=True): 0.9,
    }
    funcs = {
        "C_Ls": lambda u: 2 * np.pi * np.sin(u),
        "x_0": lambda u: np.cos(u) ** 2,
        "k_S": lambda u: 2 * np.pi + 0 * u,
    }
    num = NumericROM(rom, funcs, params)
    x = np.array([0.1, -0.2, 0.3, 0.6, 0.25, 0.4, -0.3])
    ua, uh = 0.7, -1.1
    sub = {
        **{k: v for k, v in params.items()},
        **dict(zip(rom.states, x, strict=True)),
        s.u_alpha: ua,
        s.u_h: uh,
    }
    expected = (rom.f + rom.g_alpha * ua + rom.g_h * uh).subs(sub)
    expected = expected.replace(s.C_Ls, lambda u: 2 * sp.pi * sp.sin(u)).replace(
        s.x_0, lambda u: sp.cos(u) ** 2
    )
    np.testing.assert_allclose(
        num.rhs(x, ua, uh), np.array(expected, dtype=float).ravel(), rtol=1e-12
    )
    lift = rom.outputs["lift"].subs(sub).replace(s.C_Ls, lambda u: 2 * sp.pi * sp.sin(u))
    assert num.output("lift", x) == pytest.approx(float(lift), rel=1e-12)
