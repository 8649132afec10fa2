"""Rule predictions: one table of the derived formulas (derived.json) evaluated on the fit of a
polar set over its α* grid."""

from common import logged

from rom.analysis.formulas import read_derived
from rom.analysis.tables import PREDICTION_TABLES
from rom.polars.fits import read_fit

with logged(snakemake.log[0]):
    table = PREDICTION_TABLES[snakemake.wildcards.table](
        read_fit(snakemake.input.fit),
        snakemake.params.config,
        read_derived(snakemake.input.derived),
    )
    table.to_csv(snakemake.output[0], index=False)
    print(f"{snakemake.wildcards.table}: {len(table)} rows")
