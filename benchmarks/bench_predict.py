"""Benchmark: fits + averaged predictions for 1000 mean angles (target ≤ 0.1 s).

Prints figures; not a pass/fail test.  The derivation cache is warmed first (its cold cost is
measured by bench_derive.py).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from rom.analysis.predict import Kinematics, averaged
from rom.polars import read_polar
from rom.polars.fits import fit_polar

POLAR = Path(__file__).resolve().parents[1] / "resources/polars/naca0012_re700000_sheldahl1981.csv"


def main() -> None:
    k = 0.5
    H = np.tan(np.radians(5.0)) / k
    polar = read_polar(POLAR, mirror=True).window(-40, 40)
    averaged(fit_polar(polar), Kinematics(5.0, H=H, k=k))  # warm the derivation cache
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        fit = fit_polar(polar)
        averaged(fit, Kinematics(np.linspace(-30, 30, 1000), H=H, k=k))
        times.append(time.perf_counter() - t0)
    print(
        f"fit + 1000 predictions: best {min(times) * 1e3:.1f} ms, "
        f"median {np.median(times) * 1e3:.1f} ms (target <= 100 ms)"
    )


if __name__ == "__main__":
    main()
