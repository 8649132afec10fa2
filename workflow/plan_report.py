"""The plan of a workflow run, before anything runs: a dry-run report for review and CI.

    python workflow/plan_report.py [--out results/plan] [SNAKEMAKE ARGUMENTS ...]

Runs Snakemake's dry run with the given arguments (``--configfile my.yaml``, targets, …) and
writes ``plan.md``, ``plan.html`` and ``rulegraph.svg`` under ``--out``: every job that would
run, grouped by rule, with Snakemake's reasons (changed parameters, code and input files: what
changed since the last build) and an estimate of its cost:

* a job run before: its own last wall time (Snakemake's metadata of its outputs), else the
  median of its rule's recorded jobs, times its threads for the CPU;
* a CFD job (a static angle, a plunging case): the solver CPU of its settings by the cost model
  fitted to the committed summaries' provenance (cells, steps, PIMPLE iterations → CPU;
  :mod:`cfd_cases.cost`);
* otherwise: unknown (said so);

and every config key whose value differs from the last successful run's (each run records the
configuration it was given beside its results, ``rom.config_files.BUILD_CONFIG``).

The exit status: 0 the report is written; with ``--exit-code``, 1 where jobs would run (for a
CI step that fails on a change that reruns something); 2 the dry run failed (its message
printed).
"""

from __future__ import annotations

import argparse
import base64
import json
import re
import statistics
import subprocess
import sys
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from cfd_cases.cost import fit_cost_model  # noqa: E402  (the project's root, put on the path)

JOB = re.compile(r"^(?:local)?rule (\w+):\n((?:[ \t]+.*\n)*)", re.M)
CFD_RULES = ("cfd_static", "cfd_plunge", "cfd_regime_plunge", "cfd_branch")


@dataclass
class Job:
    rule: str
    wildcards: dict
    outputs: list
    reason: str
    threads: int
    estimate_s: float | None = None
    basis: str = "unknown"
    cpu_s: float | None = field(default=None)


