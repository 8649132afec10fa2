"""Rule regime_validation: every model against the URANS plunges of each regime of (k, A_eff),
the sweep's and the regime sweep's, ranked per regime; the separation lag fitted
leave-one-regime-out (rom.analysis.regimes)."""

from common import logged

from rom.analysis.formulas import read_derived
from rom.analysis.ranking import reproducible
from rom.analysis.regimes import regime_validation
from rom.records import PlungeResult

with logged(snakemake.log[0]):
    plunges = [
        PlungeResult.from_json(p) for p in [*snakemake.input.plunge, *snakemake.input.regime]
    ]
    table, ranking = regime_validation(
        snakemake.input.polar,
        plunges,
        snakemake.params.config,
        read_derived(snakemake.input.derived),
    )
    reproducible(table).to_csv(snakemake.output.table, index=False)
    ranking.to_csv(snakemake.output.ranking, index=False)
    print(ranking[["regime", "column", "cases", "rms_dCL", "fitted_to_urans"]].to_string())
