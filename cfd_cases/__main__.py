"""Command line of the OpenFOAM coupling.

    python -m cfd_cases static --alpha-deg 5 --root DIR [--level coarse] [--reynolds 5e5] [--urans]
        [--outer-correctors 2] [--start-from CASE]
    python -m cfd_cases plunge --alpha-deg 15 --static-case DIR --root DIR [--k 0.5] [--a-eff-deg 5]
        [--cycles 8] [--max-cycles 16] [--steps-per-cycle 430] [--time-scheme Euler]
        [--stationary-tolerance 0.02]
    python -m cfd_cases sweep --alphas-deg 14 15 16 --start CASE --root DIR [--summaries DIR]
        [--level coarse] [--urans-time 120] [--urans-dt 0.01] [--mean-uncertainty 0.005]
        [--urans-max-time 240]
    python -m cfd_cases y-plus --case DIR [--time T] [--patch airfoil]
    python -m cfd_cases assess --case DIR [--tolerance T] [--stationary-tolerance 0.02]
    python -m cfd_cases save (--case DIR | --under DIR) [--timeout 600]
    python -m cfd_cases status --under DIR
    python -m cfd_cases export-reference --from results/cfd/coarse --to cfd_cases/reference/coarse
    python -m cfd_cases branch-polar --direction up --alphas-deg 14 15 16 --summaries DIR
        --campaign DIR --to DIR [--start SUMMARY]
    python -m cfd_cases campaign-polar --summaries DIR [DIR ...] --to FILE.csv
    python -m cfd_cases checkpoint --to FILE.tar.xz PATH... [--base DIR] [--start-state CASE...]
    python -m cfd_cases restore FILE.tar.xz [--into DIR]

Each run resumes an interrupted case and prints its summary as JSON; a diverged or unsettled
case, or one that is not periodic, stops with exit status 2 and one line saying why.
`assess` runs nothing: it prints what the acceptance test says of a case's record so far (a
running case's too), with exit status 0 if it would be accepted now and 1 if not.
`save` makes the solver running in a case write its state now and run on (before a planned
shut-down: a run stopped after it resumes from there); it prints the time written. With
`--under`, every case under a directory with a solver running (exit status 1 if one of them
could not be saved: each is listed with the reason). A solver
stopped with SIGTERM (kill, a scheduler, Snakemake) writes its state before it stops.
`status` lists every case under a directory with a solver running: its process, whether that
is stopped (SIGSTOP; exit status 1 if one is: `kill -CONT PID` runs it on) and its status line.
`branch-polar` writes a finished branch's polar_{up,down}.csv and its provenance from the
sweep's per-angle summaries and the campaign's static summaries below the branch;
`campaign-polar` the polar of static summaries (the a*.json of each directory; an angle in two
is refused), as the workflow's cfd_polar job does, with FILE_provenance.json beside it.
`checkpoint` packs cases (each as what its resume needs: no mesh, only its latest complete
time, its solver logs as digests; with `--start-state`, only the fields a next case starts
from) and any other files into one .tar.xz, named relative to `--base` (default: here);
`restore` unpacks one under `--into`, refusing to overwrite a file. A long run carried to
another machine that way resumes as if it had never stopped.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from rom.parameters import DEFAULT_A_EFF_DEG, DEFAULT_K

from .branch import run_sweep
from .campaign import STEADY_ITERATIONS, URANS_DT, URANS_TIME, assess_case, to_jsonable
from .checkpoint import pack, restore
from .plunge import run_plunge
from .reference_data import branch_polar_files, campaign_polar_file, export_reference
from .solvers import running_status, save_case, save_cases
from .specs import PlungeCase, StaticCase
from .static import run_static
from .wall import wall_y_plus


def parser() -> argparse.ArgumentParser:
    """The command line (its flags are a contract: README.md's command blocks are parsed by it
    in tests/test_docs.py)."""
    p = argparse.ArgumentParser(
        prog="python -m cfd_cases",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("static")
    s.add_argument("--alpha-deg", type=float, required=True)
    s.add_argument("--root", type=Path, required=True)
    _static_options(s)
    s.add_argument(
        "--urans", action="store_true", help="always run transient URANS (angles past stall)"
    )
    s.add_argument(
        "--start-from",
        type=Path,
        default=None,
        help="a finished case to start the URANS from where the steady iterations diverge "
        "(default: the nearest finished URANS angle, else uniform flow); one on another mesh "
        "level of the same domain is mapped onto this one",
    )
    w = sub.add_parser("sweep", help="one branch of the static polar, angle after angle")
    w.add_argument(
        "--alphas-deg",
        type=float,
        nargs="+",
        required=True,
        help="the angles in sweep order (up: 14 15 ... 25; down: 25 24 ... 14)",
    )
    w.add_argument("--root", type=Path, required=True, help="one directory per branch")
    w.add_argument(
        "--start",
        type=Path,
        required=True,
        help="the finished case the first angle starts from (its branch's state; one on "
        "another mesh level of the same domain is mapped onto this one)",
    )
    w.add_argument(
        "--summaries",
        type=Path,
        default=None,
        help="write a{ALPHA}.json here as each angle finishes; a rerun skips those",
    )
    _static_options(w)
    q = sub.add_parser("plunge")
    q.add_argument("--alpha-deg", type=float, required=True)
    q.add_argument("--static-case", type=Path, required=True)
    q.add_argument("--root", type=Path, required=True)
    q.add_argument("--level", default="coarse")
    q.add_argument("--reynolds", type=float, default=5e5)
    q.add_argument("--k", type=float, default=DEFAULT_K)
    q.add_argument("--a-eff-deg", type=float, default=DEFAULT_A_EFF_DEG)
    q.add_argument("--steps-per-cycle", type=int, default=PlungeCase.steps_per_cycle)
    q.add_argument("--cycles", type=int, default=PlungeCase.cycles)
    q.add_argument(
        "--max-cycles", type=int, default=None, help="run on to this many cycles if not periodic"
    )
    q.add_argument(
        "--outer-correctors",
        type=int,
        default=PlungeCase.outer_correctors,
        help="PIMPLE iterations per time step",
    )
    q.add_argument(
        "--time-scheme",
        default="Euler",
        help="Euler (default), backward, or 'CrankNicolson PSI' (off-centred, 0 <= PSI <= 1)",
    )
    q.add_argument(
        "--stationary-tolerance",
        type=float,
        default=None,
        help="accept a response with no period once its cycle means are stationary and the "
        "standard errors of the mean C_L and C_D are at most this (default: refuse it)",
    )
    q.add_argument("--processes", type=int, default=1)
    y = sub.add_parser("y-plus", help="y+ of the wall cells of a written time (not changed)")
    y.add_argument("--case", type=Path, required=True)
    y.add_argument("--time", type=float, default=None, help="default: the latest complete one")
    y.add_argument("--patch", default="airfoil")
    a = sub.add_parser("assess", help="would a case's record so far be accepted? (runs nothing)")
    a.add_argument("--case", type=Path, required=True)
    a.add_argument(
        "--tolerance",
        type=float,
        default=None,
        help="the periodicity or settling tolerance (default: the run's, 5e-3 or 2e-3)",
    )
    a.add_argument(
        "--stationary-tolerance",
        type=float,
        default=None,
        help="a plunge's stationary tolerance, as the run's (default: none)",
    )
    v = sub.add_parser("save", help="make a running case write its state now, and run on")
    which = v.add_mutually_exclusive_group(required=True)
    which.add_argument("--case", type=Path, help="the case directory")
    which.add_argument("--under", type=Path, help="every running case under this directory")
    v.add_argument(
        "--timeout", type=float, default=600.0, help="seconds to wait for the write (default 600)"
    )
    st = sub.add_parser("status", help="the running cases under a directory, and how far")
    st.add_argument("--under", type=Path, required=True, help="where to look for running cases")
    b = sub.add_parser("branch-polar", help="the polar of a finished static branch")
    b.add_argument("--direction", choices=("up", "down"), required=True)
    b.add_argument(
        "--alphas-deg",
        type=float,
        nargs="+",
        required=True,
        help="the branch's angles in the order its sweep ran them (as given to `sweep`)",
    )
    b.add_argument(
        "--summaries", type=Path, required=True, help="the sweep's --summaries directory"
    )
    b.add_argument(
        "--campaign",
        type=Path,
        required=True,
        help="the campaign's static summaries (a*.json): the polar below the branch",
    )
    b.add_argument(
        "--start",
        type=Path,
        default=None,
        help="the summary of the state the sweep started from (required going down: it is the "
        "branch's top angle)",
    )
    b.add_argument("--to", dest="dst", type=Path, required=True, help="where polar_*.csv goes")
    e = sub.add_parser("export-reference", help="copy a campaign's small summaries")
    e.add_argument("--from", dest="src", type=Path, required=True)
    e.add_argument("--to", dest="dst", type=Path, required=True)
    cp = sub.add_parser("campaign-polar", help="the polar of static summaries")
    cp.add_argument("--summaries", type=Path, nargs="+", required=True, help="a*.json here")
    cp.add_argument("--to", type=Path, required=True, help="the CSV to write")
    c = sub.add_parser("checkpoint", help="pack cases' resumable state and files in one file")
    c.add_argument("paths", type=Path, nargs="+", help="case directories, summaries, files")
    c.add_argument("--to", type=Path, required=True, help="the .tar.xz to write")
    c.add_argument("--base", type=Path, default=Path("."), help="names are relative to it")
    c.add_argument(
        "--start-state",
        type=Path,
        action="append",
        default=[],
        help="a finished case packed only as the fields a next case starts from (repeatable)",
    )
    r = sub.add_parser("restore", help="unpack a checkpoint, overwriting nothing")
    r.add_argument("archive", type=Path)
    r.add_argument("--into", type=Path, default=Path("."), help="where (default: here)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        if args.cmd == "static":
            out = run_static(
                args.alpha_deg,
                args.root,
                args.level,
                args.reynolds,
                args.airfoil,
                args.iterations,
                args.urans_time,
                args.urans_dt,
                processes=args.processes,
                urans=args.urans,
                outer_correctors=args.outer_correctors,
                start_from=args.start_from,
                mean_uncertainty=args.mean_uncertainty,
                urans_max_time=args.urans_max_time,
            )
        elif args.cmd == "sweep":
            out = run_sweep(
                args.alphas_deg,
                args.root,
                args.start,
                args.level,
                summaries=args.summaries,
                reynolds=args.reynolds,
                airfoil=args.airfoil,
                iterations=args.iterations,
                urans_time=args.urans_time,
                urans_dt=args.urans_dt,
                processes=args.processes,
                outer_correctors=args.outer_correctors,
                mean_uncertainty=args.mean_uncertainty,
                urans_max_time=args.urans_max_time,
            )
        elif args.cmd == "plunge":
            out = run_plunge(
                args.alpha_deg,
                args.static_case,
                args.root,
                args.level,
                args.reynolds,
                k=args.k,
                a_eff_deg=args.a_eff_deg,
                steps_per_cycle=args.steps_per_cycle,
                cycles=args.cycles,
                processes=args.processes,
                max_cycles=args.max_cycles,
                outer_correctors=args.outer_correctors,
                time_scheme=args.time_scheme,
                stationary_tol=args.stationary_tolerance,
            )
        elif args.cmd == "y-plus":
            out = wall_y_plus(args.case, args.time, args.patch).to_dict()
        elif args.cmd == "assess":
            out = assess_case(args.case, args.tolerance, args.stationary_tolerance)
            print(json.dumps(to_jsonable(out)))
            return 0 if out["accepted"] else 1
        elif args.cmd == "save" and args.under is not None:
            out = save_cases(args.under, args.timeout)
            print(json.dumps(to_jsonable(out)))
            return 1 if out["not_saved"] else 0
        elif args.cmd == "save":
            out = save_case(args.case, args.timeout)
        elif args.cmd == "status":
            out = running_status(args.under)
            print(json.dumps(to_jsonable(out)))
            return 1 if any(c["stopped"] for c in out["running"]) else 0
        elif args.cmd == "branch-polar":
            out = branch_polar_files(
                args.direction, args.alphas_deg, args.summaries, args.campaign, args.dst, args.start
            )
        elif args.cmd == "campaign-polar":
            out = campaign_polar_file(args.summaries, args.to)
        elif args.cmd == "checkpoint":
            out = pack(args.paths, args.to, args.base, args.start_state)
        elif args.cmd == "restore":
            out = restore(args.archive, args.into)
        else:
            out = export_reference(args.src, args.dst)
    except (ValueError, RuntimeError) as err:
        print(f"cfd_cases {args.cmd}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as why:  # Ctrl-C, or SIGTERM from a scheduler (cfd_cases.run)
        print(
            f"cfd_cases {args.cmd}: stopped ({why or 'interrupted'}); a running solver was asked "
            "to write its state first: rerun the same command to resume from there",
            file=sys.stderr,
        )
        return 130
    print(json.dumps(to_jsonable(out)))
    return 0


def _static_options(p: argparse.ArgumentParser) -> None:
    """The options of a static angle's run (``static`` and each angle of a ``sweep``)."""
    p.add_argument("--level", default="coarse")
    p.add_argument("--reynolds", type=float, default=5e5)
    p.add_argument("--airfoil", default="NACA 0012")
    p.add_argument("--iterations", type=int, default=STEADY_ITERATIONS)
    p.add_argument(
        "--urans-time",
        type=float,
        default=URANS_TIME,
        help="length of a static URANS run (c/U); with --mean-uncertainty its shortest",
    )
    p.add_argument(
        "--urans-max-time",
        type=float,
        default=None,
        help="the longest a static URANS is run on to (default: twice --urans-time)",
    )
    p.add_argument(
        "--mean-uncertainty",
        type=float,
        default=None,
        help="run a static URANS on until the standard uncertainty of its mean C_L "
        "(the polar's cl_std) is at most this",
    )
    p.add_argument("--urans-dt", type=float, default=URANS_DT)
    p.add_argument("--processes", type=int, default=1)
    p.add_argument(
        "--outer-correctors",
        type=int,
        default=StaticCase.outer_correctors,
        help="PIMPLE iterations per URANS time step (an unresolved lift reruns with 10)",
    )


if __name__ == "__main__":
    sys.exit(main())
