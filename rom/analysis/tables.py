"""The prediction tables of the workflow: the averaged theory over the α* grid for each figure's
motion (Figs 5b, 6, 7, 8, 9a) and for the URANS cases' kinematics (Fig. 9a).

A config is the validated ``config/config.yaml`` as a dict (:mod:`rom.config`); nothing here
knows Snakemake.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..config import ConfigError, alpha_grid
from ..polars.ensemble import FitEnsemble, fit_ensemble
from ..polars.fits import PolarFit, through_points
from .predict import Kinematics, ROMSettings, averaged, averaged_bands, averaged_each
from .provenance import prediction_provenance
from .validity import assess

__all__ = [
    "plunge_kinematics",
    "settings_from_config",
    "plunge_table",
    "pitch_table",
    "added_mass_table",
    "separation_table",
    "PREDICTION_TABLES",
    "cfd_theory_curve",
    "prediction_ensemble",
    "stall_aware_means",
    "STALL_AWARE",
    "VERDICT_COLUMNS",
    "table_provenance",
]

# the validated route beside the paper's series in every table: the stall-aware ROM
# (Kirchhoff's lift (4.15) at the lagged separation x_s) averaged at finite amplitude on PCHIP
# through the polar's points, with the configured (by default the paper's) τ̂₁ = 2, the best
# model of the URANS ranking fitted to nothing (model_ranking.csv: RMS ΔC̄_L 0.082 on the
# coarse sweep's branch polar, Øye's 0.077); the cross-validated τ̂₁ is not used: its folds
# are the very cases it is scored on
STALL_AWARE = {"stall_model": "kirchhoff", "method": "finite", "fit": "pchip"}
# the verdict on the paper's series (rom.analysis.validity), a column each
VERDICT_COLUMNS = (
    "validity",
    "validity_CL",
    "validity_CD",
    "validity_xs",
    "validity_reasons",
    "series_truncation_dCL",
    "series_truncation_dCD",
    "series_truncation_dxs",
)
# the verdict columns of the drag-only tables (pitching's χ_T, Figs 6 and 8)
DRAG_VERDICT_COLUMNS = ("validity_CD", "validity_reasons", "series_truncation_dCD")


def stall_aware_means(fit: PolarFit, kin: Kinematics, config: Mapping) -> dict:
    """The cycle means of the validated route (:data:`STALL_AWARE`) for ``kin``: a record of
    :func:`rom.analysis.predict.averaged`, ``NaN`` at an angle it refuses."""
    settings = settings_from_config(config, suction="alpha", stall_model="kirchhoff")
    record, _ = averaged_each(through_points(fit), kin, settings, method="finite")
    return record


def plunge_kinematics(config: Mapping, alpha_deg) -> Kinematics:
    """The configured plunge (``kinematics.k``, ``kinematics.a_eff_deg``) at mean angle(s)."""
    return Kinematics.from_config(config["kinematics"], alpha_deg)


def settings_from_config(config: Mapping, **changes) -> ROMSettings:
    """The ROM's constants of the ``rom`` config block, with ``changes``."""
    return ROMSettings.from_config(config["rom"], **changes)


def prediction_ensemble(
    fit: PolarFit, config: Mapping, needs_curvature: bool = True
) -> FitEnsemble | None:
    """The ensemble of admissible fits of ``fit``'s polar that the ``uncertainty`` block of the
    config asks for (:func:`rom.polars.ensemble.fit_ensemble`); ``None`` without the block."""
    u = config.get("uncertainty")
    if u is None:
        return None
    return fit_ensemble(
        fit, u["bootstrap"], seed=u["seed"], level=u["level"], needs_curvature=needs_curvature
    )


