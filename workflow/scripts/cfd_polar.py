"""Rule cfd_polar: the static URANS polar as a project CSV, with its provenance."""

from common import logged

from rom.polars.urans import write_campaign_polar
from rom.records import StaticResult

with logged(snakemake.log[0]):
    summaries = [StaticResult.from_json(p) for p in snakemake.input.summaries]
    write_campaign_polar(snakemake.output.polar, snakemake.output.provenance, summaries)
