"""Rule report_page: the report's front page (rom.analysis.report_page) from the workflow's
figures, tables, derived formulas and errata."""

import json
import os
from pathlib import Path

import markdown
import yaml
from common import logged

from rom.analysis.report_page import (
    Figure,
    Section,
    Table,
    formulas_section,
    front_page,
    printed_against_derived,
)
from rom.figures import URANS_FIGURES, theory_ids

with logged(snakemake.log[0]):
    inp = snakemake.input
    captions = yaml.safe_load(Path(inp.captions).read_text())
    table_captions = {Path(p).stem: Path(p).read_text().strip() for p in inp.table_captions}
    sets = snakemake.params.polar_sets

    def theory_figures(ids):
        out = []
        for png in map(Path, inp.theory_figures):
            ps, fig = png.parent.parent.name, png.stem
            if fig in ids:
                c = captions["theory"][fig]
                title = c["title"] + (f" ({ps})" if len(sets) > 1 else "")
                out.append(Figure(f"{ps}-{fig}", title, f"{c['caption']} Polar set {ps}.", png))
        return sorted(out, key=lambda f: (ids.index(f.png.stem), f.anchor))

    def tables(paths):
        key = {"verification_summary": "verification_table"}  # the table's caption file
        return [
            Table(
                Path(p).stem,
                Path(p).stem.replace("_", " ").capitalize(),
                table_captions[key.get(Path(p).stem, Path(p).stem)],
                Path(p),
            )
            for p in paths
        ]

    urans = [
        Figure(
            f"urans-{Path(p).stem}",
            captions["urans"][Path(p).stem]["title"],
            captions["urans"][Path(p).stem]["caption"],
            Path(p),
        )
        for p in inp.urans_figures
    ]
    order = [f.id for f in URANS_FIGURES]  # the registry's (rom.figures)
    urans.sort(key=lambda f: order.index(f.png.stem) if f.png.stem in order else len(order))
    records = json.loads(Path(inp.derived).read_text())
    page_dir = Path(snakemake.output[0]).resolve().parent
    # the derivation's own page, beside derived.json (made by the same job)
    formulas_page = os.path.relpath(
        Path(inp.derived).resolve().with_name("formulas.html"), page_dir
    )
    sections = [
        Section(
            "model",
            "The model and the static polar (§4)",
            "The reduced-order model (4.17)–(4.19) is driven by the steady polar: its smoothing "
            "spline C_L,s(α), the suction parameter k_S(α) and Kirchhoff's separation point "
            "x0(α) are what every averaged result below is evaluated on.",
            figures=theory_figures(theory_ids("model")),
        ),
        Section(
            "averaged",
            "Averaged results (§5)",
            "Cycle-mean changes under small-amplitude, high-frequency oscillation, derived by "
            "the project's symbolic engine (Lie brackets, the variation-of-constants series and "
            "averaging) for the paper's model; C_L,s′, C_L,s″, … are derivatives of the steady "
            "lift curve at α*, H the plunge and A_α the pitch amplitude, k the reduced "
            "frequency. Every variant is on the "
            f"<a href='{formulas_page}'>formulas page</a>.",
            html_body=formulas_section(records),
            figures=theory_figures(theory_ids("averaged")),
        ),
    ]
    if urans or inp.urans_tables:
        sections.append(
            Section(
                "urans",
                "URANS validation (§6)",
                "OpenFOAM v1912 cases of this project (cfd_cases/reference/README.md): the "
                "theory is evaluated on the same solver's static polar, as in §6.",
                figures=urans,
                tables=tables(inp.urans_tables),
            )
        )
    sections.append(
        Section(
            "verification",
            "Verification by simulation",
            "Every averaged formula against brute-force periodic orbits of the full ROM as "
            "ε → 0 in the scaling (5.2).",
            figures=[
                Figure(
                    "verification-figure",
                    "Verification of the averaged formulas",
                    table_captions["verification"],
                    Path(inp.verification_figure),
                )
            ],
            tables=tables([inp.verification_table]),
        )
    )
    # the file's own title is the section's: not repeated under it
    text = Path(inp.errata).read_text()
    if text.startswith("# "):
        text = text.split("\n", 1)[1]
    errata = markdown.markdown(text, extensions=["tables"])
    errata = printed_against_derived(records) + errata
    sections.append(Section("errata", "Errata of the printed paper", html_body=errata))
    page = front_page(
        "Geometric-control averaging of an oscillating wing",
        "A rebuild of H. E. Taha, L. Pla Olea, N. Khalifa, C. Gonzalez and A. S. Rezaei, J. Fluid "
        "Mech. (2021), doi:10.1017/jfm.2021.826, from the polar sets " + ", ".join(sets) + ".",
        sections,
        Path(snakemake.output[0]),
    )
    Path(snakemake.output[0]).write_text(page)
