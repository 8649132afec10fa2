"""The static polars of a URANS campaign, from its per-angle summaries (:mod:`rom.records`):
the campaign's own (each angle on its own start) and one flow state's branch past stall."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..files import write_atomic
from ..records import mean_lift_uncertainty
from .formats import write_csv
from .polar import Polar
from .sources import SourceError

__all__ = ["cfd_polar", "branch_polar", "write_campaign_polar", "write_branch_polar"]


def cfd_polar(summaries: list[dict]) -> tuple[Polar, dict]:
    """The static URANS polar from per-angle summaries (``cfd_cases.static.run_static``), with
    its provenance."""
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
        # each point's own uncertainty, for the fit weighted by it (fit: weighted)
        cl_std=np.array([mean_lift_uncertainty(s) for s in rows]),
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
        "cl_std": "each point's standard uncertainty of its mean C_L: the standard error of the "
        "time mean (from its lift spectrum; a steady run's iteration wobble) and the settling "
        "change, in quadrature (rom.records.mean_lift_uncertainty)",
    }
    return polar, provenance


def branch_polar(
    campaign: list[dict], branch: list[dict], direction: str, start: dict | None = None
) -> tuple[Polar, dict]:
    """The static URANS polar of one flow state past stall: the campaign's angles
    below the branch, the branch's own angles (``cfd_cases.branch.run_sweep``, each started
    from its neighbour's final state) and, going ``down``, the campaign's angle ``start`` it
    started from.  A polar from one branch, not a mix of the two states a fresh start can
    land in.  Summaries as ``cfd_cases.static.run_static`` writes them."""
    lo = min(s["alpha_deg"] for s in branch)
    keep = [s for s in campaign if s["alpha_deg"] < lo]
    if direction == "down":
        top = max(s["alpha_deg"] for s in branch)
        if start is None:
            raise SourceError(
                f"the downward branch {top:g}..{lo:g} deg needs the summary of the state it "
                "started from (the campaign's solution at its top angle)"
            )
        if start["alpha_deg"] <= top:
            raise SourceError(
                f"the downward branch {top:g}..{lo:g} deg starts at {start['alpha_deg']:g} deg, "
                "not above it: start it from the campaign's solution at its top angle"
            )
        keep.append(start)
    polar, prov = cfd_polar([*keep, *branch])
    polar = replace(polar, source=f"{polar.source}; {direction}ward static branch")
    branch_angles = sorted(s["alpha_deg"] for s in branch)
    return polar, {**prov, "branch": direction, "branch_angles_deg": branch_angles}


def write_branch_polar(
    polar_path: Path | str,
    provenance_path: Path | str,
    campaign: list[dict],
    branch: list[dict],
    direction: str,
    start: dict | None = None,
) -> dict:
    """Write one static branch's polar (:func:`branch_polar`) as CSV and its provenance as
    JSON, each whole or not at all; returns the provenance."""
    polar, prov = branch_polar(campaign, branch, direction, start)
    write_csv(polar, polar_path)
    write_atomic(Path(provenance_path), json.dumps(prov, indent=1))
    return prov


def write_campaign_polar(
    polar_path: Path | str, provenance_path: Path | str, summaries: list[dict]
) -> dict:
    """Write the campaign's static polar (:func:`cfd_polar`) as CSV and its provenance as JSON,
    each whole or not at all; returns the provenance."""
    polar, prov = cfd_polar(summaries)
    write_csv(polar, polar_path)
    write_atomic(Path(provenance_path), json.dumps(prov, indent=1) + "\n")
    return prov
