"""The figures of the URANS validation (§6): Figs 9(b), 10, 11, 13, 14, 15, LESP of the cases
(Fig. 12), the static polar's two branches past stall and the regimes' lift change (the
meshes' figures: :mod:`rom.plots.meshes`)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ..kinematics import plunge_angle
from .common import (
    band_label,
    band_yerr,
    draw_band,
    fit_axis_to_values,
    has_band,
    static_polar_panels,
)

__all__ = [
    "fig9b_lift_change",
    "fig10_cycle",
    "fig14_thrust",
    "fig15_spectrum",
    "fig_vorticity",
    "fig12_lesp_cfd",
    "fig_static_hysteresis",
    "regime_lift_change",
    "regime_error_map",
    "lift_change_panels",
]


def fig9b_lift_change(table: pd.DataFrame) -> plt.Figure:
    """Fig. 9(b): mean-lift change of plunging, theory (5.13) on the CFD polar vs URANS."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    x = table["alpha_star_deg"]
    bars = [
        ("dCL_cfd", "URANS plunging − static"),
        ("dCL_theory", "theory (5.13) on the URANS polar"),
    ]
    bars += [
        ("dCL_rom", "ROM (4.17) at the URANS amplitude, same polar"),
        ("dCL_kirchhoff_pchip", "stall-aware ROM (Kirchhoff's lift at the lagged x_s), PCHIP"),
        ("dCL_kirchhoff_pchip_cv", r"the same, $\hat\tau_1$ fitted on the other half of the cases"),
        ("dCL_oye_form_pchip", "stall-aware ROM (Øye's form at the lagged x_s), PCHIP"),
        ("dCL_quasi_steady_polar", r"quasi-steady: static data over $\alpha_{eff}(t)$"),
        ("dCL_oye_pchip", "Øye (1991), PCHIP through the static points"),
        ("dCL_hgm_pchip", "Hansen–Gaunaa–Madsen (2004), PCHIP through the static points"),
    ]
    bars = [(c, lab) for c, lab in bars if c in table]
    w = 0.8 / len(bars)
    for i, (col, label) in enumerate(bars):
        # the bands over the ensemble of fits as error bars, where a model has one
        yerr = band_yerr(table, col)
        ax.bar(
            x + (i - (len(bars) - 1) / 2) * w,
            table[col],
            w,
            label=label,
            yerr=yerr,
            error_kw={"lw": 0.8, "capsize": 1.5},
        )
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"$\bar C_L - C_{L,s}(\alpha^*)$")
    title = "Lift enhancement / deficiency due to plunging"
    clipped = fit_axis_to_values(ax, *(table[c] for c, _ in bars))
    if any(has_band(table, c) for c, _ in bars):
        title += f"\n(error bars: {band_label()}" + ("; clipped at the axes)" if clipped else ")")
    ax.set_title(title)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return fig


def fig10_cycle(fit, plunges: list[dict], alphas=(15.0, 20.0)) -> plt.Figure:
    """Fig. 10: C_L over the last cycle against the quasi-steady C_L,s(α_eff)."""
    chosen = [p for p in plunges if p["alpha_star_deg"] in alphas] or plunges[:2]
    fig, axes = plt.subplots(1, len(chosen), figsize=(6 * len(chosen), 4), squeeze=False)
    for ax, p in zip(axes[0], chosen, strict=True):
        lc = p["last_cycle"]
        t = np.asarray(lc["t_over_T"])
        a_eff = np.radians(p["alpha_star_deg"]) + plunge_angle(2 * np.pi * t, p["H"], p["k"])
        ax.plot(t, lc["Cl"], label="URANS")
        ax.plot(t, fit.cl(a_eff), "--", label=r"quasi-steady $C_{L,s}(\alpha_{eff})$")
        m = p["response_period_cycles"]
        period = "" if m == 1 else f" (period-{m} response: its last {m} cycles)"
        if p.get("response") == "stationary":
            period = " (no period: its last cycle)"
        ax.set_title(rf"$\alpha^*$ = {p['alpha_star_deg']:g}°{period}", fontsize=10)
        ax.set_xlabel("t / T")
        ax.set_ylabel(r"$C_L$")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    return fig


