"""The workflow's library side: config checks, polar sets, fits and the prediction tables.

The Snakemake rules (``workflow/``) call these through thin scripts; nothing here knows
Snakemake.  A config is the validated ``config/config.yaml`` as a dict.
"""

from __future__ import annotations

import contextlib
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from .config import ConfigError, alpha_grid, check_config, polar_set_config
from .fits import PolarFit, fit_polar
from .paper import URANS_CLAIMS
from .polars import MIN_POINTS, Polar, PolarError, read_polar
from .predict import Kinematics, ROMSettings, averaged, simulated
from .theodorsen import lesp_plunge

__all__ = [
    "ConfigError",
    "check_config",
    "make_polar",
    "load_fit",
    "settings_from_config",
    "plunge_kinematics",
    "alpha_grid",
    "polar_set_config",
    "plunge_table",
    "pitch_table",
    "added_mass_table",
    "lesp_table",
    "separation_table",
    "PREDICTION_TABLES",
    "fit_table",
    "cfd_polar",
    "plunge_validation",
    "paper_comparison",
    "cfd_theory_curve",
    "grid_convergence_index",
    "plunge_convergence",
]


def plunge_kinematics(config: Mapping, alpha_deg) -> Kinematics:
    kin = config["kinematics"]
    H = float(np.tan(np.radians(kin["a_eff_deg"])) / kin["k"])
    return Kinematics(alpha_deg, H=H, k=kin["k"])


def settings_from_config(config: Mapping, **changes) -> ROMSettings:
    r = config["rom"]
    base = {
        "k_hf": r["k_hf"],
        "k_alphadot": r["k_alphadot"],
        "hinge_a": r["hinge_a"],
        "mu_v": r["mu_v"],
        "tau_v_hat": r["tau_v_hat"],
        "tau1_hat": r["tau1_hat"],
        "tau2_hat": r["tau2_hat"],
        "lift_dynamics": r["lift_dynamics"],
    }
    base.update(changes)
    return ROMSettings(**base)


def make_polar(spec: Mapping, base: Path | str = ".", log: Path | None = None) -> Polar:
    """The static polar of a polar set: read a file, or run XFOIL / NeuralFoil."""
    source = spec["source"]
    if source == "file":
        polar = read_polar(Path(base) / spec["path"])
    else:
        start, stop, step = spec["alpha_deg"]
        grid = np.arange(start, stop + 1e-9, step)
        if source == "xfoil":
            from .sources import xfoil_polar

            polar = xfoil_polar(
                spec["airfoil"], spec["reynolds"], grid, spec["mach"], spec["n_crit"], log=log
            )
        elif source == "neuralfoil":
            from .sources import neuralfoil_polar

            polar = neuralfoil_polar(
                spec["airfoil"], spec["reynolds"], grid, spec["mach"], spec["n_crit"]
            )
        else:  # pragma: no cover - the schema restricts the sources
            raise ConfigError(f"unknown polar source {source!r}")
    from dataclasses import replace

    return replace(
        polar, airfoil=polar.airfoil or spec["airfoil"], reynolds=polar.reynolds or spec["reynolds"]
    )


def load_fit(polar_csv: Path | str, spec: Mapping) -> PolarFit:
    """Fit the polar of a set as configured (mirror, window, smoothing, C_D,f)."""
    polar = read_polar(polar_csv, mirror=spec["mirror"])
    lo, hi = spec["fit_range_deg"]
    polar = polar.window(lo, hi)
    if polar.alpha_deg.size < MIN_POINTS:
        raise PolarError(f"{polar_csv}: fewer than {MIN_POINTS} angles in fit_range_deg")
    return fit_polar(polar, lam=spec["smoothing"], cd_friction=spec["cd_friction"])


