"""Rule cfd_mesh_study: the static attached range on two mesh levels, side by side."""

import json
from pathlib import Path

from common import logged

from rom.analysis.urans_cases import mesh_sensitivity
from rom.records import StaticResult

with logged(snakemake.log[0]):
    read = lambda paths: [StaticResult.from_json(p) for p in paths]  # noqa: E731
    table, levels = mesh_sensitivity(read(snakemake.input.base), read(snakemake.input.study))
    table.to_csv(snakemake.output.table, index=False)
    Path(snakemake.output.provenance).write_text(json.dumps(levels, indent=1))
    print(table.to_string())