def dry_run(args: list[str], given_config: Path | None = None) -> tuple[int, str]:
    """Snakemake's dry run with ``args``; with ``given_config`` the workflow writes the
    configuration it was given there (as a successful run records it)."""
    import os

    snakemake = Path(sys.executable).with_name("snakemake")
    from rom.config_files import GIVEN_CONFIG_ENV

    env = {**os.environ, GIVEN_CONFIG_ENV: str(given_config)} if given_config else None
    proc = subprocess.run(
        [str(snakemake), "-n", "--cores", "2", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=env,
    )
    return proc.returncode, proc.stdout + proc.stderr


def parse(text: str) -> list[Job]:
    jobs = []
    for m in JOB.finditer(text + "\n"):
        rule, body = m.groups()
        if rule == "all":
            continue
        fields_ = dict(re.findall(r"^\s+(\w+): (.*)$", body, re.M))
        wildcards = dict(
            kv.split("=", 1) for kv in fields_.get("wildcards", "").split(", ") if "=" in kv
        )
        jobs.append(
            Job(
                rule,
                wildcards,
                [o.strip() for o in fields_.get("output", "").split(",") if o.strip()],
                fields_.get("reason", ""),
                int(fields_.get("threads", "1")),
            )
        )
    return jobs


def recorded_times() -> tuple[dict[str, float], dict[str, list[float]]]:
    """The last wall time of each recorded output, and of each rule's outputs."""
    by_output, by_rule = {}, defaultdict(list)
    for f in (ROOT / ".snakemake/metadata").glob("*"):
        try:
            meta = json.loads(f.read_text())
            name = base64.b64decode(f.name.replace("@", "/")).decode()
        except (OSError, ValueError):
            continue
        if meta.get("starttime") and meta.get("endtime"):
            wall = float(meta["endtime"]) - float(meta["starttime"])
            by_output[name] = wall
            by_rule[meta.get("rule", "")].append(wall)
    return by_output, by_rule


def estimate(jobs: list[Job], config: dict) -> None:
    by_output, by_rule = recorded_times()
    cfd = config.get("cfd", {})
    model = None
    if any(j.rule in CFD_RULES for j in jobs):
        model = fit_cost_model(ROOT / "cfd_cases/reference")
    for j in jobs:
        if j.rule in CFD_RULES and model is not None:
            level = j.wildcards.get("level", cfd.get("level", "coarse"))
            if j.rule == "cfd_static":
                urans = float(j.wildcards.get("alpha", 0)) >= cfd["urans_from_deg"]
                j.cpu_s = model.static(
                    level, cfd["iterations"], urans, cfd["urans_time"], cfd["urans_dt"]
                )
            elif j.rule == "cfd_branch":
                n = len((cfd.get("branches") or {}).get("alpha_deg", []))
                j.cpu_s = n * model.static(level, 0, True, cfd["urans_time"], cfd["urans_dt"])
            else:
                j.cpu_s = model.plunging(
                    level, cfd["steps_per_cycle"], cfd["cycles"], cfd["plunge_outer_correctors"]
                )
            j.estimate_s = j.cpu_s / max(j.threads, 1)
            j.basis = f"cost model ({model.cases} committed cases)"
            continue
        own = [by_output[o] for o in j.outputs if o in by_output]
        if own:
            j.estimate_s, j.basis = max(own), "its last run"
        elif by_rule.get(j.rule):
            j.estimate_s = statistics.median(by_rule[j.rule])
            j.basis = f"median of {len(by_rule[j.rule])} recorded {j.rule} jobs"
        if j.estimate_s is not None:
            j.cpu_s = j.estimate_s * j.threads


def hours(seconds: float | None) -> str:
    if seconds is None:
        return "?"
    if seconds >= 3600:
        return f"{seconds / 3600:.1f} h"
    if seconds >= 60:
        return f"{seconds / 60:.1f} min"
    return f"{seconds:.0f} s"


def _why(jobs: list[Job], shown: int = 3) -> str:
    """Snakemake's reasons of a rule's jobs, by kind, with the files they name (a few)."""
    kinds: dict[str, set] = defaultdict(set)
    for j in jobs:
        for clause in filter(None, (c.strip() for c in j.reason.split(";"))):
            kind, _, files = clause.partition(":")
            kinds[kind.strip()].update(f.strip() for f in files.split(",") if f.strip())
    parts = []
    for kind, files in kinds.items():
        names = sorted(files)
        more = f" (+{len(names) - shown} more)" if len(names) > shown else ""
        parts.append(f"{kind}: {', '.join(names[:shown])}{more}" if names else kind)
    return "; ".join(parts)


NODE = re.compile(r'^\s*(\d+)\[label = "([^"]+)"', re.M)
EDGE = re.compile(r"^\s*(\d+) -> (\d+)", re.M)


def rule_graph(args: list[str]) -> tuple[dict[int, str], list[tuple[int, int]]]:
    """The rules of the run and which feeds which (Snakemake's ``--rulegraph``)."""
    code, text = dry_run(["--rulegraph", *args])
    if code:
        return {}, []
    return (
        {int(i): name for i, name in NODE.findall(text)},
        [(int(a), int(b)) for a, b in EDGE.findall(text)],
    )


def rule_graph_svg(names: dict[int, str], edges: list[tuple[int, int]], running: set[str]) -> str:
    """The rule graph drawn as SVG, without Graphviz: each rule in the row of its longest chain
    of inputs, the rules that would run filled; an arrow from a rule to each that reads it."""
    import html

    inputs = defaultdict(list)
    for a, b in edges:
        inputs[b].append(a)
    row: dict[int, int] = {}

    def depth(n: int, seen: frozenset = frozenset()) -> int:
        if n not in row:
            row[n] = 1 + max((depth(m, seen | {n}) for m in inputs[n] if m not in seen), default=-1)
        return row[n]

    for n in names:
        depth(n)
    rows = defaultdict(list)
    for n in sorted(names, key=lambda n: names[n]):
        rows[row[n]].append(n)
    box_h, gap_x, gap_y, char_w = 24, 14, 46, 7.0
    width = {n: 16 + char_w * len(names[n]) for n in names}
    where: dict[int, tuple[float, float]] = {}
    total_w = max(sum(width[n] + gap_x for n in ns) for ns in rows.values()) + gap_x
    for r, ns in rows.items():
        x = (total_w - sum(width[n] + gap_x for n in ns) + gap_x) / 2
        for n in ns:
            where[n] = (x, 10 + r * (box_h + gap_y))
            x += width[n] + gap_x
    height = 20 + (max(rows) + 1) * (box_h + gap_y) - gap_y
    parts = [
        f"<svg xmlns='http://www.w3.org/2000/svg' width='{total_w:.0f}' height='{height:.0f}' "
        "font-family='sans-serif' font-size='11'><defs><marker id='a' viewBox='0 0 8 8' "
        "refX='8' refY='4' markerWidth='7' markerHeight='7' orient='auto'>"
        "<path d='M0,0 L8,4 L0,8 z' fill='#888'/></marker></defs>"
    ]
    for a, b in edges:
        (xa, ya), (xb, yb) = where[a], where[b]
        parts.append(
            f"<line x1='{xa + width[a] / 2:.1f}' y1='{ya + box_h:.1f}' x2='{xb + width[b] / 2:.1f}'"
            f" y2='{yb:.1f}' stroke='#888' stroke-width='1.2' marker-end='url(#a)'/>"
        )
    for n, name in names.items():
        x, y = where[n]
        fill = "#ffd98a" if name in running else "#ffffff"
        parts.append(
            f"<g><title>{html.escape(name)}</title><rect x='{x:.1f}' y='{y:.1f}' rx='6' "
            f"width='{width[n]:.1f}' height='{box_h}' fill='{fill}' stroke='#555'/>"
            f"<text x='{x + width[n] / 2:.1f}' y='{y + 16:.1f}' text-anchor='middle'>"
            f"{html.escape(name)}</text></g>"
        )
    return "".join(parts) + "</svg>"


def report(jobs: list[Job], args: list[str]) -> str:
    by_rule = defaultdict(list)
    for j in jobs:
        by_rule[j.rule].append(j)
    cpu = sum(j.cpu_s or 0 for j in jobs)
    unknown = sum(j.cpu_s is None for j in jobs)
    cfd = [j for j in jobs if j.rule in CFD_RULES]
    lines = [
        "# Workflow plan",
        "",
        f"Dry run of `snakemake {' '.join(args)}`: **{len(jobs)} jobs would run**, "
        f"≈ {hours(cpu)} CPU" + (f" ({unknown} jobs without an estimate)" if unknown else ""),
    ]
    if cfd:
        lines.append(
            f"of which **{len(cfd)} URANS jobs, ≈ {hours(sum(j.cpu_s or 0 for j in cfd))} "
            "solver CPU** (the cost model of the committed cases)."
        )
    lines += ["", "| rule | jobs | CPU (estimate) | why |", "|---|---|---|---|"]
    for rule, js in by_rule.items():
        why = _why(js)
        lines.append(f"| `{rule}` | {len(js)} | {hours(sum(j.cpu_s or 0 for j in js))} | {why} |")
    lines += ["", "## Every job", "", "| rule | wildcards | estimate | from |", "|---|---|---|---|"]
    for j in jobs:
        wc = ", ".join(f"{k}={v}" for k, v in j.wildcards.items()) or "–"
        lines.append(f"| `{j.rule}` | {wc} | {hours(j.cpu_s)} | {j.basis} |")
    return "\n".join(lines) + "\n"


def changed_since_last_build(config: dict) -> str:
    """The config keys whose values differ from the last successful run's (recorded beside its
    results, ``rom.config_files.BUILD_CONFIG``), as a section of the plan."""
    from rom.config_files import BUILD_CONFIG, config_changes

    recorded = ROOT / config.get("results_dir", "results") / BUILD_CONFIG
    if not recorded.is_file():
        return "\n## Config since the last build\n\nNo build recorded in this results folder.\n"
    changes = config_changes(yaml.safe_load(recorded.read_text()) or {}, config)
    lines = ["", "## Config since the last build", ""]
    if not changes:
        lines.append("No config key changed.")
    else:
        lines += ["| key | last build | now |", "|---|---|---|"]
        lines += [f"| `{k}` | {json.dumps(a)} | {json.dumps(b)} |" for k, a, b in changes]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "results/plan")
    ap.add_argument("--exit-code", action="store_true", help="exit 1 where jobs would run")
    known, rest = ap.parse_known_args(argv)
    from rom.config_files import config_files, yaml_problem

    problems = [p for f in config_files(rest) if (p := yaml_problem(f))]
    if problems:  # Snakemake's own message names neither the file nor the line
        print("\n".join(problems), file=sys.stderr)
        return 2
    known.out.mkdir(parents=True, exist_ok=True)
    given = known.out / "given_config.json"
    code, text = dry_run(rest, given_config=given)
    if code:
        print(text[-3000:], file=sys.stderr)
        return 2
    config = json.loads(given.read_text())  # the workflow's own merge of config.yaml and args
    jobs = parse(text)
    estimate(jobs, config)
    md = report(jobs, rest)
    md += changed_since_last_build(config)
    names, edges = rule_graph(rest)
    svg = rule_graph_svg(names, edges, {j.rule for j in jobs}) if names else ""
    if svg:
        (known.out / "rulegraph.svg").write_text(svg)
        md += "\n## Rule graph\n\n`rulegraph.svg`: each rule below those it reads; filled, "
        md += "the rules with jobs to run.\n"
    (known.out / "plan.md").write_text(md)
    import markdown

    body = markdown.markdown(md, extensions=["tables"]) + svg
    (known.out / "plan.html").write_text(
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>Workflow plan"
        "</title><style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px}"
        f"</style></head><body>{body}</body></html>"
    )
    print(md.split("\n\n")[1])
    print(f"wrote {known.out / 'plan.md'} and {known.out / 'plan.html'}")
    return 1 if jobs and known.exit_code else 0


if __name__ == "__main__":
    sys.exit(main())
