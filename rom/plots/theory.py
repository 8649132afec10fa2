"""The paper's figures of the theory on a fitted polar: Figs 4–8, 9(a) and 12 (§5, §6)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .common import (
    angle_grid,
    band_label,
    draw_band,
    fit_axis_to_values,
    has_band,
    polar_label,
    shade_validity,
    stall_aware_label,
)

__all__ = [
    "fig4_curvature",
    "fig5a_static",
    "fig7_separation",
    "fig5b_thrust",
    "fig6_pitch_thrust",
    "fig8_added_mass",
    "fig9a_mean_lift",
    "fig12_lesp",
]


def fig4_curvature(fit) -> plt.Figure:
    """Fig. 4: the steady lift curve with the sign of its curvature C''_L,s shaded."""
    a = angle_grid(fit)
    deg = np.degrees(a)
    fig, ax = plt.subplots(figsize=(7, 4.2))
    d2 = fit.cl(a, 2)
    ax.fill_between(
        deg,
        0,
        1,
        where=d2 > 0,
        transform=ax.get_xaxis_transform(),
        color="tab:green",
        alpha=0.15,
        label=r"$C''_{L,s}>0$: lift enhancement",
    )
    ax.fill_between(
        deg,
        0,
        1,
        where=d2 < 0,
        transform=ax.get_xaxis_transform(),
        color="tab:red",
        alpha=0.12,
        label=r"$C''_{L,s}<0$: lift deficiency",
    )
    ax.plot(fit.polar.alpha_deg, fit.polar.cl, "k.", ms=4, label="data")
    ax.plot(deg, fit.cl(a), "k-", lw=1.5, label="smoothing cubic spline")
    ext = fit.extrema()
    for x in ext["peaks_deg"]:
        ax.axvline(x, color="tab:red", lw=0.8, ls="--")
    for x in ext["troughs_deg"]:
        ax.axvline(x, color="tab:green", lw=0.8, ls="--")
    ax.set_xlabel(r"$\alpha$ (deg)")
    ax.set_ylabel(r"$C_{L,s}$")
    ax.set_title(f"Curvature of the steady lift curve, {polar_label(fit)}")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    return fig


def fig5a_static(fit, table: pd.DataFrame | None = None) -> plt.Figure:
    """Fig. 5(a): C_L, C_D, C_L tan α, the suction C_S (5.16) and k_S (5.17) against α; with a
    plunge table that carries them, the bands of C_L,s and k_S over the ensemble of fits."""
    a = angle_grid(fit)
    deg = np.degrees(a)
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    (line,) = ax.plot(deg, fit.cl(a), label=r"$C_L$")
    if table is not None and has_band(table, "CL_s"):
        draw_band(
            ax, table["alpha_deg"], table, "CL_s", line.get_color(), rf"$C_L$, {band_label()}"
        )
    ax.plot(deg, fit.cd(a), label=r"$C_D$")
    ax.plot(deg, fit.cl(a) * np.tan(a), label=r"$C_L\tan\alpha$")
    ax.plot(deg, fit.suction(a), label=r"$C_S$ (5.16)")
    ax.set_xlabel(r"$\alpha$ (deg)")
    ax.set_ylabel("coefficient")
    ax.grid(alpha=0.3)
    ax2 = ax.twinx()
    ax2.plot(deg, fit.ks(a), "k--", label=r"$k_S$ (5.17)")
    if table is not None and has_band(table, "k_S"):
        draw_band(ax2, table["alpha_deg"], table, "k_S", "k", rf"$k_S$, {band_label()}")
    ax2.axhline(2 * np.pi, color="grey", lw=0.8, ls=":")
    ax2.set_ylabel(r"$k_S$")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper left")
    ax.set_title(
        f"Static polar and suction parameter, {polar_label(fit)} "
        f"($C_{{D,f}}$ = {fit.cd_friction:.4f})"
    )
    return fig


def fig7_separation(table: pd.DataFrame, fit) -> plt.Figure:
    """Fig. 7: Kirchhoff's x0(α) and the mean separation x̄_s under plunging
    (:func:`rom.analysis.tables.separation_table`): the paper's series (shaded where its
    verdict is not ``valid``; drawn only inside the chord, where x̄_s can lie) and the
    stall-aware ROM at finite amplitude."""
    deg = table["alpha_deg"].to_numpy()
    a_eff, k = float(table["a_eff_deg"].iloc[0]), float(table["k"].iloc[0])
    fig, ax = plt.subplots(figsize=(7, 4.2))
    if "validity_xs" in table:
        shade_validity(ax, deg, table["validity_xs"])
    ax.plot(deg, table["x0"], "k-", label=r"$x_0(\alpha)$ (5.21)")
    series = table["xs_mean"].to_numpy(dtype=float)
    ax.plot(
        deg,
        np.where((series >= 0) & (series <= 1), series, np.nan),
        "tab:blue",
        label=rf"$\bar x_s$, plunging, $A_{{eff}}$ = {a_eff:.3g}°, $k$ = {k:g} "
        r"(series, O($\epsilon^2$))",
    )
    if "xs_mean_stall_aware" in table:
        ax.plot(
            deg,
            table["xs_mean_stall_aware"],
            color="tab:purple",
            lw=1.4,
            label=rf"$\bar x_s$, {stall_aware_label(table)}",
        )
    clipped = table["x0_clipped"].to_numpy().astype(bool)
    if clipped.any():
        ax.plot(
            deg[clipped],
            table["x0"][clipped],
            "x",
            color="tab:red",
            ms=3,
            label="x0 clipped to [0, 1]",
        )
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel("separation point / chord")
    ax.set_title(f"Steady and mean separation point, {polar_label(fit)}")
    ax.legend(fontsize=7, loc="lower center")  # the curves leave the middle free
    ax.grid(alpha=0.3)
    return fig


def fig5b_thrust(table: pd.DataFrame, title: str = "") -> plt.Figure:
    """Fig. 5(b): χ_T of plunging vs α*: total, (5.14) alone, no suction, full suction (the
    series, shaded where its drag verdict is not ``valid``), and the stall-aware ROM at finite
    amplitude."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    a = table["alpha_deg"]
    if "validity_CD" in table:
        shade_validity(ax, a, table["validity_CD"])
    ax.plot(a, table["chi_T_total"], "k-", lw=1.8, label=r"total, $k_S(\alpha)$: (5.14)+(5.18)")
    ax.plot(a, table["chi_T_5_14"], "tab:blue", label=r"(5.14), no $k_S$-derivatives")
    ax.plot(a, table["chi_T_no_suction"], "tab:orange", label=r"no suction, $k_S=0$")
    ax.plot(a, table["chi_T_full_suction"], "tab:green", label=r"full suction, $k_S=2\pi$")
    if "chi_T_stall_aware" in table:
        ax.plot(
            a,
            table["chi_T_stall_aware"],
            color="tab:purple",
            lw=1.4,
            label=stall_aware_label(table),
        )
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"$\chi_T$ (> 0: thrust)")
    ax.set_title(f"Thrust control parameter of plunging{title}")
    ax.legend(fontsize=7, loc="lower right")  # past stall the curves stay above it
    ax.grid(alpha=0.3)
    return fig


