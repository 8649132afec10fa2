"""The ``rom`` subcommands, each a function from the parsed arguments to an exit status that
delegates to the library (the heavy modules imported inside, by the command that needs them).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from ..parameters import plunge_amplitude
from .parser import GRID_AXES

__all__ = ["COMMANDS"]


def _load_fit(args: argparse.Namespace):
    from ..polars.fits import load_fit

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
    from ..analysis.predict import Kinematics, ROMSettings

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


def _grid_axes(args: argparse.Namespace) -> bool:
    """Whether `rom averaged` asks for a grid (an axis of more than one value); a single value
    of each axis is put back as a number (the one-case record, unchanged)."""
    grid = any(isinstance(getattr(args, a), list) and len(getattr(args, a)) > 1 for a in GRID_AXES)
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
    from ..analysis.grid import prediction_grid
    from ..analysis.provenance import prediction_provenance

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
    from ..files import replacing, write_atomic

    with replacing(args.csv) as tmp:
        table.to_csv(tmp, index=False)
    provenance = prediction_provenance(fit, settings, args.method, args.polar)
    sidecar = args.csv.with_name(args.csv.name + ".provenance.json")
    write_atomic(sidecar, json.dumps({"cases": len(table), **provenance}, indent=1) + "\n")
    print(f"wrote {args.csv} ({len(table)} cases) and {sidecar}")
    return 0


def _cmd_averaged(args: argparse.Namespace) -> int:
    from ..analysis.predict import averaged
    from ..analysis.provenance import prediction_provenance
    from ..analysis.validity import assess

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
        from ..analysis.predict import averaged_bands
        from ..polars.ensemble import fit_ensemble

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
    from ..analysis.predict import simulated
    from ..analysis.provenance import prediction_provenance
    from ..analysis.validity import finite_validity

    kin, settings = _kinematics(args)  # the motion's checks first: they cost nothing
    fit = _load_fit(args)
    record = simulated(fit, kin, settings, eps=args.eps)
    record |= finite_validity(kin, record)
    record |= prediction_provenance(fit, settings, "simulate", args.polar)
    _print_record(record, args.json)
    return 0


def _cmd_reference_model(args: argparse.Namespace) -> int:
    from ..analysis.provenance import prediction_provenance
    from ..kinematics import effective_amplitude_deg
    from ..numerics.reference_models import reference_plunge

    H = _plunge_H(args)
    a_eff = args.plunge_aeff_deg
    if a_eff is None:
        a_eff = effective_amplitude_deg(H, args.k)
    fit = _load_fit(args)
    record = reference_plunge(args.model, fit, args.alpha_deg, args.k, a_eff, args.tau1_hat)
    record["tau_c_over_U"] = record["tau_hat"] / 2  # tau_hat is Uτ/b, in half chords
    record |= prediction_provenance(fit, None, f"reference model {args.model}", args.polar)
    _print_record(record, args.json)
    return 0


def _cmd_fit(args: argparse.Namespace) -> int:
    from ..files import replacing
    from ..polars.fit_file import fit_table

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

    from ..analysis.verification import study, summary, write_study
    from ..plots.common import save
    from ..plots.verification import verification_figure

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
    from ..analysis.formulas import to_latex, write_all
    from ..engine.derive import DeriveOptions, derive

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
        from ..engine.stall import delayed_stall_terms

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


# each subcommand's function (rom.cli.main runs the one asked for)
COMMANDS = {
    "derive": _cmd_derive,
    "verify": _cmd_verify,
    "averaged": _cmd_averaged,
    "simulate": _cmd_simulate,
    "fit": _cmd_fit,
    "reference-model": _cmd_reference_model,
}
