"""Benchmark: periodic orbit by shooting vs naive long integration, and the full study.

Targets: shooting ≥ 20× faster than long integration at equal accuracy; the full
verification study ≤ 60 s on 2 cores.  Prints figures; not a pass/fail test.
"""

from __future__ import annotations

import time

import numpy as np

from rom.analysis.verification import run_study
from rom.numerics.problem import Case, ModelParameters
from rom.numerics.simulate import long_integration, simulate_periodic


def main() -> None:
    params = ModelParameters(
        lift_curve=lambda a: 1.25 * np.sin(np.pi * a / 0.52),
        separation_curve=lambda a: 1 / (1 + np.exp((a - 0.28) / 0.04)),
        suction=lambda a: 2 * np.pi * (1 + 0.6 * np.sin(4 * a)),
        lift_dynamics="convective",  # the poles move with U: the harder case for shooting
        tau2_hat=0.5,
    )
    case = Case(0.24, A_alpha=0.03, H=0.05, phase=0.7, k=0.5, U=2.0)
    simulate_periodic(params, [case])  # compile
    t0 = time.perf_counter()
    fast = simulate_periodic(params, [case])
    t_fast = time.perf_counter() - t0
    t0 = time.perf_counter()
    cl, cd, xs, periods = long_integration(params, case, tol=1e-10)
    t_slow = time.perf_counter() - t0
    err = max(abs(fast.CL_mean[0] - cl), abs(fast.CD_mean[0] - cd), abs(fast.xs_mean[0] - xs))
    print(f"shooting          : {t_fast * 1e3:8.1f} ms")
    print(f"long integration  : {t_slow * 1e3:8.1f} ms ({periods} periods to settle at 1e-10)")
    print(f"speed-up          : {t_slow / t_fast:8.1f}x (target >= 20x); |difference| {err:.1e}")
    t0 = time.perf_counter()
    table = run_study()
    print(
        f"full verification study: {time.perf_counter() - t0:.1f} s for {len(table)} "
        "simulated means (target <= 60 s)"
    )


if __name__ == "__main__":
    main()
