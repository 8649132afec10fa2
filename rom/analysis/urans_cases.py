"""The URANS campaign's cases as tables (§6): what each plunging number was computed on, from
which cycle it is periodic, the static polar's mesh sensitivity, the campaign's cost and the
LESP of the cases (Fig. 12)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from rom.records import PlungeResult

from .theodorsen import lesp_plunge

__all__ = [
    "urans_label",
    "response_label",
    "cycles_to_periodicity",
    "mesh_sensitivity",
    "campaign_cost",
    "cases_lesp",
]


def urans_label(plunge: Mapping) -> str:
    """Mesh level, cells, step and time scheme of a plunging URANS summary: what a number
    taken from it was computed on."""
    prov, spec = plunge["provenance"], plunge.get("spec", {})
    return (
        f"{prov['mesh_level']} mesh ({prov['cells']} cells), T/{prov['steps_per_cycle']}, "
        f"{spec.get('time_scheme', 'Euler')}"
    )


def response_label(plunge: Mapping) -> str:
    """How a plunging summary's mean was taken: "period m" (its cycle means repeat every m
    cycles) or "no period: a stationary mean from cycle c" (a statistic over the cycles from
    c, ``cfd_cases.periodicity.plunge_summary`` with a stationary tolerance); a summary or a
    row of :func:`rom.analysis.convergence.plunge_convergence`'s table."""
    if plunge.get("response", "periodic") == "stationary":
        return f"no period: a stationary mean from cycle {plunge['averaged_from_cycle']}"
    return f"period {plunge.get('response_period_cycles', 1)}"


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
            f"{p['cycles_run']} cycles, {response_label(p)}",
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
