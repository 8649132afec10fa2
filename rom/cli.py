"""Command line of the averaging analysis: rom derive (the O(ε²) corrections from the
symbolic engine), rom fit (a polar's fitted curves), rom averaged (cycle means of a polar: the
series or the finite-amplitude average, with the verdict on each), rom simulate (the ROM's
periodic orbit), rom reference-model (Øye's and HGM's dynamic-stall models) and rom verify
(the ε → 0 study against simulation)."""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

# only the vocabulary at import: `rom --help`, `--version` and a refused flag answer without
# loading sympy, scipy, pandas or matplotlib (each command imports what it computes with)
from .analysis.provenance import DISTRIBUTION, package_version
from .parameters import (
    AVERAGING_METHODS,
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
    plunge_amplitude,
)

__all__ = ["main", "build_parser", "DISTRIBUTION"]


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit status 2 (no usage dump, no traceback)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def _integer_at_least(minimum: int):
    """An argparse type: an integer >= ``minimum``, with a one-line message otherwise."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {value}")
        return value

    return parse


_positive_int = _integer_at_least(1)
_nonnegative_int = _integer_at_least(0)


def _fraction(text: str) -> float:
    value = _finite(text)
    if not 0.0 < value < 1.0:
        raise argparse.ArgumentTypeError(f"must lie strictly between 0 and 1, got {value:g}")
    return value


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def _axis(kind):
    """An argparse type: one value, a list ``a,b,c`` or a range ``lo:hi:step`` (both ends
    included) of values of ``kind`` (a type function); a list of floats."""

    def parse(text: str) -> list[float]:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise argparse.ArgumentTypeError(f"a range is lo:hi:step, got {text!r}")
            lo, hi, step = (_finite(x) for x in parts)
            if step <= 0 or hi < lo:
                raise argparse.ArgumentTypeError(
                    f"range {text!r}: needs lo <= hi and step > 0, e.g. 0:20:0.5"
                )
            n = math.floor((hi - lo) / step + 1e-9) + 1
            if n > 100_000:
                raise argparse.ArgumentTypeError(f"range {text!r}: {n} values, at most 100000")
            values = [lo + i * step for i in range(n)]
        else:
            values = [_finite(x) for x in text.split(",") if x.strip()]
        return [kind(repr(v)) for v in values]

    return parse


def _nonnegative(text: str) -> float:
    value = _finite(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value:g}")
    return value


def _positive(text: str) -> float:
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {value:g}")
    return value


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
        type=_finite,
        nargs=2,
        metavar=("LO", "HI"),
        default=FIT_RANGE_DEG,
        help="angles of the polar that are fitted (default: %(default)s)",
    )
    p.add_argument(
        "--smoothing",
        type=_positive,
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
        type=_nonnegative,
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
        type=_axis(_finite) if grid else _finite,
        required=True,
        help=f"mean angle of attack α* (degrees){more}",
    )
    p.add_argument(
        "--plunge-H",
        type=_nonnegative,
        default=0.0,
        help="plunge amplitude H per half chord b, (3.1) (default: %(default)s)",
    )
    p.add_argument(
        "--plunge-aeff-deg",
        type=_axis(_nonnegative) if grid else _nonnegative,
        default=None,
        help=f"alternatively, the plunge's effective-angle amplitude arctan(Hk){more}",
    )
    p.add_argument(
        "--pitch-amplitude-deg",
        type=_nonnegative,
        default=0.0,
        help="pitch amplitude A_α of (3.1), degrees (default: %(default)s)",
    )
    p.add_argument("--phase-deg", type=_finite, default=0.0, help="plunge phase φ of (3.1)")
    p.add_argument(
        "--k",
        type=_axis(_positive) if grid else _positive,
        default=[0.5] if grid else 0.5,
        help=f"reduced frequency ωb/U (default: 0.5){more}",
    )
    p.add_argument(
        "--khf",
        type=_finite,
        default=d.k_hf,
        help="high-frequency lift gain (default: %(default)s)",
    )
    p.add_argument(
        "--k-alphadot",
        type=_finite,
        default=None,
        help="rotational circulation coefficient (default: π(1 − 2a), potential flow)",
    )
    p.add_argument(
        "--hinge-a",
        type=_finite,
        default=d.hinge_a,
        help="pitch axis a·b behind mid-chord (default: %(default)s, quarter chord)",
    )
    p.add_argument(
        "--mu-v", type=_finite, default=d.mu_v, help="added mass / πρb² (default: %(default)s)"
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
        type=_nonnegative,
        default=None,
        help="added-mass lag Uτ_v/b; 0: algebraic law x_v = a_1/2; "
        "omitted: the paper's finite lag (no added mass at O(ε²))",
    )
    p.add_argument(
        "--tau1-hat",
        type=_positive,
        default=d.tau1_hat,
        help="Goman–Khrabrov lag (default: %(default)s)",
    )
    p.add_argument(
        "--tau2-hat",
        type=_finite,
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
    return f"{package_version()} ({Path(__file__).resolve().parent})"


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rom", description=__doc__)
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
    d.add_argument("--order", type=_positive_int, default=2, help="order n of the lift dynamics")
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
        type=_nonnegative_int,
        default=None,
        help="add the uncertainty band of each mean (keys <key>_lo, <key>_hi) over an ensemble "
        "of fits: this many wild-bootstrap copies of the polar's points, each fitted by every "
        "choice the method can use (0: the fit choices alone; default: no bands)",
    )
    a.add_argument(
        "--band-level",
        type=_fraction,
        default=0.9,
        help="central fraction of the ensemble a band spans (default: %(default)s)",
    )
    a.add_argument("--seed", type=_nonnegative_int, default=0, help="of the bootstrap's signs")
    sm = sub.add_parser(
        "simulate",
        help="cycle means of the periodic orbit of the ROM for a polar",
        description="Integrate the time-periodic ROM (4.17) to its periodic orbit.",
    )
    _add_polar_args(sm)
    _add_motion_args(sm)
    sm.add_argument(
        "--eps",
        type=_positive,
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
    r.add_argument("--alpha-deg", type=_finite, required=True, help="mean angle of attack α*")
    r.add_argument("--plunge-H", type=_nonnegative, default=0.0, help="plunge amplitude H / b")
    r.add_argument("--plunge-aeff-deg", type=_nonnegative, default=None, help="or its arctan(Hk)")
    r.add_argument("--k", type=_positive, default=0.5, help="reduced frequency ωb/U")
    r.add_argument(
        "--tau1-hat",
        type=_nonnegative,
        default=OYE_TAU_HAT,
        help="the separation lag Uτ/b (Øye's τ, HGM's T_f; default: %(default)s, the "
        "published 3 c/U of both)",
    )
    r.add_argument("--json", action="store_true", help="print one JSON object")
    f = sub.add_parser("fit", help="fitted curves of a polar on a grid")
    _add_polar_args(f)
    f.add_argument("--json", action="store_true")
    f.add_argument("--csv", type=Path, help="write the fitted curves to this CSV")
    f.add_argument("--step-deg", type=_positive, default=0.25)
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


def _load_fit(args: argparse.Namespace):
    from .polars.fits import load_fit

    spec = {
        "mirror": args.mirror,
        "fit_range_deg": args.fit_range_deg,
        "smoothing": args.smoothing,
        "cd_friction": args.cd_friction,
        "fit": args.fit,
    }
    return load_fit(args.polar, spec, range_name="--fit-range-deg")


def _plunge_H(args: argparse.Namespace) -> float:
    """The plunge amplitude H of --plunge-H or --plunge-aeff-deg (one of them), after refusing
    a motion with no amplitude at all: its cycle means are the steady values, which a user who
    forgot the amplitude would take for a prediction."""
    H = args.plunge_H
    if args.plunge_aeff_deg is not None:
        if H:
            raise ValueError("give --plunge-H or --plunge-aeff-deg, not both")
        H = plunge_amplitude(args.k, args.plunge_aeff_deg)
    if H == 0 and getattr(args, "pitch_amplitude_deg", 0.0) == 0:
        pitch = ", --pitch-amplitude-deg" if hasattr(args, "pitch_amplitude_deg") else ""
        raise ValueError(
            f"no oscillation: --plunge-aeff-deg, --plunge-H{pitch} are all 0 or not given, so "
            "every mean would be the steady value; give an amplitude, e.g. --plunge-aeff-deg 5"
        )
    return H


def _kinematics(args: argparse.Namespace):
    from .analysis.predict import Kinematics, ROMSettings

    _single(args)
    H = _plunge_H(args)
    kin = Kinematics(args.alpha_deg, H, args.pitch_amplitude_deg, args.phase_deg, args.k)
    settings = ROMSettings(
        k_hf=args.khf,
        lift_dynamics=args.lift_dynamics,
        hinge_a=args.hinge_a,
        k_alphadot=args.k_alphadot,
        mu_v=args.mu_v,
        tau_v_hat=args.tau_v_hat,
        tau1_hat=args.tau1_hat,
        tau2_hat=args.tau2_hat,
        suction=args.suction,
        stall_model=args.stall_model,
    )
    return kin, settings


def _print_record(rec: dict, as_json: bool) -> None:
    clean = {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in rec.items()}
    if as_json:
        print(json.dumps(clean))
        return
    for k, v in clean.items():
        if isinstance(v, float):
            print(f"{k:>22s}  {v:.6g}")
        elif isinstance(v, list) and k == "validity_reasons":  # one reason a line
            print(f"{k:>22s}  {v[0] if v else '(none)'}")
            for reason in v[1:]:
                print(f"{'':>22s}  {reason}")
        else:
            print(f"{k:>22s}  {v}")


GRID_AXES = ("alpha_deg", "k", "plunge_aeff_deg")


def _grid_axes(args: argparse.Namespace) -> bool:
    """Whether `rom averaged` asks for a grid (an axis of more than one value); a single value
    of each axis is put back as a number (the one-case record, unchanged)."""
    grid = any(
        isinstance(getattr(args, a), list) and len(getattr(args, a)) > 1 for a in GRID_AXES
    )
    if not grid:
        _single(args)
    return grid


def _single(args: argparse.Namespace) -> None:
    """Each grid axis of one value as that value (`rom averaged` parses them as lists)."""
    for a in GRID_AXES:
        v = getattr(args, a, None)
        if isinstance(v, list) and len(v) <= 1:
            setattr(args, a, v[0] if v else None)


def _cmd_grid(args: argparse.Namespace) -> int:
    from .analysis.grid import prediction_grid
    from .analysis.provenance import prediction_provenance

    if args.plunge_H or args.pitch_amplitude_deg:
        raise ValueError(
            "a grid is of plunging by its amplitude: give --plunge-aeff-deg (a list or range), "
            "not --plunge-H or --pitch-amplitude-deg"
        )
    if args.plunge_aeff_deg is None or not any(args.plunge_aeff_deg):
        raise ValueError("no oscillation: give --plunge-aeff-deg, e.g. --plunge-aeff-deg 5")
    if args.bootstrap is not None or args.json:
        raise ValueError(
            "a grid is a CSV table (--csv FILE, or standard output): no --json, no --bootstrap"
        )
    for a in args.plunge_aeff_deg:
        plunge_amplitude(args.k[0], a)  # its range check, before any fit
    args.plunge_H, one = 0.0, argparse.Namespace(**vars(args))
    one.alpha_deg, one.k, one.plunge_aeff_deg = (
        args.alpha_deg[0],
        args.k[0],
        args.plunge_aeff_deg[0],
    )
    _, settings = _kinematics(one)  # the ROM's constants, checked as for one case
    fit = _load_fit(args)
    table = prediction_grid(
        fit, args.alpha_deg, args.k, args.plunge_aeff_deg, settings, method=args.method
    )
    if args.csv is None:
        table.to_csv(sys.stdout, index=False)
        return 0
    from .files import replacing, write_atomic

    with replacing(args.csv) as tmp:
        table.to_csv(tmp, index=False)
    provenance = prediction_provenance(fit, settings, args.method, args.polar)
    sidecar = args.csv.with_name(args.csv.name + ".provenance.json")
    write_atomic(sidecar, json.dumps({"cases": len(table), **provenance}, indent=1) + "\n")
    print(f"wrote {args.csv} ({len(table)} cases) and {sidecar}")
    return 0


def _cmd_averaged(args: argparse.Namespace) -> int:
    from .analysis.predict import averaged
    from .analysis.provenance import prediction_provenance
    from .analysis.validity import assess

    if _grid_axes(args):
        return _cmd_grid(args)
    if args.csv is not None:
        raise ValueError(
            "--csv writes a grid's table: give a list or range to --alpha-deg, --k or "
            "--plunge-aeff-deg"
        )
    kin, settings = _kinematics(args)  # the motion's checks first: they cost nothing
    fit = _load_fit(args)
    record = averaged(fit, kin, settings, method=args.method)
    record |= assess(fit, kin, settings, record, method=args.method)
    if args.bootstrap is not None:
        from .analysis.predict import averaged_bands
        from .polars.ensemble import fit_ensemble

        ensemble = fit_ensemble(
            fit,
            args.bootstrap,
            seed=args.seed,
            level=args.band_level,
            needs_curvature=args.method == "series",
        )
        for key, (lo, hi) in averaged_bands(ensemble, kin, settings, method=args.method).items():
            record[f"{key}_lo"], record[f"{key}_hi"] = lo, hi
    record |= prediction_provenance(fit, settings, args.method, args.polar)
    _print_record(record, args.json)
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    from .analysis.predict import simulated
    from .analysis.provenance import prediction_provenance
    from .analysis.validity import finite_validity

    kin, settings = _kinematics(args)  # the motion's checks first: they cost nothing
    fit = _load_fit(args)
    record = simulated(fit, kin, settings, eps=args.eps)
    record |= finite_validity(kin, record)
    record |= prediction_provenance(fit, settings, "simulate", args.polar)
    _print_record(record, args.json)
    return 0


def _cmd_reference_model(args: argparse.Namespace) -> int:
    from .analysis.provenance import prediction_provenance
    from .numerics.reference_models import reference_plunge

    H = _plunge_H(args)
    a_eff = args.plunge_aeff_deg
    if a_eff is None:
        a_eff = math.degrees(math.atan(H * args.k))
    fit = _load_fit(args)
    record = reference_plunge(args.model, fit, args.alpha_deg, args.k, a_eff, args.tau1_hat)
    record["tau_c_over_U"] = record["tau_hat"] / 2  # tau_hat is Uτ/b, in half chords
    record |= prediction_provenance(fit, None, f"reference model {args.model}", args.polar)
    _print_record(record, args.json)
    return 0


def _cmd_fit(args: argparse.Namespace) -> int:
    from .files import replacing
    from .polars.fits import fit_table

    fit = _load_fit(args)
    table, meta = fit_table(fit, args.step_deg)
    if args.csv:
        with replacing(args.csv) as tmp:
            table.to_csv(tmp, index=False)
        print(f"wrote {args.csv}")
    if args.json:
        print(json.dumps({**meta, **{k: v.tolist() for k, v in table.items()}}))
    elif not args.csv:
        print(json.dumps(meta))
    return 0


def _cmd_verify(args: argparse.Namespace) -> int:
    import time

    from .analysis.verification import study, summary, write_study
    from .plots.common import save
    from .plots.verification import verification_figure

    _writable_outside_workflow(args.out)
    t0 = time.perf_counter()
    table = study(quick=args.quick)
    paths = write_study(args.out, table)
    paths += save(verification_figure(table), Path(args.out) / "verification")
    s = summary(table)
    elapsed = time.perf_counter() - t0
    print(f"{len(s)} case groups, {len(table)} simulations in {elapsed:.1f} s")
    print(
        f"derived: min observed order {s['verdict_order_derived'].min():.2f}, "
        f"max |c2| {s['c2_derived'].abs().max():.2e}"
    )
    for p in paths:
        print(f"wrote {p}")
    return 0


def _workflow_results(path: Path) -> list[Path]:
    """The results directories of the workflow whose project holds ``path`` (the nearest
    parent with a ``Snakefile`` and ``config/config.yaml``): its own and the CI
    configuration's ``results_dir``."""
    import yaml

    for root in path.resolve().parents:
        if (root / "Snakefile").is_file() and (root / "config/config.yaml").is_file():
            found = []
            for config in (root / "config/config.yaml", root / ".test/config/config.yaml"):
                try:
                    found.append(root / yaml.safe_load(config.read_text())["results_dir"])
                except (OSError, yaml.YAMLError, TypeError, KeyError):
                    continue
            return [p.resolve() for p in found]
    return []


