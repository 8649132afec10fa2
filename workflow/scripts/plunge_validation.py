"""Rule plunge_validation: theory from the CFD static polar against CFD plunging (Figs 9–15) and
the comparison with the paper's stated URANS results."""

import json
from pathlib import Path

import numpy as np
import pandas as pd

from rom import figures
from rom.derive import read_derived
from rom.pipeline import (
    campaign_cost,
    cfd_theory_curve,
    logged,
    paper_comparison,
    plunge_validation,
)

with logged(snakemake.log[0]):
    cfg = snakemake.params.config
    plunges = [json.loads(Path(p).read_text()) for p in snakemake.input.plunge]
    statics = [json.loads(Path(p).read_text()) for p in snakemake.input.static]
    formulas = read_derived(snakemake.input.derived)
    table, fit = plunge_validation(snakemake.input.polar, plunges, cfg, formulas)
    table.to_csv(snakemake.output.table, index=False)
    lev = None
    for observed in snakemake.input.observations:  # the LEV judged from the snapshots
        lev = {float(a): v for a, v in json.loads(Path(observed).read_text())["lev"].items()}
    comparison = paper_comparison(table, lev)
    comparison.to_csv(snakemake.output.comparison, index=False)
    campaign_cost(statics, plunges).to_csv(snakemake.output.cost, index=False)
    out = {Path(p).stem: Path(p).with_suffix("") for p in snakemake.output.figs}
    cfd_means = pd.DataFrame(
        {"alpha_deg": table["alpha_star_deg"], "CL_mean": table["CL_mean_cfd"]}
    )
    theory = cfd_theory_curve(fit, cfg, formulas)
    figures.save(figures.fig9a_mean_lift(fit, theory, cfd_means), out["fig9a"])
    figures.save(figures.fig9b_lift_change(table), out["fig9b"])
    figures.save(figures.fig10_cycle(fit, plunges), out["fig10"])
    figures.save(figures.fig12_lesp_cfd(plunges, cfg["lesp"]["critical"]), out["fig12"])
    figures.save(figures.fig14_thrust(table), out["fig14"])
    figures.save(figures.fig15_spectrum(plunges, statics), out["fig15"])
    vorticity_figure = {20.0: "fig11", 15.0: "fig13"}  # the paper's α* of each figure
    for path in snakemake.input.vorticity:
        snap = dict(np.load(path))
        a = float(snap["alpha_star_deg"])
        title = rf"Vorticity over the last plunging cycle, $\alpha^*$ = {a:g}°"
        figures.save(figures.fig_vorticity(snap, title), out[vorticity_figure[a]])
    print(table.to_string())
    print(comparison.to_string())
