"""Benchmark: the URANS validation rebuilt from the committed reference data (the target: "make all
rebuilding figures 9–15 from the committed reference data in seconds").

Prints figures; not a pass/fail test.  Times ``plunge_validation`` (theory, the ROM at the URANS
amplitude and the quasi-steady mean for every plunging case) on its own, then Snakemake forced to
rebuild the validation rules (tables, Figs 9–15, the mesh-sensitivity figure) from the reference,
start-up included.  Both are given in wall and CPU time: with CFD cases running on the same
cores the wall time says more about the machine's load than about the code.
"""

from __future__ import annotations

import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from rom.analysis.validation import plunge_validation
from rom.records import PlungeResult

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    reference = ROOT / config["cfd"]["reference"]
    plunges = [PlungeResult.from_json(p) for p in sorted((reference / "plunge").glob("a*.json"))]
    wall, cpu = [], []
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        plunge_validation(reference / "polar.csv", plunges, config)
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    print(
        f"plunge_validation, {len(plunges)} cases: best {min(wall):.2f} s wall "
        f"(median {np.median(wall):.2f} s), best {min(cpu):.2f} s CPU"
    )
    target = f"{config['results_dir']}/cfd_reference/{reference.name}/plunge_validation.csv"
    cmd = [sys.executable, "-m", "snakemake", "--cores", "1", target, "mesh_sensitivity_figure"]
    cmd += ["--forcerun", "plunge_validation", "mesh_sensitivity_figure", "--quiet"]
    t0, c0 = time.perf_counter(), _children_cpu()
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    print(
        f"snakemake rebuild of the URANS validation from {reference.relative_to(ROOT)}: "
        f"{time.perf_counter() - t0:.1f} s wall, {_children_cpu() - c0:.1f} s CPU "
        "(target: seconds, not CFD hours)"
    )


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


if __name__ == "__main__":
    main()