def fit_table(fit: PolarFit, step_deg: float = 0.25) -> tuple[pd.DataFrame, dict]:
    """The fitted curves on a grid, and the fit's metadata (extrema, C_D,f, smoothing)."""
    grid = np.radians(np.arange(fit.polar.alpha_deg[0], fit.polar.alpha_deg[-1] + 1e-9, step_deg))
    table = pd.DataFrame(
        {
            "alpha_deg": np.degrees(grid),
            "CL_s": fit.cl(grid),
            "dCL_dalpha": fit.cl(grid, 1),
            "d2CL_dalpha2": fit.cl(grid, 2),
            "CD": fit.cd(grid),
            "CS": fit.suction(grid),
            "k_S": fit.ks(grid),
            "x0": fit.x0(grid, strict=False),
            "x0_clipped": fit.x0_flags(grid).astype(int),
        }
    )
    meta = {
        "polar": fit.polar.source,
        "airfoil": fit.polar.airfoil,
        "reynolds": fit.polar.reynolds,
        "cd_friction": fit.cd_friction,
        "cd_friction_source": fit.cd_friction_source,
        "smoothing": "GCV" if np.isnan(fit.lam_cl) else fit.lam_cl,
        **fit.extrema(),
        "curvature_sign_changes_deg": fit.curvature_sign_changes(),
        "not_converged_deg": list(fit.polar.missing_deg),
        "notes": list(fit.polar.notes),
    }
    return table, meta


def plunge_table(fit: PolarFit, config: Mapping, formulas=None) -> pd.DataFrame:
    """Plunging at A_eff over the α* grid: mean lift, drag, separation and χ_T (Figs 5b, 7, 9a).

    χ_T variants of Fig. 5(b): total with k_S(α) ((5.14) + (5.18)); (5.14) alone (k_S at α*, no
    k_S-derivatives); no suction (k_S = 0); full suction (k_S = 2π).
    """
    grid = alpha_grid(config)
    kin = plunge_kinematics(config, grid)
    total = averaged(fit, kin, settings_from_config(config, suction="alpha"), formulas)
    table = pd.DataFrame(
        {
            "alpha_deg": grid,
            "CL_s": total["CL_s"],
            "CL_mean": total["CL_mean"],
            "CD_s": total["CD_s"],
            "CD_mean": total["CD_mean"],
            "xs_0": total["xs_0"],
            "xs_mean": total["xs_mean"],
            "xs_0_clipped": total["xs_0_clipped"],
            "d2CL_dalpha2": total["d2CL_dalpha2"],
            "k_S": total["k_S"],
            "chi_T_total": total["chi_T"],
        }
    )
    for col, ks in (
        ("chi_T_5_14", None),
        ("chi_T_no_suction", 0.0),
        ("chi_T_full_suction", 2 * np.pi),
    ):
        settings = settings_from_config(config, suction="constant", k_S_constant=ks)
        res = averaged(fit, kin, settings, formulas)
        table[col] = res["chi_T"]
    table.attrs["H"] = kin.H
    return table


def pitch_table(fit: PolarFit, config: Mapping, formulas=None) -> pd.DataFrame:
    """χ_T of pitching (the bracket of (5.19)) for each k and pitch axis (Fig. 6)."""
    grid = alpha_grid(config)
    kin_cfg = config["kinematics"]
    amp = kin_cfg["pitch_amplitude_deg"]
    rows = []
    for k in kin_cfg["pitch_k"]:
        for a in kin_cfg["pitch_axes_a"]:
            kin = Kinematics(grid, pitch_amplitude_deg=amp, k=k)
            settings = settings_from_config(config, hinge_a=a, k_alphadot=None)
            res = averaged(fit, kin, settings, formulas)
            chi = -(res["CD_mean"] - res["CD_s"]) / (np.radians(amp) ** 2 / 4)
            rows.append(pd.DataFrame({"alpha_deg": grid, "k": k, "hinge_a": a, "chi_T": chi}))
    return pd.concat(rows, ignore_index=True)


def added_mass_table(fit: PolarFit, config: Mapping, formulas=None) -> pd.DataFrame:
    """Added-mass part of χ_T of pitching at the configured axis, for each k (Fig. 8).

    The difference between the algebraic added-mass law (τ_v = 0, (5.23)) and the paper's
    finite lag (no added mass at O(ε²)).
    """
    grid = alpha_grid(config)
    kin_cfg = config["kinematics"]
    amp = kin_cfg["pitch_amplitude_deg"]
    rows = []
    for k in kin_cfg["added_mass_k"]:
        kin = Kinematics(grid, pitch_amplitude_deg=amp, k=k)
        zero = averaged(fit, kin, settings_from_config(config, tau_v_hat=0.0), formulas)
        lag = averaged(fit, kin, settings_from_config(config, tau_v_hat=None), formulas)
        chi = -(zero["CD_mean"] - lag["CD_mean"]) / (np.radians(amp) ** 2 / 4)
        rows.append(pd.DataFrame({"alpha_deg": grid, "k": k, "chi_T_added_mass": chi}))
    return pd.concat(rows, ignore_index=True)


