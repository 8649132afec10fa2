"""Case directories: written once, reused only by the same run, extended, started from another."""

from __future__ import annotations

import json
import shutil
import tempfile
from dataclasses import asdict, fields
from pathlib import Path

from .dictionaries import write_dictionaries
from .foam import time_directories
from .mesh import MeshLevel
from .specs import OPENFOAM_VERSION, CaseError, Flow, PlungeCase, StaticCase, mesh_level

MANIFEST = "case.json"


_TRANSIENT_KEYS = ("outer_correctors", "courant_limit", "time_scheme")


def _manifest(spec: StaticCase | PlungeCase) -> dict:
    d = asdict(spec)
    if isinstance(spec, StaticCase) and spec.steady:
        for key in _TRANSIENT_KEYS:  # no meaning for SIMPLE iterations
            d.pop(key, None)
    if isinstance(spec, StaticCase) and spec.time_scheme == "backward":
        d.pop("time_scheme", None)  # static cases written before the key existed used backward
    d["mesh"] = asdict(mesh_level(spec.mesh))
    d["openfoam"] = OPENFOAM_VERSION
    return d


_LENGTH_KEYS = ("iterations", "end_time", "cycles")  # how long a run is, not what it is


def _strip_length(manifest: dict) -> dict:
    return {k: v for k, v in manifest.items() if k not in _LENGTH_KEYS}


def _extend(spec: StaticCase | PlungeCase, case: Path, manifest: dict) -> None:
    """Let an existing case run longer: new end time (and motion table), same everything else."""
    with tempfile.TemporaryDirectory() as tmp:
        write_dictionaries(spec, Path(tmp))
        shutil.copy2(Path(tmp) / "system" / "controlDict", case / "system" / "controlDict")
        table = Path(tmp) / "constant" / "6DoF.dat"
        if table.exists():
            shutil.copy2(table, case / "constant" / "6DoF.dat")
    (case / MANIFEST).write_text(json.dumps(manifest, indent=1))


def write_case(spec: StaticCase | PlungeCase, case: Path | str) -> Path:
    """Write a case directory, atomically; refuse to reuse a directory of another run.

    An existing directory written for the same specification (``case.json``) is kept as is, so
    the run resumes from its latest time; one that differs only in its length (iterations, end
    time, cycles) is extended; a directory without a manifest, or of another run, is refused.
    """
    case = Path(case)
    manifest = _manifest(spec)
    if case.exists():
        old = case / MANIFEST
        if not old.exists():
            raise CaseError(
                f"{case} exists but holds no {MANIFEST}: a half-written or foreign case; remove "
                "it or choose another directory"
            )
        previous = json.loads(old.read_text())
        facts = previous.pop("facts", None)
        if previous == manifest:
            return case
        if _strip_length(previous) == _strip_length(manifest):
            _extend(spec, case, {**manifest, "facts": facts})  # same run, run longer
            return case
        raise CaseError(
            f"{case} holds a case of another run (its {MANIFEST} differs); remove it or "
            "choose another directory"
        )
    case.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{case.name}.", dir=case.parent))
    try:
        facts = write_dictionaries(spec, tmp)
        (tmp / MANIFEST).write_text(json.dumps({**manifest, "facts": facts}, indent=1))
        tmp.rename(case)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return case


def spec_of(manifest: dict) -> StaticCase | PlungeCase:
    """The specification a case's manifest (:data:`MANIFEST`) was written from by
    :func:`write_case`; keys a manifest leaves out (a steady case's transient ones) take their
    defaults, which its dictionaries do not read."""
    kind = {"static": StaticCase, "plunge": PlungeCase}[manifest["kind"]]
    given = {f.name for f in fields(kind) if f.init} - {"flow", "mesh"}
    return kind(
        flow=Flow(**manifest["flow"]),
        mesh=MeshLevel(**manifest["mesh"]),
        **{k: v for k, v in manifest.items() if k in given},
    )


def restore_dictionaries(case: Path | str) -> bool:
    """Write back, from its manifest, the ``system/`` and ``constant/`` dictionaries of a case
    that has none: a start state restored from a checkpoint holds only its manifest and the
    fields a next case reads (:mod:`cfd_cases.checkpoint`), and a case mapped from it needs its
    mesh made again.  Its time directories are kept as they are.  Returns whether it wrote."""
    case = Path(case)
    if (case / "system" / "controlDict").is_file():
        return False
    manifest = json.loads((case / MANIFEST).read_text())
    with tempfile.TemporaryDirectory() as tmp:
        write_dictionaries(spec_of(manifest), Path(tmp))
        for sub in ("system", "constant"):
            shutil.copytree(Path(tmp) / sub, case / sub, dirs_exist_ok=True)
    return True


# the fields a case started from another takes from it (their internal fields)
START_FIELDS = ("U", "p", "k", "omega", "nut")


def latest_solution(source: Path | str) -> tuple[float, Path]:
    """The latest written time of case ``source`` and its directory, the solution a case
    started from it takes; refused (:class:`CaseError`) where it has none beyond time 0 (the
    initial conditions, not a solution)."""
    t, latest = time_directories(Path(source))[-1]
    if t == 0:
        raise CaseError(f"{source} has no solution beyond time 0; run it first")
    return t, latest


def initialize_from(case: Path | str, source: Path | str) -> float:
    """Start ``case`` from the latest solution of ``source`` (same mesh): copy the internal fields
    of :data:`START_FIELDS` into ``case/0`` keeping ``case``'s boundary conditions.  Returns the
    source time used."""
    from foamlib import FoamFieldFile

    case, source = Path(case), Path(source)
    t, latest = latest_solution(source)
    for name in START_FIELDS:
        src = FoamFieldFile(latest / name)
        dst = FoamFieldFile(case / "0" / name)
        dst.internal_field = src.internal_field
    return t


def solver_application(manifest: dict) -> str:
    """The solver of a case, from its manifest (:data:`MANIFEST`): pimpleFoam for a
    plunging or transient static case, simpleFoam for a steady one."""
    if manifest["kind"] == "plunge" or not manifest.get("steady", True):
        return "pimpleFoam"
    return "simpleFoam"
