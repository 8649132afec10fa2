"""What every figure shares: writing PNG and PDF reproducibly, the angle grid of a fitted polar
and its label."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["save", "angle_grid", "polar_label"]


def save(fig: plt.Figure, stem: Path) -> list[Path]:
    """Write ``stem.png`` and ``stem.pdf``; return the paths."""
    stem.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for ext in ("png", "pdf"):
        path = stem.with_suffix(f".{ext}")
        # no creation date in the PDF: a rerun reproduces the same bytes
        meta = {"CreationDate": None} if ext == "pdf" else {}
        fig.savefig(path, dpi=150, bbox_inches="tight", metadata=meta)
        out.append(path)
    plt.close(fig)
    return out


def angle_grid(fit, step_deg: float = 0.1, margin_deg: float = 0.0) -> np.ndarray:
    lo = fit.alpha_min + np.radians(margin_deg)
    hi = fit.alpha_max - np.radians(margin_deg)
    return np.arange(lo, hi + 1e-12, np.radians(step_deg))


def polar_label(fit) -> str:
    p = fit.polar
    re = f", Re = {p.reynolds:.3g}" if p.reynolds else ""
    return f"{p.airfoil or 'polar'}{re}"
