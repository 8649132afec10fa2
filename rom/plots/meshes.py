"""The figures of the mesh levels: the static polar's mesh sensitivity over the attached
range, each mesh's static polar past stall (with its upward sweep where it has one), and the
mean-lift change of plunging per mesh."""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import pandas as pd

from ..polars import Polar
from .common import static_polar_panels
from .urans import lift_change_panels

__all__ = ["fig_mesh_sensitivity", "mesh_static_polars", "mesh_lift_change"]


def fig_mesh_sensitivity(table: pd.DataFrame, levels: dict) -> plt.Figure:
    """Static C_L and C_D on two mesh levels over the study's angles (top) and the change from
    the campaign's level in per cent (bottom; ``rom.analysis.urans_cases.mesh_sensitivity``)."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True, height_ratios=(2, 1))
    names = {w: f"{v['mesh_level']} ({v['cells']} cells)" for w, v in levels.items()}
    a = table["alpha_deg"]
    for col, c, label in ((0, "CL", r"$C_{L,s}$"), (1, "CD", r"$C_{D,s}$")):
        top, bottom = axes[0, col], axes[1, col]
        top.plot(a, table[f"{c}_base"], "k-o", label=names["base"])
        top.plot(a, table[f"{c}_study"], "s--", color="tab:red", mfc="none", label=names["study"])
        top.set_ylabel(label)
        top.legend(fontsize=8)
        bottom.plot(a, table[f"d{c}_pct"], "s-", color="tab:red")
        bottom.axhline(0, color="grey", lw=0.8)
        bottom.set_ylabel(f"change of {label} (%)")
        bottom.set_xlabel(r"$\alpha$ (deg)")
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
    fig.suptitle("Mesh sensitivity of the static URANS polar (attached range)")
    fig.tight_layout()
    return fig


def mesh_static_polars(
    polars: Mapping[str, Polar], upward: Mapping[str, Polar] | None = None
) -> plt.Figure:
    """C_L,s and C_D,s against α of each mesh's static polar (the one its plunges are scored
    on, solid) and of its upward sweep where it has one (each angle started from the last,
    dashed), one colour a mesh, with each point's standard uncertainty where the polar has it:
    where each mesh's lift drops, and whether the meshes agree on a like history past it."""
    upward = upward or {}
    colours = dict(zip(polars, plt.rcParams["axes.prop_cycle"].by_key()["color"], strict=False))
    solid = dict(marker="o", ms=4, lw=1.2, error=True)
    dashed = dict(ls="--", marker="^", ms=5, mfc="none")
    scored = [
        (polar, dict(solid, color=colours[mesh]), f"{mesh}: scored polar")
        for mesh, polar in polars.items()
    ]
    swept = [
        (polar, dict(dashed, color=colours.get(mesh, "k")), f"{mesh}: upward sweep")
        for mesh, polar in upward.items()
    ]
    return static_polar_panels(
        scored + swept, "The static URANS polar of each mesh: where the lift drops"
    )


def mesh_lift_change(table: pd.DataFrame) -> plt.Figure:
    """ΔC̄_L against α* for each mesh: its URANS (black) and the models on its own polar
    (:func:`rom.analysis.meshes.mesh_validation`), one panel a mesh."""
    return lift_change_panels(
        table,
        "mesh",
        "Mean-lift change of plunging per mesh: URANS and models on its own polar",
        sharey=True,  # the mesh's effect on the truth is what the panels show
    )
