"""Rule lesp: the leading-edge suction parameter (6.1) over the plunging cycle (Fig. 12)."""

from common import logged

from rom.analysis.theodorsen import lesp_table

with logged(snakemake.log[0]):
    lesp_table(snakemake.params.config).to_csv(snakemake.output[0], index=False)
