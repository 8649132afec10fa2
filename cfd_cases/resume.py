"""Resuming a case where it stopped: which written times are complete (a half-written one is set
aside), and a leg back onto the write schedule from a time written off it (on a signal).
"""

from __future__ import annotations

import math
from pathlib import Path

from foamlib import FoamFile

from .foam import time_directories

__all__ = [
    "RESUME_FIELDS",
    "complete_time",
    "latest_resumable_time",
    "set_aside_incomplete_times",
    "next_scheduled_write",
]

# OpenFOAM ends every file it writes with this line: a file without it was cut short
_FOOTER = b"// ************************************************************************* //"


# what every written time of the project's cases holds, and so what a resume reads of one; a
# checkpoint packs these (cfd_cases.checkpoint)
RESUME_FIELDS = ("U", "p", "phi", "k", "omega", "nut", "uniform/time")
# and a moving mesh's: its points, and the face velocity its flux correction reads (resumed
# without it, a tiny plunge ended 1.6e-4 off in C_L, against 1e-7 with it)
MOVING_MESH_FIELDS = ("Uf", "polyMesh/points")


def complete_time(time_dir: Path, fields: tuple[str, ...] = RESUME_FIELDS) -> bool:
    """Whether OpenFOAM finished writing ``time_dir``: its ``fields`` (by default all a resume
    reads, with :data:`MOVING_MESH_FIELDS` in a case with a moving mesh) are there and every
    file in it ends with OpenFOAM's closing line."""
    if fields == RESUME_FIELDS and (time_dir.parent / "constant" / "dynamicMeshDict").is_file():
        fields = RESUME_FIELDS + MOVING_MESH_FIELDS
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


def latest_resumable_time(case: Path, fields: tuple[str, ...] = RESUME_FIELDS) -> float:
    """The latest written time a resume of ``case`` starts from: complete (:func:`complete_time`
    with ``fields``) and reached by the force record, or 0.

    The solver writes a step's fields before its function objects record that step's forces (at
    the top of the next step), so a kill in between leaves a complete time the record does not
    reach; resumed from it, the record would lack that step."""
    recorded = None
    for t, d in reversed(time_directories(case)):
        if t == 0:
            break
        if complete_time(d, fields):
            recorded = _record_end(case) if recorded is None else recorded
            if t <= recorded * (1 + 1e-9) + 1e-9:
                return t
    return 0.0


def set_aside_incomplete_times(case: Path) -> list[Path]:
    """Rename the written times after :func:`latest_resumable_time` that a killed run left
    half-written or unrecorded (``5.5`` → ``5.5.incomplete``), so that the resumed run starts
    from the last complete one; kept, not deleted. Returns the new names."""
    moved = []
    resume = latest_resumable_time(case)
    for t, d in reversed(time_directories(case)):
        if t <= resume:
            break
        target = d.with_name(d.name + ".incomplete")
        n = 1
        while target.exists():
            n += 1
            target = d.with_name(f"{d.name}.incomplete{n}")
        d.rename(target)
        moved.append(target)
    return moved


def written_by(case: Path, processes: int) -> Path:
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


def control_dict(case: Path) -> FoamFile:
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
    d = control_dict(Path(case))
    schedule, end = _write_schedule(d), float(d["endTime"])
    if schedule is None or time_ >= end:
        return None
    base, interval, _ = schedule
    n = (time_ - base) / interval
    if abs(n - round(n)) < 1e-6:  # on it, to the 10 digits a time is written with
        return None
    return min(base + math.ceil(n) * interval, end)


def begin_leg(case: Path, start: float, to: float) -> None:
    path = case / "system" / "controlDict"
    d = control_dict(case)
    _, _, in_steps = _write_schedule(d)
    interval = round((to - start) / float(d["deltaT"])) if in_steps else to - start
    text = path.read_text()
    leg = f"{_LEG_MARKER}\nwriteInterval {interval!r};\nendTime {to!r};\n"
    path.write_text(text + ("" if text.endswith("\n") else "\n") + leg)


def end_leg(case: Path) -> None:
    path = case / "system" / "controlDict"
    text = path.read_text() if path.exists() else ""
    if _LEG_MARKER in text:
        path.write_text(text[: text.index(_LEG_MARKER)])


def latest_time(case: Path) -> float:
    times = time_directories(case)
    return times[-1][0] if times else 0.0
