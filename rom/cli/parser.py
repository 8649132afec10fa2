"""The ``rom`` command line's parser: its subcommands, flags, their types and defaults (the
vocabulary and defaults are :mod:`rom.parameters`'s, so that parsing loads no SymPy, SciPy,
pandas or matplotlib).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..analysis.provenance import package_version
from ..parameters import (
    AVERAGING_METHODS,
    DEFAULT_K,
    DEFAULT_SUCTION,
    FIT_CHOICES,
    FIT_RANGE_DEG,
    LIFT_DYNAMICS_CHOICES,
    MOTIONS,
    OUTPUTS,
    OYE_TAU_HAT,
    ROUTES,
    STALL_MODEL_CHOICES,
    SUCTION_CHOICES,
    TAU_V_SCALINGS,
    TRUNCATIONS,
    ROMConstants,
)
from .types import axis, finite, fraction, nonnegative, nonnegative_int, positive, positive_int

__all__ = ["build_parser", "GRID_AXES"]


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit status 2 (no usage dump, no traceback)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def _add_polar_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--polar",
        type=Path,
        required=True,
        help="polar file: CSV alpha_deg,cl,cd[,cm], XFOIL .pol, or AeroDyn table",
    )
    p.add_argument(
        "--mirror",
        action="store_true",
        help="symmetric airfoil: complete the polar by symmetry where it has no data",
    )
    p.add_argument(
        "--fit-range-deg",
        type=finite,
        nargs=2,
        metavar=("LO", "HI"),
        default=FIT_RANGE_DEG,
        help="angles of the polar that are fitted (default: %(default)s)",
    )
    p.add_argument(
        "--smoothing",
        type=positive,
        default=None,
        help="smoothing parameter of the C_L,s spline (default: GCV)",
    )
    p.add_argument(
        "--fit",
        choices=FIT_CHOICES,
        default="gcv",
        help="the lift curve: gcv (smoothing spline), weighted (the same, each point weighted "
        "by 1/cl_std², the polar's cl_std column) or pchip (through the points, no C″: not for "
        "--method series) (default: %(default)s)",
    )
    p.add_argument(
        "--cd-friction",
        type=nonnegative,
        default=None,
        help="skin-friction drag C_D,f of (5.16) (default: the drag at zero lift)",
    )


def _add_motion_args(p: argparse.ArgumentParser, grid: bool = False) -> None:
    """The motion and the ROM's constants; with ``grid``, --alpha-deg, --k and
    --plunge-aeff-deg take lists (a,b,c) or ranges (lo:hi:step) as well as one value."""
    d = ROMConstants()
    more = "; a list a,b,c or a range lo:hi:step gives a grid of cases" if grid else ""
    p.add_argument(
        "--alpha-deg",
        type=axis(finite) if grid else finite,
        required=True,
        help=f"mean angle of attack α* (degrees){more}",
    )
    p.add_argument(
        "--plunge-H",
        type=nonnegative,
        default=0.0,
        help="plunge amplitude H per half chord b, (3.1) (default: %(default)s)",
    )
    p.add_argument(
        "--plunge-aeff-deg",
        type=axis(nonnegative) if grid else nonnegative,
        default=None,
        help=f"alternatively, the plunge's effective-angle amplitude arctan(Hk){more}",
    )
    p.add_argument(
        "--pitch-amplitude-deg",
        type=nonnegative,
        default=0.0,
        help="pitch amplitude A_α of (3.1), degrees (default: %(default)s)",
    )
    p.add_argument("--phase-deg", type=finite, default=0.0, help="plunge phase φ of (3.1)")
    p.add_argument(
        "--k",
        type=axis(positive) if grid else positive,
        default=[DEFAULT_K] if grid else DEFAULT_K,
        help=f"reduced frequency ωb/U (default: {DEFAULT_K:g}){more}",
    )
    p.add_argument(
        "--khf",
        type=nonnegative,
        default=d.k_hf,
        help="high-frequency lift gain (default: %(default)s)",
    )
    p.add_argument(
        "--k-alphadot",
        type=finite,
        default=None,
        help="rotational circulation coefficient (default: π(1 − 2a), potential flow)",
    )
    p.add_argument(
        "--hinge-a",
        type=finite,
        default=d.hinge_a,
        help="pitch axis a·b behind mid-chord (default: %(default)s, quarter chord)",
    )
    p.add_argument(
        "--mu-v", type=nonnegative, default=d.mu_v, help="added mass / πρb² (default: %(default)s)"
    )
    p.add_argument(
        "--stall-model",
        choices=STALL_MODEL_CHOICES,
        default=d.stall_model,
        help="none: the circulatory lift of the static curve C_L,s(α_eff), the paper's; "
        "kirchhoff: Kirchhoff's lift (4.15) at the lagged separation x_s (a delayed stall; "
        "its lag is --tau1-hat); oye: Øye's x_s C_L,att + (1 - x_s) C_L,fs at that x_s; the "
        "O(ε²) series of both is derived too, for the pure motions (default: %(default)s)",
    )
    p.add_argument(
        "--tau-v-hat",
        type=nonnegative,
        default=None,
        help="added-mass lag Uτ_v/b; 0: algebraic law x_v = a_1/2; "
        "omitted: the paper's finite lag (no added mass at O(ε²))",
    )
    p.add_argument(
        "--tau1-hat",
        type=positive,
        default=d.tau1_hat,
        help="Goman–Khrabrov lag (default: %(default)s)",
    )
    p.add_argument(
        "--tau2-hat",
        type=nonnegative,
        default=d.tau2_hat,
        help="Goman–Khrabrov delay (default: %(default)s)",
    )
    p.add_argument(
        "--lift-dynamics",
        choices=LIFT_DYNAMICS_CHOICES,
        default=d.lift_dynamics,
        help="paper: G(iω) → k_hf; convective: R.T. Jones' Wagner approximation at k",
    )
    p.add_argument(
        "--suction",
        choices=SUCTION_CHOICES,
        default=DEFAULT_SUCTION,
        help="k_S(α) from the polar (default) or its constant value at α*",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")


def _version() -> str:
    """The installed distribution's version (and the source it runs from)."""
    return f"{package_version()} ({Path(__file__).resolve().parent.parent})"


