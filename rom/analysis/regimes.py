"""Every model against URANS plunges away from the sweep's operating point: the regime sweep of
reduced frequency k and amplitude A_eff (the coarse mesh, scored against its own static polar),
ranked regime by regime, with the one constant fitted to URANS (the stall-aware ROM's
separation lag τ̂₁) fitted leave-one-regime-out: each regime's cases are predicted with the lag
that fits every *other* regime best, so that no regime is scored by a constant fitted to it.

The paper's ε-analysis is a statement about how ΔC̄_L scales with amplitude and frequency; the
ranking per regime is where that statement, and each model, is measured."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from .ranking import CROSS_VALIDATED, model_ranking
from .validation import plunge_validation, within_polar

__all__ = ["regime_of", "regime_label", "regime_validation", "LEAVE_ONE_REGIME_OUT"]

LEAVE_ONE_REGIME_OUT = {
    f"dCL_{CROSS_VALIDATED}": "τ̂₁ on the other regimes of (k, A_eff) (leave-one-regime-out; "
    "column tau1_hat_cv)",
}


def regime_of(plunge) -> tuple[float, float]:
    """A case's regime: (k, A_eff in degrees), A_eff rounded to 0.01° (arctan(Hk) of a case
    set up at 5° comes back as 4.99999…)."""
    return (round(float(plunge.k), 6), round(float(plunge.a_eff_deg), 2))


def regime_label(regime: tuple[float, float]) -> str:
    k, a = regime
    return f"k = {k:g}, A_eff = {a:g}°"


def regime_validation(
    polar_csv: Path | str, plunges: list, config: Mapping, formulas=None
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The models of :func:`rom.analysis.validation.plunge_validation` against plunging cases
    of several regimes (the k = 0.5, A_eff = 5° sweep and the regime sweep together).

    A case whose oscillation α* ± A_eff leaves the polar's range (mirrored) cannot be predicted
    by a model of that polar: it is listed with its URANS means and ``scored`` False, and
    left out of the ranking.

    Returns
    -------
    table
        One row per case: ``regime``, ``k``, ``a_eff_deg``, ``scored`` and, for scored cases,
        every model's columns, the lag ``tau1_hat_cv`` fitted on the other regimes.
    ranking
        :func:`rom.analysis.ranking.model_ranking` per regime (``regime``; ``all``: every
        scored case), the same columns.
    """
    scored, off_polar = within_polar(polar_csv, plunges)
    config = {k: v for k, v in config.items() if k != "uncertainty"}  # no bands here
    table, _, _ = plunge_validation(polar_csv, scored, config, formulas, folds_by=regime_of)
    order = sorted(scored, key=lambda s: s.alpha_star_deg)  # the table's rows
    table.insert(0, "regime", [regime_label(regime_of(p)) for p in order])
    table.insert(1, "k", [regime_of(p)[0] for p in order])
    table.insert(2, "a_eff_deg", [regime_of(p)[1] for p in order])
    table.insert(3, "scored", True)
    left = [
        {
            "regime": regime_label(regime_of(p)),
            "k": regime_of(p)[0],
            "a_eff_deg": regime_of(p)[1],
            "scored": False,
            "alpha_star_deg": p.alpha_star_deg,
            "CL_mean_cfd": p.CL_mean,
            "not_scored_because": why,
        }
        for p, why in off_polar
    ]
    if left:
        table = pd.concat([table, pd.DataFrame(left)], ignore_index=True)
    table = table.sort_values(["k", "a_eff_deg", "alpha_star_deg"], kind="stable")
    table = table.reset_index(drop=True)
    rankings = []
    ok = table[table["scored"]]
    for label, group in [("all", ok), *ok.groupby("regime", sort=False)]:
        r = model_ranking(group.reset_index(drop=True), fitted=LEAVE_ONE_REGIME_OUT)
        r.insert(0, "regime", label)
        rankings.append(r)
    return table, pd.concat(rankings, ignore_index=True)
