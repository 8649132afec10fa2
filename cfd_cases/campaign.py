"""The URANS campaign as functions the workflow calls: one static angle, one plunging case, and the
summaries (small JSON/CSV) that leave the case directories.

Static angles run steady ``simpleFoam`` first; if the coefficients do not settle (past stall),
transient ``pimpleFoam`` URANS continues from that solution and its settled mean is used.
Plunging cases start from the converged static solution at α*.
"""

from __future__ import annotations

import inspect
import json
import math
import platform
import sys
from dataclasses import asdict
from datetime import date
from pathlib import Path

import numpy as np
import pandas as pd

from rom.files import write_atomic
from rom.parameters import HALF_CHORD, plunge_amplitude

from .acceptance import (
    NotPeriodic,
    NotSettled,
    UnresolvedLift,
    cycle_means,
    plunge_summary,
    static_summary,
)
from .directories import MANIFEST, initialize_from, write_case
from .fields import vorticity_snapshots
from .foam import time_directories
from .forces import mesh_displacement, read_force_coefficients, solver_times
from .mesh import LEVELS, cell_count
from .results import StaticResult
from .run import DIVERGED, CaseDiverged, run_case
from .specs import OPENFOAM_VERSION, Flow, PlungeCase, StaticCase
from .spectra import lift_spectrum, shedding_frequency

__all__ = [
    "run_static",
    "run_sweep",
    "branch_order",
    "run_plunge",
    "assess_case",
    "static_solution",
    "plunge_case_dir",
    "plunge_vorticity",
    "provenance",
]


def _times(*cases: Path) -> dict:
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


def run_static(
    alpha_deg: float,
    root: Path | str,
    level: str = "coarse",
    reynolds: float = 5e5,
    airfoil: str = "NACA 0012",
    iterations: int = STEADY_ITERATIONS,
    urans_time: float = URANS_TIME,
    urans_dt: float = URANS_DT,
    processes: int = 1,
    tol: float = 2e-3,
    urans: bool = False,
    outer_correctors: int = StaticCase.outer_correctors,
    start_from: Path | str | None = None,
    branch_from: Path | str | None = None,
) -> dict:
    """Run (or resume) one static angle; return its summary.

    Steady iterations first; transient URANS continues from them where they do not settle or
    diverge, and always with ``urans`` (past stall: a steady RANS solution that settles there
    is one separated state, not the mean of the unsteady flow).  URANS runs ``urans_time``; a
    mean that has not settled then is run on, by half that length at a time, up to twice
    ``urans_time`` before the angle is refused.  The URANS takes ``outer_correctors`` PIMPLE
    iterations per step (default 2); a record whose lift jumps at the step scale is rerun with
    the plunging cases' 10.  Asking for 10 at once skips the 2-iteration attempt where it is
    known to burst; the 10-iteration case is the same either way.

    Where the steady iterations diverge, the URANS starts from ``start_from`` (a finished case
    on the same mesh level, e.g. a converged lower angle) if given, else from the nearest
    finished URANS angle under ``root``, else from uniform flow.

    ``branch_from`` (a finished case at a neighbouring angle on the same mesh level) follows one
    branch of a polar with two flow states past stall: no steady iterations (they pick a state
    of their own), the URANS starts from that case's final state (:func:`run_sweep`).
    """
    root = Path(root)
    for name, given in (("--start-from", start_from), ("--branch-from", branch_from)):
        if given is not None and not (Path(given).is_dir() and _has_solution(given)):
            raise ValueError(
                f"{given}: no solution to start the URANS at {alpha_deg:g} deg from; fix: run "
                f"that case first (a finished case on the same mesh level) or drop {name}"
            )
    flow = Flow(airfoil, reynolds, alpha_deg)
    urans_args = (flow, level, root, urans_time, urans_dt, processes, tol, outer_correctors)
    if branch_from is not None:  # one branch: no steady iterations, from the neighbour's state
        start = Path(branch_from)
        ran: list[Path] = []
        source, df, s, scheme, notes = _urans_retrying(*urans_args, start, ran)
        method = f"transient pimpleFoam URANS, {scheme}" + "".join(f"; {n}" for n in notes)
        method += f"; branch from {start.parent.name}/{start.name}"
        spectrum = lift_spectrum(df, start=df["Time"].iloc[-1] / 2)
        return _static_record(alpha_deg, s, method, source, level, reynolds, airfoil, ran, spectrum)
    steady = write_case(
        StaticCase(flow, level, True, iterations, processes=processes),
        root / f"steady_a{alpha_deg:g}",
    )
    method = "steady simpleFoam"
    spectrum = None
    ran = [steady]  # the cases behind the result, for its CPU time
    source = steady  # the case whose record gave the mean (a plunge at this angle starts there)
    try:
        run_case(steady)
        df = read_force_coefficients(steady)
        s = static_summary(df, tol=tol, case=str(steady))
        if urans:
            raise NotSettled("past stall: URANS asked for")
    except (NotSettled, CaseDiverged) as why:
        reason = (
            "URANS asked for past stall"
            if urans and isinstance(why, NotSettled)
            else type(why).__name__
        )
        # start from the steady solution, unless it diverged: then from the nearest angle's
        # finished URANS (docs/decisions.md D6)
        if isinstance(why, NotSettled):
            start = steady
        elif start_from is not None:
            start = Path(start_from)
        else:
            start = _nearest_urans(root, alpha_deg)
        source, df, s, scheme, notes = _urans_retrying(*urans_args, start, ran)
        method = f"transient pimpleFoam URANS, {scheme} (steady: {reason})"
        method += "".join(f"; {n}" for n in notes)
        if start is not None and start != steady:
            method += f"; started from {start.name}"
        spectrum = lift_spectrum(df, start=df["Time"].iloc[-1] / 2)
    return _static_record(alpha_deg, s, method, source, level, reynolds, airfoil, ran, spectrum)


