"""The derived formulas as files: ``derived.json`` (read back without the engine) and the pages
that show them (LaTeX in the paper's notation, HTML, a LaTeX document).

Rendering lives here and not in :mod:`rom.engine`, so that changing how a formula is shown
re-derives nothing (the engine's source keys its cache).
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import sympy as sp

from ..engine.corrections import OUTPUTS, MeanResult
from ..engine.derive import DeriveOptions, all_options, derive_all, eval_srepr
from ..files import write_atomic
from .notation import latex_names

__all__ = [
    "to_latex",
    "write_all",
    "DerivedFormulas",
    "read_derived",
    "formulas_html",
    "formulas_tex",
]


def to_latex(expr: sp.Expr) -> str:
    """LaTeX with the paper's notation (C''_{L,s} for the second derivative at α*, …)."""
    return sp.latex(expr, symbol_names=latex_names(expr))


def write_all(
    out_dir: Path | str,
    cache: Path | None = None,
    options: list[DeriveOptions] | None = None,
) -> tuple[Path, int]:
    """Derive every option set (``options``: these only) and write ``derived.json`` (a list of
    records) to ``out_dir``.

    Each record holds the steady value and the correction as text, LaTeX and ``srepr`` (the
    exact expression, assumptions included), so that :func:`read_derived` gives the formulas
    without the engine or its cache: the workflow's predictions read this file only.
    ``cache`` is the derivation cache directory (default :func:`rom.engine.derive.cache_dir`).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table = []
    for opts, res in derive_all(list(options or all_options()), directory=cache).items():
        for name, r in res.items():
            table.append(
                {
                    **asdict(opts),
                    "output": name,
                    "steady": str(r.steady),
                    "correction": str(r.correction),
                    "latex": to_latex(r.correction),
                    "steady_srepr": sp.srepr(r.steady),
                    "correction_srepr": sp.srepr(r.correction),
                }
            )
    path = out_dir / "derived.json"
    write_atomic(path, json.dumps(table, indent=1))
    return path, len(table)


class DerivedFormulas:
    """The formulas of a ``derived.json`` (:func:`write_all`), looked up by option set.

    Expressions are rebuilt on first use only (a prediction needs a few of the records).
    """

    def __init__(self, records: list[dict], source: str = "derived.json"):
        self.source = source
        self._records: dict[tuple[str, str], dict] = {}
        for r in records:
            opts = DeriveOptions(**{f: r[f] for f in DeriveOptions.__dataclass_fields__ if f in r})
            self._records[(opts.key(), r["output"])] = r
        self._parsed: dict[str, dict[str, MeanResult]] = {}

    def __call__(self, opts: DeriveOptions) -> dict[str, MeanResult]:
        key = opts.key()
        if key not in self._parsed:
            out = {}
            for name in OUTPUTS:
                r = self._records.get((key, name))
                if r is None:
                    raise KeyError(
                        f"{self.source}: no derived {name} for {opts}; it holds the option "
                        "sets of rom.engine.derive.all_options() (rebuild it with `rom derive` "
                        "or the workflow's derive rule)"
                    )
                out[name] = MeanResult(
                    name, eval_srepr(r["steady_srepr"]), eval_srepr(r["correction_srepr"])
                )
            self._parsed[key] = out
        return self._parsed[key]


def read_derived(path: Path | str) -> DerivedFormulas:
    """The formulas written by :func:`write_all` to ``path``."""
    path = Path(path)
    return DerivedFormulas(json.loads(path.read_text()), source=str(path))


def _stall_label(record: dict) -> str:
    stall = record.get("stall_model", "none")
    return "" if stall == "none" else f", stall model {stall}"


def formulas_html(records: list[dict]) -> str:
    """A self-contained page of the derived corrections (plain text and LaTeX source)."""
    import html

    rows = []
    for r in records:
        label = (
            f"{r['motion']}, {r['output']}, lift dynamics {r['lift_dynamics']}, "
            f"τ_v {r['tau_v']}, k_S {r['suction']}{_stall_label(r)}"
        )
        rows.append(
            f"<tr><td>{html.escape(label)}</td><td><code>{html.escape(r['correction'])}</code>"
            f"</td><td><code>{html.escape(r['latex'])}</code></td></tr>"
        )
    return (
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>Derived corrections</title>"
        "<style>body{font-family:sans-serif;font-size:13px}td{border:1px solid #ccc;"
        "padding:4px;vertical-align:top}code{white-space:pre-wrap}</style></head><body>"
        "<h2>O(ε²) change of the cycle mean (mean − steady), derived by the engine</h2>"
        "<p>Symbols: C_Ls_j = j-th derivative of C<sub>L,s</sub> at α*, x_0_j and k_S_j "
        "likewise, C_Lfs_j of Øye's fully separated lift (a curve of x0); A_alpha, H, k, "
        "phi the motion (3.1); G_re, G_im the lift transfer function "
        "at the reduced frequency.</p><table><tr><th>case</th><th>correction</th>"
        "<th>LaTeX</th></tr>" + "".join(rows) + "</table></body></html>"
    )


def formulas_tex(records: list[dict]) -> str:
    """The derived corrections as a LaTeX document (one equation per case)."""
    lines = [
        r"\documentclass{article}",
        r"\usepackage{amsmath,geometry}",
        r"\geometry{margin=1.5cm}",
        r"\begin{document}",
        r"\section*{Derived $O(\epsilon^2)$ changes of the cycle means (mean $-$ steady)}",
    ]
    for r in records:
        label = (
            f"{r['motion']}, {r['output']}, lift dynamics {r['lift_dynamics']}, "
            f"$\\tau_v$ {r['tau_v']}, $k_S$ {r['suction']}{_stall_label(r)}"
        )
        lines += [rf"\paragraph{{{label}}}", r"\begin{multline*}", r["latex"], r"\end{multline*}"]
    lines.append(r"\end{document}")
    return "\n".join(lines) + "\n"