def fig14_thrust(table: pd.DataFrame) -> plt.Figure:
    """Fig. 14: χ_T of plunging, theory (5.14)+(5.18) on the CFD polar vs URANS by (6.2)."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(table["alpha_star_deg"], table["chi_T_theory"], "k-o", label="theory (5.14)+(5.18)")
    draw_band(ax, table["alpha_star_deg"], table, "chi_T_theory", "k", f"theory, {band_label()}")
    if "chi_T_rom" in table:
        ax.plot(
            table["alpha_star_deg"],
            table["chi_T_rom"],
            "^",
            color="tab:green",
            label="ROM (4.17) at the URANS amplitude",
        )
    ax.plot(table["alpha_star_deg"], table["chi_T_cfd"], "s", color="tab:red", label="URANS, (6.2)")
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"$\chi_T$ (> 0: thrust)")
    shown = [table[c] for c in ("chi_T_theory", "chi_T_rom", "chi_T_cfd") if c in table]
    title = "Thrust control parameter of plunging: theory vs URANS"
    if fit_axis_to_values(ax, *shown):
        title += "\n(the band is clipped at the axes)"
    ax.set_title(title)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig15_spectrum(plunges: list[dict], statics: list[dict], alpha: float = 20.0) -> plt.Figure:
    """Fig. 15: lift spectrum of plunging vs the static airfoil at the same angle."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    p = next((x for x in plunges if x["alpha_star_deg"] == alpha), plunges[-1])
    s = next((x for x in statics if x["alpha_deg"] == p["alpha_star_deg"]), None)
    f0 = p["k"] / (np.pi)  # forcing frequency ω/2π with ω = kU/b, U = 1, b = 1/2
    # from the first bin on: the zero-frequency bin holds the removed mean (round-off only)
    ax.semilogy(
        np.asarray(p["spectrum"]["frequency"][1:]) / f0,
        p["spectrum"]["amplitude"][1:],
        label=rf"plunging, $\alpha^*$ = {p['alpha_star_deg']:g}°",
    )
    if s is not None and "spectrum" in s:
        ax.semilogy(
            np.asarray(s["spectrum"]["frequency"][1:]) / f0,
            s["spectrum"]["amplitude"][1:],
            label="static (URANS)",
        )
    ax.set_xlim(0, 6)
    ax.set_xlabel("frequency / forcing frequency")
    ax.set_ylabel(r"$|\hat C_L|$")
    ax.set_title("Lift spectrum: lock-in to the forcing")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig_vorticity(snap: dict, title: str, clip: float = 20.0) -> plt.Figure:
    """Figs 11 and 13: vorticity ω_z c/U over the last plunging cycle (URANS snapshots)."""
    omega = np.asarray(snap["omega"], dtype=float)
    n = len(omega)
    cols = min(n, 4)
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 1.9 * rows + 0.6), squeeze=False)
    # log-spaced levels both ways, and |ω| < 1 left white: the weak far field is interpolation
    # noise of the coarse outer cells, not flow
    pos = np.geomspace(1.0, clip, 9)
    levels = np.concatenate([-pos[::-1], pos])
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    for ax, w, t in zip(axes.ravel(), omega, snap["t_over_T"], strict=False):
        cs = ax.contourf(
            snap["x"], snap["y"], np.clip(w, -clip, clip), levels, cmap="RdBu_r", extend="neither"
        )
        ax.fill(*np.asarray(snap["outline"]).T, color="0.3")
        ax.set_aspect("equal")
        ax.set_title(f"t/T = {t:.3f}", fontsize=9)
        ax.tick_params(labelsize=7)
    ticks = [t for t in (1, 2, 5, 10, 20, 50) if t <= clip]
    fig.colorbar(
        cs,
        ax=axes.ravel().tolist(),
        shrink=0.8,
        label=r"$\omega_z c/U$",
        ticks=[-t for t in ticks[::-1]] + ticks,
    )
    fig.suptitle(title, fontsize=10)
    return fig


