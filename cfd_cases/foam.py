"""Writing OpenFOAM dictionaries (a small serializer) and the environment to run the tools."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

__all__ = ["Raw", "format_entries", "write_foam_file", "foam_env", "time_directories"]


class Raw(str):
    """Text written verbatim (e.g. ``uniform (1 0 0)`` or a ``#include``)."""


def _value(v: object, indent: int) -> str:
    pad = "    " * indent
    if isinstance(v, Raw):
        return str(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, str):
        return v
    if isinstance(v, Mapping):
        inner = format_entries(v, indent + 1)
        return "\n" + pad + "{\n" + inner + pad + "}"
    if isinstance(v, Sequence):
        return "(" + " ".join(_value(x, indent) for x in v) + ")"
    raise TypeError(f"cannot write {type(v).__name__} to an OpenFOAM dictionary")


def _key(key: str) -> str:
    # regular-expression keys ("(U|k|omega)", ".*") must be quoted; div(phi,U) must not
    if not key.startswith('"') and ("|" in key or "*" in key or key.startswith("(")):
        return f'"{key}"'
    return key


def format_entries(entries: Mapping[str, object], indent: int = 0) -> str:
    pad = "    " * indent
    out = []
    for key, v in entries.items():
        key = _key(key)
        text = _value(v, indent)
        if isinstance(v, Mapping):
            out.append(f"{pad}{key}{text}\n")
        else:
            out.append(f"{pad}{key} {text};\n")
    return "".join(out)


def write_foam_file(
    path: Path, entries: Mapping[str, object], cls: str = "dictionary", location: str = ""
) -> Path:
    """Write a dictionary file with its ``FoamFile`` header (without one OpenFOAM may silently
    ignore the file, as it does a headerless ``dynamicMeshDict``)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    header = {"version": 2.0, "format": "ascii", "class": cls, "object": path.name}
    if location:
        header["location"] = f'"{location}"'
    text = "FoamFile" + _value(header, 0) + "\n\n" + format_entries(entries)
    path.write_text(text)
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
    """The time directories of a case (``0``, ``5.5``, ``1e-05`` …) with their times, sorted."""
    out = []
    for p in Path(case).iterdir():
        try:
            out.append((float(p.name), p))
        except ValueError:
            continue
    return sorted(out)
