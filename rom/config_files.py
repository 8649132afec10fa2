"""The workflow's configuration files: a file that is not YAML named with its line and column (the
project's runners ask before Snakemake, whose message names neither), and a polar set's
relative path read beside the config file that gives it.

``python -m rom.config_files [snakemake arguments]`` checks the config files they name.
"""

from __future__ import annotations

from pathlib import Path

__all__ = [
    "yaml_problem",
    "resolve_polar_paths",
    "config_files",
    "BUILD_CONFIG",
    "record_build_config",
    "config_changes",
    "GIVEN_CONFIG_ENV",
    "share_given_config",
]


def yaml_problem(path: Path | str) -> str | None:
    """Why a configuration file is not YAML, as one line naming the file, the line and the
    column (``my.yaml, line 4, column 11: …``), or None if it parses.  Snakemake's own message
    names neither, so the project's runners (``make all``, ``make plan``) ask this first."""
    import yaml

    path = Path(path)
    try:
        yaml.safe_load(path.read_text())
    except OSError as err:
        return f"{path}: cannot read the configuration ({err.strerror or err})"
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark
        where = f", line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = " ".join(x for x in (err.context, err.problem) if x)
        start = err.context_mark
        if start is not None and mark is not None and start.line != mark.line:
            what += f"; it began at line {start.line + 1}, column {start.column + 1}"
        return (
            f"{path}{where}: not YAML ({what}); check the brackets, quotes and indentation "
            "there (spaces, not tabs)"
        )
    except yaml.YAMLError as err:
        return f"{path}: not YAML ({err})"
    return None


def resolve_polar_paths(
    config: dict, configfiles: list[Path | str], base: Path | str
) -> dict[str, Path]:
    """A relative ``polar_sets.<name>.path`` read from the folder of the config file that set it,
    if the file is there, else from the project root (the shipped configs' paths are the
    root's): the config's path is rewritten to the file found (relative to the root when
    inside it).  Returns, for each set whose path came from a config file elsewhere, that
    file's folder: :func:`check_config` names it when the polar is in neither place."""
    import yaml

    base = Path(base).resolve()
    given_sets = []  # each config file's polar sets, read once: (its folder, its sets)
    for f in configfiles:
        try:
            sets = (yaml.safe_load(Path(f).read_text()) or {}).get("polar_sets") or {}
        except (OSError, yaml.YAMLError, AttributeError):
            continue
        given_sets.append((Path(f).resolve().parent, sets))
    folder_of: dict[str, Path] = {}
    for name, spec in config.get("polar_sets", {}).items():
        given = spec.get("path")
        if spec.get("source") != "file" or not isinstance(given, str) or Path(given).is_absolute():
            continue
        # the last file that sets the path is the one it came from
        folders = [
            folder
            for folder, sets in given_sets
            if isinstance(sets.get(name), dict) and sets[name].get("path") == given
        ]
        if not folders or folders[-1] == base:
            continue
        folder_of[name] = folders[-1]
        beside = folders[-1] / given
        if beside.exists():
            resolved = beside.resolve()
            spec["path"] = (
                str(resolved.relative_to(base)) if resolved.is_relative_to(base) else str(resolved)
            )
    return folder_of


def config_files(argv: list[str]) -> list[str]:
    """The config files a Snakemake command line names (``--configfile A B``, ``--configfiles``)."""
    files, taking = [], False
    for a in argv:
        if a in ("--configfile", "--configfiles"):
            taking = True
        elif a.startswith("-"):
            taking = False
        elif taking:
            files.append(a)
    return files


# the configuration of a results tree's last successful run (the workflow's onsuccess writes
# it): what a dry-run report compares the current one with
BUILD_CONFIG = ".build_config.yaml"


def record_build_config(config: dict, results_dir: Path | str) -> Path:
    """Write ``config`` (the merged configuration of a run that succeeded) beside its results."""
    import yaml

    from .files import write_atomic

    path = Path(results_dir) / BUILD_CONFIG
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, yaml.safe_dump(config, sort_keys=True))
    return path


# a dry-run report (workflow/plan_report.py) names a file here: the workflow writes the
# configuration it was given to it, Snakemake's own merge of config.yaml and the arguments
GIVEN_CONFIG_ENV = "ROM_GIVEN_CONFIG"


def share_given_config(config: dict) -> None:
    """Write ``config`` as JSON to the file ``$ROM_GIVEN_CONFIG`` names, if it names one."""
    import json
    import os

    path = os.environ.get(GIVEN_CONFIG_ENV)
    if path:
        Path(path).write_text(json.dumps(config))


def _flat(value, prefix: str = "") -> dict[str, object]:
    if isinstance(value, dict):
        out: dict[str, object] = {}
        for k, v in value.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out
    return {prefix.rstrip("."): value}


def config_changes(old: dict, new: dict) -> list[tuple[str, object, object]]:
    """The keys (dotted: ``kinematics.k``) whose values differ between two configurations, with
    the old and the new value (``None`` where a key is absent from one), in key order."""
    a, b = _flat(old), _flat(new)
    return [(k, a.get(k), b.get(k)) for k in sorted(a.keys() | b.keys()) if a.get(k) != b.get(k)]


def main(argv: list[str] | None = None) -> int:
    """``python -m rom.config [snakemake arguments]``: every config file they name parses as
    YAML, else one line each naming the file, the line and the column (exit 2)."""
    import sys

    problems = [
        p for f in config_files(sys.argv[1:] if argv is None else argv) if (p := yaml_problem(f))
    ]
    for p in problems:
        print(p, file=sys.stderr)
    return 2 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main())
