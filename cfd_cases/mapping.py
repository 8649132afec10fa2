"""A case started from another's solution: copied where both are on one mesh level, mapped by
OpenFOAM's ``mapFields`` from another level of the same domain (mesh sequencing: a fine level
started from a medium solution skips the transient a start from uniform flow or from a low
angle's steady state would run on its costly mesh)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from .directories import MANIFEST, initialize_from, latest_solution, restore_dictionaries
from .mesh import MeshLevel
from .run import _run, make_mesh
from .specs import CaseError, mesh_level

__all__ = ["start_from_solution", "mapped_level", "DOMAIN_KEYS"]

# what makes two mesh levels one domain (the far field, the wake block, the span): a solution
# maps between them; the cell counts and spacings are what a level refines
DOMAIN_KEYS = ("radius", "wake_length", "span")


def start_from_solution(case: Path | str, source: Path | str) -> float:
    """Start ``case`` (written, not run) from the latest solution of ``source``, keeping
    ``case``'s boundary conditions: its internal fields copied where ``source`` is on the same
    mesh level (:func:`cfd_cases.directories.initialize_from`), else mapped onto ``case``'s
    mesh by ``mapFields -consistent`` (the case's own fields, patch values too).  Returns the
    source time used.

    Refused (:class:`CaseError`, both cases named) where the source has no solution, or where
    it cannot be mapped (:func:`mapped_level`).
    """
    case, source = Path(case), Path(source)
    manifest = json.loads((case / MANIFEST).read_text())
    level = MeshLevel(**manifest["mesh"])  # a level of LEVELS or one given whole
    if mapped_level(source, level, manifest["flow"]["airfoil"]) is None:
        return initialize_from(case, source)
    t, latest = latest_solution(source)
    make_mesh(case)
    restore_dictionaries(source)  # one restored from a checkpoint kept its fields, not its case
    make_mesh(source)
    written = {f.name for f in (case / "0").iterdir()}
    log = case / "logs" / "mapFields.log"
    cmd = ["mapFields", str(source.resolve()), "-consistent", "-sourceTime", latest.name]
    p = _run(cmd, case, log, timeout=None)
    if p.returncode != 0 or "End" not in log.read_text():
        raise CaseError(f"{case}: mapFields from {source} failed (exit {p.returncode}); see {log}")
    # mapFields maps every field of the source's time and makes those the case lacks (a
    # function object's output, a plunge's mesh motion): the case keeps its own fields only
    for extra in (case / "0").iterdir():
        if extra.name not in written:
            (shutil.rmtree if extra.is_dir() else Path.unlink)(extra)
    return t


def mapped_level(source: Path | str, level: str | MeshLevel, airfoil: str) -> str | None:
    """The mesh level of ``source`` (a written case) where a case of ``level`` and ``airfoil``
    starting from it maps its solution (another level of the same domain), ``None`` where it
    copies it (the same level).  Refused (:class:`CaseError` naming the case, what differs
    and the fix) where the source is of another airfoil or of another domain
    (:data:`DOMAIN_KEYS`: no map covers the case's mesh)."""
    source, level = Path(source), mesh_level(level)
    if not (source / MANIFEST).is_file():
        raise CaseError(
            f"{source}: no {MANIFEST}, not a case written by cfd_cases: its mesh level is not "
            "known; fix: start from a case that `python -m cfd_cases` ran"
        )
    theirs = json.loads((source / MANIFEST).read_text())
    other = MeshLevel(**theirs["mesh"])  # a manifest's level, its defaults filled
    if other == level:
        return None
    differs = [k for k in DOMAIN_KEYS if getattr(other, k) != getattr(level, k)]
    if differs or theirs["flow"]["airfoil"] != airfoil:
        what = ", ".join(f"{k} {getattr(other, k)} against {getattr(level, k)}" for k in differs)
        what = f"another domain ({what})" if differs else f"of {theirs['flow']['airfoil']}"
        raise CaseError(
            f"{source}: a {level.name}-level case of {airfoil} cannot start from this "
            f"{other.name}-level case, {what}; fix: start from a case on the {level.name} "
            "level or on a level of the same domain"
        )
    return other.name