def _writable_outside_workflow(out: Path) -> None:
    """Refuse an output directory the workflow owns (a quick study there would be shipped in
    the next report, Snakemake none the wiser) or cannot write, before any simulation."""
    target = out.resolve()
    for results in _workflow_results(out):
        if target == results or results in target.parents:
            raise ValueError(
                f"--out {out} lies in the workflow's results directory {results}: only the "
                "workflow writes there (make all); give a directory of your own, e.g. "
                "--out rom-verification"
            )
    try:
        target.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=target):
            pass
    except OSError as err:
        raise ValueError(
            f"--out {out}: cannot write there ({err.strerror}); give a writable directory"
        ) from None


def _cmd_derive(args: argparse.Namespace) -> int:
    from .analysis.formulas import to_latex, write_all
    from .engine.derive import DeriveOptions, derive

    if args.all:
        if args.out is None:
            print("rom derive: error: --all needs --out DIR", file=sys.stderr)
            return 2
        path, n = write_all(args.out)
        print(f"wrote {n} derived corrections to {path}")
        return 0
    opts = DeriveOptions(
        args.motion,
        args.lift_dynamics,
        args.tau_v,
        args.suction,
        args.truncation,
        args.route,
        args.order,
        args.stall_model,
    )
    r = derive(opts, use_cache=not args.no_cache)[args.output]
    # a stall model: what the lag of x_s adds to the paper's result on the model's steady curve
    stall = None
    if args.stall_model != "none":
        from .engine.stall import delayed_stall_terms

        stall = delayed_stall_terms(opts, simplify=args.suction == "constant")[args.output]
    if args.format == "text":
        print(f"mean {args.output} - steady = {r.correction}")
        if stall is not None:
            print(f"of which the delayed stall (lag of x_s) = {stall}")
    elif args.format == "latex":
        print(to_latex(r.correction))
    else:
        extra = {} if stall is None else {"delayed_stall": str(stall)}
        print(
            json.dumps(
                {
                    **opts.__dict__,
                    "output": args.output,
                    "steady": str(r.steady),
                    "correction": str(r.correction),
                    "latex": to_latex(r.correction),
                    **extra,
                }
            )
        )
    return 0


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings as ``rom: warning: …`` on one line (not Python's source line)."""
    print(f"rom: warning: {message}", file=sys.stderr if file is None else file)


def main(argv: list[str] | None = None) -> int:
    import warnings

    args = build_parser().parse_args(argv)
    shown = warnings.showwarning
    warnings.showwarning = _one_line_warning
    try:
        return _run(args)
    except BrokenPipeError:
        # the reader closed the pipe (rom fit --json | head): nothing more to say; stdout is
        # pointed at /dev/null so that the interpreter's flush at exit is silent too
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    finally:
        warnings.showwarning = shown


def _run(args: argparse.Namespace) -> int:
    try:
        if args.command == "derive":
            return _cmd_derive(args)
        if args.command == "verify":
            return _cmd_verify(args)
        commands = {
            "averaged": _cmd_averaged,
            "simulate": _cmd_simulate,
            "fit": _cmd_fit,
            "reference-model": _cmd_reference_model,
        }
        return commands[args.command](args)
    except (ValueError, ArithmeticError) as exc:
        print(f"rom {args.command}: error: {exc}", file=sys.stderr)
        return 2
    return 2  # pragma: no cover - argparse enforces a command


if __name__ == "__main__":
    sys.exit(main())
