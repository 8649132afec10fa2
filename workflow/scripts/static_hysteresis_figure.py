"""Rule static_hysteresis_figure: both static branches past stall against the campaign polar."""

import json
from pathlib import Path

from common import logged

from rom.plots import urans
from rom.plots.common import save
from rom.polars import read_polar

with logged(snakemake.log[0]):
    polars = [read_polar(snakemake.input[k]) for k in ("polar", "up", "down")]
    angles = json.loads(Path(snakemake.input.provenance).read_text())["branch_angles_deg"]
    figure = urans.fig_static_hysteresis(*polars, angles)
    save(figure, Path(snakemake.output[0]).with_suffix(""))
