"""A structured C-grid around a NACA airfoil for ``blockMesh`` (six blocks, one cell thick).

Topology (chord 1, leading edge at the origin, x downstream, y up)::

       far field: semicircle of radius R about the trailing edge, then straight to the outlet
   B1 | B2 | B3        upper side: LE→split, split→TE, TE→outlet (wake)
   ---LE-------TE------- outlet    (y = 0: the block faces LE–front and TE–outlet are internal)
   B4 | B5 | B6        lower side, mirrored

The far-field vertex between B1 and B2 sits on the arc where the arc length splits in the ratio
of the two blocks' cell counts, and the outlet line is as long as the wake block needs for the
same spacing, so the cell size is continuous along the far field (a large jump there made even
laminar flow diverge on this machine).  Radial spacing starts at ``first_cell`` on the wall and
grows geometrically; along the airfoil the spacing starts at ``le_cell`` and is continuous over
the split and into the wake.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from .foam import digits, write_foam_file
from .geometry import naca4

__all__ = ["MeshLevel", "LEVELS", "write_block_mesh", "cell_count"]


@dataclass(frozen=True)
class MeshLevel:
    """Parameters of a C-grid.

    ``first_cell`` is the wall-normal height of the first cell (chords); ``n_front``, ``n_aft``,
    ``n_wake`` the cells along LE→split, split→TE and TE→outlet; ``n_radial`` the cells from the
    wall to the far field at ``radius`` chords; ``le_cell`` the spacing at the leading edge.
    """

    name: str
    first_cell: float
    n_front: int
    n_aft: int
    n_wake: int
    n_radial: int
    radius: float = 16.0
    le_cell: float = 0.004
    x_split: float = 0.3
    span: float = 0.1
    wake_cell: float = 0.01
    wake_length: float = 15.0

    def __post_init__(self) -> None:
        if not 0 < self.first_cell < 0.05:
            raise ValueError(
                f"mesh {self.name}: first_cell {self.first_cell} must lie in (0, 0.05)"
            )
        if min(self.n_front, self.n_aft, self.n_wake, self.n_radial) < 4:
            raise ValueError(f"mesh {self.name}: every cell count must be >= 4")
        if self.radius < 3:
            raise ValueError(
                f"mesh {self.name}: far-field radius {self.radius} must be >= 3 chords"
            )


LEVELS = {
    "tiny": MeshLevel("tiny", 1e-3, 12, 16, 14, 20, radius=8.0, le_cell=0.01, wake_length=7.0),
    "coarse": MeshLevel("coarse", 1e-4, 35, 50, 45, 55),
    "medium": MeshLevel("medium", 5e-5, 55, 80, 65, 85, le_cell=0.0025),
    # 1.5× the medium's cells in each direction, its first cell the paper's (§6: 2.15e-5 c)
    "fine": MeshLevel("fine", 2.15e-5, 83, 120, 98, 128, le_cell=0.0025 / 1.5),
}


def cell_count(level: MeshLevel) -> int:
    return 2 * (level.n_front + level.n_aft + level.n_wake) * level.n_radial


def _ratio(length: float, n: int, first: float) -> float:
    """Cell-to-cell ratio r with first·(rⁿ − 1)/(r − 1) = length."""
    if abs(first * n - length) < 1e-12 * length:
        return 1.0
    f = lambda r: first * (r**n - 1) / (r - 1) - length  # noqa: E731
    lo, hi = (1.0 + 1e-12, 2.0) if first * n < length else (0.2, 1.0 - 1e-12)
    while f(hi) < 0 and hi < 1e3:
        hi *= 1.5
    return brentq(f, lo, hi, xtol=1e-14)


def _expansion(length: float, n: int, first: float) -> float:
    """blockMesh expansion ratio (last/first cell) for a geometric edge starting at ``first``."""
    return _ratio(length, n, first) ** (n - 1)


def _arc_length(points: np.ndarray) -> float:
    return float(np.sum(np.hypot(*np.diff(points, axis=0).T)))


def _patch_list(patches: list[tuple[str, str, list[list[int]]]]) -> list:
    """blockMesh's ``boundary``: a list of named dictionaries."""
    return [(name, {"type": kind, "faces": faces}) for name, kind, faces in patches]


