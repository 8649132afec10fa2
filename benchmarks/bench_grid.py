"""Benchmark: predictions over a grid of plunging motions (rom.analysis.grid), per case, for
the paper's series and the stall-aware ROM at finite amplitude, against one case at a time.
Prints figures; not a test.

    python benchmarks/bench_grid.py [--alphas 41] [--ks 5] [--amplitudes 4]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from rom.analysis.grid import prediction_grid
from rom.analysis.predict import Kinematics, ROMSettings, averaged
from rom.parameters import plunge_amplitude
from rom.polars.fits import load_fit

SHIPPED = "resources/polars/naca0012_re700000_sheldahl1981.csv"
SPEC = {"mirror": True, "fit_range_deg": (-30.0, 30.0), "smoothing": None, "cd_friction": None}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--alphas", type=int, default=41)
    ap.add_argument("--ks", type=int, default=5)
    ap.add_argument("--amplitudes", type=int, default=4)
    args = ap.parse_args()
    fit = load_fit(SHIPPED, SPEC)
    alphas = np.linspace(0.0, 20.0, args.alphas)
    ks = np.geomspace(0.25, 2.0, args.ks)
    amps = np.linspace(2.0, 5.0, args.amplitudes)
    n = alphas.size * ks.size * amps.size
    for label, settings, method in (
        ("series (5.13)-(5.23)", ROMSettings(), "series"),
        ("stall-aware ROM, finite amplitude", ROMSettings(stall_model="kirchhoff"), "finite"),
    ):
        averaged(fit, Kinematics(10.0, H=0.1), settings, method=method)  # warm the caches
        t0 = time.perf_counter()
        prediction_grid(fit, alphas, ks, amps, settings, method, verdict=False)
        grid = time.perf_counter() - t0
        t0 = time.perf_counter()
        for a in alphas[:10]:
            kin = Kinematics(float(a), H=plunge_amplitude(float(ks[0]), float(amps[0])), k=ks[0])
            averaged(fit, kin, settings, method=method)
        one = (time.perf_counter() - t0) / 10
        print(
            f"{label}: {n} cases in {grid:.2f} s ({1e3 * grid / n:.2f} ms a case); "
            f"one at a time {1e3 * one:.2f} ms a case"
        )


if __name__ == "__main__":
    main()
