"""Figures of the analysis (matplotlib, no display needed)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

__all__ = ["verification_figure", "save"]

_GROUP = ["curve", "motion", "phase_deg", "suction", "tau_v", "lift_dynamics", "output"]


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


def verification_figure(table: pd.DataFrame) -> plt.Figure:
    """|simulated − predicted| cycle-mean change vs ε, derived and printed, with slopes 2 and 3."""
    outputs = ["lift", "drag", "separation"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), sharey=True)
    eps = np.array(sorted(table["eps"].unique()))
    for ax, out in zip(axes, outputs, strict=True):
        sub = table[table["output"] == out]
        for _, g in sub.groupby(_GROUP):
            g = g.sort_values("eps")
            d = g["err_derived"].abs().to_numpy()
            if np.all(d > 0):
                ax.loglog(g["eps"], d, color="tab:blue", alpha=0.15, lw=0.8)
            disc = (g["derived_over_eps2"] - g["printed_over_eps2"]).abs().max()
            if disc > 1e-9:
                ax.loglog(g["eps"], g["err_printed"].abs(), color="tab:red", alpha=0.15, lw=0.8)
        ref = 1e-3 * (eps / eps[-1]) ** 2
        ax.loglog(eps, ref, "k--", lw=1.2, label="slope 2")
        ax.loglog(eps, 1e-5 * (eps / eps[-1]) ** 3, "k:", lw=1.5, label="slope 3")
        ax.plot([], [], color="tab:blue", label="derived (this engine)")
        ax.plot([], [], color="tab:red", label="printed (paper), where it differs")
        ax.set_xticks(eps)
        ax.set_xticklabels([f"{e:g}" for e in eps])
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
        ax.set_title(f"mean {out}")
        ax.set_xlabel(r"$\epsilon$")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel(r"|simulated $-$ predicted| change of the cycle mean")
    axes[-1].legend(loc="lower right", fontsize=8)
    fig.suptitle(
        "Averaged formulas against brute-force simulation of the ROM (4.17), scaling (5.2)"
    )
    return fig


def _grid(fit, step_deg: float = 0.1, margin_deg: float = 0.0) -> np.ndarray:
    lo = fit.alpha_min + np.radians(margin_deg)
    hi = fit.alpha_max - np.radians(margin_deg)
    return np.arange(lo, hi + 1e-12, np.radians(step_deg))


def _label(fit) -> str:
    p = fit.polar
    re = f", Re = {p.reynolds:.3g}" if p.reynolds else ""
    return f"{p.airfoil or 'polar'}{re}"


def fig4_curvature(fit) -> plt.Figure:
    """Fig. 4: the steady lift curve with the sign of its curvature C''_L,s shaded."""
    a = _grid(fit)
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
    ax.set_title(f"Curvature of the steady lift curve, {_label(fit)}")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    return fig


def fig5a_static(fit) -> plt.Figure:
    """Fig. 5(a): C_L, C_D, C_L tan α, the suction C_S (5.16) and k_S (5.17) against α."""
    a = _grid(fit)
    deg = np.degrees(a)
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    ax.plot(deg, fit.cl(a), label=r"$C_L$")
    ax.plot(deg, fit.cd(a), label=r"$C_D$")
    ax.plot(deg, fit.cl(a) * np.tan(a), label=r"$C_L\tan\alpha$")
    ax.plot(deg, fit.suction(a), label=r"$C_S$ (5.16)")
    ax.set_xlabel(r"$\alpha$ (deg)")
    ax.set_ylabel("coefficient")
    ax.grid(alpha=0.3)
    ax2 = ax.twinx()
    ax2.plot(deg, fit.ks(a), "k--", label=r"$k_S$ (5.17)")
    ax2.axhline(2 * np.pi, color="grey", lw=0.8, ls=":")
    ax2.set_ylabel(r"$k_S$")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper left")
    ax.set_title(
        f"Static polar and suction parameter, {_label(fit)} ($C_{{D,f}}$ = {fit.cd_friction:.4f})"
    )
    return fig


def fig7_separation(table: pd.DataFrame, fit) -> plt.Figure:
    """Fig. 7: Kirchhoff's x0(α) and the mean separation x̄_s under plunging
    (:func:`rom.pipeline.separation_table`)."""
    deg = table["alpha_deg"].to_numpy()
    a_eff, k = float(table["a_eff_deg"].iloc[0]), float(table["k"].iloc[0])
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(deg, table["x0"], "k-", label=r"$x_0(\alpha)$ (5.21)")
    ax.plot(
        deg,
        np.clip(table["xs_mean"], -0.2, 1.2),
        "tab:blue",
        label=rf"$\bar x_s$, plunging, $A_{{eff}}$ = {a_eff:.3g}°, $k$ = {k:g}",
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
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel("separation point / chord")
    ax.set_title(f"Steady and mean separation point, {_label(fit)}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig5b_thrust(table: pd.DataFrame, title: str = "") -> plt.Figure:
    """Fig. 5(b): χ_T of plunging vs α*: total, (5.14) alone, no suction, full suction."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    a = table["alpha_deg"]
    ax.plot(a, table["chi_T_total"], "k-", lw=1.8, label=r"total, $k_S(\alpha)$: (5.14)+(5.18)")
    ax.plot(a, table["chi_T_5_14"], "tab:blue", label=r"(5.14), no $k_S$-derivatives")
    ax.plot(a, table["chi_T_no_suction"], "tab:orange", label=r"no suction, $k_S=0$")
    ax.plot(a, table["chi_T_full_suction"], "tab:green", label=r"full suction, $k_S=2\pi$")
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"$\chi_T$ (> 0: thrust)")
    ax.set_title(f"Thrust control parameter of plunging{title}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig6_pitch_thrust(table: pd.DataFrame, title: str = "") -> plt.Figure:
    """Fig. 6: χ_T of pitching vs α* for several k and pitch axes."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    styles = ["-", "--", ":", "-."]
    for i, (k, g) in enumerate(table.groupby("k")):
        for j, (a, h) in enumerate(g.groupby("hinge_a")):
            ax.plot(
                h["alpha_deg"],
                h["chi_T"],
                styles[j % 4],
                color=f"C{i}",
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
    for k, g in table.groupby("k"):
        ax.plot(g["alpha_deg"], g["chi_T_added_mass"], label=f"k = {k:g}")
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"added-mass $\chi_T$")
    ax.set_title(f"Added-mass thrust of pitching (τ_v = 0){title}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig9a_mean_lift(fit, table: pd.DataFrame, cfd: pd.DataFrame | None = None) -> plt.Figure:
    """Fig. 9(a): the steady lift curve and the mean lift of plunging (theory, and CFD if any)."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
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
    if cfd is not None and len(cfd):
        ax.plot(cfd["alpha_deg"], cfd["CL_mean"], "o", color="tab:red", label="URANS plunging")
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"$C_L$")
    ax.set_title(f"Lift enhancement and deficiency, {_label(fit)}")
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
        ("dCL_quasi_steady_polar", r"quasi-steady: static data over $\alpha_{eff}(t)$"),
    ]
    bars = [(c, lab) for c, lab in bars if c in table]
    w = 0.8 / len(bars)
    for i, (col, label) in enumerate(bars):
        ax.bar(x + (i - (len(bars) - 1) / 2) * w, table[col], w, label=label)
    ax.axhline(0, color="grey", lw=0.8)
    ax.set_xlabel(r"$\alpha^*$ (deg)")
    ax.set_ylabel(r"$\bar C_L - C_{L,s}(\alpha^*)$")
    ax.set_title("Lift enhancement / deficiency due to plunging")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig10_cycle(fit, plunges: list[dict], alphas=(15.0, 20.0)) -> plt.Figure:
    """Fig. 10: C_L over the last cycle against the quasi-steady C_L,s(α_eff)."""
    chosen = [p for p in plunges if p["alpha_star_deg"] in alphas] or plunges[:2]
    fig, axes = plt.subplots(1, len(chosen), figsize=(6 * len(chosen), 4), squeeze=False)
    for ax, p in zip(axes[0], chosen, strict=True):
        lc = p["last_cycle"]
        t = np.asarray(lc["t_over_T"])
        a_eff = np.radians(p["alpha_star_deg"]) - np.arctan(p["H"] * p["k"] * np.sin(2 * np.pi * t))
        ax.plot(t, lc["Cl"], label="URANS")
        ax.plot(t, fit.cl(a_eff), "--", label=r"quasi-steady $C_{L,s}(\alpha_{eff})$")
        m = p["response_period_cycles"]
        period = "" if m == 1 else f" (period-{m} response: its last {m} cycles)"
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
    ax.set_title("Thrust control parameter of plunging: theory vs URANS")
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


