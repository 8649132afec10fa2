"""The workflow's configuration checks beyond its schema: names, files, and that every
oscillation α* ± A_eff stays on the fitted polar.

Light on purpose (numpy and the polar reader only): Snakemake imports it at every parse, dry
runs included.  A config is the validated ``config/config.yaml`` as a dict.
"""

from __future__ import annotations

import importlib.util
import math
import shutil
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .polars import PolarError, read_polar

__all__ = [
    "ConfigError",
    "alpha_grid",
    "polar_set_config",
    "check_config",
    "grid_note",
    "typed_overrides",
    "schema_problem",
    "regime_case_name",
]


class ConfigError(ValueError):
    """A configuration that cannot run, naming the key and the fix."""


def typed_overrides(config: dict, schema: Mapping) -> dict:
    """Numbers, booleans and nulls back from text where the schema wants them, in place.

    Snakemake reads the values nested in a ``--config`` override as text (``--config
    'kinematics={k: 1.0}'`` gives ``k = '1.0'``); a leaf whose schema type does not allow a
    string is read again as YAML, and a number YAML 1.1 leaves as text (``reynolds: 5e5``,
    without a dot) as a number.  Text the schema allows (an airfoil, a path) is left alone.
    """
    import yaml

    defs = schema.get("definitions", {})

    def resolve(node: Mapping) -> Mapping:
        ref = node.get("$ref", "")
        return defs.get(ref.rsplit("/", 1)[-1], node) if ref else node

    def fix(value, node: Mapping):
        node = resolve(node)
        if isinstance(value, str):
            types = node.get("type", "string")
            types = [types] if isinstance(types, str) else types
            if "string" not in types and "enum" not in node:
                try:
                    parsed = yaml.safe_load(value)
                except yaml.YAMLError:
                    return value
                if isinstance(parsed, str) and ("number" in types or "integer" in types):
                    # YAML 1.1 reads 5e5 (no dot) as text; a number is what was meant
                    try:
                        parsed = float(value)
                    except ValueError:
                        return value
                    if "number" not in types and parsed.is_integer():
                        parsed = int(parsed)
                return value if isinstance(parsed, str) else parsed
            return value
        if isinstance(value, dict):
            props, extra = node.get("properties", {}), node.get("additionalProperties")
            for k, v in value.items():
                sub = props.get(k, extra if isinstance(extra, Mapping) else {})
                value[k] = fix(v, sub)
        elif isinstance(value, list):
            item = node.get("items", {})
            value[:] = [fix(v, item) for v in value]
        return value

    return fix(config, schema)


def schema_problem(config: Mapping, schema: Mapping) -> str | None:
    """Every schema violation of the configuration, one line each, or None.

    Each names the key by its dotted path, and a misspelt key the nearest valid one (the
    validator's own report prints the whole schema, hundreds of lines).  Where one key breaks
    several rules (a wrong type under ``anyOf``, say) its most relevant one is said.
    """
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    lines: list[str] = []
    by_place: dict[tuple, list] = {}
    for err in validator.iter_errors(config):
        by_place.setdefault(tuple(err.absolute_path), []).append(err)
    for place in sorted(by_place, key=lambda p: [str(x) for x in p]):
        errors = by_place[place]
        # every missing and every unknown key of an object; of the rest, the most relevant
        keys = [e for e in errors if e.validator in ("required", "additionalProperties")]
        rest = [e for e in errors if e not in keys]
        chosen = keys + ([jsonschema.exceptions.best_match(rest)] if rest else [])
        for err in chosen:
            line = _schema_line(err)
            if line not in lines:
                lines.append(line)
    return "\n".join(lines) if lines else None


def _schema_line(err) -> str:
    import difflib

    where = ".".join(str(p) for p in err.absolute_path)
    at = f"{where}." if where else ""
    if err.validator == "additionalProperties":
        valid = list(err.schema.get("properties", {}))
        unknown = sorted(set(err.instance) - set(valid))
        key = unknown[0] if unknown else "?"
        near = difflib.get_close_matches(key, valid, n=1)
        hint = f"; did you mean {at}{near[0]}?" if near else ""
        return f"unknown key {at}{key}{hint} (valid here: {', '.join(valid)})"
    if err.validator == "required":
        return f"{where or 'the configuration'}: {err.message}"
    return f"{where or 'the configuration'} = {err.instance!r}: {err.message}"


def alpha_grid(config: Mapping) -> np.ndarray:
    g = config["alpha_grid"]
    if g["stop_deg"] <= g["start_deg"]:
        raise ConfigError(
            f"alpha_grid: stop_deg {g['stop_deg']} must exceed start_deg {g['start_deg']}"
        )
    return np.arange(g["start_deg"], g["stop_deg"] + 1e-9, g["step_deg"])


