"""The URANS validation (§6): the theory and the full ROM on the static URANS polar against the
plunging means (Figs 9b, 14), the quasi-steady reference, LESP of the cases (Fig. 12), the mesh
sensitivity of the static polar and the campaign's cost."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from cfd_cases.results import PlungeResult

from ..numerics.reference_models import oye_plunge, reference_plunge
from ..polars import Polar, PolarError, read_polar
from ..polars.ensemble import FitEnsemble
from ..polars.fits import PchipCurve, fit_polar
from .predict import Kinematics, averaged, averaged_bands, simulated
from .tables import prediction_ensemble, settings_from_config
from .theodorsen import lesp_plunge

__all__ = [
    "plunge_validation",
    "model_ranking",
    "model_cost",
    "reproducible",
    "quasi_steady_lift_change",
    "cycles_to_periodicity",
    "mesh_sensitivity",
    "campaign_cost",
    "cases_lesp",
    "urans_label",
]


def plunge_validation(
    polar_csv: Path | str,
    plunges: list[PlungeResult],
    config: Mapping,
    formulas=None,
    ensemble: FitEnsemble | None = None,
):
    """Theory on the CFD static polar against the CFD plunging means (§6, Figs 9b and 14).

    χ_T from CFD by (6.2): −(C̄_D − C_D,s(α*))/(H²k²/4) with the sign of χ_T (thrust > 0).
    Two steps between the O(ε²) theory and the URANS say where a difference comes from: the
    ROM's periodic orbit at the case's finite amplitude on the same fitted polar (``*_rom``:
    what the truncation drops), and the quasi-steady mean of the polar's own points
    (``dCL_quasi_steady_polar``: what the smoothing spline changes).  Øye's engineering
    dynamic-stall model (1991, its published lag) on the same spline (``dCL_oye``) and on PCHIP
    through the points (``dCL_oye_pchip``) is the reference the theory is ranked against.
    The stall-aware ROMs enter twice: their own O(ε²) series (``dCL_theory_kirchhoff``,
    ``dCL_theory_oye_form``: the paper's theory plus the delayed-stall terms the engine derives
    for them) and their averaging at finite amplitude (``dCL_kirchhoff``, ``dCL_oye_form``).

    With an ensemble of fits (``ensemble``, default: the config's ``uncertainty`` block, see
    :func:`rom.analysis.tables.prediction_ensemble`), the bands ``<column>_lo``/``_hi`` of the
    theory (``dCL_theory``, ``chi_T_theory``: its members with a C″_L,s) and of the finite-amplitude
    ROM, the stall-aware ROM and Øye's model on the points (``dCL_finite_pchip``,
    ``dCL_kirchhoff_pchip``, ``dCL_oye_pchip``: over every member, PCHIP and splines alike, so
    that the band holds the choice of fit as well as the scatter of the points).  Returns the
    table, the fit and the ensemble (``None`` without one).
    """
    polar = read_polar(polar_csv, mirror=True)
    fit = fit_polar(polar.window(-30, 30))
    points = PchipCurve(polar.window(-30, 30))
    # the spline weighted by each point's own uncertainty, where the polar carries it (cl_std)
    weighted = None if polar.cl_std is None else fit_polar(polar.window(-30, 30), fit="weighted")
    # the ROM on the polar's own points: its lift curve (and with it Kirchhoff's x0) by PCHIP,
    # the spline's k_S; for the finite-amplitude averaging, which needs no C″_L,s
    on_points = replace(fit, cl_spline=points.interpolant)
    if ensemble is None:
        ensemble = prediction_ensemble(fit, config, needs_curvature=False)
    rows, lagged = [], []
    plunges = sorted(plunges, key=lambda s: s.alpha_star_deg)
    for p in plunges:
        a, k = p.alpha_star_deg, p.k
        kin = Kinematics(a, H=p.H, k=k)
        # the paper's ROM for the paper's rows, whatever rom.stall_model the figures use
        settings = settings_from_config(config, suction="alpha", stall_model="none")
        stall = replace(settings, stall_model="kirchhoff")
        oye_form = replace(settings, stall_model="oye")
        cl_s = float(np.interp(a, polar.alpha_deg, polar.cl))
        cd_s = float(np.interp(a, polar.alpha_deg, polar.cd))
        q = p.H**2 * k**2 / 4
        a_eff = p.a_eff_deg
        # every ranked model, by its column suffix: the call giving its cycle means
        finite = {"method": "finite"}
        models = {
            "theory": (averaged, (fit, kin, settings, formulas), {}),
            # the stall-aware ROMs' own O(ε²) series (their delayed-stall terms included)
            "theory_kirchhoff": (averaged, (fit, kin, stall, formulas), {}),
            "theory_oye_form": (averaged, (fit, kin, oye_form, formulas), {}),
            "rom": (simulated, (fit, kin, settings), {}),  # the full ROM at the URANS amplitude
            "finite_pchip": (averaged, (on_points, kin, settings), finite),
            # the stall-aware ROM: Kirchhoff's lift at the lagged x_s (the paper's τ̂₁)
            "kirchhoff": (averaged, (fit, kin, stall), finite),
            "kirchhoff_pchip": (averaged, (on_points, kin, stall), finite),
            # the stall-aware ROM in Øye's form: x_s C_L,att + (1 − x_s) C_L,fs
            "oye_form": (averaged, (fit, kin, oye_form), finite),
            "oye_form_pchip": (averaged, (on_points, kin, oye_form), finite),
            "quasi_steady_polar": (_quasi_steady_means, (polar, a, p.H, k), {}),
            "oye": (oye_plunge, (fit, a, k, a_eff), {}),
            "oye_pchip": (oye_plunge, (points, a, k, a_eff), {}),
            "hgm": (reference_plunge, ("hgm", fit, a, k, a_eff), {}),
            "hgm_pchip": (reference_plunge, ("hgm", points, a, k, a_eff), {}),
        }
        if weighted is not None:
            models |= {
                "theory_weighted": (averaged, (weighted, kin, settings, formulas), {}),
                "theory_kirchhoff_weighted": (averaged, (weighted, kin, stall, formulas), {}),
                "kirchhoff_weighted": (averaged, (weighted, kin, stall), finite),
                "oye_weighted": (oye_plunge, (weighted, a, k, a_eff), {}),
            }
        means = {}
        for name, (model, args, kwargs) in models.items():
            c0 = time.process_time()
            record = model(*args, **kwargs)
            means |= _model_means(name, record, 1e3 * (time.process_time() - c0))
        # the stall-aware ROM on the points at every separation lag of the grid, for the lag
        # chosen by cross-validation (:func:`_cross_validated_lag`)
        lagged.append([])
        for tau in SEPARATION_LAG_GRID:
            c0 = time.process_time()
            record = averaged(on_points, kin, replace(stall, tau1_hat=tau), method="finite")
            lagged[-1].append((record, 1e3 * (time.process_time() - c0)))
        rows.append(
            {
                "alpha_star_deg": a,
                "CL_s_cfd": cl_s,
                "CL_mean_cfd": p.CL_mean,
                "dCL_cfd": p.CL_mean - cl_s,
                # a percentage of a lift near zero (α* ≈ 0) means nothing
                "dCL_cfd_percent": 100 * (p.CL_mean - cl_s) / cl_s if abs(cl_s) > 0.05 else np.nan,
                **{k: v for k, v in means.items() if k.startswith("dCL_")},
                "CD_s_cfd": cd_s,
                "CD_mean_cfd": p.CD_mean,
                "dCD_cfd": p.CD_mean - cd_s,
                "chi_T_cfd": -(p.CD_mean - cd_s) / q,
                "chi_T_theory": means.pop("chi_T_theory"),
                "chi_T_rom": means.pop("chi_T_rom"),
                "periodicity": p["periodicity"],
                "cycles": p["cycles_run"],
                "response_period_cycles": p["response_period_cycles"],
                "cycles_to_periodicity": cycles_to_periodicity(
                    p["cycle_means"], p["periodicity_tolerance"], p["response_period_cycles"]
                ),
                "urans_case": urans_label(p),
                **{k: v for k, v in means.items() if not k.startswith("dCL_")},
            }
        )
    table = pd.DataFrame(rows)
    if len(rows) >= 2:
        table = _cross_validated_lag(table, lagged)
    if ensemble is not None:
        table = pd.concat([table, _bands(ensemble, plunges, config, formulas)], axis=1)
    return table, fit, ensemble


def _bands(
    ensemble: FitEnsemble, plunges: list[PlungeResult], config: Mapping, formulas
) -> pd.DataFrame:
    """The ensemble's bands of the plunging cases ``plunges`` (see :func:`plunge_validation`),
    one row per case in their order.  Cases of one (H, k) are one vectorised call per member."""
    settings = settings_from_config(config, suction="alpha", stall_model="none")
    stall = replace(settings, stall_model="kirchhoff")
    alpha = np.array([p.alpha_star_deg for p in plunges], dtype=float)
    columns = ("dCL_theory", "chi_T_theory", "dCL_finite_pchip", "dCL_kirchhoff_pchip")
    columns += ("dCL_oye_pchip",)
    bands: dict[str, np.ndarray] = {c: np.empty((2, alpha.size)) for c in columns}
    for (H, k), idx in _by_kinematics(plunges).items():
        kin = Kinematics(alpha[idx], H=H, k=k)
        a_eff = float(np.degrees(np.arctan(H * k)))
        theory = averaged_bands(ensemble, kin, settings, formulas)  # the splines only
        finite = averaged_bands(ensemble, kin, settings, method="finite")
        stalled = averaged_bands(ensemble, kin, stall, method="finite")
        for col, band in (
            ("dCL_theory", theory["dCL"]),
            ("chi_T_theory", theory["chi_T"]),
            ("dCL_finite_pchip", finite["dCL"]),
            ("dCL_kirchhoff_pchip", stalled["dCL"]),
        ):
            bands[col][:, idx] = band
        oye = [[oye_plunge(m, a, k, a_eff)["dCL"] for a in kin.alpha_deg] for m in ensemble.members]
        bands["dCL_oye_pchip"][:, idx] = ensemble.band(oye)
    out = {}
    for col, (lo, hi) in bands.items():
        out[f"{col}_lo"], out[f"{col}_hi"] = lo, hi
    return pd.DataFrame(out)


def _by_kinematics(plunges: list[PlungeResult]) -> dict[tuple[float, float], np.ndarray]:
    """Indices of the cases of each (H, k)."""
    groups: dict[tuple[float, float], list[int]] = {}
    for i, p in enumerate(plunges):
        groups.setdefault((p.H, p.k), []).append(i)
    return {key: np.array(idx) for key, idx in groups.items()}


# separation lags τ̂₁ = Uτ/b the cross-validation chooses from: the paper's 2, Hansen–Gaunaa–
# Madsen's T_f = 3 (in c/2U), Øye's 3–4 c/U (6–8), and longer, up to 12 c/U, a lag that leaves
# x_s nearly frozen over a cycle at k = 0.5 (k τ̂₁ = 12)
SEPARATION_LAG_GRID = (1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0)
CROSS_VALIDATED = "kirchhoff_pchip_cv"


def cross_validation_folds(n: int) -> list[np.ndarray]:
    """Two folds of ``n`` cases sorted by α*: alternate cases, so that each fold spans the
    attached, the stall and the post-stall angles."""
    return [np.arange(0, n, 2), np.arange(1, n, 2)]


def _cross_validated_lag(table: pd.DataFrame, lagged: list[list]) -> pd.DataFrame:
    """The stall-aware ROM on the points (``kirchhoff_pchip``) with its separation lag τ̂₁
    fitted, not taken from the paper: each fold's cases are predicted with the τ̂₁ of
    :data:`SEPARATION_LAG_GRID` that minimises the RMS error of ΔC̄_L over the *other* fold
    (:func:`cross_validation_folds`), so that no case is scored by a constant fitted to it.
    ``lagged[i][j]``: case i's (record, CPU ms) at the grid's j-th lag.  Adds the model's
    columns (suffix :data:`CROSS_VALIDATED`) and ``tau1_hat_cv``, the lag each case used."""
    urans = table["dCL_cfd"].to_numpy()
    error = np.array([[_lift(r) for r, _ in case] for case in lagged]) - urans[:, None]
    chosen = np.empty(len(table), dtype=int)
    folds = cross_validation_folds(len(table))
    for fold, other in ((folds[0], folds[1]), (folds[1], folds[0])):
        chosen[fold] = int(np.argmin(np.sqrt(np.mean(error[other] ** 2, axis=0))))
    cols = [_model_means(CROSS_VALIDATED, *lagged[i][j]) for i, j in enumerate(chosen)]
    out = pd.concat([table, pd.DataFrame(cols, index=table.index)], axis=1)
    out["tau1_hat_cv"] = [SEPARATION_LAG_GRID[j] for j in chosen]
    return out


def _lift(record: Mapping) -> float:
    return record["CL_mean"] - record["CL_s"]


WEIGHTED = "spline weighted by each point's uncertainty (Reinsch)"
# the models of the ranking: column of plunge_validation, what it is, the lift curve it uses
RANKED = (
    ("dCL_theory", "averaged theory O(ε²), (5.13)", "smoothing spline (GCV)"),
    (
        "dCL_theory_kirchhoff",
        "stall-aware ROM: Kirchhoff's lift at the lagged x_s, its averaged theory O(ε²)",
        "smoothing spline (GCV)",
    ),
    (
        "dCL_theory_oye_form",
        "stall-aware ROM: Øye's form at the lagged x_s, its averaged theory O(ε²)",
        "smoothing spline (GCV)",
    ),
    ("dCL_rom", "full ROM (4.17), periodic orbit at the URANS amplitude", "smoothing spline (GCV)"),
    (
        "dCL_finite_pchip",
        "ROM (4.17) averaged at finite amplitude (= its periodic orbit)",
        "polar points (PCHIP)",
    ),
    (
        "dCL_kirchhoff",
        "stall-aware ROM: Kirchhoff's lift at the lagged x_s, averaged at finite amplitude",
        "smoothing spline (GCV)",
    ),
    (
        "dCL_kirchhoff_pchip",
        "stall-aware ROM: Kirchhoff's lift at the lagged x_s, averaged at finite amplitude",
        "polar points (PCHIP)",
    ),
    (
        f"dCL_{CROSS_VALIDATED}",
        "stall-aware ROM: Kirchhoff's lift at the lagged x_s, averaged at finite amplitude, "
        "τ̂₁ cross-validated",
        "polar points (PCHIP)",
    ),
    (
        "dCL_oye_form",
        "stall-aware ROM: Øye's form x_s C_L,att + (1 − x_s) C_L,fs at the lagged x_s, "
        "averaged at finite amplitude",
        "smoothing spline (GCV)",
    ),
    (
        "dCL_oye_form_pchip",
        "stall-aware ROM: Øye's form x_s C_L,att + (1 − x_s) C_L,fs at the lagged x_s, "
        "averaged at finite amplitude",
        "polar points (PCHIP)",
    ),
    (
        "dCL_quasi_steady_polar",
        "quasi-steady: static points over α_eff(t)",
        "polar points (linear)",
    ),
    ("dCL_theory_weighted", "averaged theory O(ε²), (5.13)", WEIGHTED),
    (
        "dCL_theory_kirchhoff_weighted",
        "stall-aware ROM: Kirchhoff's lift at the lagged x_s, its averaged theory O(ε²)",
        WEIGHTED,
    ),
    (
        "dCL_kirchhoff_weighted",
        "stall-aware ROM: Kirchhoff's lift at the lagged x_s, averaged at finite amplitude",
        WEIGHTED,
    ),
    ("dCL_oye", "Øye (1991), τ = 3 c/U", "smoothing spline (GCV)"),
    ("dCL_oye_weighted", "Øye (1991), τ = 3 c/U", WEIGHTED),
    ("dCL_oye_pchip", "Øye (1991), τ = 3 c/U", "polar points (PCHIP)"),
    ("dCL_hgm", "Hansen, Gaunaa & Madsen (2004), published constants", "smoothing spline (GCV)"),
    (
        "dCL_hgm_pchip",
        "Hansen, Gaunaa & Madsen (2004), published constants",
        "polar points (PCHIP)",
    ),
)


# what a ranked model has fitted to the URANS sweep, and how it is kept off the cases it scores
FITTED = {
    f"dCL_{CROSS_VALIDATED}": "τ̂₁ on the other half of the cases (2 folds of alternate α*; "
    "column tau1_hat_cv)",
}


def _model_means(name: str, record: Mapping, cpu_ms: float) -> dict[str, float]:
    """A model's cycle means as columns of :func:`plunge_validation`, suffixed by its name: the
    mean-lift change ΔC̄_L from its own C_L,s(α*), C̄_L itself, the drag change ΔC̄_D (NaN for a
    model of lift alone), χ_T where it has one, and the CPU time it took for the case."""
    drag = record.get("CD_mean") is not None and record.get("CD_s") is not None
    out = {
        f"dCL_{name}": _lift(record),
        f"CL_mean_{name}": record["CL_mean"],
        f"dCD_{name}": record["CD_mean"] - record["CD_s"] if drag else np.nan,
        f"cpu_ms_{name}": cpu_ms,
    }
    if record.get("chi_T") is not None:
        out[f"chi_T_{name}"] = record["chi_T"]
    return out


def model_ranking(table: pd.DataFrame, small: float = 0.02, small_drag: float = 0.002):
    """Every model against the URANS sweep: the RMS and largest error of its mean-lift change
    ΔC̄_L, of C̄_L itself and of its drag change ΔC̄_D, the cases whose sign agrees (cases with
    |ΔC̄_L,URANS| < ``small``, |ΔC̄_D,URANS| < ``small_drag`` left out of the count), and for a
    model with uncertainty bands (``<column>_lo``/``_hi``) in how
    many cases the URANS ΔC̄_L lies within its band.  A model's ΔC̄_L is taken from its own
    C_L,s(α*), its C̄_L error includes how far its lift curve is off the static point.  Columns
    a table lacks (a model of lift alone has no drag) are NaN.  The constants come from the
    paper (the ROM's) and the models' publications (Øye's, HGM's); the one model with a constant
    fitted to these URANS cases fits it on one half and is scored on the other
    (``fitted_to_urans``, :data:`FITTED`).  All use the URANS static polar."""
    urans = table["dCL_cfd"].to_numpy()
    signed = np.abs(urans) >= small
    rows = []
    for col, model, curve in RANKED:
        if col not in table:
            continue
        name = col.removeprefix("dCL_")
        err = table[col].to_numpy() - urans
        agree = np.sign(table[col].to_numpy()[signed]) == np.sign(urans[signed])
        row = {
            "model": model,
            "lift_curve": curve,
            "column": col,
            "fitted_to_urans": FITTED.get(col, "nothing"),
            "cases": len(err),
            "rms_dCL": _rms(err),
            "max_abs_dCL": float(np.abs(err).max()),
            "sign_agreement": f"{int(agree.sum())}/{int(signed.sum())}",
            "rms_CL_mean": np.nan,
            "max_abs_CL_mean": np.nan,
            "rms_dCD": np.nan,
            "max_abs_dCD": np.nan,
            "sign_agreement_dCD": "",
        }
        if f"CL_mean_{name}" in table and "CL_mean_cfd" in table:
            e = (table[f"CL_mean_{name}"] - table["CL_mean_cfd"]).to_numpy()
            row |= {"rms_CL_mean": _rms(e), "max_abs_CL_mean": float(np.abs(e).max())}
        drag = table.get(f"dCD_{name}")
        if drag is not None and "dCD_cfd" in table and drag.notna().all():
            urans_drag = table["dCD_cfd"].to_numpy()
            e = drag.to_numpy() - urans_drag
            signed_drag = np.abs(urans_drag) >= small_drag
            same = np.sign(drag.to_numpy()[signed_drag]) == np.sign(urans_drag[signed_drag])
            row |= {
                "rms_dCD": _rms(e),
                "max_abs_dCD": float(np.abs(e).max()),
                "sign_agreement_dCD": f"{int(same.sum())}/{int(signed_drag.sum())}",
            }
        # how often the URANS lies within the model's band over the ensemble of fits: whether
        # the fit's uncertainty alone could account for the error
        row["urans_in_band"] = ""
        if f"{col}_lo" in table and f"{col}_hi" in table:
            inside = (table[f"{col}_lo"] <= urans) & (urans <= table[f"{col}_hi"])
            row["urans_in_band"] = f"{int(inside.sum())}/{len(err)}"
        rows.append(row)
    return pd.DataFrame(rows).sort_values("rms_dCL", kind="stable").reset_index(drop=True)


MEASURED = "cpu_ms_"  # columns of plunge_validation that measure this machine, not the models


def reproducible(table: pd.DataFrame) -> pd.DataFrame:
    """:func:`plunge_validation`'s table without its CPU times: what a rerun reproduces to the
    byte (the times go to :func:`model_cost`)."""
    return table.drop(columns=[c for c in table if c.startswith(MEASURED)])


def model_cost(table: pd.DataFrame) -> pd.DataFrame:
    """CPU time per case of every ranked model in :func:`plunge_validation` (milliseconds, on the
    machine that built the table, one case at a time): median and largest over the cases.  A
    measurement, so apart from the ranking, which a rerun reproduces to the byte."""
    rows = []
    for col, model, curve in RANKED:
        cpu = table.get(f"{MEASURED}{col.removeprefix('dCL_')}")
        if cpu is None:
            continue
        rows.append(
            {
                "model": model,
                "lift_curve": curve,
                "column": col,
                "cases": len(cpu),
                "cpu_ms_median": float(cpu.median()),
                "cpu_ms_max": float(cpu.max()),
            }
        )
    return pd.DataFrame(rows)


def _rms(err: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.asarray(err, dtype=float) ** 2)))


def branch_validation(
    polars: Mapping[str, Path | str], plunges: list[PlungeResult], config: Mapping, formulas=None
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The URANS validation redone on each static branch past stall (issue 16).

    ``polars`` maps a name (``campaign``, ``up``, ``down``) to its polar CSV.  Returns, per
    plunging case and polar, the static C_L,s(α*) the polar gives and the plunging mean's
    distance from it (which flow state the plunging flow is nearer), and :func:`model_ranking`
    on each polar (the theory and the models fed a polar from one flow state, not a mix).
    """
    rows, rankings = [], []
    for name, path in polars.items():
        table, _, _ = plunge_validation(path, plunges, config, formulas)
        for r in table.itertuples():
            rows.append(
                {
                    "alpha_star_deg": r.alpha_star_deg,
                    "polar": name,
                    "CL_mean_cfd": r.CL_mean_cfd,
                    "CL_s_cfd": r.CL_s_cfd,
                    "dCL_cfd": r.dCL_cfd,
                    "CD_s_cfd": r.CD_s_cfd,
                    "chi_T_cfd": r.chi_T_cfd,
                    "dCL_theory": r.dCL_theory,
                    "dCL_rom": r.dCL_rom,
                    "dCL_oye_pchip": r.dCL_oye_pchip,
                }
            )
        rankings.append(model_ranking(table).assign(polar=name))
    return pd.DataFrame(rows), pd.concat(rankings, ignore_index=True)


def urans_label(plunge: Mapping) -> str:
    """Mesh level, cells, step and time scheme of a plunging URANS summary: what a number
    taken from it was computed on."""
    prov, spec = plunge["provenance"], plunge.get("spec", {})
    return (
        f"{prov['mesh_level']} mesh ({prov['cells']} cells), T/{prov['steps_per_cycle']}, "
        f"{spec.get('time_scheme', 'Euler')}"
    )


def _quasi_steady_means(polar: Polar, alpha_star_deg: float, H: float, k: float) -> dict:
    """:func:`quasi_steady_lift_change` as cycle means (C_L,s(α*) of the points, linear)."""
    cl_s = float(np.interp(alpha_star_deg, polar.alpha_deg, polar.cl))
    return {"CL_s": cl_s, "CL_mean": cl_s + quasi_steady_lift_change(polar, alpha_star_deg, H, k)}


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


def campaign_cost(statics: list[Mapping], plunges: list[Mapping]) -> pd.DataFrame:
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


def cases_lesp(
    plunges: list[PlungeResult], alphas=(15.0, 20.0), samples: int = 201
) -> pd.DataFrame:
    """LESP (6.1) over one cycle of the kinematics of the plunging cases at ``alphas`` (the first
    two cases if none is there): Fig. 12 for the URANS cases."""
    chosen = [p for p in plunges if p.alpha_star_deg in alphas] or plunges[:2]
    theta = np.linspace(0, 2 * np.pi, samples)
    rows = [
        pd.DataFrame(
            {
                "t_over_T": theta / (2 * np.pi),
                "alpha_star_deg": p.alpha_star_deg,
                "lesp": lesp_plunge(theta, np.radians(p.alpha_star_deg), p.H, p.k),
            }
        )
        for p in chosen
    ]
    return pd.concat(rows, ignore_index=True)