def fig12_lesp_cfd(plunges: list[dict], critical: float, alphas=(15.0, 20.0)) -> plt.Figure:
    """Fig. 12 for the URANS cases: LESP (6.1) of each case's kinematics with the critical value,
    and the case's C_L over its last cycle (does the lift break where LESP passes critical?)."""
    from .theodorsen import lesp_plunge

    chosen = [p for p in plunges if p["alpha_star_deg"] in alphas] or plunges[:2]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    right = ax.twinx()
    theta = np.linspace(0, 2 * np.pi, 201)
    for i, p in enumerate(chosen):
        color = f"C{i}"
        lesp = lesp_plunge(theta, np.radians(p["alpha_star_deg"]), p["H"], p["k"])
        ax.plot(
            theta / (2 * np.pi),
            lesp,
            color=color,
            label=rf"LESP, $\alpha^*$ = {p['alpha_star_deg']:g}°",
        )
        lc = p["last_cycle"]
        right.plot(
            lc["t_over_T"],
            lc["Cl"],
            "--",
            color=color,
            lw=1,
            label=rf"URANS $C_L$, {p['alpha_star_deg']:g}°",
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


def fig_mesh_sensitivity(table: pd.DataFrame, levels: dict) -> plt.Figure:
    """Static C_L and C_D on two mesh levels over the study's angles (top) and the change from
    the campaign's level in per cent (bottom; ``rom.pipeline.mesh_sensitivity``)."""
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
