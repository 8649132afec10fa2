"""Lie brackets (2.2) on systems whose brackets are known, and the ROM's input fields."""

import sympy as sp

from rom.engine.lie import accessibility_rank, ad, iterated_bracket, lie_bracket
from rom.engine.model import SYM, ROMOptions, build_rom

x, y, th = sp.symbols("x y theta", real=True)


def test_unicycle_bracket_and_rank():
    # ẋ = cos θ v, ẏ = sin θ v, θ̇ = w: the bracket is the sideways direction (sin θ, −cos θ, 0)
    g1 = sp.Matrix([sp.cos(th), sp.sin(th), 0])
    g2 = sp.Matrix([0, 0, 1])
    assert sp.simplify(
        lie_bracket(g1, g2, (x, y, th)) - sp.Matrix([sp.sin(th), -sp.cos(th), 0])
    ) == sp.zeros(3, 1)
    assert accessibility_rank(sp.zeros(3, 1), [g1, g2], (x, y, th), {th: 0.3}, depth=2) == 3
    assert accessibility_rank(sp.zeros(3, 1), [g1, g2], (x, y, th), {th: 0.3}, depth=1) == 2


def test_brockett_integrator():
    # g1 = (1, 0, −y), g2 = (0, 1, x): [g1, g2] = (0, 0, 2), constant
    g1 = sp.Matrix([1, 0, -y])
    g2 = sp.Matrix([0, 1, x])
    z = sp.Symbol("z")
    assert lie_bracket(g1, g2, (x, y, z)) == sp.Matrix([0, 0, 2])
    assert lie_bracket(g2, g1, (x, y, z)) == sp.Matrix([0, 0, -2])


def test_antisymmetry_and_jacobi_identity():
    X = sp.Matrix([x * y, sp.sin(x), y**2])
    Y = sp.Matrix([y, x * th, 1])
    Z = sp.Matrix([th**2, 1, x])
    v = (x, y, th)
    assert sp.simplify(lie_bracket(X, Y, v) + lie_bracket(Y, X, v)) == sp.zeros(3, 1)
    jac = (
        lie_bracket(X, lie_bracket(Y, Z, v), v)
        + lie_bracket(Y, lie_bracket(Z, X, v), v)
        + lie_bracket(Z, lie_bracket(X, Y, v), v)
    )
    assert sp.simplify(jac) == sp.zeros(3, 1)
    assert iterated_bracket([X, Y, Z], v) == lie_bracket(X, lie_bracket(Y, Z, v), v)
    assert ad(X, Z, v, times=2) == lie_bracket(X, lie_bracket(X, Z, v), v)


def test_bracket_sign_gives_the_pullback():
    # Pullback of f along the flow of a constant field G = e_x for time t is f(z + t e_x),
    # whose Taylor series is f + t [G, f] + t²/2 [G, [G, f]] with the sign of (2.2).
    t = sp.Symbol("t")
    f = sp.Matrix([sp.sin(x) * y, x**3, th * x])
    G = sp.Matrix([1, 0, 0])
    v = (x, y, th)
    series = f + t * ad(G, f, v) + t**2 / 2 * ad(G, f, v, 2)
    exact = f.subs(x, x + t)
    diff = (exact - series).applyfunc(lambda e: sp.series(e, t, 0, 3).removeO())
    assert sp.simplify(diff) == sp.zeros(3, 1)


def test_rom_input_fields_commute():
    for tau_v in ("finite", "zero"):
        rom = build_rom(ROMOptions(order=2, tau_v=tau_v))
        assert sp.simplify(lie_bracket(rom.g_alpha, rom.g_h, rom.states)) == sp.zeros(
            len(rom.states), 1
        )


def test_rom_pullback_series_matches_exact_pullback():
    # The input flow of the ROM translates (x_v, α̇, ḣ) at fixed α: x = z + Q_α g_α + Q_h g_h.
    # Its exact pullback (DΦ)⁻¹ f(Φ(z)) must agree with the second-order Lie series (5.8).
    from rom.engine.averaging import Q_SYMBOLS, voc_pullback

    rom = build_rom(ROMOptions(order=1))
    F, disp = voc_pullback(rom)
    Qa, Qh = Q_SYMBOLS["alpha"], Q_SYMBOLS["h"]
    lam = sp.Symbol("lambda")
    z = sp.Matrix(rom.states)
    phi_map = z + lam * (Qa * rom.g_alpha + Qh * rom.g_h)
    Dphi = phi_map.jacobian(z)
    exact = Dphi.inv() * rom.f.subs(dict(zip(rom.states, phi_map, strict=True)), simultaneous=True)
    series = F.subs({Qa: lam * Qa, Qh: lam * Qh})
    for e_exact, e_series in zip(exact, series, strict=True):
        d = sp.series(sp.simplify(e_exact - e_series), lam, 0, 3).removeO()
        assert sp.simplify(d) == 0
    assert sp.simplify(disp - (Qa * rom.g_alpha + Qh * rom.g_h)) == sp.zeros(len(rom.states), 1)


def test_rom_accessibility_at_an_operating_point():
    # Inputs reach (x_v, α̇, ḣ) directly; [f, g_α] adds α and x_c, x_s directions.  With
    # generic numbers the distribution spans the whole state space of dimension n + 5.
    rom = build_rom(ROMOptions(order=1))
    C = sp.Function("C_Ls")
    numbers = {
        SYM.U: 1.3,
        SYM.b: 1,
        SYM.k_ad: 0.7,
        SYM.a: -0.5,
        SYM.tau_v: 0.4,
        SYM.tau_1: 2.0,
        SYM.tau_2: 0.3,
        sp.Symbol("a_0", real=True): 0.5,
        SYM.k_hf: 0.5,
    }
    f = (
        rom.f.subs(numbers)
        .replace(C, lambda u: 2 * sp.pi * sp.sin(u))
        .replace(SYM.x_0, lambda u: sp.cos(u) ** 2)
    )
    ga, gh = rom.g_alpha.subs(numbers), rom.g_h.subs(numbers)
    point = {s: 0 for s in rom.states} | {SYM.alpha: 0.2}
    assert accessibility_rank(f, [ga, gh], rom.states, point, depth=3) == len(rom.states)
