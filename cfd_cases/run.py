"""Running an OpenFOAM case: blockMesh, checkMesh, the solver (optionally MPI), with logs, and a
refusal of diverged runs.

Divergence is any of: the solver's exit status, NaN/inf in its output, an initial residual above
``max_residual`` after the first steps, a Courant number above ``max_courant``, and (watched live,
see :class:`Guards`) an adaptive step collapsing or force coefficients out of range.  A refused
case raises :class:`CaseDiverged`; its log stays under ``<case>/logs/``.  A stopped solver
writes its state first, and a running one writes it on demand (:func:`save_case`).
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import signal
import subprocess
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from foamlib import FoamFile

from . import solver_log
from .directories import MANIFEST
from .foam import foam_env, time_directories
from .progress import STATUS_FILE, Progress, end_time

__all__ = [
    "CaseDiverged",
    "CaseInterrupted",
    "RunResult",
    "run_case",
    "check_log",
    "openfoam_available",
    "complete_time",
    "RESUME_FIELDS",
    "solver_application",
    "save_case",
    "save_cases",
]

_NUM = solver_log.NUM


class CaseDiverged(RuntimeError):
    """A run that failed or diverged, naming the case, the time and what went wrong."""


class CaseTimedOut(CaseDiverged):
    """A run stopped for running past its time limit: refused as a failed run, but not
    recorded as diverged (another attempt, given more time, may finish)."""


# A solver run that diverged leaves this record in its case; a rerun with the same guards
# refuses at once with the recorded reason instead of spending the CPU to diverge again from
# the last written time (the solver is deterministic: it would, at the same time).
DIVERGED = "diverged.json"


def case_guards(manifest: dict, max_courant: float = 200.0, max_coefficient: float = 50.0):
    """The live divergence guards of a case's solver run (:class:`Guards`): a transient run's
    step may not fall below 1/100 of its nominal one."""
    nominal = manifest.get("facts", {}).get("delta_t") or manifest.get("delta_t") or 0.0
    steady = solver_application(manifest) == "simpleFoam"
    return Guards(max_courant, 0.0 if steady else nominal / 100, max_coefficient)


def _recorded_divergence(case: Path, guards: dict) -> None:
    """Raise the divergence a previous run of ``case`` with the same ``guards`` recorded."""
    record = case / DIVERGED
    if record.is_file():
        previous = json.loads(record.read_text())
        if previous.get("guards") == guards:
            raise CaseDiverged(
                f"{previous['message']} [recorded by an earlier run in {record}: delete it "
                "to run the case again]"
            )


# The solver's own signal handling (OpenFOAM optimisation switches, given on its command line):
# SIGUSR1 makes it write its state at the end of the step and run on (:func:`save_case`); the
# stop signal makes it write and stop. A run stopped that way resumes from where it stopped,
# not from its last scheduled write (up to 5 c/U earlier for a static URANS: tens of minutes on
# the medium mesh). The stop signal of a serial solver is SIGTERM, how a scheduler, Snakemake
# or ``kill`` stops a job; a parallel one's is SIGUSR2, which mpirun passes on to every rank
# (a SIGTERM to mpirun kills the ranks a second later, before they could write). SIGKILL (a
# power cut, the out-of-memory killer) still loses what was run since the last write.
WRITE_NOW = signal.SIGUSR1


def stop_signal(processes: int) -> signal.Signals:
    """The signal that makes a solver run on ``processes`` processes write and stop."""
    return signal.SIGTERM if processes <= 1 else signal.SIGUSR2


def _signal_switches(processes: int) -> list[str]:
    return [
        *("-opt-switch", f"writeNowSignal={int(WRITE_NOW)}"),
        *("-opt-switch", f"stopAtWriteNowSignal={int(stop_signal(processes))}"),
    ]


# what the solver prints when its stop signal reached it (its exit status is then 0)
_STOPPED_WRITING = "sigStopAtWriteNow : setting up write and stop"
# how long a solver asked to write and stop gets to finish its step and write, before SIGKILL:
# a step of the medium mesh at 10 PIMPLE iterations takes ~3 s (a scheduler's own grace before
# its SIGKILL, e.g. Slurm's KillWait, is 30 s by default)
STOP_GRACE = 25.0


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


def _on_sigterm_interrupt():
    """Make SIGTERM (how Snakemake and schedulers stop a job) interrupt like Ctrl-C, so the
    solver is stopped too instead of running on as an orphan; returns the old handler."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def interrupt(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")

    return signal.signal(signal.SIGTERM, interrupt)


