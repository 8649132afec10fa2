"""Rule errata_page: docs/errata.md as a self-contained HTML page for the report."""

from pathlib import Path

import markdown
from common import logged

with logged(snakemake.log[0]):
    body = markdown.markdown(Path(snakemake.input[0]).read_text(), extensions=["tables"])
    style = (
        "body{font-family:sans-serif;font-size:13px;max-width:1400px}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px;"
        "vertical-align:top}"
    )
    page = (
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>Errata</title>"
        f"<style>{style}</style></head><body>{body}</body></html>"
    )
    Path(snakemake.output[0]).write_text(page)
