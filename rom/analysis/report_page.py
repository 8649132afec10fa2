"""The report's front page: the analysis in the paper's order, readable offline in a browser.

One self-contained HTML file (figures embedded as PNG, formulas as MathML, which browsers
render natively, tables as HTML tables): the model and the static polar (§4), the averaged
results with their formulas (§5), the URANS validation (§6), the verification by simulation and
the errata.  Every figure has its own caption and is one click from the contents at the top.
"""

from __future__ import annotations

import base64
import html
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..engine.derive import eval_srepr
from .notation import mathml_name
from .paper import PRINTED

__all__ = [
    "Figure",
    "Table",
    "Section",
    "formula_mathml",
    "formulas_section",
    "front_page",
]

# the derivation the page shows: the paper's model and route (the page of every derived
# formula, formulas.html, has the rest)
SHOWN = {"route": "voc", "truncation": "second", "lift_dynamics": "paper", "tau_v": "finite"}
MOTIONS = {"plunge": "Plunging", "pitch": "Pitching", "combined": "Combined pitching–plunging"}
OUTPUTS = {
    "lift": "mean lift change ΔC̄_L",
    "drag": "mean drag change ΔC̄_D",
    "separation": "mean separation change Δx̄_s",
}
SUCTION = {"constant": "constant k_S", "alpha": "k_S(α_eff)"}


@dataclass(frozen=True)
class Figure:
    """A figure of the page: its anchor, its title and caption, and the PNG it shows."""

    anchor: str
    title: str
    caption: str
    png: Path


@dataclass(frozen=True)
class Table:
    anchor: str
    title: str
    caption: str
    csv: Path


@dataclass(frozen=True)
class Section:
    anchor: str
    title: str
    intro: str = ""
    figures: Sequence[Figure] = ()
    tables: Sequence[Table] = ()
    html_body: str = ""  # already HTML (formulas, errata)


def _character(entity: re.Match) -> str:
    if entity.group(1) in ("lt", "gt", "amp", "quot", "apos"):
        return entity.group(0)
    return html.unescape(entity.group(0))


def formula_mathml(srepr: str) -> str:
    """A derived expression (its ``srepr`` from ``derived.json``) as presentation MathML, in
    the paper's notation: C_L,s″ for the second derivative of the steady lift curve at α*."""
    return expr_mathml(eval_srepr(srepr))


def expr_mathml(expr) -> str:
    """A SymPy expression in the engine's symbols as presentation MathML (paper notation)."""
    import sympy as sp
    from sympy.printing.mathml import mathml

    names: dict[str, str] = {}
    subs = {}
    for i, sym in enumerate(sorted(expr.free_symbols, key=lambda s: s.name)):
        markup = mathml_name(sym)
        if markup is None:
            continue
        placeholder = f"Zsym{i}Z"
        subs[sym] = sp.Symbol(placeholder)
        names[f"<mi>{placeholder}</mi>"] = markup
    text = mathml(expr.xreplace(subs), printer="presentation")
    for placeholder, markup in names.items():
        text = text.replace(placeholder, markup)
    # named entities (&InvisibleTimes;, &pi;) as characters: the page is well-formed XML too
    text = re.sub(r"&(\w+);", _character, text)
    return f'<math display="block">{text}</math>'


def formulas_section(records: Sequence[Mapping]) -> str:
    """The averaged results of the paper's model, by motion, output and suction law."""
    shown = [
        r
        for r in records
        if all(r.get(k) == v for k, v in SHOWN.items()) and r.get("stall_model", "none") == "none"
    ]
    parts = []
    for motion, title in MOTIONS.items():
        rows = []
        for r in shown:
            if r["motion"] != motion:
                continue
            rows.append(
                f"<tr><td>{html.escape(OUTPUTS[r['output']])}</td>"
                f"<td>{html.escape(SUCTION[r['suction']])}</td>"
                f"<td><div class='formula'>{formula_mathml(r['correction_srepr'])}</div></td></tr>"
            )
        if rows:
            parts.append(
                f"<h3>{title}</h3><table class='formulas'><tr><th>result</th><th>suction</th>"
                f"<th>cycle mean minus steady value, O(ε²)</th></tr>{''.join(rows)}</table>"
            )
    return "".join(parts)


