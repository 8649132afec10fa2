"""Progress of a running transient case: simulated time, cycle, Courant number and an ETA.

A long run (a plunging case takes hours) says how far it is, as it runs: one line in
``<case>/status.txt`` (rewritten at every look at the log: ``tail``/``watch cat`` it) and the
same line on standard error once a minute (the job log of a workflow run).
"""

from __future__ import annotations

import sys
import time
import warnings
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

from foamlib import FoamFile

from rom.files import write_atomic

from . import solver_log

__all__ = ["Progress", "end_time", "STATUS_FILE"]

STATUS_FILE = "status.txt"


def end_time(case: Path) -> float | None:
    """``endTime`` of the case's controlDict (the run-on of a plunging case raises it)."""
    try:
        with warnings.catch_warnings():  # a leg's controlDict repeats endTime: the last counts
            warnings.simplefilter("ignore", UserWarning)
            return float(FoamFile(case / "system" / "controlDict")["endTime"])
    except Exception:  # progress is a courtesy: an unreadable controlDict must not stop a run
        return None


def _clock(seconds: float) -> str:
    m = int(round(seconds / 60))
    return f"{m // 60}h{m % 60:02d}m" if m >= 60 else f"{m}m"


@dataclass
class Progress:
    """What a solver's log says of its progress; ``period`` (c/U) counts cycles.  Its speed
    (seconds a step, the ETA) is that of the last ``window`` seconds of wall time: the run's
    average would carry a pause (a stopped job, a machine shared for a while) for hours, and
    after a pause (:meth:`_paused`) the speed is measured again from the first step after it."""

    case: Path
    application: str
    start: float
    end: float | None
    period: float | None = None
    every: float = 60.0  # seconds between lines on standard error
    window: float = 600.0
    _wall0: float = field(default_factory=time.monotonic)
    _marks: deque = field(default_factory=deque)  # (wall, time, steps) at each update
    _said: float = 0.0
    _time: float | None = None
    _courant: float | None = None
    _dt: float | None = None
    _steps: int = 0

    def update(self, text: str) -> str | None:
        """Read a new piece of the log; write the status line and return it (None: no step)."""
        times = solver_log.times(text)
        if not times:
            return None
        self._steps += len(times)
        self._time = float(times[-1])
        co, dts = solver_log.courant_max(text), solver_log.time_steps(text)
        self._courant = co[-1] if co else self._courant
        self._dt = dts[-1] if dts else self._dt
        now = time.monotonic()
        if not self._marks:
            self._marks.append((self._wall0, self.start, 0))
        elif self._paused(now, len(times)):
            # the speed is the run's after the pause: one that spans it says nothing of the run
            self._marks.clear()
        self._marks.append((now, self._time, self._steps))
        # keep the last mark at or before the window's start: the speed is over the window
        while len(self._marks) > 2 and self._marks[1][0] <= now - self.window:
            self._marks.popleft()
        line = self.line()
        write_atomic(self.case / STATUS_FILE, line + "\n")
        if now - self._said >= self.every:
            self._said = now
            print(f"{self.case.name}: {line}", file=sys.stderr, flush=True)
        return line

    def _paused(self, now: float, new_steps: int) -> bool:
        """Whether the steps just read came after a pause (a stopped job): longer than the
        window and 20 times the run's seconds a step before it, so a slow run is not one."""
        (wall0, _, steps0), (wall, _, steps) = self._marks[0], self._marks[-1]
        if steps <= steps0:
            return False
        gap = (now - wall) / new_steps
        return now - wall > self.window and gap > 20 * (wall - wall0) / (steps - steps0)

    def line(self) -> str:
        t = self._time
        parts = [f"{self.application} t = {t:.4g}"]
        if self.end:
            done = t / self.end  # of the whole run, also when this one resumed it mid-way
            parts[0] += f" of {self.end:.4g} ({100 * done:.0f} %)"
        if self.period:
            total = f" of {self.end / self.period:.3g}" if self.end else ""
            parts.append(f"cycle {t / self.period:.2f}{total}")
        if self._courant is not None:
            parts.append(f"Courant max {self._courant:.3g}")
        if self._dt is not None:
            parts.append(f"Δt {self._dt:.3g}")
        (wall0, t0, steps0), (wall, _, steps) = self._marks[0], self._marks[-1]
        elapsed = wall - wall0
        if steps > steps0 and elapsed > 0:
            parts.append(f"{elapsed / (steps - steps0):.2f} s/step")
        rate = (t - t0) / elapsed if elapsed > 0 else 0.0
        if self.end and rate > 0:
            eta = (self.end - t) / rate
            finish = time.strftime("%H:%M UTC", time.gmtime(time.time() + eta))
            parts.append(f"ETA {_clock(eta)} ({finish})")
        return ", ".join(parts)
