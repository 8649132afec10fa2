"""What every figure shares: writing PNG and PDF reproducibly, the angle grid of a fitted polar
and its label."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

__all__ = [
    "save",
    "angle_grid",
    "polar_label",
    "has_band",
    "band_label",
    "draw_band",
    "band_yerr",
    "fit_axis_to_values",
    "shade_validity",
    "stall_aware_label",
    "static_polar_panels",
]


def stall_aware_label(table) -> str:
    """The legend of the validated route's curve, with the τ̂₁ its table was computed with."""
    tau = float(table["tau1_hat_stall_aware"].iloc[0])
    return rf"stall-aware ROM at finite amplitude (PCHIP, $\hat\tau_1$ = {tau:g})"


def shade_validity(ax, x, levels) -> None:
    """Shade the α* where the paper's series is not valid (``levels``: the table's verdict
    column, :mod:`rom.analysis.validity`): hatched grey where ``invalid``, light where
    ``caution``; each shaded span reaches half a grid step either side of its angles."""
    x = np.asarray(x, dtype=float)
    levels = np.asarray(levels, dtype=object)
    for level, style in (
        ("invalid", {"color": "0.55", "alpha": 0.25, "hatch": "//", "label": "series invalid"}),
        ("caution", {"color": "0.8", "alpha": 0.25, "label": "series: caution"}),
    ):
        where = levels == level
        if where.any():
            ax.fill_between(
                x,
                0,
                1,
                where=where,
                step="mid",
                transform=ax.get_xaxis_transform(),
                lw=0,
                **style,
            )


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


def has_band(table, column: str) -> bool:
    """Whether ``table`` carries the uncertainty band ``<column>_lo``/``_hi`` of a prediction."""
    return f"{column}_lo" in table and f"{column}_hi" in table


def band_label() -> str:
    return "band over the ensemble of fits"


def draw_band(ax, x, table, column: str, color, label: str | None = None) -> None:
    """Shade the band of ``column`` between its ``_lo`` and ``_hi`` columns (if it has one)."""
    if has_band(table, column):
        ax.fill_between(
            x,
            table[f"{column}_lo"],
            table[f"{column}_hi"],
            color=color,
            alpha=0.2,
            lw=0,
            label=label,
        )


def fit_axis_to_values(ax, *values, margin: float = 0.15) -> bool:
    """Set the y-axis to the range of the plotted central ``values`` (with ``margin`` of it
    either side), so that a band far wider than every value (the O(ε²) series on a fit that
    follows the points through the stall drop) does not squash them; return whether any band
    or bar then reaches past the axes (the caller says so in the title)."""
    v = np.concatenate([np.ravel(np.asarray(x, dtype=float)) for x in values])
    v = v[np.isfinite(v)]
    if v.size == 0:
        return False
    lo, hi = float(v.min()), float(v.max())
    pad = margin * (hi - lo) if hi > lo else max(abs(hi), 1.0) * margin
    before = ax.get_ylim()
    ax.set_ylim(lo - pad, hi + pad)
    after = ax.get_ylim()
    return before[0] < after[0] - 1e-12 or before[1] > after[1] + 1e-12


def band_yerr(table, column: str):
    """Error bars (below, above) of ``column`` from its band, or ``None`` without one; a band
    that does not hold the central value (it is not the members' median) clips to zero."""
    if not has_band(table, column):
        return None
    v = table[column].to_numpy()
    below = np.clip(v - table[f"{column}_lo"].to_numpy(), 0.0, None)
    above = np.clip(table[f"{column}_hi"].to_numpy() - v, 0.0, None)
    return np.vstack([below, above])


def static_polar_panels(curves, title: str, from_deg: float | None = None) -> plt.Figure:
    """C_L,s (left) and C_D,s (right) against α of static polars: ``curves`` of (polar,
    matplotlib style, legend), a style with ``error=True`` drawing C_L's standard uncertainty
    (the polar's ``cl_std``) as bars; only angles from ``from_deg`` where given."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, coef, label in ((axes[0], "cl", r"$C_{L,s}$"), (axes[1], "cd", r"$C_{D,s}$")):
        for polar, style, name in curves:
            style = dict(style)
            error = style.pop("error", False)
            keep = polar.alpha_deg >= (from_deg if from_deg is not None else -np.inf)
            x, y = polar.alpha_deg[keep], getattr(polar, coef)[keep]
            if error and coef == "cl" and polar.cl_std is not None:
                ax.errorbar(x, y, yerr=polar.cl_std[keep], capsize=2, label=name, **style)
            else:
                ax.plot(x, y, label=name, **style)
        ax.set_xlabel(r"$\alpha$ (deg)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    return fig
