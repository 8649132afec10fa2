"""Derived cycle-mean corrections: the public entry point, with an on-disk cache.

``derive(DeriveOptions(...))`` returns, for lift, drag and separation, the steady value at α*
and the O(ε²) change of the cycle mean under the motion (3.1), derived by the project's engine
(:mod:`.averaging` by default, :mod:`.periodic_orbit` on request).  Results are cached as JSON
(sympy ``srepr``) keyed by the options and a hash of the engine's source, so nothing is
re-derived unless the engine or the options change.

The engine derives the most general case of each scaling — combined pitch–plunge with
k_S(α_eff) — and pure motions and constant suction are its exact specialisations (A_α = 0,
H = 0; k_S', k_S'' = 0).  The test suite checks each specialisation against a direct derivation.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import sympy as sp

from ..files import write_atomic
from ..layers import ENGINE_FILES, PACKAGE
from .corrections import OUTPUTS, MeanResult, substituted
from .model import STALL_MODEL_CHOICES, SUCTION_CHOICES, SYM
from .scaling import LIFT_DYNAMICS, MOTIONS, TAU_V_SCALINGS, Scaling

__all__ = [
    "DeriveOptions",
    "derive",
    "derive_all",
    "all_options",
    "thrust_control_parameter",
    "specialize",
    "cache_dir",
    "eval_srepr",
]

ROUTES = ("voc", "orbit")
TRUNCATIONS = ("second", "first")


@dataclass(frozen=True)
class DeriveOptions:
    """What to derive.

    Parameters
    ----------
    motion
        ``plunge``, ``pitch`` or ``combined`` (phase φ between them, (3.1)).
    lift_dynamics
        ``paper`` (poles O(1) in dimensional time: only k_hf survives) or ``convective``
        (poles ∝ U/b: the lift transfer function at the reduced frequency, G(ik)).
    tau_v
        ``finite`` (the paper's lag), ``zero`` (algebraic added mass) or ``convective`` (τ̂_v).
    suction
        ``constant`` k_S or ``alpha``: k_S(α_eff).
    truncation
        ``second`` (correct) or ``first`` (the paper's first-order averaging).
    route
        ``voc`` (Lie brackets, VOC, averaging) or ``orbit`` (periodic-orbit expansion).
    order
        Order n of the lift dynamics (results do not depend on it).
    stall_model
        ``none`` (the paper's ROM), ``kirchhoff`` or ``oye``: the circulatory lift through the
        lagged separation x_s (:class:`rom.engine.model.ROMOptions`).
    """

    motion: str = "combined"
    lift_dynamics: str = "paper"
    tau_v: str = "finite"
    suction: str = "alpha"
    truncation: str = "second"
    route: str = "voc"
    order: int = 2
    stall_model: str = "none"

    def __post_init__(self) -> None:
        for name, value, choices in (
            ("motion", self.motion, MOTIONS),
            ("lift_dynamics", self.lift_dynamics, LIFT_DYNAMICS),
            ("tau_v", self.tau_v, TAU_V_SCALINGS),
            ("suction", self.suction, SUCTION_CHOICES),
            ("truncation", self.truncation, TRUNCATIONS),
            ("route", self.route, ROUTES),
            ("stall_model", self.stall_model, STALL_MODEL_CHOICES),
        ):
            if value not in choices:
                raise ValueError(f"{name} must be one of {choices}, got {value!r}")
        if not isinstance(self.order, int) or isinstance(self.order, bool) or self.order < 1:
            raise ValueError(f"order must be an integer >= 1, got {self.order!r}")
        if self.route == "orbit" and self.truncation != "second":
            raise ValueError("the periodic-orbit route has no truncation choice")

    @property
    def master(self) -> DeriveOptions:
        """The general case this one specialises.  A stall model's series is derived per
        motion: √x_s makes the combined case cost minutes, the pure motions seconds."""
        if self.stall_model != "none":
            return replace(self, suction="alpha")
        return replace(self, motion="combined", suction="alpha")

    def key(self) -> str:
        values = asdict(self)
        if values["stall_model"] == "none":  # the paper's ROM keeps the keys it always had
            del values["stall_model"]
        return "-".join(str(v) for v in values.values())


# the stall models' series in the workflow's ``derived.json``: the pure motions, which the
# prediction tables (``rom.stall_model``) and the URANS validation use; each costs seconds, a
# combined one minutes (derived on request)
STALL_SERIES_MOTIONS = ("plunge", "pitch")


def all_options(**fixed: object) -> Iterator[DeriveOptions]:
    """Every motion × lift dynamics × τ_v × suction of the paper's ROM (second-order, VOC
    route), and of each stall model for :data:`STALL_SERIES_MOTIONS`: the workflow's
    ``derived.json``.  Other stall-model series are derived on request (``rom derive
    --stall-model``, the verification study)."""
    for stall_model in STALL_MODEL_CHOICES:
        motions = MOTIONS if stall_model == "none" else STALL_SERIES_MOTIONS
        for motion in motions:
            for ld in LIFT_DYNAMICS:
                for tv in TAU_V_SCALINGS:
                    for suction in SUCTION_CHOICES:
                        yield DeriveOptions(
                            motion, ld, tv, suction, stall_model=stall_model, **fixed
                        )


def _engine_hash() -> str:
    h = hashlib.sha256()
    for name in ENGINE_FILES:
        h.update((PACKAGE / name).read_bytes())
    return h.hexdigest()[:16]


def cache_dir() -> Path:
    """``$ROM_CACHE_DIR``, else ``$XDG_CACHE_HOME/rom`` (``~/.cache/rom``)."""
    env = os.environ.get("ROM_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "rom"


def specialize(results: dict[str, MeanResult], opts: DeriveOptions) -> dict[str, MeanResult]:
    """Specialise a combined, k_S(α) result to ``opts.motion`` and ``opts.suction``."""
    subs: dict[sp.Symbol, sp.Expr] = {}
    if opts.motion == "plunge":
        subs[SYM.A_alpha] = 0
    elif opts.motion == "pitch":
        subs[SYM.H] = 0
    if opts.suction == "constant":
        subs[SYM.derivative("k_S", 0)] = SYM.k_S
        for j in range(1, 8):
            subs[SYM.derivative("k_S", j)] = 0
    if not subs:
        return results
    return {
        name: MeanResult(name, substituted(r.steady, subs), substituted(r.correction, subs))
        for name, r in results.items()
    }


def _compute(opts: DeriveOptions) -> dict[str, MeanResult]:
    scaling = Scaling(opts.lift_dynamics, opts.tau_v)
    if opts.route == "voc":
        from .averaging import voc_average

        return voc_average(
            opts.motion,
            scaling,
            opts.suction,
            opts.order,
            truncation=opts.truncation,
            stall_model=opts.stall_model,
        )
    from .periodic_orbit import orbit_average

    return orbit_average(
        opts.motion, scaling, opts.suction, opts.order, stall_model=opts.stall_model
    )


def _cache_file(opts: DeriveOptions, directory: Path) -> Path:
    return directory / f"{opts.key()}-{_engine_hash()}.json"


def _load(path: Path) -> dict[str, MeanResult] | None:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    out = {}
    for name in OUTPUTS:
        entry = data["results"][name]
        out[name] = MeanResult(
            name, eval_srepr(entry["steady_srepr"]), eval_srepr(entry["correction_srepr"])
        )
    return out


def eval_srepr(text: str) -> sp.Expr:
    """Rebuild an expression written by ``sympy.srepr`` (assumptions included)."""
    namespace: dict[str, object] = {}
    exec("from sympy import *", namespace)  # noqa: S102 - srepr output is sympy constructors
    return eval(text, namespace)  # noqa: S307


def _store(path: Path, opts: DeriveOptions, results: dict[str, MeanResult]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    data = {
        "options": asdict(opts),
        "engine": _engine_hash(),
        "results": {
            name: {
                "steady": str(r.steady),
                "correction": str(r.correction),
                "steady_srepr": sp.srepr(r.steady),
                "correction_srepr": sp.srepr(r.correction),
            }
            for name, r in results.items()
        },
    }
    write_atomic(path, json.dumps(data, indent=1))


def derive(
    opts: DeriveOptions | None = None, use_cache: bool = True, directory: Path | None = None
) -> dict[str, MeanResult]:
    """Steady values and O(ε²) cycle-mean changes of lift, drag and separation.

    Parameters
    ----------
    opts
        What to derive (:class:`DeriveOptions`).
    use_cache
        Read and write the on-disk cache.
    directory
        Cache directory (default :func:`cache_dir`).
    """
    opts = opts or DeriveOptions()
    directory = directory or cache_dir()
    path = _cache_file(opts, directory)
    if use_cache and path.exists():
        hit = _load(path)
        if hit is not None:
            return hit
    master = opts.master
    mpath = _cache_file(master, directory)
    general = _load(mpath) if use_cache and mpath.exists() else None
    if general is None:
        general = _compute(master)
        if use_cache:
            _store(mpath, master, general)
    results = specialize(general, opts)
    if use_cache and opts != master:
        _store(path, opts, results)
    return results


def _family(master: DeriveOptions, members: list[DeriveOptions]) -> dict[DeriveOptions, dict]:
    """A general case and its specialisations, derived in one worker process."""
    general = _compute(master)
    return {master: general} | {o: specialize(general, o) for o in members if o != master}


def derive_all(
    options: list[DeriveOptions] | None = None, workers: int = 2, directory: Path | None = None
) -> dict[DeriveOptions, dict[str, MeanResult]]:
    """Derive many option sets: each general case not yet cached, with its specialisations, in
    parallel processes; the rest from the cache."""
    options = list(options or all_options())
    directory = directory or cache_dir()
    families: dict[DeriveOptions, list[DeriveOptions]] = {}
    for o in options:
        if not _cache_file(o.master, directory).exists():
            families.setdefault(o.master, []).append(o)
    derived: dict[DeriveOptions, dict[str, MeanResult]] = {}
    if families:
        todo = sorted(families, key=DeriveOptions.key)
        with ProcessPoolExecutor(max_workers=max(1, workers)) as pool:
            for family in pool.map(_family, todo, [families[m] for m in todo]):
                for o, res in family.items():
                    _store(_cache_file(o, directory), o, res)
                derived |= family
    return {o: derived[o] if o in derived else derive(o, directory=directory) for o in options}


def thrust_control_parameter(drag_change: sp.Expr, motion: str) -> sp.Expr:
    """χ_T: minus the mean drag change per unit kinematic factor (§5.4).

    Plunging: χ_T = −ΔC̄_D / (H² k² / 4), the bracket of (5.14); pitching: −ΔC̄_D / (A_α²/4),
    the bracket of (5.19).
    """
    if motion == "plunge":
        return sp.expand(-drag_change / (SYM.H**2 * SYM.k**2 / 4))
    if motion == "pitch":
        return sp.expand(-drag_change / (SYM.A_alpha**2 / 4))
    raise ValueError("χ_T is defined for pure plunging or pure pitching")
