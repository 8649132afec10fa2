"""Rule predictions: one table of the derived formulas (derived.json) evaluated on the fit of a
polar set over its α* grid."""

import json

from common import logged

from rom.analysis.formulas import read_derived
from rom.analysis.tables import PREDICTION_TABLES, table_provenance
from rom.files import write_atomic
from rom.polars.fit_file import read_fit

with logged(snakemake.log[0]):
    name = snakemake.wildcards.table
    fit = read_fit(snakemake.input.fit)
    table = PREDICTION_TABLES[name](
        fit, snakemake.params.config, read_derived(snakemake.input.derived)
    )
    table.to_csv(snakemake.output.table, index=False)
    provenance = table_provenance(fit, snakemake.params.config, name, snakemake.input.polar)
    write_atomic(snakemake.output.provenance, json.dumps(provenance, indent=1) + "\n")
    print(f"{name}: {len(table)} rows")
