"""Rule figure: one figure of a polar set, by its number, from the files it draws from."""

from pathlib import Path

import pandas as pd
from common import logged

from rom.plots import theory
from rom.plots.common import save
from rom.polars.fits import read_fit

with logged(snakemake.log[0]):
    fig_id = snakemake.wildcards.fig
    inp = snakemake.input
    fit = read_fit(inp.fit) if "fit" in inp.keys() else None
    title = f", {fit.polar.airfoil}" if fit is not None else ""
    if fig_id == "fig4":
        fig = theory.fig4_curvature(fit)
    elif fig_id == "fig5a":
        fig = theory.fig5a_static(fit, pd.read_csv(inp.plunge))
    elif fig_id == "fig5b":
        fig = theory.fig5b_thrust(pd.read_csv(inp.plunge), title)
    elif fig_id == "fig6":
        fig = theory.fig6_pitch_thrust(pd.read_csv(inp.pitch), title)
    elif fig_id == "fig7":
        fig = theory.fig7_separation(pd.read_csv(inp.separation), fit)
    elif fig_id == "fig8":
        fig = theory.fig8_added_mass(pd.read_csv(inp.added_mass), title)
    elif fig_id == "fig9a":
        fig = theory.fig9a_mean_lift(fit, pd.read_csv(inp.plunge))
    elif fig_id == "fig12":
        fig = theory.fig12_lesp(pd.read_csv(inp.lesp), snakemake.params.config["lesp"]["critical"])
    else:
        raise ValueError(f"no figure {fig_id!r}")
    save(fig, Path(snakemake.output.png).with_suffix(""))
    print(f"wrote {snakemake.output.png}")
