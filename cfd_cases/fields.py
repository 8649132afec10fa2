"""Written fields of a plunging case as small, solver-free data: vorticity snapshots over the last
cycle on a uniform grid around the airfoil (the paper's Figs 11 and 13).

OpenFOAM computes the vorticity (``postProcess -func vorticity``) and the cell centres
(``writeCellCentres``); the cells are interpolated linearly onto a grid in the frame of the free
stream (x along U, the airfoil pitched up by α*), so the figures need neither OpenFOAM nor the case.
The motion is a rigid translation, so the airfoil-frame cell centres are those of time 0 and the
vorticity does not depend on the frame.
"""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import numpy as np

from .foam import foam_env, time_directories
from .geometry import naca4

__all__ = ["vorticity_snapshots", "FieldError"]


class FieldError(RuntimeError):
    """Fields that are missing or cannot be post-processed."""


def _post(case: Path, args: list[str]) -> None:
    env = {**foam_env(), "PWD": str(case.resolve())}
    log = case / "logs" / "postProcess.log"
    log.parent.mkdir(exist_ok=True)
    with open(log, "a") as f:
        f.write(f"\n# postProcess {' '.join(args)}\n")
        f.flush()
        rc = subprocess.run(
            ["postProcess", *args], cwd=case, stdout=f, stderr=subprocess.STDOUT, env=env
        ).returncode
    if rc != 0:
        raise FieldError(f"{case}: postProcess {' '.join(args)} failed (exit {rc}); see {log}")


def vorticity_snapshots(
    case: Path | str,
    period: float,
    alpha_deg: float,
    airfoil: str = "NACA 0012",
    window: tuple[tuple[float, float], tuple[float, float]] = ((-0.4, 2.1), (-0.6, 0.6)),
    shape: tuple[int, int] = (80, 170),
) -> dict[str, np.ndarray]:
    """Vorticity ω_z (c = U = 1) at the written times of the last complete cycle.

    Returns arrays ``x`` (nx), ``y`` (ny), ``t_over_T`` (n), ``omega`` (n, ny, nx; NaN inside the
    airfoil, float16) and the airfoil ``outline`` (m, 2), all in the free-stream frame with the
    quarter chord at the origin.
    """
    from foamlib import FoamFile
    from matplotlib.path import Path as Polygon
    from scipy.interpolate import LinearNDInterpolator
    from scipy.spatial import Delaunay

    case = Path(case)
    times = time_directories(case)
    t_end = times[-1][0] if times else 0.0
    ncyc = math.floor(t_end / period + 1e-9)
    last = ((ncyc - 1) * period + 1e-9, ncyc * period + 1e-9)
    chosen = [(t, p) for t, p in times if last[0] < t <= last[1] and t > 0]
    if ncyc < 1 or len(chosen) < 2:
        raise FieldError(
            f"{case}: fewer than 2 written times in its last cycle (latest t = {t_end:g}); "
            "run the case to its end first"
        )
    if not (case / "0" / "C").exists():
        _post(case, ["-func", "writeCellCentres", "-time", "0"])
    _post(case, ["-func", "vorticity", "-time", f"{chosen[0][1].name}:{chosen[-1][1].name}"])
    centres = np.asarray(FoamFile(case / "0" / "C")["internalField"])[:, :2]
    a = math.radians(alpha_deg)
    # into the free-stream frame: rotate by −α about the quarter chord
    rot = np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
    pts = (centres - [0.25, 0.0]) @ rot.T
    x = np.linspace(*window[0], shape[1])
    y = np.linspace(*window[1], shape[0])
    X, Y = np.meshgrid(x, y)
    margin = 1.0  # chords of cells kept around the window, so its corners lie inside the hull
    near = (
        (pts[:, 0] > window[0][0] - margin)
        & (pts[:, 0] < window[0][1] + margin)
        & (np.abs(pts[:, 1]) < max(map(abs, window[1])) + margin)
    )
    tri = Delaunay(pts[near])
    upper, lower = naca4(airfoil, 200)
    outline = (np.vstack([upper[::-1], lower[1:]]) - [0.25, 0.0]) @ rot.T
    inside = Polygon(outline).contains_points(np.column_stack([X.ravel(), Y.ravel()]))
    frames = []
    for _, p in chosen:
        f = p / "vorticity"
        if not f.exists():
            raise FieldError(f"{case}: {f} was not written; see {case / 'logs/postProcess.log'}")
        wz = np.asarray(FoamFile(f)["internalField"])[:, 2]
        grid = LinearNDInterpolator(tri, wz[near])(X, Y).ravel()
        grid[inside] = np.nan
        frames.append(grid.reshape(X.shape))
    t = np.array([t for t, _ in chosen])
    return {
        "x": x,
        "y": y,
        "t_over_T": (t - (ncyc - 1) * period) / period,
        "omega": np.asarray(frames, dtype=np.float16),
        "outline": outline,
        "alpha_star_deg": np.array(alpha_deg),
    }
