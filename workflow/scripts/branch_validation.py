"""Rule branch_validation: the URANS validation on the campaign polar and on each static
branch past stall: which flow state the plunging means are nearer, and the model
ranking on a polar from one flow state."""

from common import logged

from rom.analysis.formulas import read_derived
from rom.analysis.validation import branch_validation
from rom.records import PlungeResult

with logged(snakemake.log[0]):
    plunges = [PlungeResult.from_json(p) for p in snakemake.input.plunge]
    polars = {name: snakemake.input[name] for name in ("campaign", "up", "down")}
    formulas = read_derived(snakemake.input.derived)
    table, ranking = branch_validation(polars, plunges, snakemake.params.config, formulas)
    table.to_csv(snakemake.output.table, index=False)
    ranking.to_csv(snakemake.output.ranking, index=False)
    print(table.to_string())
    print(ranking.to_string())
