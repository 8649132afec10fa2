"""Rule cfd_polar: the static URANS polar as a project CSV, with its provenance."""

import json
from pathlib import Path

from common import logged

from rom.polars import write_csv
from rom.polars.urans import cfd_polar
from rom.records import StaticResult

with logged(snakemake.log[0]):
    polar, prov = cfd_polar([StaticResult.from_json(p) for p in snakemake.input.summaries])
    write_csv(polar, Path(snakemake.output.polar))
    Path(snakemake.output.provenance).write_text(json.dumps(prov, indent=1))