def fig12_lesp_cfd(lesp: pd.DataFrame, plunges: list[dict], critical: float) -> plt.Figure:
    """Fig. 12 for the URANS cases: LESP (6.1) of each case's kinematics (``lesp``, from
    :func:`rom.analysis.urans_cases.cases_lesp`) with the critical value, and the case's C_L over
    its last cycle (does the lift break where LESP passes critical?)."""
    by_alpha = {p["alpha_star_deg"]: p for p in plunges}
    fig, ax = plt.subplots(figsize=(7, 4.2))
    right = ax.twinx()
    for i, (a, one) in enumerate(lesp.groupby("alpha_star_deg", sort=False)):
        color = f"C{i}"
        ax.plot(
            one["t_over_T"],
            one["lesp"],
            color=color,
            label=rf"LESP, $\alpha^*$ = {a:g}°",
        )
        lc = by_alpha[a]["last_cycle"]
        right.plot(
            lc["t_over_T"],
            lc["Cl"],
            "--",
            color=color,
            lw=1,
            label=rf"URANS $C_L$, {a:g}°",
        )
    ax.axhline(critical, color="k", ls=":", lw=1, label=f"critical LESP {critical:g}")
    ax.set_xlabel("t / T")
    ax.set_ylabel("LESP (6.1)")
    right.set_ylabel(r"$C_L$ (URANS, dashed)")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = right.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="lower left")
    ax.set_title("LESP over the plunging cycle and the URANS lift")
    ax.grid(alpha=0.3)
    return fig


def fig_static_hysteresis(campaign, up, down, branch_deg: list[float]) -> plt.Figure:
    """The static hysteresis loop past stall: C_L and C_D of the upward and the
    downward branch (``rom.polars.urans.branch_polar``) over their angles ``branch_deg`` and
    two degrees below, against the campaign's polar, whose angles each started afresh."""
    return static_polar_panels(
        [
            (campaign, dict(color="k", marker="x", ls="none", ms=7), "campaign (fresh starts)"),
            (up, dict(color="tab:blue", marker="^", ls="-"), "upward sweep"),
            (down, dict(color="tab:red", marker="v", ls="--"), "downward sweep"),
        ],
        "Static URANS polar past stall: the two branches",
        from_deg=min(branch_deg) - 2.0,
    )


# the models the regime figures draw: column of the regime table, legend, marker
REGIME_MODELS = (
    ("dCL_theory", "theory (5.13), spline", "s"),
    ("dCL_kirchhoff_pchip", "stall-aware ROM, PCHIP, paper's τ̂₁", "o"),
    # τ̂₁ fitted on other cases than the one drawn: other regimes, or the other half of a mesh's
    ("dCL_kirchhoff_pchip_cv", "stall-aware ROM, PCHIP, τ̂₁ cross-validated", "D"),
    ("dCL_oye_pchip", "Øye (1991), PCHIP", "^"),
    ("dCL_hgm_pchip", "Hansen–Gaunaa–Madsen (2004), PCHIP", "v"),
    ("dCL_quasi_steady_polar", "quasi-steady polar", "x"),
)


