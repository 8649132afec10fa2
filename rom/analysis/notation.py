"""The paper's notation for the engine's symbols, in LaTeX (the formulas page) and presentation
MathML (the report): one table, so that a symbol is written the same way everywhere.

Not in :mod:`rom.engine`: changing how a formula is shown re-derives nothing.
"""

from __future__ import annotations

import sympy as sp

from ..engine.model import SYM

__all__ = ["CURVES", "SYMBOLS", "derivative_symbol", "latex_names", "mathml_name"]

# a steady curve of the polar: its LaTeX, and its MathML base letter and subscript
CURVES = {
    "C_Ls": ("C_{L,s}", ("C", "L,s")),
    "x_0": ("x_0", ("x", "0")),
    "k_S": ("k_S", ("k", "S")),
    "C_Lfs": ("C_{L,fs}", ("C", "L,fs")),
}
# the other symbols of the derived formulas: LaTeX (None: SymPy's own) and MathML
SYMBOLS = {
    SYM.alpha_star: (r"\alpha^*", "<msup><mi>α</mi><mo>*</mo></msup>"),
    SYM.A_alpha: (r"A_\alpha", "<msub><mi>A</mi><mi>α</mi></msub>"),
    SYM.phi: (None, "<mi>φ</mi>"),
    SYM.mu_v: (r"\mu_v", "<msub><mi>μ</mi><mi>v</mi></msub>"),
    SYM.k_hf: (r"k_{hf}", "<msub><mi>k</mi><mi>hf</mi></msub>"),
    SYM.k_ad: (r"k_{\dot\alpha}", "<msub><mi>k</mi><mover><mi>α</mi><mo>˙</mo></mover></msub>"),
    SYM.tau_1_hat: (r"\hat\tau_1", "<msub><mover><mi>τ</mi><mo>^</mo></mover><mn>1</mn></msub>"),
    SYM.tau_2_hat: (r"\hat\tau_2", "<msub><mover><mi>τ</mi><mo>^</mo></mover><mn>2</mn></msub>"),
    SYM.tau_v_hat: (r"\hat\tau_v", "<msub><mover><mi>τ</mi><mo>^</mo></mover><mi>v</mi></msub>"),
    SYM.G_re: (r"\operatorname{Re}G(ik)", "<mrow><mi>Re</mi><mi>G</mi></mrow>"),
    SYM.G_im: (r"\operatorname{Im}G(ik)", "<mrow><mi>Im</mi><mi>G</mi></mrow>"),
}
_BY_NAME = {sym.name: marks for sym, marks in SYMBOLS.items()}


def derivative_symbol(sym: sp.Symbol) -> tuple[str, int] | None:
    """(curve, j) of a symbol standing for the j-th derivative at α* of a polar curve
    (``C_Ls_2`` → ("C_Ls", 2); the :data:`CURVES`), else None: the inverse of
    ``SYM.derivative``."""
    base, _, order = sym.name.rpartition("_")
    return (base, int(order)) if base in CURVES and order.isdigit() else None


def latex_names(expr: sp.Expr) -> dict[sp.Symbol, str]:
    """LaTeX for the symbols of ``expr``: C''_{L,s} for the second derivative at α*, …"""
    names: dict[sp.Symbol, str] = {}
    for sym in expr.free_symbols:
        if (d := derivative_symbol(sym)) is not None:
            base, order = d
            primes = "'" * order if order <= 3 else f"^{{({order})}}"
            names[sym] = f"{CURVES[base][0]}{primes}"
    names.update({sym: latex for sym, (latex, _) in SYMBOLS.items() if latex is not None})
    return names


def _derivative_mathml(base: str, sub: str, order: int) -> str:
    marks = {0: "", 1: "′", 2: "″", 3: "‴"}
    mark = marks.get(order, f"({order})")
    sub_ml = "".join(
        f"<mi>{c}</mi>" if c.isalpha() else f"<mn>{c}</mn>" if c.isdigit() else f"<mo>{c}</mo>"
        for c in sub
    )
    if not mark:
        return f"<msub><mi>{base}</mi><mrow>{sub_ml}</mrow></msub>"
    return f"<msubsup><mi>{base}</mi><mrow>{sub_ml}</mrow><mo>{mark}</mo></msubsup>"


def mathml_name(sym: sp.Symbol) -> str | None:
    """Presentation MathML of one symbol in the paper's notation (C_L,s″ for ``C_Ls_2``), or
    None where MathML's own rendering of its name is kept."""
    if (d := derivative_symbol(sym)) is not None:
        return _derivative_mathml(*CURVES[d[0]][1], d[1])
    if sym.name in CURVES:
        return _derivative_mathml(*CURVES[sym.name][1], 0)
    marks = _BY_NAME.get(sym.name)
    return marks[1] if marks else None
