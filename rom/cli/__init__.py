"""Command line of the averaging analysis: rom derive (the O(ε²) corrections from the
symbolic engine), rom fit (a polar's fitted curves), rom averaged (cycle means of a polar: the
series or the finite-amplitude average, with the verdict on each), rom simulate (the ROM's
periodic orbit), rom reference-model (Øye's and HGM's dynamic-stall models) and rom verify
(the ε → 0 study against simulation).

The parser is :mod:`rom.cli.parser`'s, each subcommand a function of :mod:`rom.cli.commands`
that delegates to the library.
"""

from __future__ import annotations

import argparse
import sys

# only the parser at import: `rom --help`, `--version` and a refused flag answer without
# loading sympy, scipy, pandas or matplotlib (each command imports what it computes with)
from ..analysis.provenance import DISTRIBUTION
from .commands import COMMANDS
from .parser import build_parser

__all__ = ["main", "build_parser", "DISTRIBUTION"]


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
        return COMMANDS[args.command](args)
    except (ValueError, ArithmeticError) as exc:
        print(f"rom {args.command}: error: {exc}", file=sys.stderr)
        return 2
    return 2  # pragma: no cover - argparse enforces a command
