"""Writing OpenFOAM dictionaries (through foamlib) and the environment to run the tools."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from foamlib import FoamCase, FoamFieldFile, FoamFile

__all__ = ["DimensionSet", "digits", "words", "write_foam_file", "foam_env", "time_directories"]

DimensionSet = FoamFile.DimensionSet


def digits(x: float, fmt: str) -> float | int:
    """``x`` to the digits the case files have always been written with (``fmt``, e.g.
    ``.10g``), so that a rerun writes the same case; integral values as integers."""
    v = float(format(x, fmt))
    return int(v) if v.is_integer() else v


def words(text: str):
    """A multi-word entry (``Gauss linear limited corrected 0.5``) as foamlib's tuple of tokens,
    numbers as numbers (one word: that word)."""

    def token(w: str):
        try:
            return int(w)
        except ValueError:
            try:
                return float(w)
            except ValueError:
                return w

    tokens = tuple(token(w) for w in text.split())
    return tokens[0] if len(tokens) == 1 else tokens


def _key(key: str) -> str:
    # regular-expression keys ("(U|k|omega)", ".*") must be quoted; div(phi,U) must not
    if not key.startswith('"') and ("|" in key or "*" in key or key.startswith("(")):
        return f'"{key}"'
    return key


def _quoted(entries: Mapping[str, object]) -> dict[str, object]:
    return {_key(k): _quoted(v) if isinstance(v, Mapping) else v for k, v in entries.items()}


def write_foam_file(
    path: Path, entries: Mapping[str, object], cls: str = "dictionary", location: str = ""
) -> Path:
    """Write a dictionary file with its ``FoamFile`` header (without one OpenFOAM may silently
    ignore the file, as it does a headerless ``dynamicMeshDict``), through foamlib's mapping
    API: a field file (``cls`` ``vol…Field``) as a :class:`foamlib.FoamFieldFile`, so that its
    values are written as ``uniform …``.  The file is written anew, not edited."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.unlink(missing_ok=True)
    header = {"version": 2.0, "format": "ascii", "class": cls, "object": path.name}
    if location:
        header["location"] = f'"{location}"'
    kind = FoamFieldFile if cls.endswith("Field") else FoamFile
    with kind(path) as f:
        f["FoamFile"] = header
        for key, value in _quoted(entries).items():
            f[key] = value
    return path


def foam_env() -> dict[str, str]:
    """Environment for Debian's OpenFOAM: WM_PROJECT_DIR must point at the install, and Open MPI
    refuses root without the two ALLOW variables."""
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def time_directories(case: Path | str) -> list[tuple[float, Path]]:
    """The time directories of a case (``0``, ``5.5``, ``1e-05`` …) with their times, sorted,
    as foamlib's :class:`foamlib.FoamCase` finds them."""
    return [(t.time, t.path) for t in FoamCase(case)]
