"""Rule predictions: one table of the derived formulas (derived.json) evaluated on the fit of a
polar set over its α* grid."""

from rom.derive import read_derived
from rom.fits import read_fit
from rom.pipeline import PREDICTION_TABLES, logged

with logged(snakemake.log[0]):
    table = PREDICTION_TABLES[snakemake.wildcards.table](
        read_fit(snakemake.input.fit),
        snakemake.params.config,
        read_derived(snakemake.input.derived),
    )
    table.to_csv(snakemake.output[0], index=False)
    print(f"{snakemake.wildcards.table}: {len(table)} rows")
