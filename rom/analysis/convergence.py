"""One plunging URANS case on several meshes or time steps: the convergence table, and the
study a manifest describes, its series' grid convergence indices (:mod:`rom.analysis.gci`)."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from rom.records import PlungeResult, StaticResult, mean_lift_uncertainty

from .gci import grid_convergence_index
from .urans_cases import cycles_to_periodicity

__all__ = [
    "plunge_convergence",
    "refinement_ratios",
    "convergence_study",
    "combined_uncertainty",
    "gci_table",
]

# the standard uncertainty of each quantity of the table, for the statistical check of a series
STANDARD_UNCERTAINTY = {
    "CL_mean": "CL_mean_u",
    "CD_mean": "CD_mean_u",
    "dCL": "dCL_u",
    "CL_s": "CL_s_u",
}
# the columns of the convergence table (:func:`plunge_convergence`)
TABLE_COLUMNS = (
    "case alpha_star_deg level cells first_cell steps_per_cycle mean_delta_t time_scheme "
    "CL_mean CD_mean CL_s CD_s dCL chi_T response response_period_cycles cycles_run "
    "periodic_from_cycle averaged_from_cycle CL_mean_u CD_mean_u dCL_u CL_s_u cpu_time_s"
).split()
# what a series refines unless its manifest entry names ``quantities``: the plunge's means
PLUNGE_QUANTITIES = ("CL_mean", "CD_mean", "dCL")
# two solutions whose difference is within this many standard errors of it are not told apart
NOISE_SIGMAS = 2.0


def plunge_convergence(cases: Mapping[str, tuple[dict, dict]]) -> pd.DataFrame:
    """The same plunging case on several meshes or time steps, side by side.

    ``cases`` maps a label to (plunging summary, static summary at α* on the same mesh level),
    both as written by ``cfd_cases.campaign``; a static summary ``None`` (not run yet on that
    level) leaves ΔC̄_L and χ_T of the case NaN rather than taking them from another mesh, and
    a plunging summary ``None`` (a level with only its static point, e.g. a finer mesh whose
    plunge is still to run) leaves every plunge column NaN, its level and cells the static's.
    One row each: mesh level, cells, first cell, steps per cycle, the mean step taken, time
    scheme, C̄_L, C̄_D, C_L,s, ΔC̄_L = C̄_L − C_L,s, χ_T by (6.2), the response (periodic, or
    stationary with no period), its period, the cycle from which it is periodic or averaged,
    the standard uncertainties of C̄_L, C̄_D, ΔC̄_L and C_L,s (``*_u``: a stationary
    response's standard errors, a periodic one's last change of its means; with the static
    point's, :func:`rom.records.mean_lift_uncertainty`) and the solver CPU time.
    """
    rows, nan = [], float("nan")
    for label, (p, s) in cases.items():
        if p is None:
            rows.append(_static_only_row(label, s))
            continue
        prov, spec = p["provenance"], p.get("spec", {})
        q = p["H"] ** 2 * p["k"] ** 2 / 4
        period = p.get("response_period_cycles", 1)
        stationary = p.get("response", "periodic") == "stationary"
        # the standard uncertainty of the means: a stationary response's standard errors, or
        # for a periodic one the change of its means over the last period (what the
        # periodicity test allowed, as a static case's settling change)
        u_cl, u_cd = (p["CL_mean_se"], p["CD_mean_se"]) if stationary else (p["periodicity"],) * 2
        u_s = nan if s is None else mean_lift_uncertainty(s)  # the static mean's (NaN: none)
        rows.append(
            {
                "case": label,
                "alpha_star_deg": p["alpha_star_deg"],
                "level": prov["mesh_level"],
                "cells": prov["cells"],
                "first_cell": prov.get("first_cell"),
                "steps_per_cycle": prov["steps_per_cycle"],
                # the step taken on average (a Courant limit shortens some): NaN where the
                # summary predates the record
                "mean_delta_t": prov.get("mean_delta_t", float("nan")),
                "time_scheme": spec.get("time_scheme", "Euler"),
                "CL_mean": p["CL_mean"],
                "CD_mean": p["CD_mean"],
                "CL_s": nan if s is None else s["CL"],
                "CD_s": nan if s is None else s["CD"],
                "dCL": nan if s is None else p["CL_mean"] - s["CL"],
                "chi_T": nan if s is None else -(p["CD_mean"] - s["CD"]) / q,
                "response": "stationary" if stationary else "periodic",
                "response_period_cycles": nan if stationary else period,
                "cycles_run": p["cycles_run"],
                "periodic_from_cycle": nan
                if stationary
                else cycles_to_periodicity(p["cycle_means"], p["periodicity_tolerance"], period),
                "averaged_from_cycle": p.get(
                    "averaged_from_cycle", p["cycles_run"] - p.get("cycles_averaged", 0) + 1
                ),
                "CL_mean_u": u_cl,
                "CD_mean_u": u_cd,
                # of ΔC̄_L: the plunge's and the static mean's, independent runs
                "dCL_u": float(np.hypot(u_cl, u_s)),
                "CL_s_u": u_s,
                "cpu_time_s": prov.get("cpu_time_s", float("nan")),
            }
        )
    # the columns in a plunge row's order, whatever row comes first (a static-only row: NaN)
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)


def _static_only_row(label: str, s: Mapping) -> dict:
    """The row of a level that has only its static point (:func:`plunge_convergence`): its mesh
    and C_L,s, C_D,s; the plunge's columns are filled with NaN by the table."""
    prov = s["provenance"]
    return {
        "case": label,
        "alpha_star_deg": s["alpha_deg"],
        "level": prov["mesh_level"],
        "cells": prov["cells"],
        "first_cell": prov.get("first_cell"),
        "CL_s": s["CL"],
        "CD_s": s["CD"],
        "CL_s_u": mean_lift_uncertainty(s),
        "cpu_time_s": prov.get("cpu_time_s", float("nan")),
    }


def convergence_study(manifest: Path | str) -> tuple[pd.DataFrame, list[dict]]:
    """The convergence table and GCIs that a manifest (``cases.json``) describes.

    The manifest lists ``cases`` (``label``, ``plunge`` and ``static`` summaries, paths relative
    to the manifest; ``static`` may be null while that level's static case runs, ``plunge``
    null for a level that has only its static point) and
    ``series`` (``labels`` coarse → fine, refinement ``ratio`` of mesh size
    or time step — a number, one per refinement, or ``"cells"``/``"steps"`` to read it from the
    summaries (:func:`refinement_ratios`) — the scheme's formal ``order`` where only two
    solutions exist, and optionally the ``quantities`` it refines, of C̄_L, C̄_D, ΔC̄_L and
    the static lift C_L,s, by their columns ``CL_mean``, ``CD_mean``, ``dCL``, ``CL_s``; the
    first three if not given), and optionally
    ``combined`` (``name``, ``series``: the series in independent directions, each by its name
    (the GCI of its finest solution) or as ``{"name": …, "solution": "coarser"}`` (the GCI at
    its next-coarser level: a step error measured at T/430 → T/860 taken at T/430)).  Each series
    gives Roache's GCI of C̄_L, C̄_D and ΔC̄_L of its finest solution, with the standard
    uncertainties of its solutions and whether its last refinement is within their noise
    (``within_noise``); each ``combined`` entry the GCIs of its series in quadrature
    (:func:`combined_uncertainty`).
    """
    manifest = Path(manifest)
    spec = json.loads(manifest.read_text())
    base = manifest.parent
    cases = {}
    for c in spec["cases"]:
        if c.get("plunge") is None and c.get("static") is None:
            raise ValueError(
                f"{manifest}: case {c['label']!r} names neither a plunge nor a static summary; "
                "fix: give at least one, or leave the case out"
            )
        summaries = []
        for key in ("plunge", "static"):
            if c.get(key) is None:
                summaries.append(None)
                continue
            path = base / c[key]
            if not path.is_file():
                raise FileNotFoundError(
                    f"{manifest}: case {c['label']!r} names {c[key]}, which is not there; fix the "
                    "path or commit the summary"
                )
            record = PlungeResult if key == "plunge" else StaticResult
            summaries.append(record.from_json(path))  # a malformed one: file, key, fix
        cases[c["label"]] = tuple(summaries)
    table = plunge_convergence(cases)
    by_label = table.set_index("case")
    gcis = []
    for s in spec.get("series", []):
        unknown = [label for label in s["labels"] if label not in by_label.index]
        if unknown:
            raise ValueError(f"{manifest}: series {s['name']!r} names unknown cases {unknown}")
        ratios = refinement_ratios(
            by_label.loc[s["labels"]], s["ratio"], f"{manifest}: {s['name']!r}"
        )
        quantities = s.get("quantities", PLUNGE_QUANTITIES)
        unknown = [q for q in quantities if q not in STANDARD_UNCERTAINTY]
        if unknown:
            raise ValueError(
                f"{manifest}: series {s['name']!r} refines unknown quantities {unknown}; fix: "
                f"name some of {list(STANDARD_UNCERTAINTY)}"
            )
        for quantity in quantities:
            values = [float(by_label.loc[label, quantity]) for label in s["labels"]]
            if not np.all(np.isfinite(values)):
                missing = [
                    lab for lab, v in zip(s["labels"], values, strict=True) if not np.isfinite(v)
                ]
                gcis.append(
                    {
                        "series": s["name"],
                        "quantity": quantity,
                        "values": values,
                        "error": f"{missing}: {_NOT_YET[quantity]} on that level yet",
                    }
                )
                continue
            try:
                g = grid_convergence_index(values, ratios, s.get("order"))
            except ValueError as why:  # non-monotone three-level series: said, not hidden
                g = {"error": str(why)}
            u = STANDARD_UNCERTAINTY[quantity]
            se = [float(by_label.loc[label, u]) for label in s["labels"]]
            # a refinement whose change is within the solutions' sampling noise (a stationary
            # response's mean is a statistic) measures the noise, not the discretisation error
            noise = float(np.hypot(se[-1], se[-2]))
            g["standard_uncertainties"] = se
            g["within_noise"] = bool(abs(values[-1] - values[-2]) <= NOISE_SIGMAS * noise)
            gcis.append({"series": s["name"], "quantity": quantity, "values": values, **g})
    for c in spec.get("combined", []):
        gcis.extend(combined_uncertainty(gcis, c["name"], c["series"]))
    return table, gcis


def refinement_ratios(cases: pd.DataFrame, ratio, series: str) -> float | list[float]:
    """The refinement ratio of each step of a series (its rows of the convergence table,
    coarse → fine) as its manifest gives it: a number (every step) or one per step, passed on
    as given (:func:`grid_convergence_index` checks them), ``"cells"``
    (the mesh size h ∝ N^(-1/2) of these 2-D meshes, one cell across the span: r = √(N_fine /
    N_coarse), the time step the same) or ``"steps"`` (the time step: the ratio of the steps
    per cycle, the mesh the same).  Read from the summaries, a ratio cannot drift from the
    meshes it describes.  ``series`` names the series in the errors."""
    if not isinstance(ratio, str):
        return ratio
    measure, fixed = {
        "cells": ("cells", "steps_per_cycle"),
        "steps": ("steps_per_cycle", "cells"),
    }.get(ratio, (None, None))
    if measure is None:
        raise ValueError(
            f"{series}: ratio {ratio!r}: give a number, one per refinement, 'cells' or 'steps'"
        )
    n = cases[measure].to_numpy(dtype=float)
    if not np.all(np.isfinite(n)):
        raise ValueError(
            f"{series}: ratio {ratio!r}, but {list(cases.index[~np.isfinite(n)])} have no "
            f"{measure} (a static point has no step per cycle); fix: a series of plunges, "
            "or give the ratios"
        )
    # a static point has no step per cycle nor time scheme: unknown is no difference
    if cases[fixed].nunique() > 1 or cases["time_scheme"].nunique() > 1:
        raise ValueError(
            f"{series}: ratio {ratio!r} refines one thing, but its cases differ in "
            f"{fixed} {list(cases[fixed])} or time scheme {list(cases['time_scheme'])}; fix: a "
            "series of cases that differ only in the refined one, or give the ratios"
        )
    r = n[1:] / n[:-1]
    return list(np.sqrt(r) if ratio == "cells" else r)


def combined_uncertainty(gcis: list[dict], name: str, series: list[str]) -> list[dict]:
    """The numerical uncertainty of one solution refined in several independent directions
    (mesh size, time step): the GCIs of each direction's series combined in quadrature, per
    quantity (Roache 1998; ASME V&V 20 §2-4, errors of independent sources).  It assumes each
    direction's relative error does not depend on the other's level (the time-step error
    measured on the coarse mesh holds on the fine one).  A quantity missing from any series,
    or with no GCI there, gets an ``error`` instead."""
    # each series by name (its finest solution's GCI) or {"name", "solution": "coarser"}
    refs = [
        (r, "gci") if isinstance(r, str) else (r["name"], _GCI_AT[r.get("solution", "finest")])
        for r in series
    ]
    out = []
    # what every series refines (the plunge's means where one is absent: it is said missing)
    named = [{g["quantity"] for g in gcis if g["series"] == n} for n, _ in refs]
    common = set.intersection(*named) if all(named) else set(PLUNGE_QUANTITIES)
    for quantity in [q for q in STANDARD_UNCERTAINTY if q in common]:
        parts = {g["series"]: g for g in gcis if g["quantity"] == quantity}
        missing = [n for n, key in refs if n not in parts or key not in parts[n]]
        row = {"series": name, "quantity": quantity, "combined": list(series)}
        if missing:
            row["error"] = f"no GCI of {quantity} in {missing}"
        else:
            row["gci"] = float(np.sqrt(sum(parts[n][key] ** 2 for n, key in refs)))
            row["within_noise"] = any(parts[n]["within_noise"] for n, _ in refs)
        out.append(row)
    return out


def gci_table(gcis: Sequence[Mapping]) -> pd.DataFrame:
    """The GCIs of :func:`convergence_study` as a table, one row per series and quantity:
    its solutions coarse → fine, the order used (observed or formal), whether that is the
    observed one, the observed order p̂ of three solutions and the safety factor
    (:func:`~rom.analysis.gci.grid_convergence_index`), the Richardson limit, the
    finest solution's GCI in percent, whether its last refinement is within the noise, and
    the reason where there is no GCI; a combination's row has its GCI and the series it
    combines instead of solutions."""
    rows = []
    for g in gcis:
        values = g.get("values")
        rows.append(
            {
                "series": g["series"],
                "quantity": g["quantity"],
                "solutions": " → ".join(f"{v:.4g}" for v in values) if values else "",
                "order": g.get("order", float("nan")),
                "observed_order": bool(g.get("observed", 0.0)),
                "observed_p": g.get("observed_p", float("nan")),
                "safety_factor": g.get("safety_factor", float("nan")),
                "extrapolated": g.get("extrapolated", float("nan")),
                "gci_percent": 100 * g["gci"] if "gci" in g else float("nan"),
                "within_noise": g.get("within_noise"),
                "combines": "; ".join(
                    c if isinstance(c, str) else f"{c['name']} at its {c['solution']} solution"
                    for c in g.get("combined", [])
                ),
                "no_gci_because": g.get("error", ""),
            }
        )
    return pd.DataFrame(rows)


# which GCI of a series a ``combined`` entry takes, by the solution it names
_GCI_AT = {"finest": "gci", "coarser": "gci_coarser"}
# what a level lacks where a quantity of a series is NaN there
_NOT_YET = {
    "CL_mean": "no plunge",
    "CD_mean": "no plunge",
    "dCL": "no plunge or no static C_L,s",
    "CL_s": "no static C_L,s",
}
