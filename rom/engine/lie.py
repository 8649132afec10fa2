"""Lie brackets of vector fields, iterated brackets and the accessibility distribution (§2, §5 (i)).

Sign convention of the paper, eq. (2.2)::

    [g_j, g_k] = (∂g_k/∂x) g_j − (∂g_j/∂x) g_k,     ad_X Y = [X, Y].

With this sign the pullback of f along the flow of a vector field G is
f + t [G, f] + t²/2 [G, [G, f]] + … (5.6).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import sympy as sp

__all__ = [
    "lie_bracket",
    "ad",
    "iterated_bracket",
    "accessibility_distribution",
    "accessibility_rank",
]


def lie_bracket(g_j: sp.Matrix, g_k: sp.Matrix, x: Sequence[sp.Symbol]) -> sp.Matrix:
    """[g_j, g_k] = (∂g_k/∂x) g_j − (∂g_j/∂x) g_k, eq. (2.2)."""
    xs = sp.Matrix(list(x))
    return g_k.jacobian(xs) * g_j - g_j.jacobian(xs) * g_k


def ad(X: sp.Matrix, Y: sp.Matrix, x: Sequence[sp.Symbol], times: int = 1) -> sp.Matrix:
    """ad_X^times Y = [X, [X, … [X, Y]]]."""
    out = Y
    for _ in range(times):
        out = lie_bracket(X, out, x)
    return out


def iterated_bracket(fields: Sequence[sp.Matrix], x: Sequence[sp.Symbol]) -> sp.Matrix:
    """[X_1, [X_2, … [X_{m-1}, X_m]]] for ``fields = (X_1, …, X_m)``."""
    if not fields:
        raise ValueError("need at least one vector field")
    out = fields[-1]
    for X in reversed(fields[:-1]):
        out = lie_bracket(X, out, x)
    return out


def accessibility_distribution(
    drift: sp.Matrix,
    inputs: Sequence[sp.Matrix],
    x: Sequence[sp.Symbol],
    depth: int,
) -> list[tuple[str, sp.Matrix]]:
    """Generators of the accessibility distribution up to bracket ``depth``.

    Starts from the input fields g_i and closes under brackets with f and the g_i, as in the
    accessibility rank condition (Nijmeijer & van der Schaft).  Returns ``(label, field)``
    pairs; labels spell the bracket, e.g. ``[f,g1]``.
    """
    names = {"f": drift, **{f"g{i + 1}": g for i, g in enumerate(inputs)}}
    layer = [(f"g{i + 1}", g) for i, g in enumerate(inputs)]
    out = list(layer)
    for _ in range(depth - 1):
        new = []
        for label, Y in layer:
            for nx, X in names.items():
                new.append((f"[{nx},{label}]", sp.simplify(lie_bracket(X, Y, x))))
        out += new
        layer = new
    return out


def accessibility_rank(
    drift: sp.Matrix,
    inputs: Sequence[sp.Matrix],
    x: Sequence[sp.Symbol],
    point: Mapping[sp.Symbol, object],
    depth: int,
) -> int:
    """Rank of the accessibility distribution (up to ``depth``) at an operating point."""
    fields = accessibility_distribution(drift, inputs, x, depth)
    M = sp.Matrix.hstack(*[F.subs(point) for _, F in fields])
    return M.rank(simplify=True)
