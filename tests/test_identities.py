"""rom.engine.identities.is_zero: the engine's zero test gives simplify's verdict, faster.

Each exact rewriting it tries first has a zero here that it is the first to show, then a zero
only ``simplify`` shows, and expressions that are not zero."""

import pytest
import sympy as sp

from rom.engine.identities import is_zero

x = sp.Symbol("x", positive=True)
r, phi = sp.symbols("r phi", real=True)

ZEROS = {
    "expand": (r + 1) ** 2 - r**2 - 2 * r - 1,
    "cancel": (r**2 - 1) / (r - 1) - r - 1,
    "exponential": sp.cos(phi) ** 3 + sp.sin(phi) ** 2 * sp.cos(phi) - sp.cos(phi),
    "exponential, tan": sp.tan(phi) * sp.cos(phi) - sp.sin(phi),
    "simplify only": sp.gamma(x + 1) - x * sp.gamma(x),
}
NONZEROS = {
    "square": sp.sin(phi) ** 2,
    "abs": sp.Abs(r) - r,
    "near miss": sp.cos(phi) ** 2 + sp.sin(phi) ** 2 - 1 + r**3 / (r**2 + 1),
}


@pytest.mark.parametrize("name", ZEROS)
def test_zeros_are_zero_as_simplify_says(name):
    assert sp.simplify(ZEROS[name]) == 0  # the example is a zero
    assert is_zero(ZEROS[name])


def test_each_rewriting_is_needed_for_its_example():
    # the examples reach the stage they name: expand alone leaves the rational one, and
    # cancel leaves the trigonometric ones, so each stage of is_zero is exercised
    def exponential(e):
        return sp.cancel(sp.expand(e.rewrite(sp.exp)))

    assert sp.expand(ZEROS["expand"]) == 0
    assert sp.expand(ZEROS["cancel"]) != 0
    assert sp.cancel(sp.expand(ZEROS["cancel"])) == 0
    for name in ("exponential", "exponential, tan", "simplify only"):
        assert sp.cancel(sp.expand(ZEROS[name])) != 0, name
    for name in ("exponential", "exponential, tan"):
        assert exponential(sp.cancel(sp.expand(ZEROS[name]))) == 0, name
    assert exponential(sp.cancel(sp.expand(ZEROS["simplify only"]))) != 0


@pytest.mark.parametrize("name", NONZEROS)
def test_nonzeros_are_not(name):
    assert sp.simplify(NONZEROS[name]) != 0
    assert not is_zero(NONZEROS[name])


def test_a_matrix_is_zero_when_every_entry_is():
    assert is_zero(sp.Matrix([ZEROS["cancel"], ZEROS["exponential"]]))
    assert not is_zero(sp.Matrix([ZEROS["cancel"], NONZEROS["square"]]))