def _urans_retrying(flow, level, root, urans_time, urans_dt, processes, tol, outer, start, ran):
    """The static URANS of an angle, retried as the campaign's policy says: Euler where
    backward diverges; the plunging cases' PIMPLE iterations where the lift jumps at the step
    scale (unconverged iterations), or where Euler diverges too (unconverged iterations that
    grow into a divergence: the up branch's 16°, started from the attached 15° state), then
    backward again and Euler.  Appends every attempted case to ``ran`` (a failed attempt costs
    CPU too); returns the case, its record, its settled mean, the time scheme and notes on the
    PIMPLE iterations."""
    scheme, asked, retried, diverged = "backward", outer, [], []
    while True:
        ran.append(_urans_dir(root, flow.alpha_deg, scheme, outer))
        try:
            source, df, s = _static_urans(
                flow, level, root, urans_time, urans_dt, processes, tol, scheme, outer, start
            )
            break
        except CaseDiverged as why:
            # what stopped it, without the case path and the advice: "force coefficient 56.2
            # beyond ±50 near t = 19.8" (the summary keeps it; the log says it at once)
            reason = str(why).split(": ", 1)[-1].split(";")[0]
            diverged.append(f"{scheme}, {outer} PIMPLE iterations, diverged: {reason}")
            if scheme == "backward":
                scheme = "Euler"
            elif outer < PlungeCase.outer_correctors:
                retried.append(f"{outer} PIMPLE iterations: backward and Euler diverged")
                scheme, outer = "backward", PlungeCase.outer_correctors
            else:
                raise
            print(f"{why}\n  retrying with {scheme}, {outer} PIMPLE iterations", file=sys.stderr)
        except UnresolvedLift as why:
            if outer >= PlungeCase.outer_correctors:
                raise
            retried.append(f"{outer} PIMPLE iterations: lift not resolved")
            outer = PlungeCase.outer_correctors
            # the log says why the angle runs again, as it does for a divergence
            print(f"{why}\n  retrying with {scheme}, {outer} PIMPLE iterations", file=sys.stderr)
    notes = list(diverged)
    if retried:
        notes.append(f"{outer} PIMPLE iterations ({'; '.join(retried)})")
    elif asked != StaticCase.outer_correctors:
        notes.append(f"{outer} PIMPLE iterations (asked for)")
    return source, df, s, scheme, notes


def _static_record(alpha_deg, s, method, source, level, reynolds, airfoil, ran, spectrum) -> dict:
    """The summary of a static angle (:func:`run_static`) from its settled mean ``s``."""
    out = {
        "alpha_deg": alpha_deg,
        "CL": s.CL,
        "CD": s.CD,
        "CL_std": s.CL_std,
        "CD_std": s.CD_std,
        "method": method,
        "case": source.name,
        "window": s.window,
        "samples": s.samples,
        "settling_change": float(s.settled_change),
        "settling_tolerance": float(s.settling_tolerance),
        "provenance": provenance(
            level,
            reynolds=reynolds,
            airfoil=airfoil,
            **_times(*ran),
        ),
    }
    if spectrum is not None:
        out["shedding_frequency"] = shedding_frequency(spectrum)
        out["spectrum"] = spectrum.iloc[:200].to_dict(orient="list")
    return out


