"""Rule plunge_validation: theory from the CFD static polar against CFD plunging (Figs 9b–15)."""

import json
from pathlib import Path

from rom import figures
from rom.pipeline import logged, plunge_validation

with logged(snakemake.log[0]):
    plunges = [json.loads(Path(p).read_text()) for p in snakemake.input.plunge]
    statics = [json.loads(Path(p).read_text()) for p in snakemake.input.static]
    table, fit = plunge_validation(snakemake.input.polar, plunges, snakemake.params.config)
    table.to_csv(snakemake.output.table, index=False)
    out = {Path(p).stem: Path(p) for p in snakemake.output.figs}
    figures.save(figures.fig9b_lift_change(table), out["fig9b"].with_suffix(""))
    figures.save(figures.fig10_cycle(fit, plunges), out["fig10"].with_suffix(""))
    figures.save(figures.fig14_thrust(table), out["fig14"].with_suffix(""))
    figures.save(figures.fig15_spectrum(plunges, statics), out["fig15"].with_suffix(""))
    print(table.to_string())
