"""Rule regime_figures: ΔC̄_L against α* per regime of (k, A_eff), URANS and models, and each
model's error over the regimes (the regime of validity, measured)."""

from pathlib import Path

import pandas as pd
from common import logged

from rom.plots.common import save
from rom.plots.urans import regime_error_map, regime_lift_change

with logged(snakemake.log[0]):
    table = pd.read_csv(snakemake.input.table)
    ranking = pd.read_csv(snakemake.input.ranking)
    save(regime_lift_change(table), Path(snakemake.output.lift).with_suffix(""))
    save(regime_error_map(ranking), Path(snakemake.output.error).with_suffix(""))
