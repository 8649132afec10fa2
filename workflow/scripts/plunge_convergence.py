"""Rule plunge_convergence: one plunging URANS case on several meshes and steps, the GCIs, and
the paper's mean-lift claims against the most refined case at each angle."""

import json
from pathlib import Path

from common import logged

from rom.analysis.claims import refined_lift_comparison
from rom.analysis.convergence import convergence_study, gci_table

with logged(snakemake.log[0]):
    table, gcis = convergence_study(snakemake.input.manifest)
    table.to_csv(snakemake.output.table, index=False)
    Path(snakemake.output.gci).write_text(json.dumps(gcis, indent=1))
    gci_table(gcis).to_csv(snakemake.output.gci_table, index=False)
    comparison = refined_lift_comparison(table)
    comparison.to_csv(snakemake.output.comparison, index=False)
    print(table.to_string())
    print(json.dumps(gcis, indent=1))
    print(comparison.to_string())