def printed_against_derived(records: Sequence[Mapping]) -> str:
    """The paper's printed averaged results (:data:`rom.analysis.paper.PRINTED`) beside the
    engine's for the same motion and output (the §5 settings, constant k_S), both rendered;
    a printed part of a result (its added-mass or k_S-derivative part) or a special case is
    shown with what it is part of, the verdicts being the errata table's below."""
    derived = {
        (r["motion"], r["output"]): r["correction_srepr"]
        for r in records
        if all(r.get(k) == v for k, v in SHOWN.items())
        and r.get("stall_model", "none") == "none"
        and r["suction"] == "constant"
    }
    rows = []
    for eq, f in PRINTED.items():
        theirs = derived.get((f.motion, f.output)) if f.kind == "mean change" else None
        if eq == "5.15":  # Garrick's thrust: (5.14) in potential flow, not a result of its own
            cell = "the potential-flow case of the plunge drag above (errata table)"
        elif theirs:
            cell = f"<div class='formula'>{formula_mathml(theirs)}</div>"
        else:
            cell = html.escape(f"{f.kind} of the {f.motion} {f.output} result (errata table)")
        rows.append(
            f"<tr><td>({eq})</td><td>{html.escape(f.motion)}, {html.escape(f.output)}</td>"
            f"<td><div class='formula'>{expr_mathml(f.expr)}</div>"
            f"<div class='reading'>{html.escape(f.reading)}</div></td><td>{cell}</td></tr>"
        )
    return (
        "<table class='formulas'><tr><th>eq.</th><th>motion, output</th><th>printed</th>"
        f"<th>derived (the engine)</th></tr>{''.join(rows)}</table>"
    )


def _png(path: Path) -> str:
    return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode()


# the columns a reader looks at in the widest tables (the rest stay in the CSV, which the note
# beneath the table names): the URANS change against the main models' and the ranking's errors
SHOWN_COLUMNS = {
    "plunge_validation": (
        "alpha_star_deg",
        "CL_s_cfd",
        "CL_mean_cfd",
        "dCL_cfd",
        "dCL_theory",
        "dCL_rom",
        "dCL_kirchhoff_pchip",
        "dCL_oye_pchip",
        "dCL_hgm_pchip",
        "chi_T_cfd",
        "chi_T_theory",
        "response_period_cycles",
        "urans_case",
    ),
    "regime_validation": (
        "regime",
        "alpha_star_deg",
        "scored",
        "CL_s_cfd",
        "dCL_cfd",
        "dCL_theory",
        "dCL_kirchhoff_pchip",
        "dCL_kirchhoff_pchip_cv",
        "tau1_hat_cv",
        "dCL_oye_pchip",
        "dCL_hgm_pchip",
        "not_scored_because",
    ),
    "model_ranking": (
        "model",
        "lift_curve",
        "fitted_to_urans",
        "cases",
        "rms_dCL",
        "max_abs_dCL",
        "sign_agreement",
        "rms_dCD",
    ),
}
SHOWN_COLUMNS["model_ranking_by_regime"] = ("regime", *SHOWN_COLUMNS["model_ranking"])
SHOWN_COLUMNS["model_ranking_by_mesh"] = (
    "mesh",
    "cells",
    "cases_scored",
    *SHOWN_COLUMNS["model_ranking"],
)
SHOWN_COLUMNS["mesh_validation"] = (
    "mesh",
    *(c for c in SHOWN_COLUMNS["regime_validation"] if c != "regime"),
)

# what a reader sees above a shown column (the CSV keeps its names): the quantity, its source
# and its unit
COLUMN_LABELS = {
    "alpha_star_deg": "α* (°)",
    "CL_s_cfd": "C_L,s, URANS",
    "CL_mean_cfd": "C̄_L, URANS",
    "dCL_cfd": "ΔC̄_L, URANS",
    "dCL_theory": "ΔC̄_L, series (5.13)",
    "dCL_rom": "ΔC̄_L, ROM (4.17)",
    "dCL_kirchhoff_pchip": "ΔC̄_L, stall-aware ROM",
    "dCL_kirchhoff_pchip_cv": "ΔC̄_L, stall-aware ROM, τ̂₁ fitted elsewhere",
    "tau1_hat_cv": "τ̂₁ fitted elsewhere",
    "dCL_oye_pchip": "ΔC̄_L, Øye",
    "dCL_hgm_pchip": "ΔC̄_L, HGM",
    "chi_T_cfd": "χ_T, URANS",
    "chi_T_theory": "χ_T, series (6.2)",
    "response_period_cycles": "response period (cycles)",
    "urans_case": "URANS case",
    "not_scored_because": "not scored because",
    "cases_scored": "cases scored",
    "lift_curve": "lift curve",
    "fitted_to_urans": "fitted to URANS",
    "rms_dCL": "rms ΔC̄_L error",
    "max_abs_dCL": "max |ΔC̄_L error|",
    "sign_agreement": "sign of ΔC̄_L right",
    "rms_dCD": "rms ΔC̄_D error",
}