def polar_set_config(
    config: Mapping, name: str, polar_range: tuple[float, float] | None = None
) -> dict:
    """The configuration as polar set ``name`` sees it.

    A set's own ``alpha_grid`` range (a polar narrower than the others) replaces the global
    one.  Without one, given the set's ``polar_range`` (degrees, from :func:`check_config`),
    the global grid follows the polar: it keeps the mean angles α* whose oscillation
    α* ± ``kinematics.a_eff_deg`` stays on it (the step and the lattice of the global grid are
    kept, so the sets' α* coincide where they overlap).
    """
    own = config["polar_sets"][name].get("alpha_grid")
    if own:
        return {**config, "alpha_grid": {**config["alpha_grid"], **own}}
    if polar_range is None:
        return dict(config)
    g = config["alpha_grid"]
    a_eff = config["kinematics"]["a_eff_deg"]
    start, stop, step = g["start_deg"], g["stop_deg"], g["step_deg"]
    lo, hi = polar_range[0] + a_eff, polar_range[1] - a_eff
    first = start + max(0, math.ceil((lo - start) / step - 1e-9)) * step
    last = start + math.floor((min(hi, stop) - start) / step + 1e-9) * step
    if last < first - 1e-9:
        raise ConfigError(
            f"polar set {name!r} covers {polar_range[0]:g}..{polar_range[1]:g} deg: no mean "
            f"angle of alpha_grid ({start:g}..{stop:g} deg) keeps α* ± a_eff_deg = "
            f"{a_eff:g} deg on it; widen the polar (or its fit_range_deg) or reduce "
            "kinematics.a_eff_deg"
            + ("" if config["polar_sets"][name]["mirror"] else ", or set mirror: true")
        )
    return {
        **config,
        "alpha_grid": {**g, "start_deg": round(first, 9), "stop_deg": round(last, 9)},
    }


def grid_note(config: Mapping, name: str, polar_range: tuple[float, float]) -> str | None:
    """A line saying how polar set ``name``'s mean angles follow its polar, if they were cut
    from the global grid (None when the set uses the grid as given)."""
    g = config["alpha_grid"]
    own = polar_set_config(config, name, polar_range)["alpha_grid"]
    if config["polar_sets"][name].get("alpha_grid") or (
        own["start_deg"] == g["start_deg"] and own["stop_deg"] == g["stop_deg"]
    ):
        return None
    a_eff = config["kinematics"]["a_eff_deg"]
    return (
        f"polar set {name}: mean angles {own['start_deg']:g}..{own['stop_deg']:g} deg of "
        f"alpha_grid {g['start_deg']:g}..{g['stop_deg']:g}: α* ± {a_eff:g} deg must stay on "
        f"its polar ({polar_range[0]:g}..{polar_range[1]:g} deg)"
    )


