"""The workflow's configuration checks beyond its schema: names, files, and that every
oscillation α* ± A_eff stays on the fitted polar.

Light on purpose (numpy and the polar reader only): Snakemake imports it at every parse, dry
runs included.  A config is the validated ``config/config.yaml`` as a dict.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .polars import PolarError, read_polar

__all__ = ["ConfigError", "alpha_grid", "polar_set_config", "check_config"]


class ConfigError(ValueError):
    """A configuration that cannot run, naming the key and the fix."""


def alpha_grid(config: Mapping) -> np.ndarray:
    g = config["alpha_grid"]
    if g["stop_deg"] <= g["start_deg"]:
        raise ConfigError(
            f"alpha_grid: stop_deg {g['stop_deg']} must exceed start_deg {g['start_deg']}"
        )
    return np.arange(g["start_deg"], g["stop_deg"] + 1e-9, g["step_deg"])


def polar_set_config(config: Mapping, name: str) -> dict:
    """The configuration as polar set ``name`` sees it: its own ``alpha_grid`` range, if it
    gives one (a polar narrower than the others), in place of the global one."""
    own = config["polar_sets"][name].get("alpha_grid")
    if not own:
        return dict(config)
    return {**config, "alpha_grid": {**config["alpha_grid"], **own}}


def _polar_range(spec: Mapping, base: Path, name: str) -> tuple[float, float]:
    """The α range (degrees) the fitted polar of a set will cover."""
    lo_fit, hi_fit = spec["fit_range_deg"]
    if spec["source"] == "file":
        if "path" not in spec:
            raise ConfigError(f"polar_sets.{name}.path: a 'file' source needs a path")
        path = base / spec["path"]
        if not path.exists():
            raise ConfigError(
                f"polar_sets.{name}.path: {spec['path']} does not exist; give an existing "
                "polar file (CSV, XFOIL .pol, AeroDyn table)"
            )
        try:
            polar = read_polar(path, mirror=spec["mirror"])
        except PolarError as err:
            raise ConfigError(f"polar_sets.{name}.path: {err}") from None
        lo, hi = polar.alpha_range_deg
    else:  # a tool, or the URANS campaign: the configured α grid
        start, stop, step = spec["alpha_deg"]
        if step <= 0 or stop <= start:
            raise ConfigError(f"polar_sets.{name}.alpha_deg: need start < stop and step > 0")
        lo, hi = (-stop, stop) if spec["mirror"] else (start, stop)
    return max(lo, lo_fit), min(hi, hi_fit)


def check_config(config: Mapping, base: Path | str = ".") -> None:
    """Checks beyond the schema: names, files, and that every oscillation stays on the polar."""
    base = Path(base)
    sets = config["polar_sets"]
    for name in config["active_polar_sets"]:
        if name not in sets:
            raise ConfigError(
                f"active_polar_sets: {name!r} is not defined under polar_sets "
                f"(defined: {', '.join(sets)})"
            )
    kin = config["kinematics"]
    a_eff = kin["a_eff_deg"]
    for name in config["active_polar_sets"]:
        spec = sets[name]
        grid = alpha_grid(polar_set_config(config, name))
        lo, hi = _polar_range(spec, base, name)
        need_lo, need_hi = grid[0] - a_eff, grid[-1] + a_eff
        if need_lo < lo - 1e-9 or need_hi > hi + 1e-9:
            raise ConfigError(
                f"alpha_grid with kinematics.a_eff_deg = {a_eff:g}: the oscillations span "
                f"{need_lo:g}..{need_hi:g} deg but polar set {name!r} covers {lo:g}..{hi:g} deg; "
                f"narrow alpha_grid (or give polar_sets.{name}.alpha_grid), reduce a_eff_deg, "
                "widen fit_range_deg or set mirror: true"
            )
        for a in config["lesp"]["alpha_star_deg"]:
            if not lo <= a <= hi:
                raise ConfigError(
                    f"lesp.alpha_star_deg: {a:g} deg lies outside polar set {name!r} "
                    f"({lo:g}..{hi:g} deg)"
                )
    cfd = config["cfd"]
    if cfd["max_cycles"] < cfd["cycles"]:
        raise ConfigError(
            f"cfd.max_cycles = {cfd['max_cycles']} is below cfd.cycles = {cfd['cycles']}: "
            "the run-on limit must be at least the cycles every case runs; raise it"
        )
    study = cfd.get("mesh_study")
    if study:
        if study["level"] == cfd["level"]:
            raise ConfigError(
                f"cfd.mesh_study.level is cfd.level ({cfd['level']!r}): a mesh study needs a "
                "second level; choose another or set cfd.mesh_study: null"
            )
        extra = sorted(set(study["alpha_deg"]) - set(cfd["static_alpha_deg"]))
        if extra:
            raise ConfigError(
                f"cfd.mesh_study.alpha_deg: {extra} deg not in cfd.static_alpha_deg, so there is "
                "no base-level result to compare with; add them there or drop them here"
            )
    ref = cfd.get("reference")
    if not cfd["enabled"] and ref is not None and not (base / ref).is_dir():
        raise ConfigError(
            f"cfd.reference: {base / ref} is not a directory; point it at exported campaign "
            "summaries (`python -m cfd_cases export-reference`) or set cfd.reference: null"
        )
