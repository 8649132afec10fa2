"""Benchmark: what a URANS step costs on each mesh level, and what the fine level's 20° cases
would cost (real OpenFOAM).

Runs the same transient static case (α = 20°, 10 PIMPLE iterations, the campaign's solver
settings) for a few steps at a fixed small step on each level and prints the solver CPU per
step, per cell and step, and the fine level's projected cost: the medium level's committed
20° cases (their measured CPU) scaled by the measured cost per step and by the steps the
Courant limit takes on the finer leading edge (its spacing ``le_cell``, the cell where the
limit binds). Run it on an idle machine (another solver beside it doubles every figure).
Prints figures; not a test.

    python benchmarks/bench_mesh_levels.py [--steps 30] [--levels coarse medium fine]
"""

from __future__ import annotations

import argparse
import json
import re
import tempfile
import time
from pathlib import Path

from cfd_cases.directories import write_case
from cfd_cases.mesh import LEVELS, cell_count
from cfd_cases.run import openfoam_available, run_case
from cfd_cases.specs import Flow, StaticCase

ROOT = Path(__file__).resolve().parents[1]
MEDIUM_CASES = {  # the medium level's 20° cases, committed with their CPU
    "static 20° (URANS)": ROOT / "cfd_cases/reference/convergence/medium/static_a20.json",
    "plunge 20° (k 0.5, A_eff 5°)": ROOT / "cfd_cases/reference/medium/plunge/a20.json",
}
DT = 0.002  # small enough that no level meets the Courant limit from the uniform start
WARM_UP = 5  # steps left out: the first ones from the uniform start cost more


def cpu_per_step(case: Path) -> float:
    # the impulsive start from uniform flow has a force spike (C_L ~ 100 for a few steps) that
    # the divergence guard would stop: it is not what is measured here
    run_case(case, max_coefficient=1e9)
    log = (case / "logs" / "pimpleFoam.log").read_text()
    times = [float(t) for t in re.findall(r"ExecutionTime = ([\d.]+) s", log)]
    return (times[-1] - times[WARM_UP]) / (len(times) - 1 - WARM_UP)


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=30)
    p.add_argument("--levels", nargs="+", default=["coarse", "medium", "fine"])
    args = p.parse_args()
    if not openfoam_available():
        raise SystemExit("OpenFOAM (Debian openfoam) is not installed: nothing to measure")
    per_step = {}
    with tempfile.TemporaryDirectory() as tmp:
        for level in args.levels:
            spec = StaticCase(
                Flow(alpha_deg=20.0),
                mesh=level,
                steady=False,
                end_time=(args.steps + WARM_UP) * DT,
                delta_t=DT,
                write_every=1e3,
                outer_correctors=10,
            )
            t0 = time.perf_counter()
            per_step[level] = cpu_per_step(write_case(spec, Path(tmp) / level))
            cells = cell_count(LEVELS[level])
            print(
                f"{level:7s} {cells:6d} cells: {per_step[level]:.3f} s CPU per step, "
                f"{1e6 * per_step[level] / cells:.2f} µs per cell and step "
                f"({time.perf_counter() - t0:.0f} s wall)"
            )
    if {"medium", "fine"} <= per_step.keys():
        steps = LEVELS["medium"].le_cell / LEVELS["fine"].le_cell  # Courant-limited steps
        ratio = per_step["fine"] / per_step["medium"] * steps
        print(
            f"fine / medium: {per_step['fine'] / per_step['medium']:.2f}× per step, "
            f"{steps:.2f}× the steps (the leading-edge spacing): {ratio:.1f}× per unit time"
        )
        for name, path in MEDIUM_CASES.items():
            cpu = json.loads(path.read_text())["provenance"]["cpu_time_s"] / 3600
            print(f"  {name}: medium {cpu:.1f} h CPU → fine ≈ {ratio * cpu:.0f} h")


if __name__ == "__main__":
    main()