@dataclass(frozen=True)
class Guards:
    """Live divergence tests of a transient run.

    A fixed step diverges with a growing Courant number; an adaptive step (Courant-limited)
    hides that by shrinking the step instead, so a step far below the nominal one and force
    coefficients out of any physical range count as divergence too.
    """

    max_courant: float = 200.0
    min_delta_t: float = 0.0
    max_coefficient: float = 50.0

    def check(self, text: str) -> str | None:
        """What in this piece of solver output says the run diverged, or None."""
        co = solver_log.courant_max(text)
        bad = [c for c in co if not math.isfinite(c) or c > self.max_courant]
        if bad:
            return f"Courant number {bad[0]:.3g} above {self.max_courant:g}"
        dts = solver_log.time_steps(text)
        small = [d for d in dts if not d >= self.min_delta_t]
        if small:
            return f"time step {small[0]:.3g} below {self.min_delta_t:.3g} (1/100 of nominal)"
        cl = [float(c) for c in re.findall(r"^\s+C[ld]\s+: (" + _NUM + r")", text, re.M)]
        big = [c for c in cl if not abs(c) <= self.max_coefficient]
        if big:
            return f"force coefficient {big[0]:.3g} beyond ±{self.max_coefficient:g}"
        return None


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


def check_log(
    text: str,
    case: Path,
    max_residual: float = 1e3,
    max_courant: float = 200.0,
    skip_steps: int = 5,
) -> dict:
    """Scan a solver log; raise :class:`CaseDiverged` on NaN/inf, huge residuals or Courant."""
    times = solver_log.times(text)
    last_time = float(times[-1]) if times else None
    fatal = re.search(r"FOAM FATAL(?: IO)? ERROR:\s*\n(.+)", text)
    if fatal or re.search(r"sigFpe::sigHandler|Floating point exception \(core", text):
        where = f" near t = {last_time:g}" if last_time is not None else ""
        what = f"fatal error: {fatal.group(1).strip()}" if fatal else "floating point exception"
        raise CaseDiverged(
            f"{case}: the solver stopped{where} ({what}); a floating point "
            "exception means divergence: reduce the time step or smooth the mesh"
        )
    courants = solver_log.courant_max(text)
    residuals = re.findall(r"Solving for (\w+), Initial residual = (" + _NUM + r")", text)
    for name, val in residuals:
        if val.lower() in ("nan", "inf", "-inf"):
            raise CaseDiverged(
                f"{case}: {name} residual is {val} near t = {last_time}; the run "
                "diverged (reduce the time step, check the mesh)"
            )
    if any(not math.isfinite(c) for c in courants):
        raise CaseDiverged(f"{case}: Courant number is not finite near t = {last_time}")
    if courants[skip_steps:] and max(courants[skip_steps:]) > max_courant:
        raise CaseDiverged(
            f"{case}: Courant number {max(courants):.3g} above {max_courant:g} "
            f"near t = {last_time}; the run is diverging (reduce the time step)"
        )
    late = [float(v) for _, v in residuals[skip_steps * 4 :]]
    if late and max(late) > max_residual:
        raise CaseDiverged(
            f"{case}: a residual reached {max(late):.3g} (> {max_residual:g}) near "
            f"t = {last_time}; the run diverged"
        )
    return {"end_time": last_time, "courant_max": max(courants) if courants else None}


# OpenFOAM ends every file it writes with this line: a file without it was cut short
_FOOTER = b"// ************************************************************************* //"
# what every written time of the project's cases holds, and so what a resume reads of one (a
# moving mesh adds polyMesh/points); a checkpoint packs these (cfd_cases.checkpoint)
RESUME_FIELDS = ("U", "p", "phi", "k", "omega", "nut", "uniform/time")


def solver_application(manifest: dict) -> str:
    """The solver of a case, from its manifest (``directories.MANIFEST``): pimpleFoam for a
    plunging or transient static case, simpleFoam for a steady one."""
    if manifest["kind"] == "plunge" or not manifest.get("steady", True):
        return "pimpleFoam"
    return "simpleFoam"


def complete_time(time_dir: Path, fields: tuple[str, ...] = RESUME_FIELDS) -> bool:
    """Whether OpenFOAM finished writing ``time_dir``: its ``fields`` (by default all a resume
    reads) are there and every file in it ends with OpenFOAM's closing line."""
    if not all((time_dir / name).is_file() for name in fields):
        return False
    for f in (p for p in time_dir.rglob("*") if p.is_file()):
        with open(f, "rb") as fh:
            fh.seek(max(f.stat().st_size - 200, 0))
            if not fh.read().rstrip().endswith(_FOOTER):
                return False
    return True


