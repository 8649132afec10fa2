"""NACA 4-digit airfoil geometry (closed, sharp trailing edge)."""

from __future__ import annotations

import re

import numpy as np

__all__ = ["naca4", "GeometryError"]


class GeometryError(ValueError):
    """An airfoil the mesh generator cannot make."""


def naca4(designation: str, n: int = 161) -> tuple[np.ndarray, np.ndarray]:
    """Upper and lower surfaces of a NACA 4-digit airfoil of unit chord, LE to TE.

    Cosine spacing with ``n`` points per side; the thickness polynomial uses −0.1036 for a
    closed trailing edge.

    Returns
    -------
    upper, lower
        Arrays of shape (n, 2), both from the leading edge (0, 0) to the trailing edge (1, 0).
    """
    m = re.fullmatch(r"\s*(?:naca)?\s*(\d)(\d)(\d{2})\s*", designation, re.IGNORECASE)
    if not m:
        raise GeometryError(
            f"airfoil {designation!r}: the mesh generator makes NACA 4-digit airfoils only "
            "(e.g. 'NACA 0012')"
        )
    mc, pc, tc = int(m.group(1)) / 100, int(m.group(2)) / 10, int(m.group(3)) / 100
    if not 0.02 <= tc <= 0.4:
        raise GeometryError(f"airfoil {designation!r}: thickness {tc:.0%} outside 2–40 %")
    if mc > 0 and not 0 < pc < 1:
        raise GeometryError(f"airfoil {designation!r}: cambered with no camber position")
    beta = np.linspace(0.0, np.pi, n)
    x = 0.5 * (1 - np.cos(beta))
    yt = 5 * tc * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
    if mc == 0:
        yc = np.zeros_like(x)
        dyc = np.zeros_like(x)
    else:
        front = x < pc
        yc = np.where(
            front,
            mc / pc**2 * (2 * pc * x - x**2),
            mc / (1 - pc) ** 2 * (1 - 2 * pc + 2 * pc * x - x**2),
        )
        dyc = np.where(front, 2 * mc / pc**2 * (pc - x), 2 * mc / (1 - pc) ** 2 * (pc - x))
    th = np.arctan(dyc)
    upper = np.column_stack([x - yt * np.sin(th), yc + yt * np.cos(th)])
    lower = np.column_stack([x + yt * np.sin(th), yc - yt * np.cos(th)])
    upper[0] = lower[0] = (0.0, 0.0)
    upper[-1] = lower[-1] = (1.0, 0.0)
    return upper, lower
