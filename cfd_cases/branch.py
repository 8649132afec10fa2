"""One branch of the static polar past stall: its angles in sweep order, each started from its
neighbour's final state, so that the polar holds one flow state; a finished branch's summaries,
checked to be one branch.
"""

from __future__ import annotations

import inspect
import json
from pathlib import Path

from rom.files import write_atomic
from rom.records import StaticResult

from .campaign import to_jsonable
from .static import run_static

__all__ = ["run_sweep", "branch_order", "branch_summaries", "branch_summary_path"]


def branch_summary_path(directory: Path | str, alpha_deg: float) -> Path:
    """Where :func:`run_sweep` keeps the summary of one angle of a branch (``a{α}.json``),
    and where :func:`branch_summaries` reads it."""
    return Path(directory) / f"a{alpha_deg:g}.json"


def run_sweep(
    alphas_deg: list[float],
    root: Path | str,
    start: Path | str,
    level: str = "coarse",
    summaries: Path | str | None = None,
    **static_kw,
) -> list[dict]:
    """One branch of the static polar past stall: the angles in the order given
    (up: 14, 15, … 25; down: 25, 24, … 14), each a URANS started from the final state of the
    angle before (the first from ``start``), each run to a settled mean as :func:`run_static`.

    With ``summaries`` (a directory) each angle's summary is written there as ``a{α}.json``
    as it finishes, and an angle whose summary is there is not run again: a sweep stopped
    mid-way resumes at its first unfinished angle (that one from its last written time).
    Each summary records under ``sweep`` the start and the settings it was run with; a kept
    summary run otherwise (a changed ``urans_time``, another start) is refused, not reused.
    """
    root, prev = Path(root), Path(start)
    out_dir = Path(summaries) if summaries is not None else None
    # what made each summary: a kept one must match what is asked now, else it is stale
    # (resolved against run_static's defaults: the command line and the workflow spell them
    # differently; the processes do not change the flow)
    defaults = inspect.signature(run_static).parameters
    keys = ("reynolds", "airfoil", "iterations", "urans_time", "urans_dt", "tol")
    keys += ("outer_correctors",)
    asked = {"level": level, **{k: static_kw.get(k, defaults[k].default) for k in keys}}
    # the window's settings where given (a summary from before they existed had neither)
    for k in ("mean_uncertainty", "urans_max_time"):
        if static_kw.get(k) is not None:
            asked[k] = static_kw[k]
    done = []
    for a in alphas_deg:
        path = branch_summary_path(out_dir, a) if out_dir is not None else None
        made = {"start": str(prev), **asked}
        if path is not None and path.exists():
            summary = json.loads(path.read_text())
            if summary.get("sweep") != made:
                raise ValueError(
                    f"{path}: this angle of the branch was run with {summary.get('sweep')}, "
                    f"now asked for {made}; fix: delete {out_dir} and {root} to rerun the "
                    "branch with the new settings, or restore them"
                )
        else:
            summary = {**run_static(a, root, level, branch_from=prev, **static_kw), "sweep": made}
            if path is not None:  # whole or not at all: a rerun trusts what it finds
                write_atomic(path, json.dumps(to_jsonable(summary), indent=1))
        done.append(summary)
        prev = root / summary["case"]
    return done


def branch_summaries(
    directory: Path | str, alphas_deg: list[float], start: dict | None = None
) -> list[StaticResult]:
    """The summaries of a finished static branch, as :func:`run_sweep` writes them
    (``a{α}.json`` in ``directory``), for the angles in sweep order.

    Refused (``ValueError`` naming the file and the fix) if an angle has no summary (the branch
    is not finished: a partial branch is not a polar), a summary is not one, or the summaries
    are not one branch: each angle must have started from the final state of the one before
    (the first, with ``start``, from the case of that summary).
    """
    d = Path(directory)
    missing = [a for a in alphas_deg if not branch_summary_path(d, a).is_file()]
    if missing:
        raise ValueError(
            f"{d}: no summary of {', '.join(f'{a:g}' for a in missing)} deg; the branch is "
            "not finished (fix: rerun its `python -m cfd_cases sweep` command, which resumes "
            "at its first unfinished angle)"
        )
    rows = [StaticResult.from_json(branch_summary_path(d, a)) for a in alphas_deg]
    # each angle with the one it must have started from (the first: the start, if given)
    if start is not None:
        pairs = zip([start, *rows[:-1]], rows, strict=True)
    else:
        pairs = zip(rows[:-1], rows[1:], strict=True)
    for before, s in pairs:
        started = Path(s.get("sweep", {}).get("start", "")).name
        if started != before["case"]:
            raise ValueError(
                f"{s.source}: started from {started or 'no recorded state'}, not from the final "
                f"state of the {before['alpha_deg']:g} deg case before it ({before['case']}): "
                "these summaries are not one branch (fix: give the angles in the order the "
                "sweep ran them, or rerun the branch)"
            )
    return rows


def branch_order(alpha_deg: list[float], direction: str) -> list[float]:
    """The angles a static branch runs, in sweep order: ``up`` all of them rising
    (the first from a lower angle's solution); ``down`` the rest falling, from the top angle's
    own solution (the campaign's, which starts the downward branch)."""
    angles = sorted({float(a) for a in alpha_deg})
    if direction == "up":
        return angles
    if direction == "down":
        return angles[::-1][1:]
    raise ValueError(f"branch direction {direction!r}: up or down")
