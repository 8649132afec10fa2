"""Rule verification_figure: the ε → 0 study's errors against ε, from its table."""

from pathlib import Path

import pandas as pd
from common import logged

from rom.plots.common import save
from rom.plots.verification import verification_figure

with logged(snakemake.log[0]):
    table = pd.read_csv(snakemake.input.table)
    for p in save(verification_figure(table), Path(snakemake.output.png).with_suffix("")):
        print(f"wrote {p}")
