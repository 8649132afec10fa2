"""Running an OpenFOAM case: blockMesh, checkMesh, the solver (optionally MPI), with logs, and a
refusal of diverged runs.

Divergence is any of: the solver's exit status, NaN/inf in its output, an initial residual above
``max_residual`` after the first steps, a Courant number above ``max_courant``, and (watched live,
see :class:`~cfd_cases.guards.Guards`) an adaptive step collapsing or force coefficients out of
range.  A refused case raises :class:`~cfd_cases.guards.CaseDiverged`; its log stays under
``<case>/logs/``.  A stopped solver writes its state first (:mod:`cfd_cases.solvers`), and the
case resumes from it (:mod:`cfd_cases.resume`).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from . import solver_log
from .directories import MANIFEST, solver_application
from .foam import foam_env
from .guards import (
    DIVERGED,
    CaseDiverged,
    CaseTimedOut,
    Guards,
    case_guards,
    check_forces,
    check_log,
    recorded_divergence,
)
from .progress import Progress, end_time
from .resume import (
    begin_leg,
    control_dict,
    end_leg,
    latest_time,
    next_scheduled_write,
    set_aside_incomplete_times,
    written_by,
)
from .solvers import signal_switches, stop_signal
from .specs import CaseError

__all__ = ["CaseInterrupted", "RunResult", "make_mesh", "run_case", "openfoam_available"]

_NUM = solver_log.NUM


# what the solver prints when its stop signal reached it (its exit status is then 0)
_STOPPED_WRITING = "sigStopAtWriteNow : setting up write and stop"
# how long a solver asked to write and stop gets to finish its step and write, before SIGKILL:
# a step of the medium mesh at 10 PIMPLE iterations takes ~3 s (a scheduler's own grace before
# its SIGKILL, e.g. Slurm's KillWait, is 30 s by default)
STOP_GRACE = 25.0


# signals a solver dies of by its own fault (OpenFOAM's FOAM_SIGFPE trap re-raises SIGFPE on a
# floating-point exception; a segmentation fault, an abort): a failed run, which a rerun from
# the same time repeats, unlike a stop from outside (SIGTERM, SIGINT, SIGKILL, SIGHUP)
CRASH_SIGNALS = frozenset(
    int(s) for s in (signal.SIGFPE, signal.SIGSEGV, signal.SIGABRT, signal.SIGBUS, signal.SIGILL)
)


class CaseInterrupted(RuntimeError):
    """A solver stopped from outside (a signal: kill, a scheduler, a shut-down machine).

    Not a divergence: the callers that answer a divergence with a fallback (a steady angle's
    URANS) must not answer a kill with one; the case resumes from its last written time.
    """


@dataclass
class RunResult:
    case: Path
    application: str
    wall_time: float
    end_time: float | None
    courant_max: float | None
    log: Path


def openfoam_available() -> bool:
    return all(shutil.which(x) for x in ("blockMesh", "checkMesh", "simpleFoam", "pimpleFoam"))


def _run(
    cmd: list[str],
    case: Path,
    log: Path,
    timeout: float | None,
    guards: Guards | None = None,
    poll: float = 5.0,
    progress: Progress | None = None,
    stop: tuple[signal.Signals, float] | None = None,
) -> subprocess.CompletedProcess:
    """Run one OpenFOAM tool with its output appended to ``log``.

    With ``guards``, the log is watched while the solver runs and the run is stopped as soon as
    it diverges (a diverging run can otherwise go on for hours); with ``progress``, what it
    reads there is reported as the run goes (:mod:`cfd_cases.progress`).  If the watcher is
    stopped (SIGTERM, Ctrl-C) while the tool runs, a solver started with the signal switches is
    sent ``stop`` = (its stop signal, a grace in seconds) to write its state and stop, and is
    killed if it has not stopped by then; any other tool is killed at once.
    """
    log.parent.mkdir(parents=True, exist_ok=True)
    env = {**foam_env(), "PWD": str(case.resolve())}  # OpenFOAM checks PWD == cwd
    with open(log, "a") as f:
        f.write(f"\n# {' '.join(cmd)}\n")
        f.flush()
        start = log.stat().st_size
        proc = subprocess.Popen(cmd, cwd=case, stdout=f, stderr=subprocess.STDOUT, env=env)
        previous = _on_sigterm_interrupt()
        try:
            return _watch(proc, cmd, case, log, timeout, guards, poll, start, progress)
        finally:  # an interrupted watcher (Ctrl-C, a stopped job) takes the solver with it
            if proc.poll() is None and stop is not None:
                proc.send_signal(stop[0])  # write the state it has reached, then stop
                try:
                    proc.wait(timeout=stop[1])
                except (subprocess.TimeoutExpired, KeyboardInterrupt):  # a second stop: now
                    pass
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            if previous is not None:
                signal.signal(signal.SIGTERM, previous)


def _slurm_slots(nproc: int) -> list[str]:
    """mpirun's options inside a Slurm job that holds ``nproc`` CPUs for its one task (how a
    Snakemake job with that many threads is submitted): Open MPI counts the allocation's tasks
    as its slots, one, and refuses a second rank; the ranks may share the task's CPUs, which
    are theirs.  Nothing outside Slurm, or where the task holds fewer CPUs (a real lack)."""
    cpus = os.environ.get("SLURM_CPUS_PER_TASK", "")
    if os.environ.get("SLURM_JOB_ID") and cpus.isdigit() and int(cpus) >= nproc:
        return ["--oversubscribe"]
    return []


def _on_sigterm_interrupt():
    """Make SIGTERM (how Snakemake and schedulers stop a job) interrupt like Ctrl-C, so the
    solver is stopped too instead of running on as an orphan; returns the old handler."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def interrupt(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")

    return signal.signal(signal.SIGTERM, interrupt)


