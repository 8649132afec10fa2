"""What every case of the URANS campaign shares: its provenance and CPU times, the campaign's
defaults, plain-JSON summaries, and :func:`assess_case` (what the acceptance tests say of a
record so far).  The cases themselves: :mod:`cfd_cases.static` (one static angle),
:mod:`cfd_cases.branch` (a static branch past stall), :mod:`cfd_cases.plunge` (one plunging
case).
"""

from __future__ import annotations

import json
import platform
from dataclasses import asdict
from datetime import date
from pathlib import Path

import numpy as np
import pandas as pd

from .acceptance import (
    NotPeriodic,
    NotSettled,
    UnresolvedLift,
    static_summary,
    urans_static_summary,
)
from .directories import MANIFEST
from .forces import read_force_coefficients, solver_times
from .mesh import LEVELS, cell_count
from .periodicity import cycle_means, plunge_summary
from .specs import OPENFOAM_VERSION

__all__ = ["assess_case", "case_times", "provenance", "to_jsonable", "written_length"]


def case_times(*cases: Path) -> dict:
    """Solver CPU and wall time of the cases behind one result, summed over restarts."""
    cpu, wall = (sum(x) for x in zip(*(solver_times(c) for c in cases), strict=True))
    return {"cpu_time_s": cpu, "wall_time_s": wall}


def provenance(level: str, **extra) -> dict:
    return {
        "solver": OPENFOAM_VERSION,
        "turbulence_model": "k-omega SST",
        "mesh_level": level,
        "cells": cell_count(LEVELS[level]),
        "first_cell": LEVELS[level].first_cell,
        "machine": platform.machine(),
        "date": date.today().isoformat(),
        **extra,
    }


# The campaign's defaults (config/config.yaml's cfd block and the command line take these): the
# steady iterations before a URANS fallback, and the static URANS's length (chords travelled)
# and step.
STEADY_ITERATIONS = 2500
URANS_TIME = 120.0
URANS_DT = 0.01


def assess_case(
    case: Path | str, tol: float | None = None, stationary_tol: float | None = None
) -> dict:
    """What the acceptance tests say of a case's record so far, without running it: for a case
    still running (or stopped), whether its summary would be taken now, and if not, why.

    A plunging case gets the periodicity test (and with ``stationary_tol`` the stationarity
    test) of :func:`run_plunge`, with its cycle means; a static one the settling test of
    :func:`run_static` (steady, or URANS past stall).  ``tol`` defaults to those tests' own.
    Returns ``accepted``, ``reason`` (why not, else None), ``summary`` (the means the run would
    report, else None), the record's last ``time`` and, for a plunge, ``cycle_means``.
    """
    case = Path(case)
    manifest = case / MANIFEST
    if not manifest.is_file():
        raise ValueError(
            f"{case}: no case.json; not a case written by cfd_cases (fix: give the case "
            "directory itself, e.g. results/cfd/coarse/plunge/plunge_a20_k0.5_aeff5)"
        )
    spec = json.loads(manifest.read_text())
    df = read_force_coefficients(case, to_latest_time=False)  # a running record lags its writes
    given = {} if tol is None else {"tol": tol}
    out = {"case": str(case), "kind": spec["kind"], "time": float(df["Time"].iloc[-1])}
    try:
        if spec["kind"] == "plunge":
            period = float(spec["facts"]["period"])
            cm = cycle_means(df, period)
            out["cycles_complete"] = len(cm)
            out["cycle_means"] = cm.to_dict(orient="list")
            s = plunge_summary(df, period, case=str(case), stationary_tol=stationary_tol, **given)
        elif spec.get("steady", True):
            s = static_summary(df, case=str(case), **given)
        else:
            s = urans_static_summary(df, case=str(case), **given)
    except (NotPeriodic, NotSettled, UnresolvedLift) as why:
        return {**out, "accepted": False, "reason": str(why), "summary": None}
    summary = {k: v for k, v in asdict(s).items() if not isinstance(v, pd.DataFrame)}
    return {**out, "accepted": True, "reason": None, "summary": summary}


def written_length(case: Path, key: str, default: float) -> float:
    """A length (``cycles``, ``end_time``) an existing case was last set to run, else
    ``default``: resuming must not shorten a run-on, since a run may grow but never shrink."""
    manifest = case / MANIFEST
    if not manifest.exists():
        return default
    return json.loads(manifest.read_text()).get(key, default)


def to_jsonable(d: dict) -> dict:
    """Summaries hold numpy scalars and tuples: make them plain JSON."""
    return json.loads(
        json.dumps(
            d,
            default=lambda o: (
                o.tolist()
                if hasattr(o, "tolist")
                else float(o)
                if isinstance(o, np.floating)
                else str(o)
            ),
        )
    )
