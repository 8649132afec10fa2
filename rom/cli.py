"""Command line: ``rom derive …`` (more subcommands join as the workflow grows)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .corrections import OUTPUTS
from .derive import ROUTES, TRUNCATIONS, DeriveOptions, all_options, derive, derive_all, to_latex
from .model import SUCTION_CHOICES
from .scaling import LIFT_DYNAMICS, MOTIONS, TAU_V_SCALINGS

__all__ = ["main", "build_parser"]


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit status 2 (no usage dump, no traceback)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rom", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    d = sub.add_parser(
        "derive",
        help="print a derived cycle-mean correction",
        description="Derive the O(ε²) change of the cycle-mean lift, drag or separation "
        "with the project's symbolic engine (VOC pullback, averaging).",
    )
    d.add_argument("--motion", choices=MOTIONS, default="plunge")
    d.add_argument("--output", choices=OUTPUTS, default="lift")
    d.add_argument("--lift-dynamics", choices=LIFT_DYNAMICS, default="paper")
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
    d.add_argument("--format", choices=("text", "latex", "json"), default="text")
    d.add_argument(
        "--all", action="store_true", help="derive every motion/option set and write them to --out"
    )
    d.add_argument("--out", type=Path, help="directory for --all (JSON and LaTeX)")
    d.add_argument("--no-cache", action="store_true")
    v = sub.add_parser(
        "verify",
        help="run the eps -> 0 verification study against brute-force simulation",
        description="Simulate the time-periodic ROM for a decreasing sequence of eps in the "
        "scaling (5.2) and compare the cycle means with the derived and printed formulas.",
    )
    v.add_argument("--out", type=Path, default=Path("results/verification"))
    v.add_argument(
        "--quick", action="store_true", help="a small subset (two curves, three motions)"
    )
    return parser


def _cmd_verify(args: argparse.Namespace) -> int:
    import time

    from .verify import run_study, summary, write_study

    t0 = time.perf_counter()
    if args.quick:
        table = run_study(
            curves=("peak", "trough"),
            motions=(("plunge", 0.0), ("pitch", 0.0), ("combined", 1.5707963267948966)),
            suctions=("alpha",),
            tau_vs=("zero", "finite"),
            lifts=("convective",),
        )
    else:
        table = run_study()
    paths = write_study(args.out, table)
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


def _cmd_derive(args: argparse.Namespace) -> int:
    if args.all:
        if args.out is None:
            print("rom derive: error: --all needs --out DIR", file=sys.stderr)
            return 2
        results = derive_all(list(all_options()))
        args.out.mkdir(parents=True, exist_ok=True)
        table = []
        for opts, res in results.items():
            for name, r in res.items():
                table.append(
                    {
                        **opts.__dict__,
                        "output": name,
                        "steady": str(r.steady),
                        "correction": str(r.correction),
                        "latex": to_latex(r.correction),
                    }
                )
        tmp = args.out / "derived.json.tmp"
        tmp.write_text(json.dumps(table, indent=1))
        tmp.replace(args.out / "derived.json")
        print(f"wrote {len(table)} derived corrections to {args.out / 'derived.json'}")
        return 0
    opts = DeriveOptions(
        args.motion,
        args.lift_dynamics,
        args.tau_v,
        args.suction,
        args.truncation,
        args.route,
        args.order,
    )
    r = derive(opts, use_cache=not args.no_cache)[args.output]
    if args.format == "text":
        print(f"mean {args.output} - steady = {r.correction}")
    elif args.format == "latex":
        print(to_latex(r.correction))
    else:
        print(
            json.dumps(
                {
                    **opts.__dict__,
                    "output": args.output,
                    "steady": str(r.steady),
                    "correction": str(r.correction),
                    "latex": to_latex(r.correction),
                }
            )
        )
    return 0


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.command == "derive":
            return _cmd_derive(args)
        if args.command == "verify":
            return _cmd_verify(args)
    except (ValueError, ArithmeticError) as exc:
        print(f"rom {args.command}: error: {exc}", file=sys.stderr)
        return 2
    return 2  # pragma: no cover - argparse enforces a command


if __name__ == "__main__":
    sys.exit(main())
