"""One static angle of the campaign: steady ``simpleFoam`` first; where the coefficients do not
settle (past stall), transient ``pimpleFoam`` URANS from that solution (or from the nearest
finished URANS angle), its settled mean taken; the summary a static angle leaves.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from rom.records import correlation_time, mean_standard_error

from .acceptance import NotSettled, UnresolvedLift, static_summary, urans_static_summary
from .campaign import (
    STEADY_ITERATIONS,
    URANS_DT,
    URANS_TIME,
    case_times,
    provenance,
    written_length,
)
from .directories import write_case
from .foam import time_directories
from .forces import read_force_coefficients
from .guards import DIVERGED, CaseDiverged
from .mapping import mapped_level, start_from_solution
from .run import run_case
from .specs import Flow, PlungeCase, StaticCase, check_error_target
from .spectra import lift_spectrum, shedding_frequency

__all__ = ["run_static", "static_solution"]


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
    mean_uncertainty: float | None = None,
    urans_max_time: float | None = None,
) -> dict:
    """Run (or resume) one static angle; return its summary.

    Steady iterations first; transient URANS continues from them where they do not settle or
    diverge, and always with ``urans`` (past stall: a steady RANS solution that settles there
    is one separated state, not the mean of the unsteady flow).  URANS runs ``urans_time``; a
    mean that has not settled then is run on, by half that length at a time, up to twice
    ``urans_time`` (or ``urans_max_time``) before the angle is refused.  With
    ``mean_uncertainty`` the window ends by the mean's own error instead (:class:`UransWindow`):
    a settled mean whose standard error is above it is run on the same way until it is not,
    so that ``urans_time`` is the shortest run, and refused at ``urans_max_time``.  The URANS
    takes ``outer_correctors`` PIMPLE iterations per step (default 2); a record whose lift
    jumps at the step scale is rerun with the plunging cases' 10.  Asking for 10 at once skips
    the 2-iteration attempt where it is known to burst; the 10-iteration case is the same
    either way.

    Where the steady iterations diverge, the URANS starts from ``start_from`` (a finished case
    of the same domain, e.g. a converged lower angle; on another mesh level its solution is
    mapped, :func:`cfd_cases.mapping.start_from_solution`) if given, else from the nearest
    finished URANS angle under ``root``, else from uniform flow.

    ``branch_from`` (a finished case at a neighbouring angle, of the same domain) follows one
    branch of a polar with two flow states past stall: no steady iterations (they pick a state
    of their own), the URANS starts from that case's final state (:func:`run_sweep`).
    """
    root = Path(root)
    mapped = {}  # the level of a given start on another level of the domain, mapped
    for name, given in (("--start-from", start_from), ("--branch-from", branch_from)):
        if given is not None and not (Path(given).is_dir() and has_solution(given)):
            raise ValueError(
                f"{given}: no solution to start the URANS at {alpha_deg:g} deg from; fix: run "
                f"that case first (a finished case of the same domain) or drop {name}"
            )
        if given is not None:  # another domain refused now, not after the steady iterations
            mapped[name] = mapped_level(given, level, airfoil)
    flow = Flow(airfoil, reynolds, alpha_deg)
    window = UransWindow(urans_time, urans_max_time or 2 * urans_time, mean_uncertainty)
    # what the URANS would be given, refused now rather than after the steady iterations (or
    # by the solver: a zero time step is a floating-point exception in its first step)
    StaticCase(
        flow,
        level,
        False,
        iterations,
        window.longest,
        urans_dt,
        processes=processes,
        outer_correctors=outer_correctors,
    )
    urans_args = (flow, level, root, window, urans_dt, processes, tol, outer_correctors)
    if branch_from is not None:  # one branch: no steady iterations, from the neighbour's state
        start = Path(branch_from)
        ran: list[Path] = []
        source, df, s, scheme, notes = _urans_retrying(*urans_args, start, ran)
        method = f"transient pimpleFoam URANS, {scheme}" + "".join(f"; {n}" for n in notes)
        method += f"; branch from {start.parent.name}/{start.name}"
        if mapped.get("--branch-from") is not None:
            method += f" (its {mapped['--branch-from']}-level solution mapped)"
        out = _static_record(alpha_deg, s, method, source, level, reynolds, airfoil, ran, df)
        return window.recorded(out)
    steady = write_case(
        StaticCase(flow, level, True, iterations, processes=processes),
        root / f"steady_a{alpha_deg:g}",
    )
    method = "steady simpleFoam"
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
            if start_from is not None and start == Path(start_from) and mapped.get("--start-from"):
                method += f" (its {mapped['--start-from']}-level solution mapped)"
        out = _static_record(alpha_deg, s, method, source, level, reynolds, airfoil, ran, df)
        return window.recorded(out)
    return _static_record(alpha_deg, s, method, source, level, reynolds, airfoil, ran)


def _urans_retrying(flow, level, root, window, urans_dt, processes, tol, outer, start, ran):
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
                flow, level, root, window, urans_dt, processes, tol, scheme, outer, start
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


def _static_record(alpha_deg, s, method, source, level, reynolds, airfoil, ran, df=None) -> dict:
    """The summary of a static angle (:func:`run_static`) from its settled mean ``s``; of a
    URANS one (its record ``df``) with the lift spectrum of the record's last half."""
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
            **case_times(*ran),
        ),
    }
    if df is not None:
        spectrum = lift_spectrum(df, start=df["Time"].iloc[-1] / 2)
        out["shedding_frequency"] = shedding_frequency(spectrum)
        out["spectrum"] = _spectrum_record(spectrum)
    return out