def branch_summary_path(directory: Path | str, alpha_deg: float) -> Path:
    """Where :func:`run_sweep` keeps the summary of one angle of a branch (``a{α}.json``),
    and where :func:`branch_summaries` reads it."""
    return Path(directory) / f"a{alpha_deg:g}.json"


def run_sweep(
    alphas_deg: list[float],
    root: Path | str,
    start: Path | str,
    level: str = "coarse",
    summaries: Path | str | None = None,
    **static_kw,
) -> list[dict]:
    """One branch of the static polar past stall (issue 16): the angles in the order given
    (up: 14, 15, … 25; down: 25, 24, … 14), each a URANS started from the final state of the
    angle before (the first from ``start``), each run to a settled mean as :func:`run_static`.

    With ``summaries`` (a directory) each angle's summary is written there as ``a{α}.json``
    as it finishes, and an angle whose summary is there is not run again: a sweep stopped
    mid-way resumes at its first unfinished angle (that one from its last written time).
    Each summary records under ``sweep`` the start and the settings it was run with; a kept
    summary run otherwise (a changed ``urans_time``, another start) is refused, not reused.
    """
    root, prev = Path(root), Path(start)
    out_dir = Path(summaries) if summaries is not None else None
    # what made each summary: a kept one must match what is asked now, else it is stale
    # (resolved against run_static's defaults: the command line and the workflow spell them
    # differently; the processes do not change the flow)
    defaults = inspect.signature(run_static).parameters
    keys = ("reynolds", "airfoil", "iterations", "urans_time", "urans_dt", "tol")
    keys += ("outer_correctors",)
    asked = {"level": level, **{k: static_kw.get(k, defaults[k].default) for k in keys}}
    done = []
    for a in alphas_deg:
        path = branch_summary_path(out_dir, a) if out_dir is not None else None
        made = {"start": str(prev), **asked}
        if path is not None and path.exists():
            summary = json.loads(path.read_text())
            if summary.get("sweep") != made:
                raise ValueError(
                    f"{path}: this angle of the branch was run with {summary.get('sweep')}, "
                    f"now asked for {made}; fix: delete {out_dir} and {root} to rerun the "
                    "branch with the new settings, or restore them"
                )
        else:
            summary = {**run_static(a, root, level, branch_from=prev, **static_kw), "sweep": made}
            if path is not None:  # whole or not at all: a rerun trusts what it finds
                write_atomic(path, json.dumps(to_jsonable(summary), indent=1))
        done.append(summary)
        prev = root / summary["case"]
    return done


def branch_summaries(
    directory: Path | str, alphas_deg: list[float], start: dict | None = None
) -> list[StaticResult]:
    """The summaries of a finished static branch, as :func:`run_sweep` writes them
    (``a{α}.json`` in ``directory``), for the angles in sweep order.

    Refused (``ValueError`` naming the file and the fix) if an angle has no summary (the branch
    is not finished: a partial branch is not a polar), a summary is not one, or the summaries
    are not one branch: each angle must have started from the final state of the one before
    (the first, with ``start``, from the case of that summary).
    """
    d = Path(directory)
    missing = [a for a in alphas_deg if not branch_summary_path(d, a).is_file()]
    if missing:
        raise ValueError(
            f"{d}: no summary of {', '.join(f'{a:g}' for a in missing)} deg; the branch is "
            "not finished (fix: rerun its `python -m cfd_cases sweep` command, which resumes "
            "at its first unfinished angle)"
        )
    rows = [StaticResult.from_json(branch_summary_path(d, a)) for a in alphas_deg]
    # each angle with the one it must have started from (the first: the start, if given)
    if start is not None:
        pairs = zip([start, *rows[:-1]], rows, strict=True)
    else:
        pairs = zip(rows[:-1], rows[1:], strict=True)
    for before, s in pairs:
        started = Path(s.get("sweep", {}).get("start", "")).name
        if started != before["case"]:
            raise ValueError(
                f"{s.source}: started from {started or 'no recorded state'}, not from the final "
                f"state of the {before['alpha_deg']:g} deg case before it ({before['case']}): "
                "these summaries are not one branch (fix: give the angles in the order the "
                "sweep ran them, or rerun the branch)"
            )
    return rows


def branch_order(alpha_deg: list[float], direction: str) -> list[float]:
    """The angles a static branch runs, in sweep order (issue 16): ``up`` all of them rising
    (the first from a lower angle's solution); ``down`` the rest falling, from the top angle's
    own solution (the campaign's, which starts the downward branch)."""
    angles = sorted({float(a) for a in alpha_deg})
    if direction == "up":
        return angles
    if direction == "down":
        return angles[::-1][1:]
    raise ValueError(f"branch direction {direction!r}: up or down")


