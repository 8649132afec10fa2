"""Rule mesh_sensitivity_figure: the mesh study's table as a figure."""

import json
from pathlib import Path

import pandas as pd
from common import logged

from rom.plots import meshes
from rom.plots.common import save

with logged(snakemake.log[0]):
    table = pd.read_csv(snakemake.input.table)
    levels = json.loads(Path(snakemake.input.provenance).read_text())
    save(meshes.fig_mesh_sensitivity(table, levels), Path(snakemake.output[0]).with_suffix(""))
