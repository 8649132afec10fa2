"""The small files a campaign leaves for the next machine and the repository: its polar and a
static branch's, written from the per-angle summaries, and the export of a campaign's summaries
into the committed reference data (``cfd_cases/reference``).
"""

from __future__ import annotations

import shutil
from pathlib import Path

from rom.records import StaticResult

from .branch import branch_summaries

__all__ = ["branch_polar_files", "campaign_polar_file", "export_reference"]


def branch_polar_files(
    direction: str,
    alphas_deg: list[float],
    summaries: Path,
    campaign: Path,
    dst: Path,
    start: Path | None = None,
) -> dict:
    """Write ``polar_{direction}.csv`` and its provenance in ``dst`` from a finished branch
    (:func:`cfd_cases.branch.branch_summaries`) and the campaign's summaries below it."""
    from rom.polars.urans import write_branch_polar

    order = sorted(alphas_deg, reverse=direction == "down")
    if list(alphas_deg) != order or len(set(alphas_deg)) != len(alphas_deg):
        raise ValueError(
            f"--alphas-deg {' '.join(f'{a:g}' for a in alphas_deg)}: a {direction}ward branch "
            f"runs its angles {'falling' if direction == 'down' else 'rising'}; give them in "
            "the order the sweep ran them"
        )
    first = StaticResult.from_json(start) if start is not None else None
    branch = branch_summaries(summaries, alphas_deg, first)
    statics = sorted(campaign.glob("a*.json"))
    if not statics:
        raise ValueError(f"{campaign}: no static summaries (a*.json); give the campaign's")
    polar, prov = dst / f"polar_{direction}.csv", dst / f"polar_{direction}_provenance.json"
    written = write_branch_polar(
        polar, prov, [StaticResult.from_json(p) for p in statics], branch, direction, first
    )
    return {
        "polar": str(polar),
        "provenance": str(prov),
        "branch": direction,
        "angles_deg": written["angles_deg"],
    }


def campaign_polar_file(directories: list[Path], csv: Path) -> dict:
    """Write the polar of the static summaries in ``directories`` to ``csv``, its provenance
    beside it (``<stem>_provenance.json``); an angle summarised twice is refused."""
    from rom.polars.urans import write_campaign_polar

    paths = [p for d in directories for p in sorted(Path(d).glob("a*.json"))]
    if not paths:
        raise ValueError(f"{', '.join(map(str, directories))}: no static summaries (a*.json)")
    summaries = [StaticResult.from_json(p) for p in paths]
    seen: dict[float, Path] = {}
    for path, s in zip(paths, summaries, strict=True):
        if s.alpha_deg in seen:
            raise ValueError(
                f"{path} and {seen[s.alpha_deg]} both summarise {s.alpha_deg:g} deg; keep one"
            )
        seen[s.alpha_deg] = path
    provenance = csv.with_name(f"{csv.stem}_provenance.json")
    prov = write_campaign_polar(csv, provenance, summaries)
    return {"polar": str(csv), "provenance": str(provenance), "angles_deg": prov["angles_deg"]}


def export_reference(src: Path, dst: Path) -> dict:
    """Copy the polar, its provenance, the per-case summaries, the vorticity snapshots (gridded,
    float16; no OpenFOAM fields, no meshes), the mesh study's table with its provenance and the
    static branches (their polars, provenance and per-angle summaries) and the regime sweep's
    plunging cases."""
    if not (src / "static").exists():
        raise ValueError(f"{src}: no static/ summaries; run the campaign first")
    dst.mkdir(parents=True, exist_ok=True)
    copied = []
    for name in (
        "polar.csv",
        "polar_provenance.json",
        "plunge_validation.csv",
        "observations.json",
        "mesh_study.csv",
        "mesh_study_provenance.json",
    ):
        if (src / name).exists():
            shutil.copy2(src / name, dst / name)
            copied.append(name)
    for sub in (
        "static",
        "static_extended",
        "plunge",
        "regime",
        "branches",
        "branches/up",
        "branches/down",
    ):
        if (src / sub).exists():
            (dst / sub).mkdir(exist_ok=True)
            found = [*(src / sub).glob("*.json"), *(src / sub).glob("*.npz")]
            for f in sorted([*found, *(src / sub).glob("polar_*.csv")]):
                shutil.copy2(f, dst / sub / f.name)
                copied.append(f"{sub}/{f.name}")
    return {"copied": copied, "to": str(dst)}