def _record_end(case: Path) -> float:
    """The last time in a case's force record (infinite where it has none to go by)."""
    from .forces import ForceError, read_force_coefficients

    try:
        return float(read_force_coefficients(case, to_latest_time=False)["Time"].iloc[-1])
    except ForceError:
        return math.inf


def set_aside_incomplete_times(case: Path) -> list[Path]:
    """Rename the latest written times that a killed run left half-written (``5.5`` →
    ``5.5.incomplete``), so that the resumed run starts from the last complete one; kept, not
    deleted. Returns the new names.

    Half-written too: a time beyond the force record.  The solver writes a step's fields before
    its function objects record that step's forces (at the top of the next step), so a kill in
    between leaves a complete time the record does not reach; resumed from it, the record would
    lack that step."""
    moved = []
    recorded = None
    for t, d in reversed(time_directories(case)):
        if t == 0:
            break
        if complete_time(d):
            recorded = _record_end(case) if recorded is None else recorded
            if t <= recorded * (1 + 1e-9) + 1e-9:
                break
        target = d.with_name(d.name + ".incomplete")
        n = 1
        while target.exists():
            n += 1
            target = d.with_name(f"{d.name}.incomplete{n}")
        d.rename(target)
        moved.append(target)
    return moved


def _written_by(case: Path, processes: int) -> Path:
    """Where a run on ``processes`` processes writes its times (a parallel one: per process,
    until reconstructPar)."""
    return case if processes <= 1 else case / "processor0"


# A time written on a signal (save_case, a stop; docs/decisions.md D13) is off the write
# schedule, and OpenFOAM counts the scheduled writes from the time it starts at: resumed from
# there, the case would write at shifted times (a plunge's snapshots off their phases) and not
# at its end time. So a run resumed there first runs a leg to the next scheduled time, with a
# controlDict whose write interval and end time end it there; the leg's lines follow this
# marker and are removed after it (a later entry of an OpenFOAM dictionary replaces an earlier
# one).
_LEG_MARKER = "// cfd_cases: a leg back onto the write schedule (removed after it)"


def _control(case: Path) -> FoamFile:
    return FoamFile(case / "system" / "controlDict")


def _write_schedule(d: FoamFile) -> tuple[float, float, bool] | None:
    """(first time, interval in time, whether counted in steps) of a controlDict's scheduled
    writes; None where they are not fixed in time (by clock or CPU time, an adaptive step)."""
    base = float(d.get("startTime", 0))
    if d["writeControl"] in ("runTime", "adjustableRunTime"):
        return base, float(d["writeInterval"]), False
    if d["writeControl"] == "timeStep" and not d.get("adjustTimeStep", False):
        return base, float(d["writeInterval"]) * float(d["deltaT"]), True  # a steady case
    return None


def next_scheduled_write(case: Path | str, time_: float) -> float | None:
    """The first scheduled write time of ``case`` after ``time_``, if ``time_`` itself is not
    one (a time written on a signal), else None."""
    d = _control(Path(case))
    schedule, end = _write_schedule(d), float(d["endTime"])
    if schedule is None or time_ >= end:
        return None
    base, interval, _ = schedule
    n = (time_ - base) / interval
    if abs(n - round(n)) < 1e-6:  # on it, to the 10 digits a time is written with
        return None
    return min(base + math.ceil(n) * interval, end)


def _begin_leg(case: Path, start: float, to: float) -> None:
    path = case / "system" / "controlDict"
    d = _control(case)
    _, _, in_steps = _write_schedule(d)
    interval = round((to - start) / float(d["deltaT"])) if in_steps else to - start
    text = path.read_text()
    leg = f"{_LEG_MARKER}\nwriteInterval {interval!r};\nendTime {to!r};\n"
    path.write_text(text + ("" if text.endswith("\n") else "\n") + leg)


def _end_leg(case: Path) -> None:
    path = case / "system" / "controlDict"
    text = path.read_text() if path.exists() else ""
    if _LEG_MARKER in text:
        path.write_text(text[: text.index(_LEG_MARKER)])


def _latest_time(case: Path) -> float:
    times = time_directories(case)
    return times[-1][0] if times else 0.0


