"""Rule derive: every derived correction of the symbolic engine, as JSON and an HTML page."""

import json
import time
from pathlib import Path

from common import logged

from rom.analysis.formulas import formulas_html, formulas_tex, write_all

with logged(snakemake.log[0]):
    t0 = time.perf_counter()
    path, n = write_all(Path(snakemake.output.json).parent, cache=Path(snakemake.params.cache))
    records = json.loads(path.read_text())
    Path(snakemake.output.html).write_text(formulas_html(records))
    Path(snakemake.output.tex).write_text(formulas_tex(records))
    print(f"{n} corrections in {time.perf_counter() - t0:.1f} s")