def _watch(proc, cmd, case, log, timeout, guards, poll, start, progress=None):
    """Wait for the solver, stopping it past the timeout or when a guard trips."""
    t0 = time.perf_counter()
    seen = start
    while True:
        try:
            rc = proc.wait(timeout=poll)
            return subprocess.CompletedProcess(cmd, rc)
        except subprocess.TimeoutExpired:
            pass
        if timeout is not None and time.perf_counter() - t0 > timeout:
            proc.kill()
            proc.wait()
            raise CaseTimedOut(f"{case}: {cmd[0]} ran past {timeout:g} s; see {log}")
        if guards is not None:
            with open(log) as g:
                g.seek(seen)
                new = g.read()
            seen += len(new.encode())
            if progress is not None:
                progress.update(new)
            why = guards.check(new)
            if why:
                proc.kill()  # not SIGTERM: that would write the diverging state to resume from
                proc.wait()
                stopped = solver_log.times(new)
                when = f" near t = {stopped[-1]}" if stopped else ""
                raise CaseDiverged(
                    f"{case}: {why}{when}; the run is diverging and was stopped (reduce the "
                    "time step or the Courant limit, or add outer correctors); the case "
                    "resumes from its last written time"
                )


def make_mesh(case: Path | str, timeout: float | None = None) -> None:
    """Mesh a case written by :func:`cfd_cases.directories.write_case` (blockMesh, then
    checkMesh), once: a case with a mesh keeps it (blockMesh makes the same mesh to the last
    digit, so a case whose mesh was not kept gets it back).  A mesh that cannot be made or
    fails its checks is the case's setup, not a divergence another time scheme or more PIMPLE
    iterations would cure: refused (:class:`CaseError`), not retried."""
    case = Path(case)
    logs = case / "logs"
    if (case / "constant" / "polyMesh" / "points").exists():
        return
    p = _run(["blockMesh"], case, logs / "blockMesh.log", timeout)
    if p.returncode != 0:
        raise CaseError(
            f"{case}: blockMesh failed (exit {p.returncode}); see {logs / 'blockMesh.log'}; "
            "fix: a case written by cfd_cases (its system/blockMeshDict)"
        )
    p = _run(["checkMesh"], case, logs / "checkMesh.log", timeout)
    text = (logs / "checkMesh.log").read_text()
    # boundary-layer cells of a y+ ~ 1 C-grid are long and thin by design: a high aspect
    # ratio is noted, every other failed check refuses the mesh
    failed = [f for f in re.findall(r"\*\*\*(.+)", text) if "aspect ratio" not in f]
    if p.returncode != 0 or failed or "End" not in text:
        raise CaseError(
            f"{case}: checkMesh failed: {'; '.join(failed) or 'see log'} "
            f"({logs / 'checkMesh.log'}); fix: the mesh level's cell counts and spacings"
        )