def lift_change_panels(
    table: pd.DataFrame, by: str, title: str, sharey: bool = False
) -> plt.Figure:
    """ΔC̄_L against α*, one panel for each value of ``by`` (a regime of (k, A_eff), a mesh):
    the URANS (black) and the models, from a validation table's scored rows; ``sharey``: one
    ΔC̄_L axis for all (where the panels are to be read against each other)."""
    scored = table[table["scored"].astype(bool)]
    groups = list(dict.fromkeys(scored[by]))
    n = max(len(groups), 1)
    cols = min(n, 3)
    rows = -(-n // cols)
    fig, axes = plt.subplots(
        rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False, sharey=sharey
    )
    span = (scored["alpha_star_deg"].min() - 1, scored["alpha_star_deg"].max() + 1)
    for ax, group in zip(axes.flat, groups, strict=False):
        g = scored[scored[by] == group].sort_values("alpha_star_deg")
        x = g["alpha_star_deg"]
        for i, (col, label, marker) in enumerate(REGIME_MODELS):  # a model's colour in all
            if col in g and g[col].notna().any():
                ax.plot(x, g[col], marker=marker, ms=4, lw=0.9, color=f"C{i}", label=label)
        ax.plot(x, g["dCL_cfd"], "k*", ms=9, label="URANS", zorder=5)
        # a case the group's polar cannot score but whose static lift at α* it has
        off = table[~table["scored"].astype(bool) & (table[by] == group)]
        if "dCL_cfd" in off and off["dCL_cfd"].notna().any():
            ax.plot(
                off["alpha_star_deg"],
                off["dCL_cfd"],
                "*",
                mfc="none",
                mec="k",
                ms=9,
                label="URANS, not scored (its oscillation leaves the polar)",
                zorder=5,
            )
        ax.axhline(0, color="grey", lw=0.7)
        ax.set_title(str(group), fontsize=10)
        ax.set_xlim(*span)  # every panel on the same α* axis
        ax.set_xlabel(r"$\alpha^*$ (deg)")
        ax.set_ylabel(r"$\Delta\bar C_L$")
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(groups) :]:
        ax.axis("off")
    legend = {}  # every panel's entries, once (one panel may have what another lacks)
    for ax in axes.flat:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            legend.setdefault(label, handle)
    fig.legend(
        legend.values(), legend.keys(), loc="lower center", ncol=4, fontsize=7, frameon=False
    )
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.08, 1, 0.96))
    return fig


def regime_lift_change(table: pd.DataFrame) -> plt.Figure:
    """ΔC̄_L against α* for each regime of (k, A_eff): the URANS (black) and the models on the
    URANS polar (:func:`rom.analysis.regimes.regime_validation`), one panel a regime."""
    return lift_change_panels(
        table, "regime", "Mean-lift change of plunging per regime: URANS (coarse mesh) and models"
    )


def regime_error_map(ranking: pd.DataFrame) -> plt.Figure:
    """Each model's RMS error of ΔC̄_L per regime of (k, A_eff) (columns, and ``all``): where
    each model holds (:func:`rom.analysis.regimes.regime_validation`)."""
    wanted = [c for c, _, _ in REGIME_MODELS]
    names = {c: label for c, label, _ in REGIME_MODELS}
    r = ranking[ranking["column"].isin(wanted)]
    regimes = list(dict.fromkeys(r["regime"]))
    models = [c for c in wanted if c in set(r["column"])]
    grid = np.full((len(models), len(regimes)), np.nan)
    cases = [""] * len(regimes)
    for j, regime in enumerate(regimes):
        g = r[r["regime"] == regime].set_index("column")
        n = int(g["cases"].iloc[0])
        cases[j] = f"{regime}\n({n} case{'s' if n != 1 else ''})"
        for i, m in enumerate(models):
            if m in g.index:
                grid[i, j] = g.loc[m, "rms_dCL"]
    fig, ax = plt.subplots(figsize=(1.6 * len(regimes) + 3.5, 0.55 * len(models) + 1.8))
    im = ax.imshow(grid, cmap="viridis_r", aspect="auto", vmin=0.0)
    for i in range(len(models)):
        for j in range(len(regimes)):
            if np.isfinite(grid[i, j]):
                ax.text(
                    j,
                    i,
                    f"{grid[i, j]:.3f}",
                    ha="center",
                    va="center",
                    fontsize=8,
                    color="w" if grid[i, j] > 0.6 * np.nanmax(grid) else "k",
                )
    ax.set_xticks(range(len(regimes)), cases, fontsize=7)
    ax.set_yticks(range(len(models)), [names[m] for m in models], fontsize=8)
    fig.colorbar(im, ax=ax, label=r"RMS error of $\Delta\bar C_L$")
    ax.set_title("Where each model holds: its error per regime (URANS, coarse mesh)")
    fig.tight_layout()
    return fig