def _polar_range(
    spec: Mapping, base: Path, name: str, beside: Path | None = None
) -> tuple[float, float]:
    """The α range (degrees) the fitted polar of a set will cover."""
    lo_fit, hi_fit = spec["fit_range_deg"]
    if spec["source"] == "file":
        path = base / spec["path"]
        if not path.exists():
            where = f" (looked in its config file's folder {beside} and in {base})"
            where = where if beside else ""
            raise ConfigError(
                f"polar_sets.{name}.path: {spec['path']} does not exist{where}; give an "
                "existing polar file (CSV, XFOIL .pol, AeroDyn table), relative to the config "
                "file's folder or the project's"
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


def regime_case_name(case: Mapping) -> str:
    """The file stem of a regime case (``cfd.regime``): ``a16_k0.25_aeff5``."""
    return f"a{case['alpha_star_deg']:g}_k{case['k']:g}_aeff{case['a_eff_deg']:g}"


def check_config(
    config: Mapping, base: Path | str = ".", config_folders: Mapping[str, Path] | None = None
) -> dict[str, tuple[float, float]]:
    """Checks beyond the schema: names, files, tools, and that every oscillation stays on the
    polar.  Returns the α range (degrees) each active polar set's fit will cover, which
    :func:`polar_set_config` turns into the set's grid of mean angles.  ``config_folders``:
    where a set's config file is (:func:`resolve_polar_paths`), for the message of a missing
    polar."""
    base = Path(base)
    config_folders = config_folders or {}
    sets = config["polar_sets"]
    for name in config["active_polar_sets"]:
        if name not in sets:
            raise ConfigError(
                f"active_polar_sets: {name!r} is not defined under polar_sets "
                f"(defined: {', '.join(sets)})"
            )
    a_eff = config["kinematics"]["a_eff_deg"]
    ranges = {}
    for name in config["active_polar_sets"]:
        spec = sets[name]
        _check_source(spec, name)
        lo, hi = ranges[name] = _polar_range(spec, base, name, config_folders.get(name))
        grid = alpha_grid(polar_set_config(config, name, (lo, hi)))
        need_lo, need_hi = grid[0] - a_eff, grid[-1] + a_eff
        if need_lo < lo - 1e-9 or need_hi > hi + 1e-9:  # only a set's own grid can get here
            raise ConfigError(
                f"polar_sets.{name}.alpha_grid with kinematics.a_eff_deg = {a_eff:g}: the "
                f"oscillations span {need_lo:g}..{need_hi:g} deg but polar set {name!r} covers "
                f"{lo:g}..{hi:g} deg; narrow it (or drop it: the grid then follows the polar), "
                "reduce a_eff_deg or widen fit_range_deg"
                + ("" if spec["mirror"] else ", or set mirror: true")
            )
        for a in config["lesp"]["alpha_star_deg"]:
            if not lo <= a <= hi:
                raise ConfigError(
                    f"lesp.alpha_star_deg: {a:g} deg lies outside polar set {name!r} "
                    f"({lo:g}..{hi:g} deg); give angles within it in your config "
                    f"(lesp: {{alpha_star_deg: [...]}}) or leave {name!r} out of "
                    "active_polar_sets"
                )
    cfd = config["cfd"]
    if cfd["max_cycles"] < cfd["cycles"]:
        raise ConfigError(
            f"cfd.max_cycles = {cfd['max_cycles']} is below cfd.cycles = {cfd['cycles']}: "
            "the run-on limit must be at least the cycles every case runs; raise it"
        )
    longest = cfd.get("urans_max_time")
    if longest is not None and longest < cfd["urans_time"]:
        raise ConfigError(
            f"cfd.urans_max_time = {longest:g} is below cfd.urans_time = {cfd['urans_time']:g}: "
            "the longest static URANS run must be at least the first; raise it or set it null"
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
    branches = cfd.get("branches")
    if branches:
        up_from, top = branches["up_from_deg"], max(branches["alpha_deg"])
        if up_from >= min(branches["alpha_deg"]):
            raise ConfigError(
                f"cfd.branches.up_from_deg = {up_from:g} is not below the branch "
                f"({min(branches['alpha_deg']):g}..{top:g} deg): the upward branch starts "
                "from a lower angle's solution; lower it"
            )
        missing = [a for a in (up_from, top) if a not in cfd["static_alpha_deg"]]
        if missing:
            raise ConfigError(
                f"cfd.branches: {missing} deg not in cfd.static_alpha_deg, so no campaign "
                "solution to start the branch from (up: up_from_deg; down: the top angle); "
                "add them there"
            )
    regime = cfd.get("regime") or []
    missing = sorted({c["alpha_star_deg"] for c in regime} - set(cfd["static_alpha_deg"]))
    if missing:
        raise ConfigError(
            f"cfd.regime: α* {missing} deg not in cfd.static_alpha_deg, so no static solution "
            "to start those plunging cases from; add them there or drop the cases"
        )
    named = [regime_case_name(c) for c in regime]
    twice = sorted({n for n in named if named.count(n) > 1})
    if twice:
        raise ConfigError(f"cfd.regime: {', '.join(twice)} listed twice; keep one of each")
    ref = cfd.get("reference")
    if not cfd["enabled"] and ref is not None and not (base / ref).is_dir():
        raise ConfigError(
            f"cfd.reference: {base / ref} is not a directory; point it at exported campaign "
            "summaries (`python -m cfd_cases export-reference`) or set cfd.reference: null"
        )
    for mesh, directory in (cfd.get("mesh_references") or {}).items():
        if directory is not None and not (base / directory).is_dir():
            raise ConfigError(
                f"cfd.mesh_references.{mesh}: {base / directory} is not a directory; point it at "
                f"the {mesh} mesh's committed reference (its polar.csv and plunge/) or drop it"
            )
    return ranges


# the external tools of the polar sources, and how to get them
_TOOLS = {
    "xfoil": "apt-get install xfoil xvfb xauth (Debian), or choose another source",
    "neuralfoil": ".venv/bin/pip install -e '.[sources]', or choose another source",
}


def _check_source(spec: Mapping, name: str) -> None:
    """A polar source's tool is there before any job runs (the keys each source needs are the
    schema's: workflow/schemas/config.schema.yaml)."""
    source = spec["source"]
    if source == "xfoil":
        missing = shutil.which("xfoil") is None or shutil.which("xvfb-run") is None
    elif source == "neuralfoil":
        missing = importlib.util.find_spec("neuralfoil") is None
    else:
        missing = False
    if missing:
        raise ConfigError(
            f"polar_sets.{name}.source: {source} is not installed here; {_TOOLS[source]}"
        )
