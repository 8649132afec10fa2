"""Every model against the URANS plunges of each mesh, each mesh's cases scored against that
mesh's own static polar: the ranking per mesh.

The mesh moves the URANS truth (at α* = 20° the coarse and medium ΔC̄_L differ by more than
the best models differ from each other), so a ranking on one mesh alone may rank the mesh's
error. Two views per mesh: every case that mesh has, and only the α* that every mesh has
(the same operating points, so that a change of order between meshes is the mesh's, not the
case list's). The one constant fitted to URANS (the stall-aware ROM's separation lag τ̂₁)
is fitted within each mesh, on the other half of its cases, as on the sweep
(:data:`rom.analysis.ranking.FITTED`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd

from ..polars import read_polar
from ..records import PlungeResult
from .claims import paper_comparison
from .ranking import model_ranking
from .validation import plunge_validation, urans_means, within_polar

__all__ = [
    "MeshReference",
    "mesh_validation",
    "most_refined",
    "paper_comparison_by_mesh",
    "EVERY_CASE",
    "COMMON_CASES",
    "MOST_REFINED",
]

EVERY_CASE = "every case of this mesh"
COMMON_CASES = "the α* every mesh has"
MOST_REFINED = "the most refined case of each α*"

MeshReference = tuple[Path | str, Sequence[PlungeResult]]  # (static polar CSV, plunges)


def _cells(plunges: Sequence[PlungeResult]) -> int | None:
    cells = {p["provenance"].get("cells") for p in plunges}
    return cells.pop() if len(cells) == 1 else None


def _urans_change(polar, plunge: PlungeResult) -> dict:
    """The URANS means of a case its mesh's polar cannot score (:func:`urans_means`), where
    the polar reaches α* itself (nothing where it does not)."""
    lo, hi = polar.alpha_range_deg
    return urans_means(polar, plunge) if lo <= plunge.alpha_star_deg <= hi else {}


def mesh_validation(
    meshes: Mapping[str, MeshReference], config: Mapping, formulas=None
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The models of :func:`rom.analysis.validation.plunge_validation` against each mesh's
    plunging cases, on that mesh's static polar.

    A case whose oscillation leaves its mesh's polar (:func:`within_polar`: a polar still
    being run) is listed with its URANS mean (and its ΔC̄_L where the polar reaches α*) and
    ``scored`` False, and left out of the ranking.

    Parameters
    ----------
    meshes
        Mesh level (``coarse``, ``medium``, …) → (its static polar CSV, its plunging cases).
    config
        The workflow's configuration (its ``rom`` block; no uncertainty bands are computed).

    Returns
    -------
    table
        One row per case and mesh: ``mesh``, ``cells``, ``scored`` and, for scored cases,
        every model's columns (ΔC̄_L against the mesh's own C_L,s(α*)).
    ranking
        :func:`rom.analysis.ranking.model_ranking` per mesh and ``cases`` (:data:`EVERY_CASE`,
        :data:`COMMON_CASES`), the same columns.
    """
    config = {k: v for k, v in config.items() if k != "uncertainty"}  # no bands here
    tables = []
    for mesh, (polar_csv, plunges) in meshes.items():
        scored, off_polar = within_polar(polar_csv, list(plunges))
        polar = read_polar(polar_csv, mirror=True)
        rows = [
            {
                "scored": False,
                "alpha_star_deg": p.alpha_star_deg,
                "CL_mean_cfd": p.CL_mean,
                # the URANS change still, where the polar reaches α* itself
                **_urans_change(polar, p),
                "not_scored_because": why,
            }
            for p, why in off_polar
        ]
        table = pd.DataFrame(rows)
        if scored:
            table = pd.concat(
                [
                    plunge_validation(polar_csv, scored, config, formulas)[0].assign(scored=True),
                    table,
                ],
                ignore_index=True,
            )
        table.insert(0, "mesh", mesh)
        table.insert(1, "cells", _cells(plunges))
        tables.append(table.sort_values("alpha_star_deg", kind="stable"))
    table = pd.concat(tables, ignore_index=True)
    ok = table[table["scored"]]
    if ok.empty:
        raise ValueError(
            f"meshes {', '.join(meshes)}: no plunging case lies within its mesh's polar; "
            "run the static angles its oscillation spans (cfd_cases/reference/README.md)"
        )
    common = set.intersection(
        *(set(ok.loc[ok["mesh"] == mesh, "alpha_star_deg"]) for mesh in meshes)
    )
    rankings = []
    for mesh, group in ok.groupby("mesh", sort=False):
        for cases, rows in (
            (EVERY_CASE, group),
            (COMMON_CASES, group[group["alpha_star_deg"].isin(common)]),
        ):
            if rows.empty or (cases == COMMON_CASES and len(meshes) < 2):
                continue
            # a model this mesh's table has no values of (τ̂₁ cross-validated on one case)
            r = model_ranking(rows.dropna(axis=1, how="all").reset_index(drop=True))
            r.insert(0, "mesh", mesh)
            r.insert(1, "cells", group["cells"].iloc[0])
            r.insert(2, "cases_scored", cases)
            r.insert(
                3, "alpha_star_deg", " ".join(f"{a:g}" for a in sorted(rows["alpha_star_deg"]))
            )
            rankings.append(r)
    return table, pd.concat(rankings, ignore_index=True)


def _with_urans_change(table: pd.DataFrame) -> pd.DataFrame:
    """The rows of :func:`mesh_validation`'s table with a URANS ΔC̄_L: the scored cases and
    those whose mesh's polar reaches α* but not the whole oscillation (the URANS truth is
    there; only the models cannot be scored)."""
    return table[table["dCL_cfd"].notna()] if "dCL_cfd" in table else table.iloc[:0]


def most_refined(table: pd.DataFrame) -> pd.DataFrame:
    """Of :func:`mesh_validation`'s cases with a URANS ΔC̄_L, the one with the most cells at
    each α*: the sweep as the most refined URANS of each angle gives it (each ΔC̄_L against its
    own mesh's static lift)."""
    ok = _with_urans_change(table)
    best = (
        ok.sort_values(["alpha_star_deg", "cells"], kind="stable").groupby("alpha_star_deg").tail(1)
    )
    return best.reset_index(drop=True)


def paper_comparison_by_mesh(
    table: pd.DataFrame, lev: Mapping[str, Mapping[float, bool]] | None = None
) -> pd.DataFrame:
    """The paper's stated URANS results (:func:`rom.analysis.claims.paper_comparison`) against
    each mesh's sweep (every case with a URANS ΔC̄_L, scored by the models or not), and
    against the most refined case of each α* (:func:`most_refined`; its ``urans`` column names
    the mesh of every case it used). ``lev``: per mesh, the leading-edge vortex judged from
    that mesh's snapshots, where it has them."""
    lev = dict(lev or {})
    ok = _with_urans_change(table)
    parts = [
        paper_comparison(rows, lev.get(mesh)).assign(mesh=mesh)
        for mesh, rows in ok.groupby("mesh", sort=False)
    ]
    parts.append(paper_comparison(most_refined(table)).assign(mesh=MOST_REFINED))
    out = pd.concat(parts, ignore_index=True)
    return out[["mesh", *(c for c in out if c != "mesh")]]
