"""Rule predictions: the derived formulas evaluated for a polar set over the α* grid."""

from rom.pipeline import (
    added_mass_table,
    lesp_table,
    load_fit,
    logged,
    pitch_table,
    plunge_table,
    polar_set_config,
)

with logged(snakemake.log[0]):
    cfg = polar_set_config(snakemake.config, snakemake.wildcards.ps)
    fit = load_fit(snakemake.input.polar, snakemake.params.spec)
    plunge_table(fit, cfg).to_csv(snakemake.output.plunge, index=False)
    pitch_table(fit, cfg).to_csv(snakemake.output.pitch, index=False)
    added_mass_table(fit, cfg).to_csv(snakemake.output.added_mass, index=False)
    lesp_table(cfg).to_csv(snakemake.output.lesp, index=False)
    print("predictions written")