def separation_table(
    fit: PolarFit, config: Mapping, formulas=None, step_deg: float = 0.25
) -> pd.DataFrame:
    """Kirchhoff's x0 and the mean separation x̄_s of plunging at the configured k and A_eff
    (Fig. 7), over the fitted polar's range less the amplitude, every ``step_deg``."""
    kin = plunge_kinematics(config, 0.0)
    # A_eff through degrees and back, as Fig. 7 always took it: the same grid to the last bit
    margin = np.radians(float(np.degrees(kin.a_eff)))
    a = np.arange(fit.alpha_min + margin, fit.alpha_max - margin + 1e-12, np.radians(step_deg))
    deg = np.degrees(a)
    res = averaged(fit, plunge_kinematics(config, deg), settings_from_config(config), formulas)
    return pd.DataFrame(
        {
            "alpha_deg": deg,
            "x0": fit.x0(a, strict=False),
            "x0_clipped": fit.x0_flags(a).astype(int),
            "xs_mean": res["xs_mean"],
            "k": kin.k,
            "a_eff_deg": np.degrees(kin.a_eff),
        }
    )


PREDICTION_TABLES = {  # the workflow's prediction rule: table name -> builder
    "plunge": plunge_table,
    "pitch": pitch_table,
    "added_mass": added_mass_table,
    "separation": separation_table,
}


def lesp_table(config: Mapping, samples: int = 201) -> pd.DataFrame:
    """LESP (6.1) over one plunging cycle at each configured α* (Fig. 12)."""
    theta = np.linspace(0, 2 * np.pi, samples)
    kin = config["kinematics"]
    H = np.tan(np.radians(kin["a_eff_deg"])) / kin["k"]
    rows = []
    for a in config["lesp"]["alpha_star_deg"]:
        lesp = lesp_plunge(theta, np.radians(a), H, kin["k"])
        rows.append(
            pd.DataFrame({"t_over_T": theta / (2 * np.pi), "alpha_star_deg": a, "lesp": lesp})
        )
    return pd.concat(rows, ignore_index=True)


def cfd_theory_curve(fit: PolarFit, config: Mapping, formulas=None) -> pd.DataFrame:
    """The averaged mean lift of plunging (Fig. 9a) with the URANS cases' kinematics (cfd.k,
    cfd.a_eff_deg), over the part of ``alpha_grid`` the CFD polar covers with the oscillation."""
    cfd = config["cfd"]
    a_eff = cfd["a_eff_deg"]
    g = config["alpha_grid"]
    lo = max(g["start_deg"], np.degrees(fit.alpha_min) + a_eff)
    hi = min(g["stop_deg"], np.degrees(fit.alpha_max) - a_eff)
    if hi <= lo:
        raise ConfigError(
            f"cfd.a_eff_deg = {a_eff:g}: the CFD polar ({np.degrees(fit.alpha_min):.3g}.."
            f"{np.degrees(fit.alpha_max):.3g} deg) leaves no mean angle for the oscillation; "
            "extend cfd.static_alpha_deg or reduce the amplitude"
        )
    sub = {
        **config,
        "alpha_grid": {**g, "start_deg": float(lo), "stop_deg": float(hi)},
        "kinematics": {**config.get("kinematics", {}), "k": cfd["k"], "a_eff_deg": a_eff},
    }
    return plunge_table(fit, sub, formulas)


