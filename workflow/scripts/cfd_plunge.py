"""Rule cfd_plunge: one plunging case, started from the static solution at α*, with the
vorticity snapshots of its last cycle."""

import json
from pathlib import Path

import numpy as np
from common import logged

from cfd_cases.campaign import to_jsonable
from cfd_cases.plunge import plunge_vorticity, run_plunge
from cfd_cases.static import static_solution

with logged(snakemake.log[0]):
    c = snakemake.params.cfd
    alpha = float(snakemake.wildcards.alpha)
    cases = Path(snakemake.params.cases)
    with open(snakemake.input.static) as f:
        static = static_solution(cases, json.load(f))
    out = run_plunge(
        alpha,
        static,
        cases,
        c["level"],
        c["reynolds"],
        c["airfoil"],
        c["k"],
        c["a_eff_deg"],
        c["steps_per_cycle"],
        c["cycles"],
        snakemake.threads,
        max_cycles=c["max_cycles"],
        outer_correctors=c["plunge_outer_correctors"],
        stationary_tol=c["plunge_stationary_tolerance"],
    )
    snap = plunge_vorticity(cases, alpha, c["k"], c["a_eff_deg"], c["airfoil"])
    np.savez_compressed(snakemake.output.vorticity, **snap)
    with open(snakemake.output.summary, "w") as f:
        json.dump(to_jsonable(out), f, indent=1)
    print(json.dumps({k: out[k] for k in ("alpha_star_deg", "CL_mean", "CD_mean", "periodicity")}))
