"""The solvers running on this machine: their signal switches (write now; write and stop), the
cases they run (found in ``/proc``), their status, and asking them to write their state.
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

from .foam import time_directories
from .progress import STATUS_FILE
from .resume import complete_time, latest_time

__all__ = ["stop_signal", "solver_processes", "running_cases", "running_status", "save_case"]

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


def signal_switches(processes: int) -> list[str]:
    return [
        *("-opt-switch", f"writeNowSignal={int(WRITE_NOW)}"),
        *("-opt-switch", f"stopAtWriteNowSignal={int(stop_signal(processes))}"),
    ]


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
            f"latest written time is {latest_time(case):g} (a rerun resumes from there)"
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
    before = latest_time(case)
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