def paper_comparison(table: pd.DataFrame, lev: Mapping[float, bool] | None = None) -> pd.DataFrame:
    """Our URANS sweep against the paper's stated URANS results (§6), claim by claim.

    ``table`` is :func:`plunge_validation`'s; ``lev`` says, per α*, whether a leading-edge vortex
    formed in our run (from the vorticity snapshots).  A claim whose cases were not run is
    reported as such, never as agreeing.  Where the paper states a size (the mean-lift changes),
    ``size_ratio`` is ours over it.
    """
    t = table.set_index("alpha_star_deg")
    lev = dict(lev or {})

    def has(*alphas):
        return all(a in t.index for a in alphas)

    def pct(a):
        return f"{t.loc[a, 'dCL_cfd_percent']:+.1f} % (ΔC̄_L {t.loc[a, 'dCL_cfd']:+.3f})"

    rows = []
    for c in URANS_CLAIMS:
        ours, verdict, size = "not run", "not run", float("nan")
        if c.key in ("lift_20", "lift_15") and has(float(c.key[-2:])):
            a = float(c.key[-2:])
            ours = pct(a)
            size = float(t.loc[a, "dCL_cfd_percent"]) / c.percent
            want = 1 if a == 20 else -1
            verdict = "agrees in sign" if np.sign(t.loc[a, "dCL_cfd"]) == want else "disagrees"
        elif c.key == "lift_0" and has(0.0) and len(t) > 1:
            d = abs(t.loc[0.0, "dCL_cfd"])
            scale = float(t["dCL_cfd"].drop(0.0).abs().max())  # "no change" next to the others
            ours = f"ΔC̄_L {t.loc[0.0, 'dCL_cfd']:+.4f} (largest |ΔC̄_L| elsewhere {scale:.3f})"
            verdict = "agrees" if d <= 0.1 * scale else "disagrees"
        elif c.key == "drag_peak" and has(15.0, 16.0, 17.0, 18.0):  # the peak needs its region
            rise = t["CD_mean_cfd"] - t["CD_s_cfd"]
            a = float(rise.idxmax())
            ours = f"largest rise ΔC̄_D = {rise.max():+.4f} at α* = {a:g}°"
            verdict = "agrees" if a in (16.0, 17.0) else "disagrees"
        elif c.key == "thrust_pre_stall" and has(14.0):  # "up to 14°" needs the 14° case
            pre = t[t.index <= 14]["chi_T_cfd"]
            ours = ", ".join(f"{a:g}°: {v:+.2f}" for a, v in pre.items())
            verdict = "agrees" if (pre > 0).all() else "disagrees"
        elif c.key == "thrust_18" and has(18.0):
            v = t.loc[18.0, "chi_T_cfd"]
            ours = f"χ_T = {v:+.2f}"
            verdict = "agrees" if v > 0 else "disagrees"
        elif c.key == "lev" and 20.0 in lev and 15.0 in lev:
            ours = (
                f"20°: {'LEV' if lev[20.0] else 'no LEV'}; 15°: {'LEV' if lev[15.0] else 'no LEV'}"
            )
            verdict = "agrees" if lev[20.0] and not lev[15.0] else "disagrees"
        rows.append(
            {
                "claim": c.key,
                "paper": c.statement,
                "where": c.section,
                "ours": ours,
                "verdict": verdict,
                # ours over the paper's stated value (the lift claims): 1 is the same size
                "size_ratio": size,
            }
        )
    return pd.DataFrame(rows)


@contextlib.contextmanager
def logged(path: str | Path):
    """Send a rule's output to its log; on error, write the traceback there and re-raise."""
    import sys
    import traceback

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    out, err = sys.stdout, sys.stderr
    with open(path, "w") as log:
        sys.stdout = sys.stderr = log
        try:
            yield log
        except BaseException:
            traceback.print_exc(file=log)
            log.flush()
            raise
        finally:
            sys.stdout, sys.stderr = out, err


