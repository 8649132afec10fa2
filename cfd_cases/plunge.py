"""One plunging case of the campaign: started from the converged static solution at α*, run until
its cycles repeat (or, when asked, until its cycle means are stationary), with the summary it
leaves and its last cycle's vorticity.
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

from rom.kinematics import period as motion_period
from rom.parameters import DEFAULT_A_EFF_DEG, DEFAULT_K, HALF_CHORD, plunge_amplitude

from .acceptance import NotPeriodic
from .campaign import case_times, provenance, written_length
from .directories import write_case
from .fields import vorticity_snapshots
from .forces import mesh_displacement, read_force_coefficients
from .mapping import start_from_solution
from .periodicity import plunge_summary
from .run import run_case
from .specs import Flow, PlungeCase, check_error_target
from .spectra import lift_spectrum
from .static import has_solution

__all__ = ["run_plunge", "plunge_case_dir", "plunge_vorticity"]


def plunge_case_dir(root: Path | str, alpha_star_deg: float, k: float, a_eff_deg: float) -> Path:
    """Where the plunging case at α*, k, A_eff lives under ``root``."""
    return Path(root) / f"plunge_a{alpha_star_deg:g}_k{k:g}_aeff{a_eff_deg:g}"


def plunge_vorticity(
    root: Path | str, alpha_star_deg: float, k: float, a_eff_deg: float, airfoil: str
) -> dict:
    """Vorticity snapshots of the last cycle of a finished plunging case (Figs 11, 13)."""
    case_period = motion_period(k, HALF_CHORD)
    case = plunge_case_dir(root, alpha_star_deg, k, a_eff_deg)
    return vorticity_snapshots(case, case_period, alpha_star_deg, airfoil)


def run_plunge(
    alpha_star_deg: float,
    static_case: Path | str,
    root: Path | str,
    level: str = "coarse",
    reynolds: float = 5e5,
    airfoil: str = "NACA 0012",
    k: float = DEFAULT_K,
    a_eff_deg: float = DEFAULT_A_EFF_DEG,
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
        raise ValueError(
            f"max_cycles = {max_cycles} is below cycles = {cycles}; fix: --max-cycles "
            "(cfd.max_cycles) at least --cycles (cfd.cycles)"
        )
    check_error_target(
        stationary_tol,
        "--stationary-tolerance",
        "cfd.plunge_stationary_tolerance",
        "--max-cycles",
        "a response with no period is refused",
    )
    case = plunge_case_dir(root, alpha_star_deg, k, a_eff_deg)
    fresh = not case.exists()
    static_case = Path(static_case)
    if fresh and not (static_case.is_dir() and has_solution(static_case)):
        raise ValueError(
            f"{static_case}: no static solution to start the plunging case at α* = "
            f"{alpha_star_deg:g}° from (a static summary without its case, e.g. one copied from "
            "reference data); fix: run that static angle first (python -m cfd_cases static, or "
            "delete its summary so that the workflow reruns it)"
        )
    n = max(cycles, int(written_length(case, "cycles", cycles)))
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
            start_from_solution(case, static_case)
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
    times = case_times(case)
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
