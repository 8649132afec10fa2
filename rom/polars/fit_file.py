"""A fit as a file: the self-contained ``.npz`` artefact the workflow passes between jobs (the
polar fitted, the B-splines, C_D,f and how they were chosen), read back with its version
checked, and the fitted curves as a table.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.interpolate import BSpline

from ..files import replacing
from .fits import PolarFit
from .polar import Polar, PolarError

__all__ = ["FIT_FILE_VERSION", "save_fit", "read_fit", "fit_table"]


FIT_FILE_VERSION = 1  # of the arrays save_fit writes; read_fit refuses any other


def save_fit(fit: PolarFit, path: Path | str) -> Path:
    """Write a fit as a self-contained ``.npz`` artefact: the (windowed, mirrored) polar it was
    fitted to, the B-spline knots, coefficients and degrees of C_L,s, C_D and k_S, and C_D,f.
    :func:`read_fit` rebuilds the identical :class:`PolarFit` (the same floats), so the jobs
    downstream of the workflow's fit evaluate exactly the curves the fit job made."""
    path = Path(path)
    if not isinstance(fit.cl_spline, BSpline):
        raise PolarError(
            f"{fit.polar.source}: a {fit.curve} lift curve is not a B-spline; fit files hold "
            "splines (fit gcv or weighted)"
        )
    p = fit.polar
    arrays: dict[str, np.ndarray] = {
        "alpha_deg": p.alpha_deg,
        "cl": p.cl,
        "cd": p.cd,
        "ks_held": fit.ks_held,
        "cd_friction": np.array(fit.cd_friction),
        "lam_cl": np.array(fit.lam_cl),
    }
    for name in ("cm", "confidence", "cl_std"):
        if getattr(p, name) is not None:
            arrays[name] = getattr(p, name)
    for name in ("cl", "cd", "ks"):
        spl = getattr(fit, f"{name}_spline")
        arrays[f"{name}_t"], arrays[f"{name}_c"] = spl.t, spl.c
        arrays[f"{name}_k"] = np.array(spl.k)
        arrays[f"{name}_extrapolate"] = np.array(spl.extrapolate)
    meta = {
        "version": FIT_FILE_VERSION,
        "airfoil": p.airfoil,
        "reynolds": p.reynolds,
        "mach": p.mach,
        "source": p.source,
        "notes": list(p.notes),
        "missing_deg": list(p.missing_deg),
        "cd_friction_source": fit.cd_friction_source,
        "curve": fit.curve,
    }
    arrays["meta"] = np.array(json.dumps(meta))
    with replacing(path) as tmp, open(tmp, "wb") as f:  # a file: np.savez must not add ".npz"
        np.savez(f, **arrays)
    return path


def read_fit(path: Path | str) -> PolarFit:
    """The :class:`PolarFit` that :func:`save_fit` wrote to ``path``."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
        meta = json.loads(str(data["meta"]))
    except (OSError, ValueError, KeyError) as err:
        raise PolarError(
            f"{path}: not a fit written by rom (save_fit): {err}; rebuild it with the workflow's "
            "fit rule or rom.polars.fit_file.save_fit"
        ) from None
    if meta.get("version") != FIT_FILE_VERSION:
        raise PolarError(
            f"{path}: fit file version {meta.get('version')}, this rom reads "
            f"{FIT_FILE_VERSION}; rebuild the fit"
        )
    polar = Polar(
        data["alpha_deg"],
        data["cl"],
        data["cd"],
        cm=data.get("cm"),
        airfoil=meta["airfoil"],
        reynolds=meta["reynolds"],
        mach=meta["mach"],
        source=meta["source"],
        confidence=data.get("confidence"),
        notes=tuple(meta["notes"]),
        missing_deg=tuple(meta["missing_deg"]),
        cl_std=data.get("cl_std"),
    )

    def spline(name: str) -> BSpline:
        return BSpline(
            data[f"{name}_t"],
            data[f"{name}_c"],
            int(data[f"{name}_k"]),
            extrapolate=data[f"{name}_extrapolate"].item(),
        )

    return PolarFit(
        polar,
        spline("cl"),
        spline("cd"),
        spline("ks"),
        float(data["cd_friction"]),
        float(data["lam_cl"]),
        data["ks_held"],
        meta["cd_friction_source"],
        meta.get("curve", "gcv"),
    )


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
        "fit": fit.curve,
        **fit.extrema(),
        "curvature_sign_changes_deg": fit.curvature_sign_changes(),
        "not_converged_deg": list(fit.polar.missing_deg),
        "notes": list(fit.polar.notes),
    }
    return table, meta