def cfd_polar(summaries: list[dict]) -> tuple[Polar, dict]:
    """The static URANS polar from per-angle summaries (``cfd_cases.campaign.run_static``)."""
    rows = sorted(summaries, key=lambda s: s["alpha_deg"])
    a = np.array([s["alpha_deg"] for s in rows], float)
    prov = rows[0]["provenance"]
    # past stall: where the mean was taken and how much the lift fluctuates there (URANS can
    # settle on a low-lift separated state or a shedding high-lift one; the window tells which)
    notes = tuple(
        f"{s['alpha_deg']:g} deg: {s['method']}; mean over t = {s['window'][0]:.0f}.."
        f"{s['window'][1]:.0f} c/U, C_L std {s['CL_std']:.3f}"
        for s in rows
        if not s["method"].startswith("steady")
    )
    polar = Polar(
        a,
        np.array([s["CL"] for s in rows]),
        np.array([s["CD"] for s in rows]),
        airfoil=prov.get("airfoil", ""),
        reynolds=prov.get("reynolds"),
        source=f"OpenFOAM {prov['solver']}, {prov['turbulence_model']}, "
        f"{prov['mesh_level']} mesh ({prov['cells']} cells)",
        notes=notes,
    )
    provenance = {
        **{k: v for k, v in prov.items() if k not in ("wall_time_s",)},
        "angles_deg": a.tolist(),
        "wall_time_s": {f"{s['alpha_deg']:g}": s["provenance"]["wall_time_s"] for s in rows},
        "methods": {f"{s['alpha_deg']:g}": s["method"] for s in rows},
        "settling_change": {f"{s['alpha_deg']:g}": s["settling_change"] for s in rows},
    }
    return polar, provenance


def mesh_sensitivity(base: list[dict], study: list[dict]) -> tuple[pd.DataFrame, dict]:
    """Static C_L, C_D of the same angles on two mesh levels (``run_static`` summaries) and the
    change from ``base`` to ``study`` in per cent (C_L: of |C_L| where |C_L| ≥ 0.05, else
    absolute, since near α = 0 a relative change says nothing); with the provenance of both.
    """
    by_angle = {s["alpha_deg"]: s for s in base}
    missing = [s["alpha_deg"] for s in study if s["alpha_deg"] not in by_angle]
    if missing:
        raise ValueError(f"mesh study: no base-level summary at {missing} deg")
    rows = []
    for f in sorted(study, key=lambda s: s["alpha_deg"]):
        b = by_angle[f["alpha_deg"]]
        rows.append(
            {
                "alpha_deg": f["alpha_deg"],
                "CL_base": b["CL"],
                "CL_study": f["CL"],
                "dCL": f["CL"] - b["CL"],
                "dCL_pct": 100 * (f["CL"] - b["CL"]) / abs(b["CL"])
                if abs(b["CL"]) >= 0.05
                else float("nan"),
                "CD_base": b["CD"],
                "CD_study": f["CD"],
                "dCD_pct": 100 * (f["CD"] - b["CD"]) / b["CD"],
            }
        )
    levels = {}
    for which, group in (("base", base), ("study", study)):
        prov = group[0]["provenance"]
        levels[which] = {
            **{k: prov[k] for k in ("solver", "turbulence_model", "mesh_level", "cells")},
            "first_cell": prov.get("first_cell"),
            "methods": {f"{s['alpha_deg']:g}": s["method"] for s in group},
            "cpu_time_s": {f"{s['alpha_deg']:g}": s["provenance"].get("cpu_time_s") for s in group},
            "date": prov.get("date"),
        }
    return pd.DataFrame(rows), levels


def plunge_convergence(cases: Mapping[str, tuple[dict, dict]]) -> pd.DataFrame:
    """The same plunging case on several meshes or time steps, side by side (issue 16).

    ``cases`` maps a label to (plunging summary, static summary at α* on the same mesh level),
    both as written by ``cfd_cases.campaign``.  One row each: mesh level, cells, first cell,
    steps per cycle, time scheme, C̄_L, C̄_D, ΔC̄_L = C̄_L − C_L,s, χ_T by (6.2), the response
    period, the cycle from which it is periodic, and the solver CPU time.
    """
    rows = []
    for label, (p, s) in cases.items():
        prov, spec = p["provenance"], p.get("spec", {})
        q = p["H"] ** 2 * p["k"] ** 2 / 4
        period = p.get("response_period_cycles", 1)
        rows.append(
            {
                "case": label,
                "alpha_star_deg": p["alpha_star_deg"],
                "level": prov["mesh_level"],
                "cells": prov["cells"],
                "first_cell": prov.get("first_cell"),
                "steps_per_cycle": prov["steps_per_cycle"],
                "time_scheme": spec.get("time_scheme", "Euler"),
                "CL_mean": p["CL_mean"],
                "CD_mean": p["CD_mean"],
                "CL_s": s["CL"],
                "CD_s": s["CD"],
                "dCL": p["CL_mean"] - s["CL"],
                "chi_T": -(p["CD_mean"] - s["CD"]) / q,
                "response_period_cycles": period,
                "cycles_run": p["cycles_run"],
                "periodic_from_cycle": cycles_to_periodicity(
                    p["cycle_means"], p["periodicity_tolerance"], period
                ),
                "cpu_time_s": prov.get("cpu_time_s", float("nan")),
            }
        )
    return pd.DataFrame(rows)


