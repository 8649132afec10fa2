"""Benchmark: cold and cached time to derive every result of the engine.

Prints figures; it is not a pass/fail test.  Target: cold ≤ 10 s on 2 cores.
Run: ``.venv/bin/python benchmarks/bench_derive.py``.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from rom.engine.derive import all_options, derive_all


def main() -> None:
    options = list(all_options())
    with tempfile.TemporaryDirectory() as tmp:
        cache = Path(tmp)
        t0 = time.perf_counter()
        derive_all(options, workers=2, directory=cache)
        cold = time.perf_counter() - t0
        t0 = time.perf_counter()
        derive_all(options, workers=2, directory=cache)
        warm = time.perf_counter() - t0
        t0 = time.perf_counter()
        derive_all(options, workers=1, directory=cache / "serial")
        serial = time.perf_counter() - t0
    n = len(options)
    print(f"derived results      : {n} option sets x 3 outputs")
    print(f"cold, 2 processes    : {cold:6.2f} s   (target <= 10 s)")
    print(f"cold, 1 process      : {serial:6.2f} s")
    print(f"cached               : {warm:6.3f} s")


if __name__ == "__main__":
    main()
