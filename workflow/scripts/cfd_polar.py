"""Rule cfd_polar: the static URANS polar as a project CSV, with its provenance."""

import json
from pathlib import Path

from common import logged

from cfd_cases.results import StaticResult
from rom.polars import write_csv
from rom.polars.sources import cfd_polar

with logged(snakemake.log[0]):
    polar, prov = cfd_polar([StaticResult.from_json(p) for p in snakemake.input.summaries])
    write_csv(polar, Path(snakemake.output.polar))
    Path(snakemake.output.provenance).write_text(json.dumps(prov, indent=1))