def grid_convergence_index(
    values: list[float], ratio: float, order: float | None = None
) -> dict[str, float]:
    """Roache's grid convergence index of the finest of 2 or 3 solutions (coarse → fine) whose
    mesh size or time step shrinks by the constant factor ``ratio`` > 1 (ASME V&V 20).

    With three solutions and no ``order`` the observed order p = ln(ε₃₂/ε₂₁)/ln r is used
    with the safety factor 1.25; with two, the formal ``order`` must be given and the factor
    is 3.  Returns ``order``, ``observed`` (1.0 if p was observed), the Richardson-extrapolated
    value, the fine solution's estimated error and ``gci`` = factor × |error| / |fine|.
    """
    f = [float(v) for v in values]
    if len(f) not in (2, 3) or ratio <= 1:
        raise ValueError(f"need 2 or 3 solutions and a refinement ratio > 1, got {f}, {ratio}")
    observed = len(f) == 3 and order is None
    if observed:
        e32, e21 = f[1] - f[0], f[2] - f[1]
        if e21 == 0 or e32 / e21 <= 0:
            raise ValueError(
                f"solutions {f} do not converge monotonically: no observed order; give the "
                "formal order or refine further"
            )
        order = float(np.log(e32 / e21) / np.log(ratio))
    if order is None:
        raise ValueError("two solutions: give the formal order of the scheme")
    error = (f[-1] - f[-2]) / (ratio**order - 1)  # Richardson: fine minus the limit
    safety = 1.25 if len(f) == 3 else 3.0
    return {
        "order": order,
        "observed": float(observed),
        "extrapolated": f[-1] + error,
        "error_fine": error,
        "gci": safety * abs(error) / abs(f[-1]),
    }


def campaign_cost(statics: list[dict], plunges: list[dict]) -> pd.DataFrame:
    """Solver CPU and wall time of every case of the URANS campaign (from the summaries'
    provenance: the solver logs summed over restarts and failed attempts), with totals."""

    def row(case: str, alpha: float, method: str, prov: Mapping) -> dict:
        return {
            "case": case,
            "alpha_deg": alpha,
            "method": method,
            "cells": prov["cells"],
            "cpu_time_s": prov.get("cpu_time_s", float("nan")),
            "wall_time_s": prov["wall_time_s"],
        }

    rows = [
        row("static", s["alpha_deg"], s["method"], s["provenance"])
        for s in sorted(statics, key=lambda s: s["alpha_deg"])
    ] + [
        row(
            "plunge",
            p["alpha_star_deg"],
            f"{p['cycles_run']} cycles, period {p.get('response_period_cycles', 1)}",
            p["provenance"],
        )
        for p in sorted(plunges, key=lambda p: p["alpha_star_deg"])
    ]
    table = pd.DataFrame(rows)
    times = ["cpu_time_s", "wall_time_s"]
    # a case without a recorded time makes its totals unknown (NaN), not smaller
    totals = [
        {"case": f"total {kind}", **table[table["case"] == kind][times].sum(skipna=False)}
        for kind in ("static", "plunge")
    ]
    totals.append({"case": "total", **table[times].sum(skipna=False)})
    return pd.concat([table, pd.DataFrame(totals)], ignore_index=True)


def cycles_to_periodicity(cycle_means: Mapping, tol: float, period: int = 1) -> int | None:
    """The first cycle from which every cycle's mean C_L and C_D differ from those of the cycle
    ``period`` cycles earlier (the response period, 1 unless subharmonic) by less than ``tol``
    (None if the history never got there)."""
    cl, cd = np.asarray(cycle_means["CL"]), np.asarray(cycle_means["CD"])
    m = period
    change = np.maximum(np.abs(cl[m:] - cl[:-m]), np.abs(cd[m:] - cd[:-m]))  # cycle i+m+1
    for i in range(len(change)):
        if (change[i:] < tol).all():
            return i + m + 1
    return None


