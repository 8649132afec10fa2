"""Rule figure: one figure of a polar set, by its id, drawn by the function the figure registry
(rom.figures) names, from the files and config keys it lists."""

import importlib
from pathlib import Path

import pandas as pd
from common import logged

from rom.figures import theory_figure
from rom.plots.common import save
from rom.polars.fit_file import read_fit

with logged(snakemake.log[0]):
    spec = theory_figure(snakemake.wildcards.fig)
    inp = snakemake.input
    fit = read_fit(inp.fit) if "fit" in inp.keys() else None

    def argument(name):
        if name == "fit":
            return fit
        if name == "title":
            return f", {fit.polar.airfoil}"
        if "." in name:  # a config key, given as the job's params
            block, key = name.split(".", 1)
            return snakemake.params.config[block][key]
        return pd.read_csv(inp[name])  # a table the figure draws

    module, function = spec.draw.split(":")
    draw = getattr(importlib.import_module(f"rom.plots.{module}"), function)
    fig = draw(*(argument(a) for a in spec.args))
    save(fig, Path(snakemake.output.png).with_suffix(""))
    print(f"wrote {snakemake.output.png}")
