"""Benchmark: cost per time step of a plunging URANS case on the coarse C-grid (real OpenFOAM).

Compares the shipped PIMPLE settings (DIC-preconditioned CG for the pressure, no flux
correction for the rigid motion) with the earlier ones (GAMG pressure, correctPhi with its pcorr
solve).  Target: the shipped settings ≥ 4× faster per step, which is what makes the plunging
sweep (8 cases × 8 cycles × 430 steps) fit in hours on 2 cores.  Prints figures; not a test.

    python benchmarks/bench_cfd.py [--steps 20]
"""

from __future__ import annotations

import argparse
import math
import re
import tempfile
import time
from pathlib import Path

from cfd_cases.directories import write_case
from cfd_cases.run import openfoam_available, run_case
from cfd_cases.specs import Flow, PlungeCase

EARLIER = {  # the settings this project used before, as text edits of the written case
    "system/fvSolution": [
        (r"solver PCG;\s*preconditioner DIC;", "solver GAMG; smoother GaussSeidel;"),
        (r"correctPhi false;", "correctPhi true;"),
        (
            r"cellDisplacement",
            "pcorr { solver GAMG; smoother GaussSeidel; tolerance 1e-05; relTol 0; }\n"
            "    pcorrFinal { $pcorr; }\n    cellDisplacement",
        ),
    ],
}


def per_step(case: Path) -> float:
    run_case(case)
    log = (case / "logs" / "pimpleFoam.log").read_text()
    times = [float(t) for t in re.findall(r"ExecutionTime = ([\d.]+) s", log)]
    return (times[-1] - times[0]) / (len(times) - 1)


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=20)
    args = p.parse_args()
    if not openfoam_available():
        raise SystemExit("OpenFOAM (Debian openfoam) is not installed: nothing to measure")
    spec = PlungeCase(Flow(alpha_deg=5.0), k=0.5, H=math.tan(math.radians(5)) / 0.5, cycles=1)
    end = args.steps * spec.delta_t
    with tempfile.TemporaryDirectory() as tmp:
        results = {}
        for name in ("shipped", "earlier"):
            case = write_case(spec, Path(tmp) / name)
            control = case / "system" / "controlDict"
            control.write_text(
                re.sub(r"endTime [^;]+;", f"endTime {end:.10g};", control.read_text())
            )
            for path, edits in EARLIER.items() if name == "earlier" else ():
                f = case / path
                text = f.read_text()
                for old, new in edits:
                    text = re.sub(old, new, text)
                f.write_text(text)
            t0 = time.perf_counter()
            results[name] = per_step(case)
            print(f"{name:8s}: {results[name]:.3f} s per step ({time.perf_counter() - t0:.0f} s)")
    print(f"speed-up: {results['earlier'] / results['shipped']:.1f}x (target >= 4x)")


if __name__ == "__main__":
    main()
