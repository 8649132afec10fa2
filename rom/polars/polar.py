"""Static airfoil polars: the :class:`Polar` record and readers with clear errors.

Formats: the project's CSV (``alpha_deg,cl,cd[,cm][,cl_std]``, ``cl_std`` each point's standard
uncertainty of C_L for a weighted fit, ``#`` comment lines, optional
``# key: value`` metadata lines), XFOIL polar save files (``PACC``), and OpenFAST/AeroDyn airfoil
tables (``NumAlf`` followed by α, C_l, C_d[, C_m] rows).  Every problem with a file stops with a
:class:`PolarError` that names the file, the row/column or value, and the fix; nothing partial is
returned.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..files import write_atomic

__all__ = [
    "Polar",
    "PolarError",
    "read_polar",
    "read_csv",
    "read_xfoil",
    "read_aerodyn",
    "MIN_POINTS",
]

MIN_POINTS = 8  # a smoothing cubic spline with a meaningful curvature needs this many angles


class PolarError(ValueError):
    """A polar that cannot be used, with what is wrong and how to fix it."""


@dataclass(frozen=True)
class Polar:
    """A static polar: angle of attack (degrees), C_L, C_D, optional C_m, and provenance.

    ``confidence`` (NeuralFoil's analysis confidence) and ``converged`` (XFOIL, per requested
    angle) are kept when the source provides them.
    """

    alpha_deg: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray | None = None
    airfoil: str = ""
    reynolds: float | None = None
    mach: float | None = None
    source: str = ""
    confidence: np.ndarray | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)
    missing_deg: tuple[float, ...] = ()  # requested angles a solver did not converge at
    cl_std: np.ndarray | None = None  # each point's standard uncertainty of C_L, if known

    @property
    def alpha(self) -> np.ndarray:
        """Angle of attack in radians."""
        return np.radians(self.alpha_deg)

    @property
    def alpha_range_deg(self) -> tuple[float, float]:
        return float(self.alpha_deg[0]), float(self.alpha_deg[-1])

    def mirrored(self) -> Polar:
        """Extend a symmetric airfoil's polar by symmetry, C_L(−α) = −C_L(α), C_D(−α) = C_D(α),
        to the angles it lacks: the positive side's mirror image below its lowest angle and the
        negative side's above its highest (a sweep from −4° to 26° gains −26°…−5°; measured
        rows are kept as they are)."""
        a = self.alpha_deg
        if a[0] > 1e-9 or a[-1] < -1e-9:
            raise PolarError(
                f"{self.source}: mirroring needs data at α = 0 deg or on both sides of it "
                f"(the angles span {a[0]:g}..{a[-1]:g} deg); add α = 0 or set mirror: false"
            )
        below = a > -a[0] + 1e-9  # positive angles whose mirror image lies below the data
        above = a < -a[-1] - 1e-9  # negative angles whose mirror image lies above it

        def extend(v, sign):
            if v is None:
                return None
            return np.concatenate([sign * v[below][::-1], v, sign * v[above][::-1]])

        if not below.any() and not above.any():
            return self
        return replace(
            self,
            alpha_deg=extend(a, -1),
            cl=extend(self.cl, -1),
            cd=extend(self.cd, 1),
            cm=extend(self.cm, -1),
            confidence=extend(self.confidence, 1),
            cl_std=extend(self.cl_std, 1),
            notes=(*self.notes, "mirrored to the angles it lacks (symmetric airfoil)"),
        )

    def window(self, lo_deg: float, hi_deg: float) -> Polar:
        """The rows with lo ≤ α ≤ hi (degrees)."""
        m = (self.alpha_deg >= lo_deg) & (self.alpha_deg <= hi_deg)
        pick = lambda v: None if v is None else v[m]  # noqa: E731
        return replace(
            self,
            alpha_deg=self.alpha_deg[m],
            cl=self.cl[m],
            cd=self.cd[m],
            cm=pick(self.cm),
            confidence=pick(self.confidence),
            cl_std=pick(self.cl_std),
        )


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


# the lift slope near zero lift that thin-airfoil theory gives is 2π per radian; a polar whose
# slope there is beyond this factor of it either way has its angles in the other unit (the
# factor is 180/π ≈ 57 then; measured airfoils lie within 0.6–1.2 of 2π)
LIFT_SLOPE_FACTOR = 3.0


def zero_lift_slope(alpha_deg: np.ndarray, cl: np.ndarray) -> float | None:
    """The lift slope dC_L/dα (per radian) near zero lift: a least-squares line through the run
    of consecutive points with |C_L| < 0.5 around the zero-lift crossing of positive slope
    nearest α = 0 (at least the two points bracketing it).  ``None`` when C_L does not cross
    zero with a positive slope (a polar of only positive lift, say)."""
    a, c = np.asarray(alpha_deg, float), np.asarray(cl, float)
    up = np.flatnonzero((c[:-1] <= 0) & (c[1:] > 0) | (c[:-1] < 0) & (c[1:] >= 0))
    if up.size == 0:
        return None
    i = int(up[np.argmin(np.abs(a[up]))])
    lo, hi = i, i + 1
    while lo > 0 and abs(c[lo - 1]) < 0.5:
        lo -= 1
    while hi < a.size - 1 and abs(c[hi + 1]) < 0.5:
        hi += 1
    run = slice(lo, hi + 1)
    slope_per_deg = np.polyfit(a[run], c[run], 1)[0]
    return float(np.degrees(1.0) * slope_per_deg)


def _check_angles(path: Path, alpha_deg: np.ndarray, cl: np.ndarray, column: str) -> None:
    """Catch radians in a degree column (and the reverse) by the lift slope near zero lift
    against 2π per radian (every format), and by the range where no zero lift is crossed."""
    if column == "alpha_rad" and np.abs(alpha_deg).max() > 180 + 1e-6:
        raise PolarError(
            f"{path}: column alpha_rad looks like degrees (|α| up to "
            f"{np.radians(np.abs(alpha_deg).max()):g}, beyond π); name the column alpha_deg"
        )
    slope = zero_lift_slope(alpha_deg, cl)
    if slope is not None:
        ratio = slope / (2 * np.pi)
        if ratio > LIFT_SLOPE_FACTOR:
            raise PolarError(
                f"{path}: the angles in {column} look like radians: the lift slope near zero "
                f"lift is {slope:.3g} per radian taking them as degrees, {ratio:.3g}× the 2π of "
                "thin-airfoil theory (an airfoil's lies within 3× either way); convert the "
                "angles to degrees"
                + (" or name the column alpha_rad" if column == "alpha_deg" else "")
                + " (or, if the angles are degrees, C_L is not a coefficient: scale it)"
            )
        if ratio < 1 / LIFT_SLOPE_FACTOR:
            raise PolarError(
                f"{path}: the angles in {column} look like degrees: the lift slope near zero "
                f"lift is {slope:.3g} per radian taking them as radians, {ratio:.3g}× the 2π of "
                "thin-airfoil theory (an airfoil's lies within 3× either way); "
                + (
                    "name the column alpha_deg"
                    if column == "alpha_rad"
                    else "check the angles' unit"
                )
            )
    elif column != "alpha_rad" and alpha_deg.size >= MIN_POINTS and np.abs(alpha_deg).max() < 1.6:
        raise PolarError(
            f"{path}: all angles lie within ±1.6 in a degree column; if they are radians, "
            "convert them to degrees or name the column alpha_rad"
        )


def _finalize(
    path: Path,
    alpha_deg,
    cl,
    cd,
    cm=None,
    min_points: int = MIN_POINTS,
    cl_std=None,
    angle_column: str = "alpha (degrees)",
    **meta,
) -> Polar:
    alpha_deg = np.asarray(alpha_deg, dtype=float)
    cols = {"alpha": alpha_deg, "cl": np.asarray(cl, float), "cd": np.asarray(cd, float)}
    if cm is not None:
        cols["cm"] = np.asarray(cm, float)
    if cl_std is not None:
        cols["cl_std"] = np.asarray(cl_std, float)
        bad = ~(cols["cl_std"] > 0)
        if bad.any():
            i = int(np.argmax(bad))
            raise PolarError(
                f"{path}: cl_std is {cols['cl_std'][i]} at data row {i + 1}; a point's "
                "uncertainty must be > 0 (fill it, or drop the cl_std column)"
            )
    for name, v in cols.items():
        bad = ~np.isfinite(v)
        if bad.any():
            i = int(np.argmax(bad))
            raise PolarError(
                f"{path}: {name} is {v[i]} at data row {i + 1}; remove or fill the row"
            )
    if alpha_deg.size < min_points:
        raise PolarError(
            f"{path}: {alpha_deg.size} angles; the smoothing spline needs at least {min_points}"
        )
    notes: list[str] = list(meta.pop("notes", ()))
    order = np.argsort(alpha_deg, kind="stable")
    if np.any(np.diff(alpha_deg) < 0):
        warnings.warn(f"{path}: angles were not sorted; sorted them", stacklevel=3)
        notes.append("rows sorted by angle")
        cols = {k: v[order] for k, v in cols.items()}
        alpha_deg = cols["alpha"]
    dup = np.isclose(np.diff(alpha_deg), 0.0)
    if dup.any():
        keep = np.ones(alpha_deg.size, bool)
        for i in np.flatnonzero(dup):
            same = all(np.isclose(cols[k][i], cols[k][i + 1]) for k in cols)
            if not same:
                raise PolarError(
                    f"{path}: angle {alpha_deg[i]:g} deg appears twice with different values "
                    f"(cl {cols['cl'][i]:g} vs {cols['cl'][i + 1]:g}); keep one row per angle"
                )
            keep[i + 1] = False
        warnings.warn(f"{path}: dropped {int((~keep).sum())} repeated identical rows", stacklevel=3)
        notes.append("repeated identical rows dropped")
        cols = {k: v[keep] for k, v in cols.items()}
        alpha_deg = cols["alpha"]
    negative = cols["cd"] < 0
    if negative.any():
        i = int(np.argmax(negative))
        raise PolarError(
            f"{path}: cd = {cols['cd'][i]:g} at α = {alpha_deg[i]:g} deg is negative; a static "
            "polar's drag (pressure and friction) is positive, and k_S (5.17) and the thrust "
            "parameter χ_T take it as it is: fix the row (or drop it)"
        )
    _check_angles(path, alpha_deg, cols["cl"], angle_column)
    origin = meta.pop("source", None)  # a '# source:' line names where the data came from
    if origin:
        notes.append(f"read from {path}")
    return Polar(
        alpha_deg,
        cols["cl"],
        cols["cd"],
        cols.get("cm"),
        cl_std=cols.get("cl_std"),
        source=str(origin or path),
        notes=tuple(notes),
        **meta,
    )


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
    return _finalize(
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
    return _finalize(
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
    return _finalize(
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
