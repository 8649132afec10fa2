"""The model ranking of the URANS validation: the columns a model's cycle means
make in :func:`rom.analysis.validation.plunge_validation`'s table, every ranked model (what it is,
the lift curve it uses, what it fitted to the URANS), its errors against the sweep, its cost, and
the one constant fitted by cross-validation (the stall-aware ROM's separation lag)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

__all__ = [
    "RANKED",
    "FITTED",
    "SEPARATION_LAG_GRID",
    "CROSS_VALIDATED",
    "model_columns",
    "model_ranking",
    "model_cost",
    "reproducible",
    "cross_validation_folds",
    "cross_validated_lag",
]


# separation lags τ̂₁ = Uτ/b the cross-validation chooses from: the paper's 2, Hansen–Gaunaa–
# Madsen's T_f = 3 (in c/2U), Øye's 3–4 c/U (6–8), and longer, up to 12 c/U, a lag that leaves
# x_s nearly frozen over a cycle at k = 0.5 (k τ̂₁ = 12)
SEPARATION_LAG_GRID = (1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0)


CROSS_VALIDATED = "kirchhoff_pchip_cv"


def cross_validation_folds(n: int) -> list[np.ndarray]:
    """Two folds of ``n`` cases sorted by α*: alternate cases, so that each fold spans the
    attached, the stall and the post-stall angles."""
    return [np.arange(0, n, 2), np.arange(1, n, 2)]


def cross_validated_lag(
    table: pd.DataFrame, lagged: list[list], folds: list[np.ndarray] | None = None
) -> pd.DataFrame:
    """The stall-aware ROM on the points (``kirchhoff_pchip``) with its separation lag τ̂₁
    fitted, not taken from the paper: each fold's cases are predicted with the τ̂₁ of
    :data:`SEPARATION_LAG_GRID` that minimises the RMS error of ΔC̄_L over the *other* fold
    (:func:`cross_validation_folds`), so that no case is scored by a constant fitted to it.
    ``lagged[i][j]``: case i's (record, CPU ms) at the grid's j-th lag.  Adds the model's
    columns (suffix :data:`CROSS_VALIDATED`) and ``tau1_hat_cv``, the lag each case used.
    ``folds``: the row indices of each fold (default :func:`cross_validation_folds`; e.g. one
    fold per regime of (k, A_eff), each predicted with the lag fitted on all the others)."""
    urans = table["dCL_cfd"].to_numpy()
    error = np.array([[_lift(r) for r, _ in case] for case in lagged]) - urans[:, None]
    chosen = np.empty(len(table), dtype=int)
    folds = cross_validation_folds(len(table)) if folds is None else folds
    for fold in folds:
        other = np.setdiff1d(np.arange(len(table)), fold)
        chosen[fold] = int(np.argmin(np.sqrt(np.mean(error[other] ** 2, axis=0))))
    cols = [model_columns(CROSS_VALIDATED, *lagged[i][j]) for i, j in enumerate(chosen)]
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


def model_columns(name: str, record: Mapping, cpu_ms: float) -> dict[str, float]:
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


def model_ranking(
    table: pd.DataFrame,
    small: float = 0.02,
    small_drag: float = 0.002,
    fitted: Mapping[str, str] | None = None,
):
    """Every model against the URANS sweep: the RMS and largest error of its mean-lift change
    ΔC̄_L, of C̄_L itself and of its drag change ΔC̄_D, the cases whose sign agrees (cases with
    |ΔC̄_L,URANS| < ``small``, |ΔC̄_D,URANS| < ``small_drag`` left out of the count), and for a
    model with uncertainty bands (``<column>_lo``/``_hi``) in how
    many cases the URANS ΔC̄_L lies within its band.  A model's ΔC̄_L is taken from its own
    C_L,s(α*), its C̄_L error includes how far its lift curve is off the static point.  Columns
    a table lacks (a model of lift alone has no drag) are NaN.  The constants come from the
    paper (the ROM's) and the models' publications (Øye's, HGM's); the one model with a constant
    fitted to these URANS cases fits it on one half and is scored on the other
    (``fitted_to_urans``, :data:`FITTED`, or ``fitted`` where its folds are others).  All use
    the URANS static polar."""
    fitted = FITTED if fitted is None else fitted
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
            "fitted_to_urans": fitted.get(col, "nothing"),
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