def quasi_steady_lift_change(polar: Polar, alpha_star_deg: float, H: float, k: float) -> float:
    """Cycle mean of the static polar's own points (linearly interpolated) over the effective
    angle of plunging, α_eff = α* + arctan(ḣ/U) with ḣ/U = −Hk sin ωt (§4, (3.1)), minus its
    value at α*: the lift change a quasi-steady flow would give at the full amplitude, with
    neither the O(ε²) truncation nor the smoothing spline of the theory."""
    theta = np.linspace(0.0, 2 * np.pi, 1440, endpoint=False)  # the rectangle rule is spectral
    a_eff = alpha_star_deg - np.degrees(np.arctan(H * k * np.sin(theta)))
    if a_eff.min() < polar.alpha_deg[0] - 1e-9 or a_eff.max() > polar.alpha_deg[-1] + 1e-9:
        raise PolarError(
            f"{polar.source}: the effective angle of plunging at {alpha_star_deg:g} deg spans "
            f"{a_eff.min():.3g}..{a_eff.max():.3g} deg, beyond the polar's "
            f"{polar.alpha_deg[0]:g}..{polar.alpha_deg[-1]:g} deg; extend the polar"
        )
    cl = np.interp(a_eff, polar.alpha_deg, polar.cl)
    return float(cl.mean() - np.interp(alpha_star_deg, polar.alpha_deg, polar.cl))


def plunge_validation(polar_csv: Path | str, plunges: list[dict], config: Mapping, formulas=None):
    """Theory on the CFD static polar against the CFD plunging means (§6, Figs 9b and 14).

    χ_T from CFD by (6.2): −(C̄_D − C_D,s(α*))/(H²k²/4) with the sign of χ_T (thrust > 0).
    Two steps between the O(ε²) theory and the URANS say where a difference comes from: the
    ROM's periodic orbit at the case's finite amplitude on the same fitted polar (``*_rom``:
    what the truncation drops), and the quasi-steady mean of the polar's own points
    (``dCL_quasi_steady_polar``: what the smoothing spline changes).
    """
    polar = read_polar(polar_csv, mirror=True)
    fit = fit_polar(polar.window(-30, 30))
    rows = []
    for p in sorted(plunges, key=lambda s: s["alpha_star_deg"]):
        a = p["alpha_star_deg"]
        kin = Kinematics(a, H=p["H"], k=p["k"])
        settings = settings_from_config(config, suction="alpha")
        theory = averaged(fit, kin, settings, formulas)
        rom = simulated(fit, kin, settings)  # the full ROM (4.17) at the URANS amplitude
        cl_s = float(np.interp(a, polar.alpha_deg, polar.cl))
        cd_s = float(np.interp(a, polar.alpha_deg, polar.cd))
        q = p["H"] ** 2 * p["k"] ** 2 / 4
        rows.append(
            {
                "alpha_star_deg": a,
                "CL_s_cfd": cl_s,
                "CL_mean_cfd": p["CL_mean"],
                "dCL_cfd": p["CL_mean"] - cl_s,
                # a percentage of a lift near zero (α* ≈ 0) means nothing
                "dCL_cfd_percent": 100 * (p["CL_mean"] - cl_s) / cl_s
                if abs(cl_s) > 0.05
                else np.nan,
                "dCL_theory": theory["CL_mean"] - theory["CL_s"],
                "dCL_rom": rom["CL_mean"] - rom["CL_s"],
                "dCL_quasi_steady_polar": quasi_steady_lift_change(polar, a, p["H"], p["k"]),
                "CD_s_cfd": cd_s,
                "CD_mean_cfd": p["CD_mean"],
                "chi_T_cfd": -(p["CD_mean"] - cd_s) / q,
                "chi_T_theory": theory["chi_T"],
                "chi_T_rom": rom["chi_T"],
                "periodicity": p["periodicity"],
                "cycles": p["cycles_run"],
                "response_period_cycles": p["response_period_cycles"],
                "cycles_to_periodicity": cycles_to_periodicity(
                    p["cycle_means"], p["periodicity_tolerance"], p["response_period_cycles"]
                ),
            }
        )
    return pd.DataFrame(rows), fit
