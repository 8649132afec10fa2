"""Predictions over a grid of plunging motions: every (α*, k, A_eff) of three axes in one table,
the question a user asks ("what mean lift does *my* oscillation give") over frequency and
amplitude as well as the mean angle.

Each (k, A_eff) pair is one call of :func:`rom.analysis.predict.averaged` over all α* at once
(vectorised), so a row equals the one-at-a-time prediction of its case exactly (the same code
on the same numbers); an angle the route refuses is a row with ``NaN`` means and its reason.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from .predict import MEANS, Kinematics, ROMSettings, averaged_each
from .validity import assess

__all__ = ["prediction_grid", "GRID_COLUMNS"]

# the columns of a grid's table besides the verdict's (rom.analysis.validity)
GRID_COLUMNS = ("alpha_deg", "k", "A_eff_deg", "H", *MEANS, "refused")


def prediction_grid(
    fit,
    alpha_deg: Sequence[float],
    k: Sequence[float],
    a_eff_deg: Sequence[float],
    settings: ROMSettings | None = None,
    method: str = "series",
    formulas=None,
    verdict: bool = True,
) -> pd.DataFrame:
    """Cycle means of plunging for every (α*, k, A_eff) of the three axes.

    Parameters
    ----------
    fit
        The fitted polar.
    alpha_deg, k, a_eff_deg
        The axes: mean angles (degrees), reduced frequencies, amplitudes arctan(Hk) (degrees).
    settings, method, formulas
        As :func:`rom.analysis.predict.averaged`.
    verdict
        Add the verdict's columns (:func:`rom.analysis.validity.assess`).

    Returns
    -------
    pandas.DataFrame
        One row per case, ordered by k, then A_eff, then α*: :data:`GRID_COLUMNS` (``refused``:
        the reason where the route refused the case, else empty) and the verdict's.
    """
    settings = settings or ROMSettings()
    alphas = np.asarray(alpha_deg, dtype=float)
    blocks = []
    for kk in np.asarray(k, dtype=float):
        for a in np.asarray(a_eff_deg, dtype=float):
            kin = Kinematics.plunge(alphas, float(a), float(kk))
            record, refused = averaged_each(fit, kin, settings, formulas=formulas, method=method)
            block = pd.DataFrame(
                {
                    "alpha_deg": alphas,
                    "k": kk,
                    "A_eff_deg": a,
                    "H": kin.H,
                    **{m: _column(record, m, alphas.size) for m in MEANS},
                    "refused": [r or "" for r in refused],
                }
            )
            if verdict:
                ok = np.array([r is None for r in refused])
                v = _verdict(fit, kin, settings, method, record, ok, formulas)
                for col, values in v.items():
                    block[col] = values
            blocks.append(block)
    return pd.concat(blocks, ignore_index=True)


def _column(record: dict, key: str, n: int) -> np.ndarray:
    v = record.get(key)
    if v is None:
        return np.full(n, np.nan)
    return np.broadcast_to(np.asarray(v, dtype=float), (n,)).copy()


def _at(record: dict, ok: np.ndarray) -> dict:
    """``record`` at the angles ``ok`` (its per-angle arrays indexed, the rest as they are)."""
    return {
        k: (np.asarray(v)[ok] if np.ndim(v) == 1 and np.size(v) == ok.size else v)
        for k, v in record.items()
    }


def _verdict(fit, kin, settings, method, record, ok, formulas) -> dict:
    """The verdict's columns for the angles the route took (``ok``); empty where it refused
    (the ``refused`` column says why)."""
    n = ok.size
    out: dict[str, np.ndarray] = {}
    if ok.any():
        taken = Kinematics(kin.alpha_deg[ok], H=kin.H, k=kin.k)
        # the record of the angles taken: its per-angle values at those angles (no recompute)
        taken_record = record if ok.all() else _at(record, ok)
        v = assess(fit, taken, settings, taken_record, method)
    for col in ("validity", "validity_CL", "validity_CD", "validity_xs", "validity_reasons"):
        values = np.full(n, "", dtype=object)  # a refused case has no number to judge
        if ok.any():
            values[ok] = v[col]
        out[col] = values
    for col in ("series_truncation_dCL", "series_truncation_dCD", "series_truncation_dxs"):
        values = np.full(n, np.nan)
        if ok.any():
            values[ok] = np.asarray(v[col], dtype=float)
        out[col] = values
    return out
