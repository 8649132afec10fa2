"""The wall resolution a case reached: y⁺ of the first cell over the airfoil, by OpenFOAM's
``yPlus`` function object run on a copy of one written time (the case itself is not touched).

The paper's URANS resolved the wall at y⁺ < 1 (102k cells, first cell 2.15e-5 c); this says
where each of our mesh levels stands."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

from . import solver_log
from .directories import MANIFEST, solver_application
from .foam import foam_env, time_directories
from .resume import complete_time

__all__ = ["WallResolution", "wall_y_plus"]

_LINE = re.compile(
    rf"patch\s+(\S+)\s+y\+\s*:\s*min\s*=\s*({solver_log.NUM}),\s*max\s*=\s*({solver_log.NUM}),"
    rf"\s*average\s*=\s*({solver_log.NUM})"
)


@dataclass(frozen=True)
class WallResolution:
    """y⁺ = y u_τ / ν of the wall cells' centres over one patch at one written time."""

    case: str
    time: float
    patch: str
    min: float
    max: float
    average: float  # face-area weighted, as OpenFOAM's yPlus reports it

    def to_dict(self) -> dict:
        return asdict(self)


def wall_y_plus(
    case: Path | str, time: float | None = None, patch: str = "airfoil"
) -> WallResolution:
    """y⁺ over ``patch`` at the written ``time`` of ``case`` (default: its latest complete one).

    The case's own solver evaluates it (``<solver> -postProcess -func yPlus``), so the
    turbulence model and wall functions are the run's; it runs in a temporary copy of
    ``constant/``, ``system/`` and that time (with a moved mesh's points), so a case that is
    still running, or a committed one, is not written to.
    """
    case = Path(case)
    times = [(t, d) for t, d in time_directories(case) if t > 0 and complete_time(d)]
    if time is not None:
        times = [(t, d) for t, d in times if abs(t - time) <= 1e-9 * max(1.0, abs(time))]
    if not times:
        when = "any complete written time after 0" if time is None else f"time {time:g}"
        raise ValueError(f"{case}: no {when}; fix: run the case, or name a written time")
    t, source = times[-1]
    application = solver_application(json.loads((case / MANIFEST).read_text()))
    with tempfile.TemporaryDirectory(prefix="yplus_") as tmp:
        work = Path(tmp)
        for name in ("constant", "system"):
            shutil.copytree(case / name, work / name)
        shutil.copytree(source, work / source.name)
        cmd = [application, "-postProcess", "-func", "yPlus", "-time", source.name]
        done = subprocess.run(
            cmd,
            cwd=work,
            env={**foam_env(), "PWD": str(work)},
            capture_output=True,
            text=True,
        )
        log = done.stdout + done.stderr
    found = [m for m in _LINE.finditer(log) if m.group(1) == patch]
    if done.returncode != 0 or not found:
        tail = "\n".join(log.strip().splitlines()[-8:])
        raise RuntimeError(
            f"{case}: {' '.join(cmd)} gave no y+ of patch {patch!r} (exit {done.returncode}):\n"
            f"{tail}"
        )
    m = found[-1]
    return WallResolution(str(case), t, patch, *(float(m.group(i)) for i in (2, 3, 4)))
