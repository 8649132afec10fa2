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
from ..parameters import plunge_amplitude
from ..polars.ensemble import FitEnsemble, fit_ensemble
from ..polars.fits import PolarFit
from .predict import Kinematics, ROMSettings, averaged, averaged_bands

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
]


def plunge_kinematics(config: Mapping, alpha_deg) -> Kinematics:
    """The configured plunge (``kinematics.k``, ``kinematics.a_eff_deg``) at mean angle(s)."""
    kin = config["kinematics"]
    return Kinematics(alpha_deg, H=plunge_amplitude(kin["k"], kin["a_eff_deg"]), k=kin["k"])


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

    With an ``ensemble`` of fits (default: the config's ``uncertainty`` block, see
    :func:`prediction_ensemble`), the band of C_L,s, k_S, C̄_L, ΔC̄_L = C̄_L − C_L,s, x̄_s and the
    total χ_T over its members that have a C″_L,s, as ``<column>_lo`` / ``<column>_hi`` (each
    member's ΔC̄_L from its own C_L,s: the band of a difference, not the difference of bands).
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
