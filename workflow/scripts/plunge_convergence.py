"""Rule plunge_convergence: one plunging URANS case on several meshes and steps, and the GCIs."""

import json
from pathlib import Path

from common import logged

from rom.analysis.convergence import convergence_study

with logged(snakemake.log[0]):
    table, gcis = convergence_study(snakemake.input.manifest)
    table.to_csv(snakemake.output.table, index=False)
    Path(snakemake.output.gci).write_text(json.dumps(gcis, indent=1))
    print(table.to_string())
    print(json.dumps(gcis, indent=1))