def _check_forces(case: Path, limit: float) -> None:
    """A run whose force coefficients explode diverged, even if the solver kept going."""
    from .forces import ForceError, read_force_coefficients

    try:
        df = read_force_coefficients(case, to_latest_time=False)  # its forces, however far
    except ForceError:
        return
    big = df[(df["Cl"].abs() > limit) | (df["Cd"].abs() > limit)]
    if len(big):
        t = float(big["Time"].iloc[0])
        raise CaseDiverged(
            f"{case}: force coefficients exceed {limit:g} from t = {t:g} "
            f"(C_L = {big['Cl'].iloc[0]:.3g}); the run diverged: reduce the time step or "
            "relaxation, or use a smoother mesh"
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
    _recorded_divergence(case, asdict(guards))
    logs = case / "logs"
    if not (case / "constant" / "polyMesh" / "points").exists():
        p = _run(["blockMesh"], case, logs / "blockMesh.log", timeout)
        if p.returncode != 0:
            raise CaseDiverged(
                f"{case}: blockMesh failed (exit {p.returncode}); see {logs / 'blockMesh.log'}"
            )
        p = _run(["checkMesh"], case, logs / "checkMesh.log", timeout)
        text = (logs / "checkMesh.log").read_text()
        # boundary-layer cells of a y+ ~ 1 C-grid are long and thin by design: a high aspect
        # ratio is noted, every other failed check refuses the mesh
        failed = [f for f in re.findall(r"\*\*\*(.+)", text) if "aspect ratio" not in f]
        if p.returncode != 0 or failed or "End" not in text:
            raise CaseDiverged(f"{case}: checkMesh failed: {'; '.join(failed) or 'see log'}")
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
                raise CaseDiverged(f"{case}: decomposePar failed; see {logs / 'decomposePar.log'}")
        cmd = ["mpirun", "-np", str(nproc), application, "-parallel"]
    else:
        cmd = [application]
    cmd += _signal_switches(nproc)
    stop = (stop_signal(nproc), STOP_GRACE)

    def solve() -> dict:
        """One solver run from the latest written time; its log's facts."""
        start = _latest_time(_written_by(case, nproc))
        before = log.read_text() if log.exists() else ""
        progress = Progress(
            case, application, start, end_time(case), manifest.get("facts", {}).get("period")
        )
        try:
            p = _run(cmd, case, log, timeout, guards, progress=progress, stop=stop)
            if p.returncode < 0:  # killed by a signal: the run was stopped, it did not fail
                raise CaseInterrupted(
                    f"{case}: {application} was stopped by signal {-p.returncode} (started at "
                    f"t = {start:g}); rerun the same command to resume from its last written time"
                )
            text = log.read_text()[len(before) :]
            if _STOPPED_WRITING in text:  # asked to stop: it wrote its state and exited with 0
                raise CaseInterrupted(
                    f"{case}: {application} was stopped by signal {int(stop[0])} at "
                    f"t = {_latest_time(_written_by(case, nproc)):g}, its state written there "
                    f"(started at t = {start:g}); rerun the same command to resume from there"
                )
            facts = check_log(text, case, max_courant=max_courant)
            if p.returncode != 0:
                raise CaseDiverged(
                    f"{case}: {application} stopped with exit status {p.returncode} "
                    f"(started at t = {start:g}); see {log}"
                )
            _check_forces(case, max_coefficient)
        except CaseDiverged as why:
            if not isinstance(why, CaseTimedOut):
                record = {"message": str(why), "guards": asdict(guards), "started_at": start}
                (case / DIVERGED).write_text(json.dumps(record, indent=1))
            raise
        return facts

    _end_leg(case)  # a leg cut short by a kill
    latest = _latest_time(_written_by(case, nproc))
    leg_to = next_scheduled_write(case, latest)
    if leg_to is not None:  # resuming from a time written on a signal: back onto the schedule
        with open(log, "a") as f:
            f.write(f"\n# from t = {latest:g}, off the write schedule, a leg to t = {leg_to:g}\n")
        _begin_leg(case, latest, leg_to)
        try:
            facts = solve()
        finally:
            _end_leg(case)
    if leg_to is None or leg_to < float(_control(case)["endTime"]):
        facts = solve()
    if nproc > 1:
        # every new time, not only the latest: the moving mesh and the snapshots are read from them
        _run(["reconstructPar", "-newTimes"], case, logs / "reconstructPar.log", timeout)
    return RunResult(
        case, application, time.perf_counter() - t0, facts["end_time"], facts["courant_max"], log
    )


def _solvers() -> list[tuple[int, Path]]:
    """(pid, working directory) of every OpenFOAM solver running on the machine, from
    ``/proc``; :func:`run_case` starts each in its case directory."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            comm = Path(f"/proc/{pid}/comm").read_text().strip()
            cwd = os.readlink(f"/proc/{pid}/cwd")
        except OSError:  # gone, or not ours to read
            continue
        if comm in ("pimpleFoam", "simpleFoam"):
            found.append((int(pid), Path(cwd)))
    return sorted(found)


def solver_processes(case: Path | str) -> list[int]:
    """The process ids of the OpenFOAM solvers running in ``case``."""
    case = Path(case).resolve()
    return [pid for pid, cwd in _solvers() if cwd == case]


def running_cases(root: Path | str) -> list[Path]:
    """The case directories under ``root`` with a solver running in them."""
    root = Path(root).resolve()
    return sorted({cwd for _, cwd in _solvers() if cwd == root or root in cwd.parents})


def _stopped(pid: int) -> bool:
    """Whether a process is stopped (SIGSTOP, a shell's Ctrl-Z): it runs on only after
    ``kill -CONT``. From its state in ``/proc/<pid>/stat`` (after the command's parenthesis)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):  # gone meanwhile
        return False
    return state in ("T", "t")


def running_status(root: Path | str) -> dict:
    """Every case under ``root`` with a solver running: its process, whether that is stopped
    (a job paused with SIGSTOP and not continued makes no progress and says nothing of it) and
    the case's status line (:mod:`cfd_cases.progress`; null before its first step)."""
    root = Path(root).resolve()
    running = []
    for pid, cwd in _solvers():
        if cwd == root or root in cwd.parents:
            status = cwd / STATUS_FILE
            line = status.read_text().strip() if status.is_file() else None
            running.append({"case": str(cwd), "pid": pid, "stopped": _stopped(pid), "status": line})
    return {"root": str(root), "running": running}


def save_cases(root: Path | str, timeout: float = 600.0) -> dict:
    """:func:`save_case` for every case under ``root`` with a solver running (before a planned
    shut-down of a campaign): ``saved``, what each wrote, and ``not_saved``, each case with
    the reason (started without the switches, a parallel run, stopped meanwhile)."""
    saved, not_saved = [], []
    for case in running_cases(root):
        try:
            saved.append(save_case(case, timeout))
        except (ValueError, RuntimeError) as why:
            not_saved.append({"case": str(case), "reason": str(why)})
    return {"root": str(root), "saved": saved, "not_saved": not_saved}


def save_case(case: Path | str, timeout: float = 600.0, poll: float = 0.5) -> dict:
    """Make the solver running in ``case`` write its state now and run on (``WRITE_NOW``), e.g.
    before a planned shut-down: a run stopped after that resumes from there.  Waits until the
    new time is written whole and returns ``case``, ``pid``, ``time`` (the time written) and
    ``before`` (the latest time written until then).

    Raises ``ValueError`` if no solver runs there, if it runs in parallel (send ``WRITE_NOW``
    to its mpirun, which passes it to every rank), or if it was started without the signal
    switches (by a version of cfd_cases before them: the signal would kill it); ``RuntimeError``
    if the solver stops or no new time appears within ``timeout`` seconds.
    """
    case = Path(case)
    pids = solver_processes(case)
    if not pids:
        raise ValueError(
            f"{case}: no OpenFOAM solver is running in it, so there is nothing to save; its "
            f"latest written time is {_latest_time(case):g} (a rerun resumes from there)"
        )
    if len(pids) > 1:
        raise ValueError(
            f"{case}: {len(pids)} solver processes (a parallel run); fix: send signal "
            f"{int(WRITE_NOW)} to its mpirun (kill -{WRITE_NOW.name[3:]} PID), which passes it "
            "on to every rank"
        )
    pid = pids[0]
    argv = Path(f"/proc/{pid}/cmdline").read_bytes().decode().split("\0")
    if f"writeNowSignal={int(WRITE_NOW)}" not in argv:
        raise ValueError(
            f"{case}: its solver (pid {pid}) was started without the write-now switch (by an "
            f"earlier cfd_cases), and signal {int(WRITE_NOW)} would kill it; fix: let it reach "
            "its next scheduled write, or stop it and lose the time run since the last one"
        )
    before = _latest_time(case)
    os.kill(pid, WRITE_NOW)
    t0, seen = time.monotonic(), None
    while time.monotonic() - t0 < timeout:
        new = [t for t, d in time_directories(case) if t > before and complete_time(d)]
        if new and new[0] == seen:  # whole on two looks: no file of it still being written
            return {"case": str(case), "pid": pid, "time": seen, "before": before}
        seen = new[0] if new else None
        if not new and not Path(f"/proc/{pid}").exists():  # ended (its run done) or killed
            raise RuntimeError(f"{case}: its solver (pid {pid}) stopped before it wrote a time")
        time.sleep(poll)
    raise RuntimeError(
        f"{case}: no new time written within {timeout:g} s of signal {int(WRITE_NOW)} to pid "
        f"{pid}; see {case / 'logs'}"
    )
