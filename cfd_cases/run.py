"""Running an OpenFOAM case: blockMesh, checkMesh, the solver (optionally MPI), with logs, and a
refusal of diverged runs.

Divergence is any of: the solver's exit status, NaN/inf in its output, an initial residual above
``max_residual`` after the first steps, a Courant number above ``max_courant``, and (watched live,
see :class:`Guards`) an adaptive step collapsing or force coefficients out of range.  A refused
case raises :class:`CaseDiverged`; its log stays under ``<case>/logs/``.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import signal
import subprocess
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from . import solver_log
from .directories import MANIFEST
from .foam import foam_env, time_directories
from .progress import Progress, end_time

__all__ = [
    "CaseDiverged",
    "CaseInterrupted",
    "RunResult",
    "run_case",
    "check_log",
    "openfoam_available",
    "complete_time",
    "solver_application",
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
) -> subprocess.CompletedProcess:
    """Run one OpenFOAM tool with its output appended to ``log``.

    With ``guards``, the log is watched while the solver runs and the run is stopped as soon as
    it diverges (a diverging run can otherwise go on for hours); with ``progress``, what it
    reads there is reported as the run goes (:mod:`cfd_cases.progress`).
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
                proc.terminate()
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
# what every written time of the project's cases holds (a moving mesh adds polyMesh/points)
_WRITTEN = ("U", "p", "phi", "k", "omega", "nut", "uniform/time")


def solver_application(manifest: dict) -> str:
    """The solver of a case, from its manifest (``directories.MANIFEST``): pimpleFoam for a
    plunging or transient static case, simpleFoam for a steady one."""
    if manifest["kind"] == "plunge" or not manifest.get("steady", True):
        return "pimpleFoam"
    return "simpleFoam"


def complete_time(time_dir: Path) -> bool:
    """Whether OpenFOAM finished writing ``time_dir``: its fields are all there and every file
    in it ends with OpenFOAM's closing line."""
    if not all((time_dir / name).is_file() for name in _WRITTEN):
        return False
    for f in (p for p in time_dir.rglob("*") if p.is_file()):
        with open(f, "rb") as fh:
            fh.seek(max(f.stat().st_size - 200, 0))
            if not fh.read().rstrip().endswith(_FOOTER):
                return False
    return True


def set_aside_incomplete_times(case: Path) -> list[Path]:
    """Rename the latest written times that a killed run left half-written (``5.5`` →
    ``5.5.incomplete``), so that the resumed run starts from the last complete one; kept, not
    deleted. Returns the new names."""
    moved = []
    for t, d in reversed(time_directories(case)):
        if t == 0 or complete_time(d):
            break
        target = d.with_name(d.name + ".incomplete")
        n = 1
        while target.exists():
            n += 1
            target = d.with_name(f"{d.name}.incomplete{n}")
        d.rename(target)
        moved.append(target)
    return moved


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

    Resumes from the latest written time if the case ran before (``startFrom latestTime``).
    """
    case = Path(case)
    manifest = json.loads((case / MANIFEST).read_text())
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
            f.write(f"\n# {aside.name}: written only in part by an interrupted run; set aside\n")
    start = _latest_time(case)
    t0 = time.perf_counter()
    if nproc > 1:
        if not (case / "processor0").exists():
            p = _run(["decomposePar", "-force"], case, logs / "decomposePar.log", timeout)
            if p.returncode != 0:
                raise CaseDiverged(f"{case}: decomposePar failed; see {logs / 'decomposePar.log'}")
        cmd = ["mpirun", "-np", str(nproc), application, "-parallel"]
    else:
        cmd = [application]
    before = log.read_text() if log.exists() else ""
    guards = case_guards(manifest, max_courant, max_coefficient)
    _recorded_divergence(case, asdict(guards))
    progress = Progress(
        case, application, start, end_time(case), manifest.get("facts", {}).get("period")
    )
    try:
        p = _run(cmd, case, log, timeout, guards=guards, progress=progress)
        if p.returncode < 0:  # killed by a signal: the run was stopped, it did not fail
            raise CaseInterrupted(
                f"{case}: {application} was stopped by signal {-p.returncode} (started at "
                f"t = {start:g}); rerun the same command to resume from its last written time"
            )
        text = log.read_text()[len(before) :]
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
    if nproc > 1:
        # every new time, not only the latest: the moving mesh and the snapshots are read from them
        _run(["reconstructPar", "-newTimes"], case, logs / "reconstructPar.log", timeout)
    return RunResult(
        case, application, time.perf_counter() - t0, facts["end_time"], facts["courant_max"], log
    )