def plunge_table(
    fit: PolarFit, config: Mapping, formulas=None, ensemble: FitEnsemble | None = None
) -> pd.DataFrame:
    """Plunging at A_eff over the α* grid: mean lift, drag, separation and χ_T (Figs 5b, 7, 9a).

    χ_T variants of Fig. 5(b): total with k_S(α) ((5.14) + (5.18)); (5.14) alone (k_S at α*, no
    k_S-derivatives); no suction (k_S = 0); full suction (k_S = 2π).

    The verdict on the series (:data:`VERDICT_COLUMNS`, :mod:`rom.analysis.validity`) and the
    validated route's means beside it (``CL_mean_stall_aware``, ``CD_mean_stall_aware``,
    ``xs_mean_stall_aware``, ``chi_T_stall_aware``: :data:`STALL_AWARE`).

    With an ``ensemble`` of fits (default: the config's ``uncertainty`` block, see
    :func:`prediction_ensemble`), the band of C_L,s, k_S, C̄_L, ΔC̄_L = C̄_L − C_L,s, x̄_s and the
    total χ_T over its members that have a C″_L,s, as ``<column>_lo`` / ``<column>_hi`` (each
    member's ΔC̄_L from its own C_L,s: the band of a difference, not the difference of bands).
    """
    grid = alpha_grid(config)
    kin = plunge_kinematics(config, grid)
    series = settings_from_config(config, suction="alpha")
    total = averaged(fit, kin, series, formulas)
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
    verdict = assess(fit, kin, series, total)
    for col in VERDICT_COLUMNS:
        table[col] = verdict[col]
    stall = stall_aware_means(fit, kin, config)
    for col in ("CL_mean", "CD_mean", "xs_mean"):
        table[f"{col}_stall_aware"] = stall[col]
    table["chi_T_stall_aware"] = stall["chi_T"]
    table["tau1_hat_stall_aware"] = config["rom"]["tau1_hat"]
    if ensemble is None:
        ensemble = prediction_ensemble(fit, config)
    if ensemble is not None:
        table = table.assign(dCL=table["CL_mean"] - table["CL_s"])
        settings = settings_from_config(config, suction="alpha")
        bands = averaged_bands(ensemble, kin, settings, formulas)
        columns = {"CL_s": "CL_s", "k_S": "k_S", "CL_mean": "CL_mean", "dCL": "dCL"}
        columns |= {"xs_mean": "xs_mean", "chi_T": "chi_T_total"}  # band key -> table column
        for key, col in columns.items():
            table[f"{col}_lo"], table[f"{col}_hi"] = bands[key]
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
            verdict = assess(fit, kin, settings, res)
            rows.append(
                pd.DataFrame(
                    {
                        "alpha_deg": grid,
                        "k": k,
                        "hinge_a": a,
                        "chi_T": chi,
                        **{c: verdict[c] for c in DRAG_VERDICT_COLUMNS},
                    }
                )
            )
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
        algebraic = settings_from_config(config, tau_v_hat=0.0)
        zero = averaged(fit, kin, algebraic, formulas)
        lag = averaged(fit, kin, settings_from_config(config, tau_v_hat=None), formulas)
        chi = -(zero["CD_mean"] - lag["CD_mean"]) / (np.radians(amp) ** 2 / 4)
        # the verdict on the algebraic law's mean drag: the lagged law's shares its terms
        verdict = assess(fit, kin, algebraic, zero)
        rows.append(
            pd.DataFrame(
                {
                    "alpha_deg": grid,
                    "k": k,
                    "chi_T_added_mass": chi,
                    **{c: verdict[c] for c in DRAG_VERDICT_COLUMNS},
                }
            )
        )
    return pd.concat(rows, ignore_index=True)


def separation_table(
    fit: PolarFit, config: Mapping, formulas=None, step_deg: float = 0.25
) -> pd.DataFrame:
    """Kirchhoff's x0 and the mean separation x̄_s of plunging at the configured k and A_eff
    (Fig. 7), over the fitted polar's range less the amplitude, every ``step_deg``: the
    series with its verdict (``validity_xs``, ``series_truncation_dxs``) and the validated
    route's (``xs_mean_stall_aware``)."""
    kin = plunge_kinematics(config, 0.0)
    # A_eff through degrees and back, as Fig. 7 always took it: the same grid to the last bit
    margin = np.radians(float(np.degrees(kin.a_eff)))
    a = np.arange(fit.alpha_min + margin, fit.alpha_max - margin + 1e-12, np.radians(step_deg))
    deg = np.degrees(a)
    kin_grid = plunge_kinematics(config, deg)
    settings = settings_from_config(config)
    res = averaged(fit, kin_grid, settings, formulas)
    verdict = assess(fit, kin_grid, settings, res)
    return pd.DataFrame(
        {
            "alpha_deg": deg,
            "x0": fit.x0(a, strict=False),
            "x0_clipped": fit.x0_flags(a).astype(int),
            "xs_mean": res["xs_mean"],
            "k": kin.k,
            "a_eff_deg": np.degrees(kin.a_eff),
            "validity_xs": verdict["validity_xs"],
            "series_truncation_dxs": verdict["series_truncation_dxs"],
            "xs_mean_stall_aware": stall_aware_means(fit, kin_grid, config)["xs_mean"],
            "tau1_hat_stall_aware": config["rom"]["tau1_hat"],
        }
    )


def table_provenance(fit: PolarFit, config: Mapping, name: str, polar_file=None) -> dict:
    """How the prediction table ``name`` was made (its ``.provenance.json`` sidecar): the
    paper's series with the configured ROM, and for the plunging and separation tables the
    validated route beside it (:data:`STALL_AWARE`), each with the fit, the polar file it was
    fitted from (``polar_file``, hashed) and the package version, and the columns of the
    series' verdict."""
    settings = settings_from_config(config)
    out = {
        "table": name,
        "series": prediction_provenance(fit, settings, "series", polar_file),
    }
    if name in ("plunge", "separation"):
        stall = settings_from_config(config, suction="alpha", stall_model="kirchhoff")
        out["stall_aware"] = {
            "columns": "*_stall_aware",
            **prediction_provenance(through_points(fit), stall, "finite", polar_file),
        }
    columns = {
        "plunge": VERDICT_COLUMNS,
        "separation": ("validity_xs", "series_truncation_dxs"),
        "pitch": DRAG_VERDICT_COLUMNS,
        "added_mass": DRAG_VERDICT_COLUMNS,
    }
    out["verdict"] = {
        "columns": list(columns[name]),
        "of": "series",
        "module": "rom.analysis.validity",
    }
    return out


PREDICTION_TABLES = {  # the workflow's prediction rule: table name -> builder
    "plunge": plunge_table,
    "pitch": pitch_table,
    "added_mass": added_mass_table,
    "separation": separation_table,
}


def cfd_theory_curve(
    fit: PolarFit, config: Mapping, formulas=None, ensemble: FitEnsemble | None = None
) -> pd.DataFrame:
    """The averaged mean lift of plunging (Fig. 9a) with the URANS cases' kinematics (cfd.k,
    cfd.a_eff_deg), over the part of ``alpha_grid`` the CFD polar covers with the oscillation
    (with its band, as :func:`plunge_table`)."""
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
    return plunge_table(fit, sub, formulas, ensemble)