SUMMARY_BINS = 200  # the lowest bins of a lift spectrum that a summary keeps


def _spectrum_record(spectrum) -> dict:
    """The lowest :data:`SUMMARY_BINS` bins of a lift spectrum, as a summary keeps them."""
    return spectrum.iloc[:SUMMARY_BINS].to_dict(orient="list")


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
        if a != alpha_deg and (p / "logs" / "pimpleFoam.log").exists() and has_solution(p):
            found.append((abs(a - alpha_deg), p))
    return min(found)[1] if found else None


def has_solution(case: Path) -> bool:
    return any(t > 0 for t, _ in time_directories(case))


# A mean's standard error from one record is trustworthy only where the window spans many
# correlation times: at 12 it comes out about 20 % low (rom.records.mean_standard_error), and
# a short record's own estimate of τ is low too (red noise of τ = 2 c/U read 0.8 over 15 c/U)
MIN_CORRELATION_TIMES = 20


@dataclass(frozen=True)
class UransWindow:
    """How long a static URANS runs: ``shortest`` first (c/U), then on by half its length at a time
    (each end rounded up to the case's write interval, so that every run ends on a written time the
    next angle of a sweep can start from), up to ``longest``, while its mean has not settled or,
    with ``mean_uncertainty``, while the standard error of its mean C_L (the sampling part of the
    polar point's ``cl_std``, :func:`rom.records.mean_lift_uncertainty`) is above it, or while its
    window spans fewer than :data:`MIN_CORRELATION_TIMES` correlation times and the spread of C_L in
    it (which bounds its mean's error whatever the correlation) is above it too."""

    shortest: float
    longest: float
    mean_uncertainty: float | None = None

    def __post_init__(self) -> None:
        if not math.isfinite(self.shortest) or self.shortest <= 0:
            raise ValueError(
                f"--urans-time {self.shortest:g} (cfd.urans_time): a static URANS runs a "
                "positive length; fix: give its shortest run in c/U, e.g. 60"
            )
        if not self.shortest <= self.longest:
            raise ValueError(
                f"--urans-max-time {self.longest:g} is below --urans-time {self.shortest:g}; "
                "fix: give a maximum at least as long as the first run"
            )
        check_error_target(
            self.mean_uncertainty,
            "--mean-uncertainty",
            "cfd.urans_mean_uncertainty",
            "--urans-max-time",
            "the window ends when the mean has settled",
        )

    def open(self, df: pd.DataFrame, s) -> str | None:
        """Why the settled mean ``s`` of record ``df`` does not meet the target yet, else None
        (no target: never)."""
        if self.mean_uncertainty is None:
            return None
        # the spectrum the summary keeps (its lowest bins of the record's last half)
        spectrum = lift_spectrum(df, start=df["Time"].iloc[-1] / 2).iloc[:SUMMARY_BINS]
        f, a = spectrum["frequency"].to_numpy(), spectrum["amplitude"].to_numpy()
        length = s.window[1] - s.window[0]
        error = mean_standard_error(f, a, length)
        if error > self.mean_uncertainty:
            return (
                f"the mean C_L's standard error {error:.2g} is above the {self.mean_uncertainty:g}"
            )
        if s.CL_std <= self.mean_uncertainty:
            return None  # C_L's spread bounds its mean's error however long the correlation
        # else the error estimate must be one to trust: a window of many correlation times
        tau = correlation_time(f, a)
        if length < MIN_CORRELATION_TIMES * tau:
            return (
                f"the window ({length:.3g} c/U) spans {length / tau:.3g} correlation times of "
                f"{tau:.2g} c/U, fewer than the {MIN_CORRELATION_TIMES} its standard error "
                f"needs, and C_L's spread {s.CL_std:.2g} is above the {self.mean_uncertainty:g}"
            )
        return None

    def run_on(self, end: float, write_every: float) -> float:
        """The next end after a run to ``end`` that did not meet the window: half as long again,
        rounded up to a multiple of ``write_every`` (OpenFOAM writes a time only on its write
        schedule, and a run ending between two writes leaves its last state unwritten),
        and never past ``longest``."""
        longer = math.ceil(1.5 * end / write_every - 1e-9) * write_every
        return min(longer, self.longest)

    def recorded(self, summary: dict) -> dict:
        """``summary`` with the target it was run to, where it had one."""
        if self.mean_uncertainty is None:
            return summary
        return {**summary, "mean_uncertainty_target": self.mean_uncertainty}


