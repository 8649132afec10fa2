"""Rule lesp: the leading-edge suction parameter (6.1) over the plunging cycle (Fig. 12)."""

from rom.pipeline import lesp_table, logged

with logged(snakemake.log[0]):
    lesp_table(snakemake.params.config).to_csv(snakemake.output[0], index=False)