def static_solution(root: Path | str, summary: dict) -> Path:
    """The case under ``root`` whose record gave a static angle's ``summary`` (from
    :func:`run_static`): a plunging case at that angle starts from its solution. Summaries
    written before they named their case: the backward URANS case, else the steady one."""
    root = Path(root)
    if "case" in summary:
        return root / summary["case"]
    urans = _urans_dir(root, summary["alpha_deg"], "backward")
    return urans if urans.exists() else root / f"steady_a{summary['alpha_deg']:g}"


def _urans_dir(
    root: Path, alpha_deg: float, scheme: str, outer: int = StaticCase.outer_correctors
) -> Path:
    suffix = "" if scheme == "backward" else f"_{scheme.lower()}"
    if outer != StaticCase.outer_correctors:
        suffix += f"_it{outer}"
    return root / f"urans{suffix}_a{alpha_deg:g}"


def _nearest_urans(root: Path, alpha_deg: float) -> Path | None:
    """The finished static URANS case nearest in angle (a start better than uniform flow)."""
    found = []
    for p in root.glob("urans*_a*"):
        try:
            a = float(p.name.rsplit("_a", 1)[1])
        except ValueError:
            continue
        if a != alpha_deg and (p / "logs" / "pimpleFoam.log").exists() and _has_solution(p):
            found.append((abs(a - alpha_deg), p))
    return min(found)[1] if found else None


def _has_solution(case: Path) -> bool:
    return any(t > 0 for t, _ in time_directories(case))


def _static_urans(flow, level, root, urans_time, urans_dt, processes, tol, scheme, outer, start):
    """One static URANS case run to a settled mean: up to two extensions by half its length.
    A case already run longer (a run-on, or by hand) keeps its length: runs grow, never shrink."""
    case_dir = _urans_dir(root, flow.alpha_deg, scheme, outer)
    end = max(urans_time, _written(case_dir, "end_time", urans_time))
    while True:
        case = write_case(
            StaticCase(
                flow,
                level,
                False,
                end_time=end,
                delta_t=urans_dt,
                processes=processes,
                outer_correctors=outer,
                time_scheme=scheme,
            ),
            case_dir,
        )
        # a case that diverged is refused by run_case at once: nothing to start it from (a
        # restored checkpoint keeps no fields of it, cfd_cases.checkpoint)
        if not _has_solution(case) and start is not None and not (case / DIVERGED).exists():
            initialize_from(case, start)
        run_case(case)
        df = read_force_coefficients(case)
        try:
            return case, df, urans_static_summary(df, tol, str(case))
        except NotSettled:
            if end >= 2 * urans_time - 1e-9:
                raise
            end = min(1.5 * end, 2 * urans_time)


def urans_static_summary(df, tol: float = 2e-3, case: str = ""):
    """The settled mean of a static URANS record: over its last half, whole periods of its
    dominant oscillation, with the noise allowance (:func:`static_summary`, ``oscillating``)."""
    return static_summary(df, window_fraction=0.5, tol=tol, case=case, oscillating=True)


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


def _written(case: Path, key: str, default: float) -> float:
    """A length (``cycles``, ``end_time``) an existing case was last set to run, else
    ``default``: resuming must not shorten a run-on, since a run may grow but never shrink."""
    manifest = case / MANIFEST
    if not manifest.exists():
        return default
    return json.loads(manifest.read_text()).get(key, default)


def plunge_case_dir(root: Path | str, alpha_star_deg: float, k: float, a_eff_deg: float) -> Path:
    """Where the plunging case at α*, k, A_eff lives under ``root``."""
    return Path(root) / f"plunge_a{alpha_star_deg:g}_k{k:g}_aeff{a_eff_deg:g}"


def plunge_vorticity(
    root: Path | str, alpha_star_deg: float, k: float, a_eff_deg: float, airfoil: str
) -> dict:
    """Vorticity snapshots of the last cycle of a finished plunging case (Figs 11, 13)."""
    period = 2 * math.pi * HALF_CHORD / k
    case = plunge_case_dir(root, alpha_star_deg, k, a_eff_deg)
    return vorticity_snapshots(case, period, alpha_star_deg, airfoil)


