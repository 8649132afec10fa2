"""Rule figure: one figure of a polar set, by its number."""

from pathlib import Path

import pandas as pd

from rom import figures
from rom.pipeline import (
    load_fit,
    logged,
    plunge_kinematics,
    polar_set_config,
    settings_from_config,
)

with logged(snakemake.log[0]):
    cfg = polar_set_config(snakemake.config, snakemake.wildcards.ps)
    fig_id = snakemake.wildcards.fig
    fit = load_fit(snakemake.input.polar, snakemake.params.spec)
    title = f", {fit.polar.airfoil}"
    if fig_id == "fig4":
        fig = figures.fig4_curvature(fit)
    elif fig_id == "fig5a":
        fig = figures.fig5a_static(fit)
    elif fig_id == "fig5b":
        fig = figures.fig5b_thrust(pd.read_csv(snakemake.input.plunge), title)
    elif fig_id == "fig6":
        fig = figures.fig6_pitch_thrust(pd.read_csv(snakemake.input.pitch), title)
    elif fig_id == "fig7":
        fig = figures.fig7_separation(
            fit, lambda a: plunge_kinematics(cfg, a), settings_from_config(cfg)
        )
    elif fig_id == "fig8":
        fig = figures.fig8_added_mass(pd.read_csv(snakemake.input.added_mass), title)
    elif fig_id == "fig9a":
        fig = figures.fig9a_mean_lift(fit, pd.read_csv(snakemake.input.plunge))
    elif fig_id == "fig12":
        fig = figures.fig12_lesp(pd.read_csv(snakemake.input.lesp), cfg["lesp"]["critical"])
    else:
        raise ValueError(f"no figure {fig_id!r}")
    figures.save(fig, Path(snakemake.output.png).with_suffix(""))
    print(f"wrote {snakemake.output.png}")
