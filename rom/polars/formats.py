"""The polar file formats: the project's CSV (``alpha_deg,cl,cd[,cm][,cl_std]``, ``cl_std`` each
point's standard uncertainty of C_L for a weighted fit, ``#`` comment lines, optional
``# key: value`` metadata lines), XFOIL polar save files (``PACC``), and OpenFAST/AeroDyn airfoil
tables (``NumAlf`` followed by α, C_l, C_d[, C_m] rows).  Each reader ends in the checks every
polar passes (:func:`rom.polars.polar.finalize`); every problem with a file stops with a
:class:`~rom.polars.polar.PolarError` that names the file, the row/column or value, and the fix.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..files import write_atomic
from .polar import MIN_POINTS, Polar, PolarError, finalize

__all__ = ["read_polar", "read_csv", "read_xfoil", "read_aerodyn", "write_csv"]


def _read_text(path: Path) -> str:
    if path.is_dir():
        raise PolarError(
            f"{path}: is a directory; give the path of a polar file in it (CSV, XFOIL .pol, "
            "AeroDyn .dat)"
        )
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise PolarError(
            f"{path}: no such file; give the path of a polar (CSV, XFOIL .pol, AeroDyn .dat)"
        ) from None
    except OSError as err:
        raise PolarError(
            f"{path}: cannot be read ({err.strerror}); check its permissions"
        ) from None
    if raw.startswith(b"\xef\xbb\xbf"):  # a UTF-8 byte-order mark (spreadsheet exports)
        raw = raw[3:]
    if not raw.strip():
        raise PolarError(
            f"{path}: the file is empty; it needs a header and at least {MIN_POINTS} rows"
        )
    if b"\x00" in raw[:4096]:
        raise PolarError(
            f"{path}: this is a binary file, not a text polar; export the polar as CSV"
        )
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        try:
            return raw.decode("latin-1")
        except UnicodeDecodeError:  # pragma: no cover - latin-1 decodes everything
            raise PolarError(f"{path}: not a text file") from None


def _meta_from_name(path: Path) -> dict[str, object]:
    meta: dict[str, object] = {}
    m = re.search(r"(naca\d{4,5})", path.stem, re.IGNORECASE)
    if m:
        meta["airfoil"] = m.group(1).upper().replace("NACA", "NACA ")
    m = re.search(r"re(\d+(?:\.\d+)?(?:e\d+)?)", path.stem, re.IGNORECASE)
    if m:
        meta["reynolds"] = float(m.group(1))
    return meta


def read_csv(path: str | Path) -> Polar:
    """The project's CSV: header ``alpha_deg,cl,cd[,cm]`` (or ``alpha_rad``); ``#`` comments."""
    path = Path(path)
    text = _read_text(path)
    meta = _meta_from_name(path)
    rows: list[tuple[int, list[str]]] = []
    header: list[str] | None = None
    for lineno, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            miss = re.match(r"#\s*not converged \(deg\):\s*(.+)", s)
            if miss:
                meta["missing_deg"] = tuple(float(x) for x in miss.group(1).split(","))
                continue
            note = re.match(r"#\s*note:\s*(.+)", s)
            if note:
                meta.setdefault("notes", []).append(note.group(1).strip())
                continue
            m = re.match(r"#\s*(airfoil|reynolds|re|mach|source)\s*[:=]\s*(.+)", s, re.IGNORECASE)
            if m:
                key = {"re": "reynolds"}.get(m.group(1).lower(), m.group(1).lower())
                val = m.group(2).strip()
                if key in ("reynolds", "mach"):
                    try:
                        meta[key] = float(val)
                    except ValueError:
                        raise PolarError(
                            f"{path}: line {lineno}: {key} {val!r} is not a number; write it as "
                            "one (e.g. 5e5) or delete the line"
                        ) from None
                else:
                    meta[key] = val
            continue
        cells = [c.strip() for c in s.split(",")]
        if header is None:
            header = [c.lower() for c in cells]
            continue
        rows.append((lineno, cells))
    if header is None:
        raise PolarError(
            f"{path}: no header line; the first data line must be alpha_deg,cl,cd[,cm]"
        )
    unit = "deg" if "alpha_deg" in header else "rad" if "alpha_rad" in header else None
    missing = [c for c in ("cl", "cd") if c not in header]
    if unit is None or missing:
        need = (["alpha_deg"] if unit is None else []) + missing
        raise PolarError(
            f"{path}: column(s) {', '.join(need)} missing (found: {', '.join(header)}); the "
            "header must read alpha_deg,cl,cd[,cm] (angle in degrees; alpha_rad for radians)"
        )
    idx = {c: header.index(c) for c in header}
    a_col = "alpha_deg" if unit == "deg" else "alpha_rad"
    wanted = [a_col, "cl", "cd"] + [c for c in ("cm", "cl_std") if c in idx]
    data = {c: [] for c in wanted}
    for lineno, cells in rows:
        if len(cells) != len(header):
            raise PolarError(
                f"{path}: line {lineno} has {len(cells)} cells, the header has {len(header)}; "
                "fix the row"
            )
        for c in wanted:
            try:
                data[c].append(float(cells[idx[c]]))
            except ValueError:
                raise PolarError(
                    f"{path}: line {lineno}, column {c}: {cells[idx[c]]!r} is not a number; fix "
                    "the cell"
                ) from None
    alpha = np.array(data[a_col])
    alpha_deg = alpha if unit == "deg" else np.degrees(alpha)
    return finalize(
        path,
        alpha_deg,
        data["cl"],
        data["cd"],
        data.get("cm"),
        cl_std=data.get("cl_std"),
        angle_column=a_col,
        **meta,
    )