def run_case(
    case: Path | str,
    timeout: float | None = None,
    max_courant: float = 200.0,
    processes: int | None = None,
    max_coefficient: float = 50.0,
) -> RunResult:
    """Mesh (once), check and run a case written by :func:`cfd_cases.directories.write_case`.

    Resumes from the latest written time if the case ran before (``startFrom latestTime``);
    from a time written on a signal, off the write schedule, through a leg back onto it.  The
    solver writes its state on SIGUSR1 (:func:`save_case`) and writes and stops on its stop
    signal (:func:`stop_signal`; a stop raises :class:`CaseInterrupted`).
    """
    case = Path(case)
    manifest = json.loads((case / MANIFEST).read_text())
    # a divergence recorded with these guards refuses at once, before anything in the case is
    # touched (a time the killed run left half-written stays as it is, for a look)
    guards = case_guards(manifest, max_courant, max_coefficient)
    recorded_divergence(case, asdict(guards))
    logs = case / "logs"
    make_mesh(case, timeout)
    application = solver_application(manifest)
    nproc = processes or manifest.get("processes", 1)
    log = logs / f"{application}.log"
    for aside in set_aside_incomplete_times(case):
        with open(log, "a") as f:
            f.write(
                f"\n# {aside.name}: written only in part by an interrupted run (its fields, or "
                "its step of the force record); set aside\n"
            )
    t0 = time.perf_counter()
    if nproc > 1:
        if not (case / "processor0").exists():
            p = _run(["decomposePar", "-force"], case, logs / "decomposePar.log", timeout)
            if p.returncode != 0:
                raise CaseError(  # the case's setup, which a retry would not cure
                    f"{case}: decomposePar failed; see {logs / 'decomposePar.log'}; fix: a "
                    "--processes (cfd.processes) the mesh can be split into"
                )
        cmd = ["mpirun", "-np", str(nproc), *_slurm_slots(nproc), application, "-parallel"]
    else:
        cmd = [application]
    cmd += signal_switches(nproc)
    stop = (stop_signal(nproc), STOP_GRACE)

    def solve() -> dict:
        """One solver run from the latest written time; its log's facts."""
        start = latest_time(written_by(case, nproc))
        before = log.read_text() if log.exists() else ""
        progress = Progress(
            case, application, start, end_time(case), manifest.get("facts", {}).get("period")
        )
        try:
            p = _run(cmd, case, log, timeout, guards, progress=progress, stop=stop)
            if -p.returncode in CRASH_SIGNALS:  # the solver's own fault, not a stop
                sig = signal.Signals(-p.returncode)
                why = (
                    "a floating-point exception, which OpenFOAM traps: the solution diverged "
                    "to inf or NaN, or the case divides by a zero step or length"
                    if sig == signal.SIGFPE
                    else "the solver failed"
                )
                raise CaseDiverged(
                    f"{case}: {application} crashed with {sig.name} (started at t = {start:g}): "
                    f"{why}; see the stack trace in {log}"
                )
            if p.returncode < 0:  # killed by a signal: the run was stopped, it did not fail
                raise CaseInterrupted(
                    f"{case}: {application} was stopped by signal {-p.returncode} (started at "
                    f"t = {start:g}); rerun the same command to resume from its last written time"
                )
            text = log.read_text()[len(before) :]
            if _STOPPED_WRITING in text:  # asked to stop: it wrote its state and exited with 0
                raise CaseInterrupted(
                    f"{case}: {application} was stopped by signal {int(stop[0])} at "
                    f"t = {latest_time(written_by(case, nproc)):g}, its state written there "
                    f"(started at t = {start:g}); rerun the same command to resume from there"
                )
            facts = check_log(text, case, max_courant=max_courant)
            if p.returncode != 0:
                raise CaseDiverged(
                    f"{case}: {application} stopped with exit status {p.returncode} "
                    f"(started at t = {start:g}); see {log}"
                )
            check_forces(case, max_coefficient)
        except CaseDiverged as why:
            if not isinstance(why, CaseTimedOut):
                record = {"message": str(why), "guards": asdict(guards), "started_at": start}
                (case / DIVERGED).write_text(json.dumps(record, indent=1))
            raise
        return facts

    end_leg(case)  # a leg cut short by a kill
    latest = latest_time(written_by(case, nproc))
    leg_to = next_scheduled_write(case, latest)
    if leg_to is not None:  # resuming from a time written on a signal: back onto the schedule
        with open(log, "a") as f:
            f.write(f"\n# from t = {latest:g}, off the write schedule, a leg to t = {leg_to:g}\n")
        begin_leg(case, latest, leg_to)
        try:
            facts = solve()
        finally:
            end_leg(case)
    if leg_to is None or leg_to < float(control_dict(case)["endTime"]):
        facts = solve()
    if nproc > 1:
        # every new time, not only the latest: the moving mesh and the snapshots are read from them
        _run(["reconstructPar", "-newTimes"], case, logs / "reconstructPar.log", timeout)
    return RunResult(
        case, application, time.perf_counter() - t0, facts["end_time"], facts["courant_max"], log
    )