def _table_html(
    csv: Path, max_rows: int = 60, max_columns: int = 30, link: str | None = None
) -> str:
    """A CSV as an HTML table: its chosen columns (:data:`SHOWN_COLUMNS`) or its first ones,
    cut to its first rows (the CSVs put what a reader looks at first; a note names the file
    that holds the rest, ``link`` its address from the page)."""
    frame = pd.read_csv(csv, comment="#")
    cut = []
    chosen = [c for c in SHOWN_COLUMNS.get(csv.stem, ()) if c in frame]
    if chosen and len(chosen) < frame.shape[1]:
        cut.append(f"{len(chosen)} of {frame.shape[1]} columns")
        frame = frame[chosen]
    if len(frame) > max_rows:
        cut.append(f"first {max_rows} of {len(frame)} rows")
        frame = frame.head(max_rows)
    if frame.shape[1] > max_columns:
        cut.append(f"first {max_columns} of {frame.shape[1]} columns")
        frame = frame.iloc[:, :max_columns]
    whole = f"<a href='{html.escape(link)}'>{csv.name}</a>" if link else csv.name
    note = f"<p class='note'>{'; '.join(cut)}; all in {whole}</p>" if cut else ""
    if link and not cut:
        note = f"<p class='note'>The table as a file: {whole}</p>"
    frame = frame.rename(columns=COLUMN_LABELS)
    return frame.to_html(index=False, float_format=lambda v: f"{v:.4g}", na_rep="–") + note


def _inline(text: str) -> str:
    """A caption as HTML: escaped, its reStructuredText/Markdown literals (``x`` or `x`, as
    the captions files write them) as <code>, never as raw backticks."""
    escaped = html.escape(text)
    return re.sub(r"``?([^`]+?)``?", r"<code>\1</code>", escaped)


def _relative(target: Path, page: Path | None) -> str | None:
    """The address of ``target`` from the page's folder (None without a page)."""
    if page is None:
        return None
    import os

    return Path(os.path.relpath(Path(target).resolve(), Path(page).resolve().parent)).as_posix()


STYLE = """
body{font-family:Georgia,serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;
line-height:1.45}h1{font-size:1.6em}h2{border-bottom:1px solid #aaa;margin-top:2em}
nav{background:#f6f6f6;padding:.5em 1em;border:1px solid #ddd}nav ul{margin:.2em 0}
figure{margin:1.5em 0;page-break-inside:avoid}
figure img{max-width:100%;width:820px;border:1px solid #eee}
figcaption{font-size:.92em;color:#333}table{border-collapse:collapse;font-size:.85em;
margin:.6em 0}td,th{border:1px solid #ccc;padding:3px 6px;vertical-align:top}
th{background:#f0f0f0}table.formulas td{font-size:1.1em}.note{font-size:.85em;color:#555}
math{font-size:1.05em}.formula{overflow-x:auto;max-width:820px}
"""


def front_page(
    title: str, subtitle: str, sections: Sequence[Section], page: Path | None = None
) -> str:
    """The whole page: contents with a link to every section, figure and table, then the
    sections in order.  ``page``: where the page is written, so that each table links to its
    whole CSV (relative to the page)."""
    toc = []
    body = []
    figure_number = table_number = 0
    for s in sections:
        items = [
            f"<li><a href='#{f.anchor}'>{html.escape(f.title)}</a></li>" for f in s.figures
        ] + [f"<li><a href='#{t.anchor}'>{html.escape(t.title)}</a></li>" for t in s.tables]
        sub = f"<ul>{''.join(items)}</ul>" if items else ""
        toc.append(f"<li><a href='#{s.anchor}'>{html.escape(s.title)}</a>{sub}</li>")
        part = [f"<h2 id='{s.anchor}'>{html.escape(s.title)}</h2>"]
        if s.intro:
            part.append(f"<p>{s.intro}</p>")
        part.append(s.html_body)
        for f in s.figures:
            figure_number += 1
            part.append(
                f"<figure id='{f.anchor}'><img src='{_png(f.png)}' alt='{html.escape(f.title)}'>"
                f"<figcaption><b>Figure {figure_number}. {html.escape(f.title)}.</b> "
                f"{_inline(f.caption)}</figcaption></figure>"
            )
        for t in s.tables:
            table_number += 1
            part.append(
                f"<h3 id='{t.anchor}'>Table {table_number}. {html.escape(t.title)}</h3>"
                f"<p class='note'>{_inline(t.caption)}</p>"
                f"{_table_html(t.csv, link=_relative(t.csv, page))}"
            )
        body.append("".join(part))
    return (
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>"
        f"<h1>{html.escape(title)}</h1><p>{subtitle}</p>"
        f"<nav><b>Contents</b><ul>{''.join(toc)}</ul></nav>{''.join(body)}</body></html>"
    )
