"""Rule plunge_validation: theory from the CFD static polar against CFD plunging (Figs 9–15) and
the comparison with the paper's stated URANS results."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
from common import logged

from rom.analysis.claims import paper_comparison
from rom.analysis.formulas import read_derived
from rom.analysis.ranking import model_cost, model_ranking, reproducible
from rom.analysis.tables import cfd_theory_curve
from rom.analysis.urans_cases import campaign_cost, cases_lesp
from rom.analysis.validation import plunge_validation
from rom.figures import vorticity_figures
from rom.plots import urans
from rom.plots.common import save
from rom.plots.theory import fig9a_mean_lift
from rom.records import PlungeResult, StaticResult

with logged(snakemake.log[0]):
    cfg = snakemake.params.config
    plunges = [PlungeResult.from_json(p) for p in snakemake.input.plunge]
    statics = [StaticResult.from_json(p) for p in snakemake.input.static]
    formulas = read_derived(snakemake.input.derived)
    table, fit, ensemble = plunge_validation(snakemake.input.polar, plunges, cfg, formulas)
    reproducible(table).to_csv(snakemake.output.table, index=False)
    ranking = model_ranking(table)
    ranking.to_csv(snakemake.output.ranking, index=False)
    model_cost(table).to_csv(snakemake.output.model_cost, index=False)  # this machine's times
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
    theory = cfd_theory_curve(fit, cfg, formulas, ensemble)
    save(fig9a_mean_lift(fit, theory, cfd_means), out["fig9a"])
    save(urans.fig9b_lift_change(table), out["fig9b"])
    save(urans.fig10_cycle(fit, plunges), out["fig10"])
    lesp = cases_lesp(plunges)
    save(urans.fig12_lesp_cfd(lesp, plunges, cfg["lesp"]["critical"]), out["fig12"])
    save(urans.fig14_thrust(table), out["fig14"])
    save(urans.fig15_spectrum(plunges, statics), out["fig15"])
    vorticity_figure = {a: fig for fig, a in vorticity_figures().items()}
    for path in snakemake.input.vorticity:
        snap = dict(np.load(path))
        a = float(snap["alpha_star_deg"])
        title = rf"Vorticity over the last plunging cycle, $\alpha^*$ = {a:g}°"
        save(urans.fig_vorticity(snap, title), out[vorticity_figure[a]])
    print(table.to_string())
    print(comparison.to_string())
    print(ranking.to_string())
