"""Rule cfd_static: one static angle of the URANS polar (runs or resumes OpenFOAM)."""

import json

from common import logged

from cfd_cases.campaign import to_jsonable
from cfd_cases.static import run_static

with logged(snakemake.log[0]):
    c = snakemake.params.cfd
    out = run_static(
        float(snakemake.wildcards.alpha),
        snakemake.params.cases,
        c["level"],
        c["reynolds"],
        c["airfoil"],
        c["iterations"],
        c["urans_time"],
        c["urans_dt"],
        snakemake.threads,
        urans=snakemake.params.urans,
        mean_uncertainty=c["urans_mean_uncertainty"],
        urans_max_time=c["urans_max_time"],
    )
    with open(snakemake.output[0], "w") as f:
        json.dump(to_jsonable(out), f, indent=1)
    print(json.dumps({k: out[k] for k in ("alpha_deg", "CL", "CD", "method")}))