_DESCRIPTION = """\
Cycle-mean lift, drag and separation of a pitching-plunging airfoil from its steady polar:
the averaging analysis of Taha et al. (J. Fluid Mech. 2021, doi:10.1017/jfm.2021.826), the
formulas its symbolic engine derives, the time-periodic ROM they average, and its check by
simulation."""
# what `rom --help` shows a user first: one command per subcommand, on the shipped polar
_EXAMPLES = """examples:
  rom derive --motion plunge --output lift
  rom averaged --polar resources/polars/naca0012_re700000_sheldahl1981.csv --mirror \\
      --alpha-deg 12 --plunge-aeff-deg 5 --k 0.5 --json
  rom simulate --polar resources/polars/naca0012_re700000_sheldahl1981.csv --mirror \\
      --alpha-deg 12 --plunge-aeff-deg 5 --k 0.5 --json
  rom verify --quick --out rom-verification

'rom SUBCOMMAND --help' lists a subcommand's flags; README.md explains each."""


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="rom",
        description=_DESCRIPTION,
        epilog=_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    d = sub.add_parser(
        "derive",
        help="print a derived cycle-mean correction",
        description="Derive the O(ε²) change of the cycle-mean lift, drag or separation "
        "with the project's symbolic engine (VOC pullback, averaging).",
    )
    d.add_argument("--motion", choices=MOTIONS, default="plunge")
    d.add_argument("--output", choices=OUTPUTS, default="lift")
    d.add_argument("--lift-dynamics", choices=LIFT_DYNAMICS_CHOICES, default="paper")
    d.add_argument("--tau-v", choices=TAU_V_SCALINGS, default="finite")
    d.add_argument(
        "--suction",
        choices=SUCTION_CHOICES,
        default="alpha",
        help="k_S constant or k_S(alpha_eff) (default: alpha)",
    )
    d.add_argument(
        "--truncation",
        choices=TRUNCATIONS,
        default="second",
        help="'first' reproduces the paper's first-order averaging",
    )
    d.add_argument("--route", choices=ROUTES, default="voc")
    d.add_argument("--order", type=positive_int, default=2, help="order n of the lift dynamics")
    d.add_argument(
        "--stall-model",
        choices=STALL_MODEL_CHOICES,
        default="none",
        help="none: the paper's ROM; kirchhoff or oye: the lift through the lagged separation "
        "x_s, Kirchhoff's (4.15) or Øye's form (the series adds the delayed-stall term, "
        "printed too; pure motions in seconds, the combined one in minutes) "
        "(default: %(default)s)",
    )
    d.add_argument("--format", choices=("text", "latex", "json"), default="text")
    d.add_argument(
        "--all", action="store_true", help="derive every motion/option set and write them to --out"
    )
    d.add_argument("--out", type=Path, help="directory for --all (JSON and LaTeX)")
    d.add_argument("--no-cache", action="store_true")
    a = sub.add_parser(
        "averaged",
        help="cycle-mean lift, drag, separation predicted for a polar",
        description="Evaluate the engine's derived O(ε²) corrections for a static polar.",
    )
    _add_polar_args(a)
    _add_motion_args(a, grid=True)
    a.add_argument(
        "--csv",
        type=Path,
        default=None,
        help="a grid's table to this CSV (with FILE.provenance.json beside it); without it, "
        "a grid is printed as CSV",
    )
    a.add_argument(
        "--method",
        choices=AVERAGING_METHODS,
        default="series",
        help="series: the derived O(ε²) formulas (5.13)-(5.23), the paper's; finite: averaging "
        "at the actual amplitude, the ROM's periodic response harmonic by harmonic "
        "(default: %(default)s)",
    )
    a.add_argument(
        "--bootstrap",
        type=nonnegative_int,
        default=None,
        help="add the uncertainty band of each mean (keys <key>_lo, <key>_hi) over an ensemble "
        "of fits: this many wild-bootstrap copies of the polar's points, each fitted by every "
        "choice the method can use (0: the fit choices alone; default: no bands)",
    )
    a.add_argument(
        "--band-level",
        type=fraction,
        default=0.9,
        help="central fraction of the ensemble a band spans (default: %(default)s)",
    )
    a.add_argument("--seed", type=nonnegative_int, default=0, help="of the bootstrap's signs")
    sm = sub.add_parser(
        "simulate",
        help="cycle means of the periodic orbit of the ROM for a polar",
        description="Integrate the time-periodic ROM (4.17) to its periodic orbit.",
    )
    _add_polar_args(sm)
    _add_motion_args(sm)
    sm.add_argument(
        "--eps",
        type=positive,
        default=1.0,
        help="U = 1/ε (b = 1): moves the paper scaling's fixed poles (default: %(default)s)",
    )
    r = sub.add_parser(
        "reference-model",
        help="cycle-mean lift of an engineering dynamic-stall model on the same polar",
        description="Øye's dynamic-stall model (1991; Hansen, Gaunaa & Madsen 2004 form) or "
        "Hansen, Gaunaa & Madsen's four-state Beddoes-Leishman-type model (Risø-R-1354, 2004; "
        "its published constants) for plunging on the quasi-steady effective angle: the "
        "periodic state, its mean lift.",
    )
    _add_polar_args(r)
    r.add_argument(
        "--model",
        choices=["oye", "hgm"],
        default="oye",
        help="oye: Øye (1991); hgm: Hansen, Gaunaa & Madsen (2004) (default: %(default)s)",
    )
    r.add_argument("--alpha-deg", type=finite, required=True, help="mean angle of attack α*")
    r.add_argument("--plunge-H", type=nonnegative, default=0.0, help="plunge amplitude H / b")
    r.add_argument("--plunge-aeff-deg", type=nonnegative, default=None, help="or its arctan(Hk)")
    r.add_argument("--k", type=positive, default=DEFAULT_K, help="reduced frequency ωb/U")
    r.add_argument(
        "--tau1-hat",
        type=nonnegative,
        default=OYE_TAU_HAT,
        help="the separation lag Uτ/b (Øye's τ, HGM's T_f; default: %(default)s, the "
        "published 3 c/U of both)",
    )
    r.add_argument("--json", action="store_true", help="print one JSON object")
    f = sub.add_parser("fit", help="fitted curves of a polar on a grid")
    _add_polar_args(f)
    f.add_argument("--json", action="store_true")
    f.add_argument("--csv", type=Path, help="write the fitted curves to this CSV")
    f.add_argument("--step-deg", type=positive, default=0.25)
    v = sub.add_parser(
        "verify",
        help="run the eps -> 0 verification study against brute-force simulation",
        description="Simulate the time-periodic ROM for a decreasing sequence of eps in the "
        "scaling (5.2) and compare the cycle means with the derived and printed formulas.",
    )
    v.add_argument(
        "--out",
        type=Path,
        default=Path("rom-verification"),
        help="directory of the tables and figure (default: %(default)s; not the workflow's "
        "results/, which only the workflow writes)",
    )
    v.add_argument(
        "--quick", action="store_true", help="a small subset (two curves, three motions)"
    )
    return parser


GRID_AXES = ("alpha_deg", "k", "plunge_aeff_deg")
