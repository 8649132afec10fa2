"""Reading a case's records: ``forceCoeffs`` histories, the mesh motion and the solver times.

Columns are found by their header names (their order differs between OpenFOAM versions), and a
restart's extra time folder is merged (the later run wins where times overlap).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .foam import time_directories

REQUIRED = ("Time", "Cd", "Cl")


class ForceError(ValueError):
    """A forceCoeffs file that cannot be read as expected."""


def _read_one(path: Path) -> pd.DataFrame:
    """One ``coefficient.dat`` as foamlib's table reader parses it (columns named by the last
    ``#`` line of its head), checked: the required columns, no non-numbers; a last row cut short
    (a run stopped mid-write) is dropped, any other short row refused."""
    from foamlib.postprocessing.table_reader import read_dat

    try:
        df = read_dat(path)
    except (ValueError, pd.errors.ParserError) as e:  # no data rows, or rows of mixed width
        raise ForceError(f"{path}: cannot be read as a table ({e})") from e
    header = [c for c in df.columns if isinstance(c, str)]
    if "Time" not in header:
        raise ForceError(
            f"{path}: no '# Time …' header line naming every column; is this a forceCoeffs file?"
        )
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ForceError(f"{path}: column(s) {', '.join(missing)} missing (found {header})")
    df = df.apply(pd.to_numeric, errors="coerce")
    short = df.isna().any(axis=1).to_numpy()
    if short.size and short[-1]:
        df, short = df.iloc[:-1], short[:-1]  # a cut last line: a run stopped mid-write
    if short.any():
        i = int(short.argmax())
        raise ForceError(
            f"{path}: data row {i + 1} has a missing or non-number entry (NaN? a cut line?)"
        )
    if df.empty:
        raise ForceError(f"{path}: no data rows")
    return df.reset_index(drop=True)


def coefficient_files(base: Path) -> list[Path]:
    """The ``coefficient*.dat`` of a forceCoeffs directory in the order their runs wrote them.

    A run writes ``<start time>/coefficient.dat``; a run restarted from a time whose folder
    already holds one (a case killed twice before its next write) writes
    ``coefficient_<start time>.dat`` beside it instead, and a third such run overwrites that.
    So within one start time the plain name is the older run.
    """
    files = [*base.glob("*/coefficient.dat"), *base.glob("*/coefficient_*.dat")]
    return sorted(files, key=lambda p: (float(p.parent.name), p.name != "coefficient.dat"))


def read_force_coefficients(
    case: Path | str, name: str = "forceCoeffs1", to_latest_time: bool = True
) -> pd.DataFrame:
    """All ``coefficient*.dat`` of a case, merged over restarts (a later run replaces everything
    the earlier ones recorded after its start time), sorted by time.

    With ``to_latest_time`` (a finished run) the record must reach the latest solution the case
    has written: one that stops short has lost a restart's file, and its means would be those
    of part of the run.  A running case's record may lag its last write (``False``).
    """
    case = Path(case)
    base = case / "postProcessing" / name
    files = coefficient_files(base)
    if not files:
        raise ForceError(f"{base}: no coefficient.dat; did the case run with forceCoeffs?")
    parts = []
    for f in files:
        df = _read_one(f)
        t0 = float(f.parent.name)
        parts = [p[p["Time"] <= t0 + 1e-12] for p in parts]  # a restart from t0 replaces the rest
        parts.append(df)
    out = pd.concat(parts, ignore_index=True).drop_duplicates("Time", keep="last")
    out = out.sort_values("Time").reset_index(drop=True)
    written = [t for t, _ in time_directories(case)]
    if to_latest_time and written and out["Time"].iloc[-1] < written[-1] * (1 - 1e-9) - 1e-9:
        raise ForceError(
            f"{base}: the force record ends at t = {out['Time'].iloc[-1]:.6g}, before the "
            f"case's latest solution at t = {written[-1]:.6g}: a run's coefficient file is "
            "missing; fix: restore it, or delete the case so that it reruns"
        )
    return out


def mesh_displacement(case: Path | str) -> float:
    """Largest displacement of the mesh points over the written times (0 if never moved)."""
    from foamlib import FoamFile

    case = Path(case)
    base = np.asarray(FoamFile(case / "constant" / "polyMesh" / "points")[None])
    moved = 0.0
    for _, p in time_directories(case):
        pts = p / "polyMesh" / "points"
        if pts.exists():
            d = np.asarray(FoamFile(pts)[None]) - base
            moved = max(moved, float(np.max(np.linalg.norm(d, axis=1))))
    return moved


def solver_runs(log_text: str) -> list[tuple[str, str]]:
    """The runs in a solver log (``logs/<solver>.log``): each run appends after a
    ``# <command>`` line; returns (command, the last ``ExecutionTime = … s  ClockTime = … s``
    line of its run) for each run that reported one (its total: the report is a running one)."""
    import re

    report = re.compile(r"^.*ExecutionTime = [\d.eE+-]+ s\s+ClockTime = [\d.eE+-]+ s.*$", re.M)
    out = []
    parts = re.split(r"^# (.*)$", log_text, flags=re.M)  # text, command, run, ...
    for command, run in zip(["", *parts[1::2]], parts[::2], strict=True):
        found = report.findall(run)
        if found:
            out.append((command, found[-1]))
    return out


def solver_times(case: Path | str) -> tuple[float, float]:
    """CPU and wall time (s) of every solver run of a case, restarts included, from its logs
    (:func:`solver_runs`). A run under ``mpirun -np N`` reports the CPU time of one process: it
    counts N times.
    """
    import re

    cpu = wall = 0.0
    for log in sorted((Path(case) / "logs").glob("*Foam.log")):
        for command, report in solver_runs(log.read_text()):
            t = re.search(r"ExecutionTime = ([\d.eE+-]+) s\s+ClockTime = ([\d.eE+-]+) s", report)
            np_ = re.search(r"mpirun\s+-np\s+(\d+)", command)
            cpu += float(t.group(1)) * (int(np_.group(1)) if np_ else 1)
            wall += float(t.group(2))
    return cpu, wall
