"""Benchmark: averaging at finite amplitude (the ROM's periodic response harmonic by harmonic)
against the shooting periodic orbit, on the committed URANS polar's plunging cases (target
≤ 10 ms per case; the time-marched peers take 0.2–0.8 s).  Prints figures; not a
pass/fail test."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from rom.analysis.predict import Kinematics, ROMSettings, averaged, simulated
from rom.engine.model import STALL_MODEL_CHOICES
from rom.polars.fits import load_fit

POLAR = Path(__file__).resolve().parents[1] / "cfd_cases/reference/coarse/polar.csv"
SPEC = {"mirror": True, "fit_range_deg": (-30.0, 30.0), "smoothing": None, "cd_friction": None}
ALPHAS = [0.0, 12.0, 14.0, 15.0, 16.0, 17.0, 18.0, 20.0]  # the URANS sweep's α*
GRID = np.arange(0.0, 20.01, 0.25)  # the figures' α* grid


def best_of(fn, repeat: int = 5) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    fit = load_fit(POLAR, SPEC)
    H = float(np.tan(np.radians(5.0)) / 0.5)

    def kin(a):
        return Kinematics(a, H, 0.0, 0.0, 0.5)

    for model in STALL_MODEL_CHOICES:  # the paper's ROM and each stall-aware option
        st = ROMSettings(stall_model=model)
        averaged(fit, kin(12.0), st, method="finite")  # warm: the compiled model
        one = best_of(lambda st=st: [averaged(fit, kin(a), st, method="finite") for a in ALPHAS])
        one /= len(ALPHAS)
        every = best_of(lambda st=st: averaged(fit, kin(GRID), st, method="finite")) / GRID.size
        shoot = best_of(lambda st=st: [simulated(fit, kin(a), st) for a in ALPHAS], repeat=2)
        shoot /= len(ALPHAS)
        print(f"stall model {model}:")
        print(f"  finite-amplitude averaging, one case at a time: {one * 1e3:.2f} ms per case")
        print(
            f"  finite-amplitude averaging, {GRID.size} angles at once: "
            f"{every * 1e3:.2f} ms per case"
        )
        print(f"  periodic orbit by shooting (rom simulate): {shoot * 1e3:.1f} ms per case")
        print(f"  speed-up one at a time: {shoot / one:.0f}x")


if __name__ == "__main__":
    main()
