"""A long run's state in one small file, to carry it from one machine to the next.

A static branch past stall runs for days of CPU, each angle from the state the angle before
left; a machine that is replaced takes its case directories with it.  :func:`pack` writes what
resuming needs into one ``.tar.xz``: of each case, its manifest and dictionaries, its latest
complete written time (every field of it, so that a resume from there is the run that was never
stopped; 0 where it has not begun; none where it diverged), its force records and a digest of
its solver logs (each run's command and closing time report, which a result's CPU time is
summed from); summaries and other files as they are.  Not packed: the mesh (``run_case`` makes
it again with blockMesh, the same mesh to the last digit), the earlier written times, the full
logs (hundreds of MB).  A case packed as a *start state* keeps only its manifest and the fields
another case starts from (:func:`cfd_cases.directories.initialize_from`): a finished angle of a
branch, which the next angle starts from and nothing resumes.  A parallel run is packed from
its case directory once its latest time is reconstructed there (``reconstructPar
-latestTime``); the resume decomposes it again.  :func:`restore` unpacks a
checkpoint under another directory, overwriting nothing.
"""

from __future__ import annotations

import io
import tarfile
from pathlib import Path, PurePosixPath

from .directories import MANIFEST, START_FIELDS
from .foam import time_directories
from .forces import solver_runs
from .guards import DIVERGED
from .resume import RESUME_FIELDS, complete_time, latest_resumable_time
from .specs import CaseError

# the first line of a packed solver log (not "# ...": that line is a run's command)
DIGEST_HEADER = "cfd_cases checkpoint: each run's command and its closing time report only"


def log_digest(text: str) -> str:
    """A solver log reduced to what :func:`cfd_cases.forces.solver_times` reads of it."""
    runs = "".join(f"\n# {command}\n{report}\n" for command, report in solver_runs(text))
    return DIGEST_HEADER + "\n" + runs


def _case_members(case: Path, start_state: bool = False) -> list[tuple[Path, str | None]]:
    """(file, replacement text or None) of what a case's resume needs, or with ``start_state``
    what a case started from it reads (module docstring)."""
    # a start state is judged by the fields a next case reads: one restored from a checkpoint
    # holds only those, and is packed again as one when its branch moves to the next machine
    fields = START_FIELDS if start_state else RESUME_FIELDS
    complete = [(t, d) for t, d in time_directories(case) if t == 0 or complete_time(d, fields)]
    # a parallel run writes its times per process: packed from the case directory, which a
    # resume on a new machine decomposes again (run_case), once its latest time is there too
    if (case / "processor0").is_dir():
        ahead = time_directories(case / "processor0")[-1:]
        if ahead and (not complete or ahead[0][0] > complete[-1][0]):
            raise CaseError(
                f"{case}: decomposed, its latest time ({ahead[0][0]:g}) in processor* only; "
                "fix: run reconstructPar -latestTime in it before packing"
            )
    # the time a resume starts from (0 where the run has not begun) is all it reads: of a case,
    # the latest its force record reaches too (a later one a resume sets aside); a case that
    # diverged keeps none: its record refuses a rerun at once (run_case)
    if not start_state:
        resume = latest_resumable_time(case)
        complete = [(t, d) for t, d in complete if t <= resume]
    times = [d for _, d in complete[-1:]] if not (case / DIVERGED).exists() else []
    if start_state:
        if not times or times[0].name == "0":
            raise CaseError(f"{case}: no solution beyond time 0 to start another case from")
        return [(case / MANIFEST, None), *((times[0] / n, None) for n in START_FIELDS)]
    members: list[tuple[Path, str | None]] = []
    for f in sorted(p for p in case.iterdir() if p.is_file()):
        members.append((f, None))
    for sub in ("system", "constant", "postProcessing", *sorted(d.name for d in times)):
        for f in sorted(p for p in (case / sub).rglob("*") if p.is_file()):
            if sub == "constant" and "polyMesh" in f.relative_to(case).parts:
                continue  # blockMesh makes it again
            members.append((f, None))
    for log in sorted((case / "logs").glob("*Foam.log")):
        members.append((log, log_digest(log.read_text(errors="replace"))))
    return members