def read_xfoil(path: str | Path, min_points: int = MIN_POINTS) -> Polar:
    """An XFOIL polar save file (``PACC``): header, then ``alpha CL CD CDp CM …`` rows."""
    path = Path(path)
    text = _read_text(path)
    meta: dict[str, object] = {}
    m = re.search(r"Calculated polar for:\s*(.+)", text)
    if m:
        meta["airfoil"] = m.group(1).strip()
    m = re.search(r"Re\s*=\s*([\d.]+)\s*e\s*([+-]?\d+)", text)
    if m:
        meta["reynolds"] = float(m.group(1)) * 10 ** int(m.group(2))
    m = re.search(r"Mach\s*=\s*([\d.]+)", text)
    if m:
        meta["mach"] = float(m.group(1))
    lines = text.splitlines()
    try:
        head = next(i for i, ln in enumerate(lines) if re.match(r"\s*alpha\s+CL\s+CD", ln))
    except StopIteration:
        raise PolarError(
            f"{path}: no 'alpha CL CD' header; is this an XFOIL polar save file?"
        ) from None
    names = lines[head].split()
    rows = []
    for lineno, ln in enumerate(lines[head + 1 :], start=head + 2):
        if not ln.strip() or set(ln.strip()) <= {"-", " "}:
            continue
        try:
            rows.append([float(v) for v in ln.split()])
        except ValueError:
            raise PolarError(f"{path}: line {lineno} is not numeric: {ln.strip()!r}") from None
    if not rows:
        raise PolarError(f"{path}: the XFOIL polar has no converged points")
    arr = np.array(rows)
    col = {n: i for i, n in enumerate(names)}
    return finalize(
        path,
        arr[:, col["alpha"]],
        arr[:, col["CL"]],
        arr[:, col["CD"]],
        arr[:, col["CM"]] if "CM" in col else None,
        min_points=min_points,
        **meta,
    )


