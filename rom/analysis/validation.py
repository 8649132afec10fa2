"""The URANS validation (§6): the theory, the full ROM, the stall-aware ROMs and the engineering
models on the static URANS polar against the plunging means (Figs 9b, 14), with their bands over
the ensemble of fits, the quasi-steady reference, and the same on each static branch."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from rom.records import PlungeResult

from ..kinematics import effective_amplitude_deg, plunge_angle
from ..numerics.reference_models import oye_plunge, reference_plunge
from ..polars import Polar, PolarError, read_polar
from ..polars.ensemble import FitEnsemble
from ..polars.fits import PchipCurve, fit_polar, through_points
from .predict import Kinematics, averaged, averaged_bands, simulated
from .ranking import SEPARATION_LAG_GRID, cross_validated_lag, model_columns, model_ranking
from .tables import prediction_ensemble, settings_from_config
from .urans_cases import cycles_to_periodicity, urans_label

__all__ = [
    "plunge_validation",
    "within_polar",
    "urans_means",
    "branch_validation",
    "quasi_steady_lift_change",
]


def urans_means(polar: Polar, plunge: PlungeResult) -> dict:
    """A plunging URANS case's cycle means against the static polar of its own mesh: C_L,s and
    C_D,s at α* (interpolated), the changes ΔC̄_L (also as a percentage of C_L,s, NaN where the
    static lift is near zero), ΔC̄_D, χ_T by (6.2): −ΔC̄_D/(H²k²/4), and what the case was run
    on (:func:`urans_label`)."""
    a = plunge.alpha_star_deg
    cl_s = float(np.interp(a, polar.alpha_deg, polar.cl))
    cd_s = float(np.interp(a, polar.alpha_deg, polar.cd))
    q = plunge.H**2 * plunge.k**2 / 4
    return {
        "CL_s_cfd": cl_s,
        "CL_mean_cfd": plunge.CL_mean,
        "dCL_cfd": plunge.CL_mean - cl_s,
        # a percentage of a lift near zero (α* ≈ 0) means nothing
        "dCL_cfd_percent": 100 * (plunge.CL_mean - cl_s) / cl_s if abs(cl_s) > 0.05 else np.nan,
        "CD_s_cfd": cd_s,
        "CD_mean_cfd": plunge.CD_mean,
        "dCD_cfd": plunge.CD_mean - cd_s,
        "chi_T_cfd": -(plunge.CD_mean - cd_s) / q,
        "urans_case": urans_label(plunge),
    }


def within_polar(
    polar_csv: Path | str, plunges: list[PlungeResult]
) -> tuple[list[PlungeResult], list[tuple[PlungeResult, str]]]:
    """The cases a model of this polar can predict, and the others with the reason: an
    oscillation α* ± A_eff that leaves the polar's range (mirrored) has no lift curve to
    follow, and extrapolating one would score the extrapolation, not the model."""
    lo, hi = read_polar(polar_csv, mirror=True).alpha_range_deg
    scored, off = [], []
    for p in plunges:
        low, high = p.alpha_star_deg - p.a_eff_deg, p.alpha_star_deg + p.a_eff_deg
        if lo - 1e-9 <= low and high <= hi + 1e-9:
            scored.append(p)
        else:
            off.append(
                (p, f"α* ± A_eff = {low:g}..{high:g} deg leaves the polar ({lo:g}..{hi:g} deg)")
            )
    return scored, off


def plunge_validation(
    polar_csv: Path | str,
    plunges: list[PlungeResult],
    config: Mapping,
    formulas=None,
    ensemble: FitEnsemble | None = None,
    folds_by=None,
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

    ``folds_by``: a function of a case giving its fold of the separation lag's
    cross-validation (default: two folds of alternate α*); the lag of each fold's cases is
    fitted on all the other folds.
    """
    polar = read_polar(polar_csv, mirror=True)
    fit = fit_polar(polar.window(-30, 30))
    points = PchipCurve(polar.window(-30, 30))
    # the spline weighted by each point's own uncertainty, where the polar carries it (cl_std)
    weighted = None if polar.cl_std is None else fit_polar(polar.window(-30, 30), fit="weighted")
    # the ROM on the polar's own points: its lift curve (and with it Kirchhoff's x0) by PCHIP,
    # the spline's k_S; for the finite-amplitude averaging, which needs no C″_L,s
    on_points = through_points(fit)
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
            means |= model_columns(name, record, 1e3 * (time.process_time() - c0))
        # the stall-aware ROM on the points at every separation lag of the grid, for the lag
        # chosen by cross-validation (:func:`cross_validated_lag`)
        lagged.append([])
        for tau in SEPARATION_LAG_GRID:
            c0 = time.process_time()
            record = averaged(on_points, kin, replace(stall, tau1_hat=tau), method="finite")
            lagged[-1].append((record, 1e3 * (time.process_time() - c0)))
        urans = urans_means(polar, p)
        lift = ("CL_s_cfd", "CL_mean_cfd", "dCL_cfd", "dCL_cfd_percent")
        rows.append(
            {
                "alpha_star_deg": a,
                **{k: urans[k] for k in lift},
                **{k: v for k, v in means.items() if k.startswith("dCL_")},
                **{k: urans[k] for k in ("CD_s_cfd", "CD_mean_cfd", "dCD_cfd", "chi_T_cfd")},
                "chi_T_theory": means.pop("chi_T_theory"),
                "chi_T_rom": means.pop("chi_T_rom"),
                "periodicity": p["periodicity"],
                "cycles": p["cycles_run"],
                "response_period_cycles": p["response_period_cycles"],
                "cycles_to_periodicity": cycles_to_periodicity(
                    p["cycle_means"], p["periodicity_tolerance"], p["response_period_cycles"]
                ),
                "urans_case": urans["urans_case"],
                **{k: v for k, v in means.items() if not k.startswith("dCL_")},
            }
        )
    table = pd.DataFrame(rows)
    if folds_by is None and len(rows) >= 2:
        table = cross_validated_lag(table, lagged)
    elif folds_by is not None:
        keys = [folds_by(p) for p in plunges]
        groups = list(dict.fromkeys(keys))
        if len(groups) >= 2:
            folds = [np.flatnonzero([k == g for k in keys]) for g in groups]
            table = cross_validated_lag(table, lagged, folds)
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
        a_eff = effective_amplitude_deg(H, k)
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


def branch_validation(
    polars: Mapping[str, Path | str], plunges: list[PlungeResult], config: Mapping, formulas=None
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The URANS validation redone on each static branch past stall.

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
    a_eff = alpha_star_deg + np.degrees(plunge_angle(theta, H, k))
    if a_eff.min() < polar.alpha_deg[0] - 1e-9 or a_eff.max() > polar.alpha_deg[-1] + 1e-9:
        raise PolarError(
            f"{polar.source}: the effective angle of plunging at {alpha_star_deg:g} deg spans "
            f"{a_eff.min():.3g}..{a_eff.max():.3g} deg, beyond the polar's "
            f"{polar.alpha_deg[0]:g}..{polar.alpha_deg[-1]:g} deg; extend the polar"
        )
    cl = np.interp(a_eff, polar.alpha_deg, polar.cl)
    return float(cl.mean() - np.interp(alpha_star_deg, polar.alpha_deg, polar.cl))
