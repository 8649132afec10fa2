"""Rule verification: simulated cycle means against derived and printed formulas, ε → 0."""

import time
from pathlib import Path

import numpy as np

from rom.pipeline import logged
from rom.verify import run_study, write_study

with logged(snakemake.log[0]):
    t0 = time.perf_counter()
    if snakemake.params.quick:
        table = run_study(
            curves=("peak", "trough"),
            motions=(("plunge", 0.0), ("pitch", 0.0), ("combined", np.pi / 2)),
            suctions=("alpha",),
            tau_vs=("zero", "finite"),
            lifts=("convective",),
        )
    else:
        table = run_study()
    for p in write_study(Path(snakemake.output.table).parent, table):
        print(f"wrote {p}")
    print(f"{len(table)} simulated means in {time.perf_counter() - t0:.1f} s")
