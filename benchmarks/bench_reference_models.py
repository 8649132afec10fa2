"""Benchmark: the reference models (Øye; Hansen, Gaunaa & Madsen), one plunging case's periodic
state and mean lift on the
committed URANS polar (the target for the finite-amplitude averaging is ≤ 10 ms per case; the
time-marched peers take 0.2–0.8 s).  Prints figures; not a pass/fail test."""

from __future__ import annotations

import time
from pathlib import Path

from rom.numerics.reference_models import reference_plunge
from rom.polars.fits import load_fit

POLAR = Path(__file__).resolve().parents[1] / "cfd_cases/reference/coarse/polar.csv"
SPEC = {"mirror": True, "fit_range_deg": (-30.0, 30.0), "smoothing": None, "cd_friction": None}


def main() -> None:
    fit = load_fit(POLAR, SPEC)
    alphas = [0.0, 12.0, 14.0, 15.0, 16.0, 17.0, 18.0, 20.0]  # the URANS sweep's α*
    for model, name in (("oye", "Øye"), ("hgm", "Hansen-Gaunaa-Madsen")):
        reference_plunge(model, fit, 12.0, 0.5, 5.0)  # warm
        best = float("inf")
        for _ in range(5):
            t0 = time.perf_counter()
            for a in alphas:
                reference_plunge(model, fit, a, 0.5, 5.0)
            best = min(best, (time.perf_counter() - t0) / len(alphas))
        print(f"{name} periodic state and mean lift, 4096 samples a cycle: {best * 1e3:.2f} ms")


if __name__ == "__main__":
    main()
