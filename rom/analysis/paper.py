"""The paper's printed formulas, kept only as references to compare the derivation against.

Nothing in the product computes with these: predictions come from :mod:`rom.engine.derive`.
Each entry is transcribed as printed in the PDF-extracted text (garbled symbols included, with
the reading stated), tagged with its equation number.  ``docs/errata.md`` gives the verdict on each.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..engine.model import SYM

__all__ = ["PrintedFormula", "PRINTED", "printed", "URANSClaim", "URANS_CLAIMS"]

s = SYM
al = s.alpha_star
C0, C1, C2 = (s.derivative("C_Ls", k) for k in range(3))
X2 = s.derivative("x_0", 2)
K0, K1, K2 = (s.derivative("k_S", k) for k in range(3))
A, H, k, phi = s.A_alpha, s.H, s.k, s.phi
khf, kad, a, mu = s.k_hf, s.k_ad, s.a, s.mu_v
pi = sp.pi


@dataclass(frozen=True)
class PrintedFormula:
    """One printed result: the cycle-mean change of ``output`` for ``motion``.

    ``expr`` is the printed O(ε²) change (mean minus steady value) unless ``kind`` says
    otherwise; ``reading`` records how garbled symbols were read.
    """

    equation: str
    output: str
    motion: str
    expr: sp.Expr
    reading: str = ""
    kind: str = "mean change"


PRINTED: dict[str, PrintedFormula] = {
    "5.13": PrintedFormula(
        "5.13",
        "lift",
        "combined",
        sp.Rational(1, 4) * (H**2 * k**2 + khf * A**2) * C2,
        "printed 'k_lf' is read as k_hf (no k_lf is defined); no cross term is printed",
    ),
    "5.14": PrintedFormula(
        "5.14",
        "drag",
        "plunge",
        H**2 * k**2 / 4 * (C2 * sp.tan(al) - K0 / (2 * pi**2) * (C0 * C2 + khf**2 * C0**2)),
        "printed with C_L,s² in the last term (the text calls it proportional to C'_L,s)",
    ),
    "5.15": PrintedFormula(
        "5.15",
        "drag",
        "plunge",
        -pi * H**2 * k**2 * (s.G_re**2 + s.G_im**2),
        "Garrick's C_T = π H² k² |C(k)|², as a drag change −C_T for k_S = C'_L,s = 2π, C'' = 0",
    ),
    "5.18": PrintedFormula(
        "5.18",
        "drag",
        "plunge",
        -(H**2) * k**2 / 4 * (C0 / pi**2 * (khf * K1 * C1 + K2 * C0 / 4)),
        "the k_S-derivative part Δχ_T, written as its drag change −(H²k²/4) Δχ_T",
        kind="k_S-derivative part of the mean change",
    ),
    "5.19": PrintedFormula(
        "5.19",
        "drag",
        "pitch",
        A**2
        / 4
        * (
            2 * (C0 * sp.tan(al) + khf * C1) / sp.cos(al) ** 2
            + khf * C2 * sp.tan(al)
            - K0
            / (2 * pi**2)
            * (khf * C0 * C2 + khf**2 * C0**2 + k**2 * (khf * kad * (khf * kad - 2 * pi) + pi**2))
            - C0 / pi**2 * (khf * K1 * C1 + K0 * C0 / 4)
        ),
        "as printed: C_L,s² (not C'²) and k_S (not k_S'') in the last term",
    ),
    "5.20": PrintedFormula(
        "5.20",
        "separation",
        "combined",
        k**2 / 4 * X2 * (H**2 + A**2 * s.tau_2_hat**2),
        "no cross term is printed",
    ),
    "5.22": PrintedFormula(
        "5.22",
        "lift",
        "combined",
        pi / 4 * mu * k**2 * A * (H * sp.sin(2 * al) * sp.sin(phi) - 2 * a * A * sp.sin(al)),
        "added-mass part only (τ_v = 0)",
        kind="added-mass part of the mean change",
    ),
    "5.23": PrintedFormula(
        "5.23",
        "drag",
        "combined",
        -pi / 2 * mu * k**2 * A * (H * sp.cos(al) ** 2 * sp.sin(phi) - a * A * sp.cos(al)),
        "added-mass part only (τ_v = 0)",
        kind="added-mass part of the mean change",
    ),
}

# Printed model rows and inputs, for the errata of the model itself.
PRINTED_MODEL = {
    "4.17 x_v drift": -(s.x_v + (s.U * sp.cos(s.alpha) - s.hdot * sp.sin(s.alpha)) * s.alphadot)
    / s.tau_v,
    "4.17 g_alpha x_v": s.a * s.b / s.tau_v,
    "4.17 g_h x_v": sp.cos(s.alpha) / s.tau_v,
    "5.1 u_alpha": s.omega**2 * A * sp.cos(s.omega * sp.Symbol("t")),
    "5.12 factor": sp.Rational(1, 2),
}


def printed(equation: str) -> PrintedFormula:
    """The printed formula of ``equation`` (e.g. ``"5.14"``)."""
    try:
        return PRINTED[equation]
    except KeyError:
        raise KeyError(f"no printed formula {equation!r}; known: {sorted(PRINTED)}") from None


def printed_prediction(motion: str, output: str, tau_v: str, suction: str) -> sp.Expr:
    """What the paper's printed formulas predict for the mean change of ``output``.

    Plunge drag is (5.14) + (5.18), pitch drag (5.19), lift (5.13), separation (5.20); a combined
    motion adds the pure parts (the paper calls coupled effects higher order); τ_v = 0 adds the
    added-mass terms (5.22), (5.23).  Constant suction sets k_S' = k_S'' = 0 and reads the
    printed k_S as the constant.
    """
    pure = {"plunge": {A: 0}, "pitch": {H: 0}, "combined": {}}[motion]
    if output == "lift":
        expr = PRINTED["5.13"].expr
        if tau_v == "zero":
            expr = expr + PRINTED["5.22"].expr
    elif output == "drag":
        expr = sp.Integer(0)
        if motion in ("plunge", "combined"):
            expr = expr + PRINTED["5.14"].expr + PRINTED["5.18"].expr
        if motion in ("pitch", "combined"):
            expr = expr + PRINTED["5.19"].expr
        if tau_v == "zero":
            expr = expr + PRINTED["5.23"].expr
    elif output == "separation":
        expr = PRINTED["5.20"].expr
    else:
        raise ValueError(f"unknown output {output!r}")
    expr = expr.subs(pure)
    if suction == "constant":
        expr = expr.subs({K1: 0, K2: 0}).subs(K0, s.k_S)
    return sp.expand(expr)


@dataclass(frozen=True)
class URANSClaim:
    """A result the paper states for its URANS study (§6, FLUENT, NACA 0012, R = 500 K, plunging
    with k = 0.5 and A_eff = 5°), to set our own URANS campaign against."""

    key: str
    statement: str
    section: str
    percent: float | None = None  # the stated mean-lift change, where the paper gives one


URANS_CLAIMS = (
    URANSClaim(
        "lift_20",
        "mean lift +40.6 % when plunging about α* = 20° (C''_L,s > 0)",
        "§6, Fig. 9",
        40.6,
    ),
    URANSClaim(
        "lift_15",
        "mean lift −5 % when plunging about α* = 15° (C''_L,s < 0)",
        "§6, Fig. 9",
        -5.0,
    ),
    URANSClaim("lift_0", "almost no change of the mean lift about α* = 0°", "§6, Fig. 9"),
    URANSClaim(
        "drag_peak", "largest mean-drag rise over 0 ≤ α* ≤ 20° at α* = 16°, 17°", "§5.2, Fig. 14"
    ),
    URANSClaim("thrust_pre_stall", "thrust (χ_T > 0) below stall, up to α* = 14°", "§5.2, Fig. 14"),
    URANSClaim("thrust_18", "thrust again at α* = 18° (χ_T recovers past stall)", "§5.2, Fig. 14"),
    URANSClaim(
        "lev",
        "a leading-edge vortex forms over the cycle at α* = 20°, not at 15°",
        "§6, Figs 11-13",
    ),
)
