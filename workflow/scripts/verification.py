"""Rule verification: simulated cycle means against derived and printed formulas, ε → 0."""

import os
import time
from pathlib import Path

from common import logged

# the engine's content-addressed cache, kept with the results (set before rom.engine.derive is used)
os.environ["ROM_CACHE_DIR"] = str(Path(snakemake.params.cache).resolve())

from rom.analysis.verification import study, write_study  # noqa: E402

with logged(snakemake.log[0]):
    t0 = time.perf_counter()
    table = study(quick=snakemake.params.quick)
    for p in write_study(Path(snakemake.output.table).parent, table):
        print(f"wrote {p}")
    print(f"{len(table)} simulated means in {time.perf_counter() - t0:.1f} s")