def pack(
    paths: list[Path | str],
    archive: Path | str,
    base: Path | str = ".",
    start_states: list[Path | str] = (),
) -> dict:
    """Write ``archive`` (``.tar.xz``) with ``paths`` and ``start_states`` named relative to
    ``base``: a case directory (one with a ``case.json``) among ``paths`` as its resumable
    state, one among ``start_states`` as the state another case starts from, any other file or
    directory as it is.  The archive appears whole or not at all.  Returns what it holds."""
    base, archive = Path(base).resolve(), Path(archive)
    entries: list[tuple[Path, str | None]] = []
    cases = []
    starts = {Path(p).resolve() for p in start_states}
    for given in [*map(Path, paths), *map(Path, start_states)]:
        p = given.resolve()
        if not p.exists():
            raise ValueError(f"{given}: no such file or case to pack")
        if not p.is_relative_to(base):
            raise ValueError(f"{given}: not under {base}; fix: pack from a directory above it")
        if p in starts and not (p / MANIFEST).is_file():
            raise ValueError(f"{given}: not a case directory (no {MANIFEST}) to start from")
        if (p / MANIFEST).is_file():
            members = _case_members(p, start_state=p in starts)
            kept = [t for t, d in time_directories(p) if any(f.parent == d for f, _ in members)]
            cases.append(
                {
                    "case": str(p.relative_to(base)),
                    "time": max(kept, default=0.0),
                    "as": "start state" if p in starts else "resumable",
                }
            )
            entries += members
        elif p.is_dir():
            entries += [(f, None) for f in sorted(p.rglob("*")) if f.is_file()]
        else:
            entries.append((p, None))
    part = archive.with_name(archive.name + ".part")
    part.parent.mkdir(parents=True, exist_ok=True)
    with tarfile.open(part, "w:xz", preset=9) as tar:
        for f, text in entries:
            name = str(PurePosixPath(f.relative_to(base)))
            if text is None:
                tar.add(f, arcname=name, recursive=False)
            else:
                data = text.encode()
                info = tar.gettarinfo(f, arcname=name)
                info.size = len(data)
                tar.addfile(info, io.BytesIO(data))
    part.replace(archive)
    return {"archive": str(archive), "bytes": archive.stat().st_size, "cases": cases}


def restore(archive: Path | str, into: Path | str = ".") -> dict:
    """Unpack a :func:`pack` archive under ``into``.  Refused, before anything is written, if
    a file it holds is there already (a newer state would be lost) or a name leaves ``into``."""
    archive, into = Path(archive), Path(into)
    if not archive.is_file():
        raise ValueError(f"{archive}: no such checkpoint; fix: give the .tar.xz `pack` wrote")
    with tarfile.open(archive, "r:xz") as tar:
        members = tar.getmembers()
        for m in members:
            name = PurePosixPath(m.name)
            if name.is_absolute() or ".." in name.parts or not (m.isfile() or m.isdir()):
                raise ValueError(f"{archive}: {m.name} is not a file under the checkpoint's root")
        there = [m.name for m in members if m.isfile() and (into / m.name).exists()]
        if there:
            raise ValueError(
                f"{archive}: {into / there[0]} exists ({len(there)} files of the checkpoint do);"
                " restoring would overwrite a state that may be newer; fix: move those aside "
                "or restore into another directory"
            )
        tar.extractall(into, filter="data")
    cases = sorted(
        {str(PurePosixPath(m.name).parent) for m in members if m.name.endswith(MANIFEST)}
    )
    return {"into": str(into), "files": sum(m.isfile() for m in members), "cases": cases}
