"""Benchmark: the ensemble of fits behind the uncertainty bands on the
committed URANS polar: building the ensemble (each member a spline at its recovered λ, no GCV
search), the bands of the plunge table over the α* grid, and what a finite-amplitude average
costs on a fit the ROM has not seen (the compiled model is shared, only the curves change)
against one it has.  Prints figures; not a pass/fail test."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import yaml

from rom.analysis.predict import Kinematics, ROMSettings, averaged
from rom.analysis.tables import cfd_theory_curve
from rom.polars.ensemble import fit_ensemble
from rom.polars.fits import fit_polar, load_fit

ROOT = Path(__file__).resolve().parents[1]
POLAR = ROOT / "cfd_cases/reference/coarse/polar.csv"
SPEC = {"mirror": True, "fit_range_deg": (-30.0, 30.0), "smoothing": None, "cd_friction": None}
ALPHAS = np.array([0.0, 12.0, 14.0, 15.0, 16.0, 17.0, 18.0, 20.0])  # the URANS sweep's α*


def timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main() -> None:
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    n = config["uncertainty"]["bootstrap"]
    fit = load_fit(POLAR, SPEC)
    t_gcv = min(timed(lambda: fit_polar(fit.polar)) for _ in range(3))
    t_ens = timed(lambda: fit_ensemble(fit, n, needs_curvature=False))
    ens = fit_ensemble(fit, n, needs_curvature=False)
    print(
        f"fit_ensemble, {n} bootstrap copies x {ens.choices}: {len(ens.members)} members in "
        f"{t_ens:.2f} s ({1e3 * t_ens / len(ens.members):.1f} ms per member; one fit with its "
        f"GCV searches: {1e3 * t_gcv:.0f} ms)"
    )
    t_table = timed(lambda: cfd_theory_curve(fit, config, None, ens))
    print(
        f"the URANS theory curve (a plunge table) with its bands over "
        f"{len(ens.with_curvature())} spline members: {t_table:.2f} s"
    )
    H = float(np.tan(np.radians(5.0)) / 0.5)
    kin = Kinematics(ALPHAS, H, 0.0, 0.0, 0.5)
    settings = ROMSettings(suction="alpha")
    new, seen = [], []
    for m in ens.members[:12]:
        new.append(timed(lambda m=m: averaged(m, kin, settings, method="finite")))
        seen.append(timed(lambda m=m: averaged(m, kin, settings, method="finite")))
    print(
        f"finite-amplitude average, {ALPHAS.size} cases at once: {1e3 * np.median(new):.1f} ms "
        f"on a new fit, {1e3 * np.median(seen):.1f} ms on the same fit again (medians of 12)"
    )


if __name__ == "__main__":
    main()
