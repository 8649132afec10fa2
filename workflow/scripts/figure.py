"""Rule figure: one figure of a polar set, by its number, from the files it draws from."""

from pathlib import Path

import pandas as pd

from rom import figures
from rom.fits import read_fit
from rom.pipeline import logged

with logged(snakemake.log[0]):
    fig_id = snakemake.wildcards.fig
    inp = snakemake.input
    fit = read_fit(inp.fit) if "fit" in inp.keys() else None
    title = f", {fit.polar.airfoil}" if fit is not None else ""
    if fig_id == "fig4":
        fig = figures.fig4_curvature(fit)
    elif fig_id == "fig5a":
        fig = figures.fig5a_static(fit)
    elif fig_id == "fig5b":
        fig = figures.fig5b_thrust(pd.read_csv(inp.plunge), title)
    elif fig_id == "fig6":
        fig = figures.fig6_pitch_thrust(pd.read_csv(inp.pitch), title)
    elif fig_id == "fig7":
        fig = figures.fig7_separation(pd.read_csv(inp.separation), fit)
    elif fig_id == "fig8":
        fig = figures.fig8_added_mass(pd.read_csv(inp.added_mass), title)
    elif fig_id == "fig9a":
        fig = figures.fig9a_mean_lift(fit, pd.read_csv(inp.plunge))
    elif fig_id == "fig12":
        fig = figures.fig12_lesp(pd.read_csv(inp.lesp), snakemake.params.config["lesp"]["critical"])
    else:
        raise ValueError(f"no figure {fig_id!r}")
    figures.save(fig, Path(snakemake.output.png).with_suffix(""))
    print(f"wrote {snakemake.output.png}")