def run_plunge(
    alpha_star_deg: float,
    static_case: Path | str,
    root: Path | str,
    level: str = "coarse",
    reynolds: float = 5e5,
    airfoil: str = "NACA 0012",
    k: float = 0.5,
    a_eff_deg: float = 5.0,
    steps_per_cycle: int = PlungeCase.steps_per_cycle,
    cycles: int = PlungeCase.cycles,
    processes: int = 1,
    tol: float = 5e-3,
    max_cycles: int | None = None,
    outer_correctors: int = PlungeCase.outer_correctors,
    time_scheme: str = PlungeCase.time_scheme,
    stationary_tol: float | None = None,
) -> dict:
    """Run (or resume) one plunging case from the static solution; return its summary.

    The case runs ``cycles`` cycles; a response that is not periodic then (near stall it can
    take longer to lock in) is run on, by half that number of cycles at a time, up to
    ``max_cycles`` (default: ``cycles``, no run-on) before it is refused.  ``outer_correctors``
    PIMPLE iterations per step (a lift that jumps at the step scale is refused, not run on).
    With ``stationary_tol`` a response that never repeats is accepted once its cycle means are
    stationary and their means' standard errors are within it (``plunge_summary``); the
    summary's ``response`` says which test it passed.
    """
    root = Path(root)
    H = plunge_amplitude(k, a_eff_deg)
    max_cycles = cycles if max_cycles is None else max_cycles
    if max_cycles < cycles:
        raise ValueError(f"max_cycles = {max_cycles} is below cycles = {cycles}")
    case = plunge_case_dir(root, alpha_star_deg, k, a_eff_deg)
    fresh = not case.exists()
    static_case = Path(static_case)
    if fresh and not (static_case.is_dir() and _has_solution(static_case)):
        raise ValueError(
            f"{static_case}: no static solution to start the plunging case at α* = "
            f"{alpha_star_deg:g}° from (a static summary without its case, e.g. one copied from "
            "reference data); fix: run that static angle first (python -m cfd_cases static, or "
            "delete its summary so that the workflow reruns it)"
        )
    n = max(cycles, int(_written(case, "cycles", cycles)))
    while True:
        spec = PlungeCase(
            Flow(airfoil, reynolds, alpha_star_deg),
            k,
            H,
            0.0,
            level,
            steps_per_cycle,
            n,
            processes=processes,
            outer_correctors=outer_correctors,
            time_scheme=time_scheme,
        )
        write_case(spec, case)
        if fresh:
            initialize_from(case, static_case)
            fresh = False
        run_case(case)
        df = read_force_coefficients(case)
        try:
            s = plunge_summary(
                df, spec.period, tol=tol, case=str(case), stationary_tol=stationary_tol
            )
            break
        except NotPeriodic:
            if n >= max_cycles:
                raise
            n = min(n + max(cycles // 2, 1), max_cycles)
    moved = mesh_displacement(case)
    if moved < 0.5 * spec.H * HALF_CHORD:  # half the amplitude H b: the motion did not apply
        raise RuntimeError(
            f"{case}: the mesh moved by {moved:.3g} only (expected {2 * H * HALF_CHORD:.3g});"
            " check constant/dynamicMeshDict"
        )
    times = _times(case)
    spectrum = lift_spectrum(df, start=df["Time"].iloc[-1] - 4 * spec.period)
    return {
        "alpha_star_deg": alpha_star_deg,
        "k": k,
        "H": H,
        "a_eff_deg": a_eff_deg,
        "CL_mean": s.CL_mean,
        "CD_mean": s.CD_mean,
        "cycles_run": s.cycles_run,
        "cycles_averaged": s.cycles_averaged,
        "periodicity": s.periodicity,
        "periodicity_tolerance": tol,
        "response_period_cycles": s.response_period,
        "response": s.response,
        "stationary_tolerance": stationary_tol,
        "averaged_from_cycle": s.averaged_from_cycle,
        "CL_mean_se": s.CL_mean_se,
        "CD_mean_se": s.CD_mean_se,
        "CL_range": list(s.CL_range),
        "cycle_means": s.cycle_means.to_dict(orient="list"),
        "last_cycle": s.last_cycle[["t_over_T", "Cl", "Cd"]].to_dict(orient="list"),
        "spectrum": spectrum.iloc[:200].to_dict(orient="list"),
        "mesh_displacement": moved,
        "provenance": provenance(
            level,
            reynolds=reynolds,
            airfoil=airfoil,
            delta_t=spec.delta_t,
            steps_per_cycle=steps_per_cycle,
            # the steps taken (one force record each): the Courant limit and the write times
            # shorten some, so the mean step says what the run resolved
            time_steps=len(df),
            mean_delta_t=float(df["Time"].iloc[-1] - df["Time"].iloc[0]) / max(len(df) - 1, 1),
            **times,
            wall_time_per_cycle_s=times["wall_time_s"] / max(s.cycles_run, 1),
        ),
        "spec": json.loads(json.dumps(asdict(spec), default=str)),
    }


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