def _static_urans(flow, level, root, window, urans_dt, processes, tol, scheme, outer, start):
    """One static URANS case run to a settled mean (and to ``window``'s uncertainty): extended by
    half its length at a time up to ``window.longest``.  A case already run longer (a run-on, or
    by hand) keeps its length: runs grow, never shrink."""
    case_dir = _urans_dir(root, flow.alpha_deg, scheme, outer)
    end = max(window.shortest, written_length(case_dir, "end_time", window.shortest))
    while True:
        spec = StaticCase(
            flow,
            level,
            False,
            end_time=end,
            delta_t=urans_dt,
            processes=processes,
            outer_correctors=outer,
            time_scheme=scheme,
        )
        case = write_case(spec, case_dir)
        # a case that diverged is refused by run_case at once: nothing to start it from (a
        # restored checkpoint keeps no fields of it, cfd_cases.checkpoint)
        if not has_solution(case) and start is not None and not (case / DIVERGED).exists():
            start_from_solution(case, start)
        run_case(case)
        df = read_force_coefficients(case)
        try:
            s = urans_static_summary(df, tol, str(case))
        except NotSettled:
            if end >= window.longest - 1e-9:
                raise
            end = window.run_on(end, spec.write_every)
            continue
        why = window.open(df, s)
        if why is None:
            return case, df, s
        if end >= window.longest - 1e-9:
            raise NotSettled(
                f"{case}: after {end:g} c/U {why} asked for (--mean-uncertainty); fix: a "
                "longer --urans-max-time (the run resumes) or a larger --mean-uncertainty"
            )
        end = window.run_on(end, spec.write_every)