def _shade_worst(ax, table: pd.DataFrame, column: str) -> None:
    """Shade the α* where the series' verdict ``column`` is not ``valid`` for at least one of
    the table's curves (several k and pitch axes share an α* axis)."""
    if column not in table:
        return
    rank = {"valid": 0, "caution": 1, "invalid": 2}
    worst = table.groupby("alpha_deg")[column].agg(lambda v: max(v, key=rank.__getitem__))
    shade_validity(ax, worst.index.to_numpy(), worst.to_numpy())


def fig6_pitch_thrust(table: pd.DataFrame, title: str = "") -> plt.Figure:
    """Fig. 6: χ_T of pitching vs α* for several k and pitch axes."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    _shade_worst(ax, table, "validity_CD")
    styles = ["-", "--", ":", "-."]
    groups = list(table.groupby("k"))
    for i, (k, g) in enumerate(groups):
        # where χ_T hardly depends on k the curves coincide: each later k thinner, on top
        width = 1.2 + 1.6 * (len(groups) - 1 - i) / max(len(groups) - 1, 1)
        for j, (a, h) in enumerate(g.groupby("hinge_a")):
            ax.plot(
                h["alpha_deg"],
                h["chi_T"],
                styles[j % 4],
                color=f"C{i}",
                lw=width,
                label=f"k = {k:g}, a = {a:g}",
            )
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"$\chi_T$ of pitching (> 0: thrust)")
    ax.set_title(f"Thrust control parameter of pitching{title}")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    return fig


def fig8_added_mass(table: pd.DataFrame, title: str = "") -> plt.Figure:
    """Fig. 8: added-mass part of χ_T of pitching vs α* at several reduced frequencies."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    _shade_worst(ax, table, "validity_CD")
    for k, g in table.groupby("k"):
        ax.plot(g["alpha_deg"], g["chi_T_added_mass"], label=f"k = {k:g}")
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"added-mass $\chi_T$")
    ax.set_title(f"Added-mass thrust of pitching (τ_v = 0){title}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig9a_mean_lift(fit, table: pd.DataFrame, cfd: pd.DataFrame | None = None) -> plt.Figure:
    """Fig. 9(a): the steady lift curve and the mean lift of plunging: the paper's series
    (shaded where its lift verdict is not ``valid``), the stall-aware ROM at finite amplitude,
    and CFD if any."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    if "validity_CL" in table:
        shade_validity(ax, table["alpha_deg"], table["validity_CL"])
    a = np.radians(table["alpha_deg"].to_numpy())
    ax.plot(table["alpha_deg"], fit.cl(a), "k-", label=r"steady $C_{L,s}$ (smoothing spline)")
    # the polar's own points in the plotted range: how far the smoothed curve departs from them
    pa = np.degrees(fit.polar.alpha)
    shown = (pa >= table["alpha_deg"].min() - 1e-9) & (pa <= table["alpha_deg"].max() + 1e-9)
    ax.plot(
        pa[shown],
        fit.polar.cl[shown],
        "k.",
        ms=5,
        label="static data" + (" (URANS)" if "OpenFOAM" in (fit.polar.source or "") else ""),
    )
    ax.plot(
        table["alpha_deg"],
        table["CL_mean"],
        "tab:blue",
        label=r"mean $\bar C_L$, plunging (theory, O($\epsilon^2$))",
    )
    draw_band(ax, table["alpha_deg"], table, "CL_mean", "tab:blue", rf"$\bar C_L$, {band_label()}")
    shown = [fit.polar.cl[shown], table["CL_mean"]]
    if "CL_mean_stall_aware" in table:
        ax.plot(
            table["alpha_deg"],
            table["CL_mean_stall_aware"],
            color="tab:purple",
            lw=1.4,
            label=rf"mean $\bar C_L$, {stall_aware_label(table)}",
        )
        shown.append(table["CL_mean_stall_aware"])
    if cfd is not None and len(cfd):
        ax.plot(cfd["alpha_deg"], cfd["CL_mean"], "o", color="tab:red", label="URANS plunging")
        shown.append(cfd["CL_mean"])
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"$C_L$")
    title = f"Lift enhancement and deficiency, {polar_label(fit)}"
    if fit_axis_to_values(ax, *shown):
        title += "\n(the band is clipped at the axes)"
    ax.set_title(title)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig12_lesp(table: pd.DataFrame, critical: float) -> plt.Figure:
    """Fig. 12: LESP (6.1) over the plunging cycle with the critical value."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for a, g in table.groupby("alpha_star_deg"):
        ax.plot(g["t_over_T"], g["lesp"], label=rf"$\alpha^*$ = {a:g}°")
        above = g[g["lesp"] > critical]
        if len(above):
            ax.plot(above["t_over_T"].iloc[0], above["lesp"].iloc[0], "kx")
    ax.axhline(critical, color="k", ls="--", lw=1, label=f"critical LESP {critical:g}")
    ax.set_xlabel("t / T")
    ax.set_ylabel("LESP")
    ax.set_title("Leading-edge suction parameter over the plunging cycle, Theodorsen C(k)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig
