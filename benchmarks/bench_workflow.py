"""Benchmark: the cost of the workflow's bookkeeping: parsing and planning a dry run,
and a no-op `snakemake --cores 2` on built results (what `make all` costs when nothing
changed).  Prints figures; not a pass/fail test.  Run after `make all` (the default config) so
that the no-op run has nothing to do; otherwise it says so.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def timed(args: list[str]) -> tuple[float, subprocess.CompletedProcess]:
    t0 = time.perf_counter()
    proc = subprocess.run(SNAKEMAKE + args, cwd=ROOT, capture_output=True, text=True)
    return time.perf_counter() - t0, proc


def main(repeats: int = 3) -> int:
    dry = [timed(["-n", "--nolock", "--quiet", "rules"])[0] for _ in range(repeats)]
    print(f"dry run (parse, config checks, DAG): best {min(dry):.2f} s of {repeats}")
    noop, proc = [], None
    for _ in range(repeats):
        t, proc = timed(["--cores", "2", "--quiet", "rules"])
        noop.append(t)
    nothing = "Nothing to be done" in proc.stdout + proc.stderr
    state = "nothing to do" if nothing else "it ran jobs: build first with `make all`"
    print(f"no-op snakemake --cores 2: best {min(noop):.2f} s of {repeats} ({state})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