def write_block_mesh(path: Path, airfoil: str, level: MeshLevel) -> dict[str, float]:
    """Write ``system/blockMeshDict`` for ``airfoil`` at ``level``; return mesh facts."""
    upper, lower = naca4(airfoil, 201)
    R, L = level.radius, level.span
    xs = level.x_split
    iu = int(np.argmin(np.abs(upper[:, 0] - xs)))
    il = int(np.argmin(np.abs(lower[:, 0] - xs)))
    U_pt, L_pt = upper[iu], lower[il]
    nf, na, nw, nr = level.n_front, level.n_aft, level.n_wake, level.n_radial
    # the far-field vertex above the split point sits straight above it, so that the radial
    # block edges leave the airfoil (nearly) normal to it; the far-field spacing is kept
    # continuous by grading the outer edges instead
    phi_u = float(np.arccos((xs - 1.0) / R))
    x_out = 1.0 + level.wake_length
    far_cell = R * (phi_u - np.pi / 2) / na  # uniform over the short arc above the aft block
    # 2-D vertices (z = 0); the z = span copies follow with index + 12
    v = {
        "LE": (0.0, 0.0),
        "U": tuple(U_pt),
        "TE": (1.0, 0.0),
        "Lo": tuple(L_pt),
        "F": (1.0 - R, 0.0),
        "FU": (1.0 + R * np.cos(phi_u), R * np.sin(phi_u)),
        "FT": (1.0, R),
        "OT": (x_out, R),
        "OM": (x_out, 0.0),
        "OB": (x_out, -R),
        "FB": (1.0, -R),
        "FL": (1.0 + R * np.cos(phi_u), -R * np.sin(phi_u)),
    }
    names = list(v)
    idx = {k: i for i, k in enumerate(names)}
    verts = [(*v[k], 0.0) for k in names] + [(*v[k], L) for k in names]

    def hexv(a0, a1, f1, f0):
        q = [idx[a0], idx[a1], idx[f1], idx[f0]]
        return q + [i + 12 for i in q]

    # spacing along the airfoil: from le_cell at LE to the split, continuous into the aft part
    # and on into the wake
    len_front_u = _arc_length(upper[: iu + 1])
    len_front_l = _arc_length(lower[: il + 1])
    len_aft_u = _arc_length(upper[iu:])
    len_aft_l = _arc_length(lower[il:])
    r_front = _ratio(len_front_u, nf, level.le_cell)
    split_cell = level.le_cell * r_front ** (nf - 1)
    e_front = r_front ** (nf - 1)
    e_front_l = _expansion(len_front_l, nf, level.le_cell)
    e_aft = _expansion(len_aft_u, na, split_cell)
    e_aft_l = _expansion(len_aft_l, na, level.le_cell * e_front_l)
    te_cell = split_cell * e_aft
    e_wake = _expansion(x_out - 1.0, nw, te_cell)

    # radial: first_cell at the wall on every radial edge (each edge has its own length)
    def radial(p, q):
        return _expansion(float(np.hypot(*(np.array(q) - np.array(p)))), nr, level.first_cell)

    e_le = radial(v["LE"], v["F"])
    e_u = radial(v["U"], v["FU"])
    e_lo = radial(v["Lo"], v["FL"])
    e_te_t = radial(v["TE"], v["FT"])
    e_te_b = radial(v["TE"], v["FB"])
    # at the outlet the wake needs no wall resolution: start there at wake_cell, not first_cell
    # (thin cells a chord long at the outlet made the steady solver diverge)
    e_out = _expansion(float(R), nr, max(level.first_cell, level.wake_cell))

    e_far_front = 1.0 / _expansion(R * (np.pi - phi_u), nf, far_cell)  # coarse at F, fine at FU
    e_far_wake = _expansion(x_out - 1.0, nw, far_cell)  # fine at FT, coarse at the outlet

    def grading(e_in, e_outer, e_r0, e_r1):
        # blockMesh edge order: x1 (0-1, 3-2, 7-6, 4-5), x2 (0-3, 1-2, 5-6, 4-7), x3 (4 × 1)
        return [e_in, e_outer, e_outer, e_in, e_r0, e_r1, e_r1, e_r0, 1, 1, 1, 1]

    blocks = [
        # (vertices, cells along, grading)
        (hexv("LE", "U", "FU", "F"), nf, grading(e_front, e_far_front, e_le, e_u)),
        (hexv("U", "TE", "FT", "FU"), na, grading(e_aft, 1, e_u, e_te_t)),
        (hexv("TE", "OM", "OT", "FT"), nw, grading(e_wake, e_far_wake, e_te_t, e_out)),
        (hexv("Lo", "LE", "F", "FL"), nf, grading(1 / e_front_l, 1 / e_far_front, e_lo, e_le)),
        (hexv("TE", "Lo", "FL", "FB"), na, grading(1 / e_aft_l, 1, e_te_b, e_lo)),
        (hexv("OM", "TE", "FB", "OB"), nw, grading(1 / e_wake, 1 / e_far_wake, e_out, e_te_b)),
    ]
    block_list: list = []
    for q, n, gr in blocks:
        block_list += ["hex", list(q), [n, nr, 1], "edgeGrading", [digits(g, ".8g") for g in gr]]

    def point(x, y, z):
        return [digits(x, ".8f"), digits(y, ".8f"), digits(z, "g")]

    def poly(a, b, pts, z):
        return ["polyLine", a, b, [point(x, y, z) for x, y in pts[1:-1]]]

    def arc(a, b, angle, z):
        return ["arc", a, b, point(1.0 + R * np.cos(angle), R * np.sin(angle), z)]

    edges: list = []
    for off, z in ((0, 0.0), (12, L)):
        for edge in (
            poly(idx["LE"] + off, idx["U"] + off, upper[: iu + 1], z),
            poly(idx["U"] + off, idx["TE"] + off, upper[iu:], z),
            poly(idx["Lo"] + off, idx["LE"] + off, lower[: il + 1][::-1], z),
            poly(idx["TE"] + off, idx["Lo"] + off, lower[il:][::-1], z),
            arc(idx["F"] + off, idx["FU"] + off, (np.pi + phi_u) / 2, z),
            arc(idx["FU"] + off, idx["FT"] + off, (phi_u + np.pi / 2) / 2, z),
            arc(idx["FL"] + off, idx["F"] + off, -(np.pi + phi_u) / 2, z),
            arc(idx["FB"] + off, idx["FL"] + off, -(phi_u + np.pi / 2) / 2, z),
        ):
            edges += edge  # blockMesh's edges: one flat list of (kind, start, end, points)

    def face(q, which):
        sel = {
            "inner": (0, 1, 5, 4),
            "outer": (3, 7, 6, 2),
            "x1max": (1, 2, 6, 5),
            "x1min": (0, 4, 7, 3),
            "front": (0, 3, 2, 1),
            "back": (4, 5, 6, 7),
        }[which]
        return [q[i] for i in sel]

    airfoil_faces = [face(blocks[i][0], "inner") for i in (0, 1, 3, 4)]
    far_faces = [face(b[0], "outer") for b in blocks]
    far_faces += [face(blocks[2][0], "x1max"), face(blocks[5][0], "x1min")]
    fb_faces = [face(b[0], w) for b in blocks for w in ("front", "back")]
    entries = {
        "convertToMeters": 1,
        "vertices": [[digits(c, ".10g") for c in p] for p in verts],
        "blocks": block_list,
        "edges": edges,
        "boundary": _patch_list(
            [
                ("airfoil", "wall", airfoil_faces),
                ("farfield", "patch", far_faces),
                ("frontAndBack", "empty", fb_faces),
            ]
        ),
        "mergePatchPairs": [],
    }
    write_foam_file(Path(path), entries)
    return {
        "cells": cell_count(level),
        "first_cell": level.first_cell,
        "le_cell": level.le_cell,
        "split_cell": split_cell,
        "te_cell": te_cell,
        "far_field_cell": far_cell,
        "outlet_x": x_out,
        "radius": R,
        "span": L,
    }
