"""Rule cfd_branch: one static branch past stall (up or down), angle after angle from the
previous angle's final state, and its polar with provenance."""

import json

from common import logged

from cfd_cases.branch import branch_order, run_sweep
from cfd_cases.static import static_solution
from rom.polars.urans import write_branch_polar
from rom.records import StaticResult

with logged(snakemake.log[0]):
    c = snakemake.params.cfd
    direction = snakemake.wildcards.direction
    start = StaticResult.from_json(snakemake.input.start)
    summaries = run_sweep(
        branch_order(snakemake.params.alpha_deg, direction),
        snakemake.params.cases,
        static_solution(snakemake.params.campaign_cases, start),
        c["level"],
        # each angle's summary as it finishes: a stopped branch resumes at its first unfinished
        summaries=snakemake.params.summaries,
        reynolds=c["reynolds"],
        airfoil=c["airfoil"],
        iterations=c["iterations"],
        urans_time=c["urans_time"],
        urans_dt=c["urans_dt"],
        mean_uncertainty=c["urans_mean_uncertainty"],
        urans_max_time=c["urans_max_time"],
        processes=snakemake.threads,
    )
    campaign = [StaticResult.from_json(p) for p in snakemake.input.campaign]
    prov = write_branch_polar(
        snakemake.output.polar,
        snakemake.output.provenance,
        campaign,
        summaries,
        direction,
        start,
    )
    print(json.dumps({"branch": direction, "angles_deg": prov["branch_angles_deg"]}))
