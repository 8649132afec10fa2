"""Rule mesh_sensitivity_figure: the mesh study's table as a figure."""

import json
from pathlib import Path

import pandas as pd

from rom import figures
from rom.pipeline import logged

with logged(snakemake.log[0]):
    table = pd.read_csv(snakemake.input.table)
    levels = json.loads(Path(snakemake.input.provenance).read_text())
    figures.save(
        figures.fig_mesh_sensitivity(table, levels), Path(snakemake.output[0]).with_suffix("")
    )