def read_aerodyn(path: str | Path) -> Polar:
    """An OpenFAST/AeroDyn airfoil file: the first table after ``NumAlf`` (α in degrees)."""
    path = Path(path)
    text = _read_text(path)
    lines = text.splitlines()
    meta: dict[str, object] = _meta_from_name(path)
    n = None
    start = None
    for i, ln in enumerate(lines):
        parts = ln.split()
        if len(parts) >= 2 and parts[1] == "Re" and "reynolds" not in meta:
            try:
                meta["reynolds"] = float(parts[0]) * 1e6  # AeroDyn gives Re in millions
            except ValueError:
                pass
        if len(parts) >= 2 and parts[1] == "NumAlf":
            try:
                n = int(float(parts[0]))
            except ValueError:
                raise PolarError(
                    f"{path}: line {i + 1}: NumAlf {parts[0]!r} is not an integer"
                ) from None
            start = i + 1
            break
    if n is None:
        raise PolarError(f"{path}: no NumAlf line; is this an AeroDyn airfoil table?")
    tables = _aerodyn_tables(lines)
    if tables > 1:  # several Reynolds numbers or control settings: which one is not ours to guess
        raise PolarError(
            f"{path}: {tables} tables (NumTabs {tables}); the workflow reads one polar per "
            "file: save the table of your Reynolds number alone (NumTabs 1)"
        )
    rows = []
    for j, ln in enumerate(lines[start:], start=start + 1):
        s = ln.strip()
        if not s or s.startswith("!"):
            continue
        try:
            rows.append([float(v) for v in s.split()[:4]])
        except ValueError:
            raise PolarError(f"{path}: line {j}: {s!r} is not a numeric table row") from None
        if len(rows) == n:
            break
    if len(rows) < n:
        raise PolarError(f"{path}: NumAlf says {n} rows but the table has {len(rows)}")
    arr = np.array(rows)
    return finalize(
        path, arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3] if arr.shape[1] > 3 else None, **meta
    )


def _aerodyn_tables(lines: list[str]) -> int:
    """The number of tables an AeroDyn file holds: its ``NumTabs`` value, or its NumAlf lines."""
    for ln in lines:
        parts = ln.split()
        if len(parts) >= 2 and parts[1] == "NumTabs":
            try:
                return int(float(parts[0]))
            except ValueError:
                break
    return sum(1 for ln in lines if len(ln.split()) >= 2 and ln.split()[1] == "NumAlf")


def write_csv(polar: Polar, path: str | Path) -> Path:
    """Write a polar in the project's CSV format, metadata as ``# key: value`` lines (atomic)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    head = [f"# airfoil: {polar.airfoil}"] if polar.airfoil else []
    if polar.reynolds is not None:  # an unknown Reynolds number is left out, not written "None"
        head.append(f"# reynolds: {polar.reynolds}")
    head.append(f"# source: {polar.source}")
    if polar.mach is not None:
        head.append(f"# mach: {polar.mach}")
    head += [f"# note: {n}" for n in polar.notes]
    if polar.missing_deg:
        head.append(f"# not converged (deg): {', '.join(f'{x:g}' for x in polar.missing_deg)}")
    cols = ["alpha_deg", "cl", "cd"] + (["cm"] if polar.cm is not None else [])
    if polar.confidence is not None:
        cols.append("confidence")
    if polar.cl_std is not None:
        cols.append("cl_std")
    lines = [",".join(cols)]
    for i in range(polar.alpha_deg.size):
        row = [polar.alpha_deg[i], polar.cl[i], polar.cd[i]]
        if polar.cm is not None:
            row.append(polar.cm[i])
        if polar.confidence is not None:
            row.append(polar.confidence[i])
        if polar.cl_std is not None:
            row.append(polar.cl_std[i])
        lines.append(",".join(f"{v:.8g}" for v in row))
    return write_atomic(path, "\n".join(head + lines) + "\n")


def read_polar(path: str | Path, mirror: bool = False) -> Polar:
    """Read a polar of any supported format (by content and extension)."""
    path = Path(path)
    text = _read_text(path)
    if "NumAlf" in text:
        polar = read_aerodyn(path)
    elif "XFOIL" in text.upper() and re.search(r"alpha\s+CL\s+CD", text):
        polar = read_xfoil(path)
    else:
        polar = read_csv(path)
    return polar.mirrored() if mirror else polar
