"""Where a polar set's static polar comes from: a file, XFOIL (Debian ``xfoil``) or NeuralFoil
(PyPI).  The URANS campaign's polars, from its summaries, are :mod:`rom.polars.urans`'s.

XFOIL is run under a virtual X display (``xvfb-run -a xfoil``: the Debian build needs a display,
and turning plotting off crashes it) with a subprocess timeout; angles it does not converge at
are recorded in the polar's notes and ``missing_deg``, never silently dropped.  NeuralFoil keeps
its ``analysis_confidence`` per angle.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from .formats import read_polar, read_xfoil
from .polar import MIN_POINTS, Polar, PolarError

__all__ = [
    "parse_naca",
    "xfoil_polar",
    "neuralfoil_polar",
    "make_polar",
    "SourceError",
]


class SourceError(PolarError):
    """A polar source that could not produce a usable polar."""


def parse_naca(designation: str) -> str:
    """Normalise a NACA 4- or 5-digit designation (``"NACA 0012"``, ``"naca0012"`` → ``"0012"``)."""
    m = re.fullmatch(r"\s*(?:naca)?\s*(\d{4}|\d{5})\s*", designation, re.IGNORECASE)
    if not m:
        raise SourceError(
            f"airfoil {designation!r} is not a NACA 4- or 5-digit designation (e.g. 'NACA 0012')"
        )
    digits = m.group(1)
    if len(digits) == 4 and int(digits[2:]) == 0:
        raise SourceError(f"airfoil NACA {digits} has zero thickness; give a thickness digit pair")
    return digits


def _check_conditions(reynolds: float, mach: float, n_crit: float, alpha_deg) -> np.ndarray:
    if not np.isfinite(reynolds) or reynolds <= 0:
        raise SourceError(f"Reynolds number {reynolds} must be a positive number")
    if not 0 <= mach < 0.7:
        raise SourceError(f"Mach number {mach} must lie in [0, 0.7) for these tools")
    if not 0 < n_crit < 20:
        raise SourceError(f"n_crit {n_crit} must lie in (0, 20)")
    a = np.asarray(alpha_deg, dtype=float)
    if a.ndim != 1 or a.size < MIN_POINTS or np.any(np.diff(a) <= 0):
        raise SourceError(f"the α grid needs at least {MIN_POINTS} increasing angles, got {a}")
    return a


def xfoil_polar(
    airfoil: str,
    reynolds: float,
    alpha_deg,
    mach: float = 0.0,
    n_crit: float = 9.0,
    iterations: int = 200,
    timeout: float = 300.0,
    log: str | Path | None = None,
) -> Polar:
    """Run XFOIL for a NACA airfoil and return its polar.

    Angles are run upward from the smallest (XFOIL converges better marching in α); each that
    does not converge is listed in ``missing_deg`` and the notes.  Fewer than
    :data:`rom.polars.MIN_POINTS` converged angles is an error.
    """
    digits = parse_naca(airfoil)
    a = _check_conditions(reynolds, mach, n_crit, alpha_deg)
    exe = shutil.which("xfoil")
    runner = shutil.which("xvfb-run")
    if exe is None or runner is None:
        raise SourceError(
            "XFOIL needs Debian's 'xfoil' and 'xvfb' packages: apt-get install xfoil xvfb"
        )
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        pol = tmp / "polar.txt"
        cmds = [
            f"NACA {digits}",
            "PANE",
            "OPER",
            f"VISC {reynolds:.6g}",
            f"MACH {mach:.4g}",
            "VPAR",
            f"N {n_crit:g}",
            "",
            f"ITER {iterations}",
            "PACC",
            pol.name,
            "",
        ]
        cmds += [f"ALFA {x:.4f}" for x in a]
        cmds += ["PACC", "", "QUIT"]
        try:
            proc = subprocess.run(
                [runner, "-a", exe],
                input="\n".join(cmds) + "\n",
                capture_output=True,
                text=True,
                cwd=tmp,
                timeout=timeout,
            )
        except subprocess.TimeoutExpired:
            raise SourceError(
                f"XFOIL (NACA {digits}, Re {reynolds:g}) ran past {timeout:g} s; raise the "
                "timeout or reduce the α grid"
            ) from None
        if log is not None:
            Path(log).parent.mkdir(parents=True, exist_ok=True)
            Path(log).write_text(proc.stdout)
        if not pol.exists():
            raise SourceError(f"XFOIL wrote no polar (exit {proc.returncode}); see its log")
        try:
            polar = read_xfoil(pol, min_points=0)
        except PolarError:  # no converged angle at all
            polar = Polar(np.array([]), np.array([]), np.array([]))
    got = polar.alpha_deg
    missing = tuple(float(x) for x in a if not np.any(np.isclose(got, x, atol=1e-3)))
    if got.size < MIN_POINTS:
        raise SourceError(
            f"XFOIL converged at only {got.size} of {a.size} angles for NACA {digits}, "
            f"Re {reynolds:g}; try more iterations, a finer α step or another n_crit"
        )
    return replace(
        polar,
        airfoil=f"NACA {digits}",
        reynolds=reynolds,
        mach=mach,
        source=f"xfoil (NACA {digits}, Re {reynolds:g}, Mach {mach:g}, n_crit {n_crit:g})",
        missing_deg=missing,
        notes=(*polar.notes, f"XFOIL did not converge at {len(missing)} angle(s): {list(missing)}")
        if missing
        else polar.notes,
    )


def neuralfoil_polar(
    airfoil: str,
    reynolds: float,
    alpha_deg,
    mach: float = 0.0,
    n_crit: float = 9.0,
    model_size: str = "xlarge",
) -> Polar:
    """NeuralFoil's polar of a NACA airfoil, with ``analysis_confidence`` kept per angle.

    NeuralFoil is incompressible; a Mach number above 0 is refused rather than ignored.
    """
    digits = parse_naca(airfoil)
    a = _check_conditions(reynolds, mach, n_crit, alpha_deg)
    if mach > 0:
        raise SourceError("NeuralFoil is incompressible: use mach 0 (or XFOIL for Mach > 0)")
    try:
        import aerosandbox as asb
        import neuralfoil as nf
    except ImportError:
        raise SourceError("NeuralFoil is not installed: pip install neuralfoil") from None
    aero = nf.get_aero_from_airfoil(
        asb.Airfoil(f"naca{digits}"), alpha=a, Re=reynolds, n_crit=n_crit, model_size=model_size
    )
    conf = np.asarray(aero["analysis_confidence"], float)
    return Polar(
        a.copy(),
        np.asarray(aero["CL"], float),
        np.asarray(aero["CD"], float),
        np.asarray(aero["CM"], float),
        airfoil=f"NACA {digits}",
        reynolds=reynolds,
        mach=0.0,
        source=f"neuralfoil {getattr(nf, '__version__', '')} ({model_size}; NACA {digits}, "
        f"Re {reynolds:g}, n_crit {n_crit:g})",
        confidence=conf,
        notes=(f"analysis_confidence min {conf.min():.2f} at {a[np.argmin(conf)]:g} deg",),
    )


def make_polar(spec: dict, base: Path | str = ".", log: Path | None = None) -> Polar:
    """The static polar of a polar set (its config block): read a file, or run XFOIL /
    NeuralFoil over the set's ``alpha_deg`` grid."""
    source = spec["source"]
    if source == "file":
        polar = read_polar(Path(base) / spec["path"])
    else:
        start, stop, step = spec["alpha_deg"]
        grid = np.arange(start, stop + 1e-9, step)
        if source == "xfoil":
            polar = xfoil_polar(
                spec["airfoil"], spec["reynolds"], grid, spec["mach"], spec["n_crit"], log=log
            )
        elif source == "neuralfoil":
            polar = neuralfoil_polar(
                spec["airfoil"], spec["reynolds"], grid, spec["mach"], spec["n_crit"]
            )
        else:  # pragma: no cover - the schema restricts the sources
            raise PolarError(f"unknown polar source {source!r}")
    # the set's airfoil and Reynolds number are the user's word; a file that says otherwise (in
    # its `# key: value` lines or its name) is noted, not obeyed
    notes = list(polar.notes)
    for key, said in (("airfoil", polar.airfoil), ("reynolds", polar.reynolds)):
        if said and str(said) != str(spec[key]) and not _same_number(said, spec[key]):
            notes.append(f"the file gives {key} {said}; the polar set's {spec[key]} is used")
    return replace(
        polar, airfoil=spec["airfoil"], reynolds=float(spec["reynolds"]), notes=tuple(notes)
    )


def _same_number(a, b) -> bool:
    try:
        return float(a) == float(b)
    except (TypeError, ValueError):
        return False
