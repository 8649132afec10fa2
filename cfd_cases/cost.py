"""What a CFD case costs before it runs: solver CPU per cell, time step and PIMPLE iteration,
fitted to the committed summaries' provenance (their cells, steps, iterations and measured CPU
time), and the estimate of a static angle or a plunging case from its settings.

The fit is a median of per-case ratios, one per kind of run (steady SIMPLE iterations, static
URANS, plunging URANS): the cost of a step is proportional to the cells and to the PIMPLE
iterations within a few per cent on this machine, and a median is not moved by a case that
was restarted or run beside another.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .mesh import LEVELS, cell_count

__all__ = ["CostModel", "fit_cost_model"]


@dataclass(frozen=True)
class CostModel:
    """Solver CPU seconds per cell and step (× PIMPLE iterations for the transient runs),
    and how many committed cases each rate was fitted to."""

    steady: float
    urans: float
    plunge: float
    cases: dict

    def static(
        self,
        level: str,
        iterations: int,
        urans: bool,
        urans_time: float,
        urans_dt: float,
        outer_correctors: int = 2,
    ) -> float:
        """CPU seconds of a static angle: the steady iterations, and with ``urans`` the
        transient run of ``urans_time`` at ``urans_dt`` (its nominal steps; a run on to twice
        the time where the mean has not settled is not foreseen)."""
        cells = cell_count(LEVELS[level])
        cpu = self.steady * cells * iterations
        if urans:
            cpu += self.urans * cells * (urans_time / urans_dt) * outer_correctors
        return float(cpu)

    def plunging(
        self, level: str, steps_per_cycle: int, cycles: int, outer_correctors: int
    ) -> float:
        """CPU seconds of a plunging case run ``cycles`` cycles (a run on is not foreseen)."""
        cells = cell_count(LEVELS[level])
        return float(self.plunge * cells * steps_per_cycle * cycles * outer_correctors)


def fit_cost_model(reference: Path | str) -> CostModel:
    """The rates of :class:`CostModel` from every summary under ``reference`` (the committed
    campaign and convergence study) that records its cells and CPU time."""
    steady, urans, plunge = [], [], []
    for path in sorted(Path(reference).rglob("*.json")):
        try:
            d = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        if not isinstance(d, dict) or "provenance" not in d:
            continue
        prov = d["provenance"]
        cpu, cells = prov.get("cpu_time_s"), prov.get("cells")
        if not cpu or not cells:
            continue
        if "time_steps" in prov and "spec" in d:  # a plunging case
            iterations = d["spec"].get("outer_correctors", 10)
            plunge.append(cpu / (cells * prov["time_steps"] * iterations))
        elif str(d.get("method", "")).startswith("steady"):
            iterations = d.get("samples", 625) * 4  # the mean is over the last quarter
            steady.append(cpu / (cells * iterations))
        elif "window" in d and "transient" in str(d.get("method", "")):
            dt = 0.01  # the campaign's nominal step (cfd.urans_dt)
            iterations = 10 if "10 PIMPLE" in d["method"] else 2
            urans.append(cpu / (cells * (d["window"][1] / dt) * iterations))
    if not (steady and urans and plunge):
        raise ValueError(
            f"{reference}: the cost model needs committed steady, static URANS and plunging "
            f"summaries with their CPU time (found {len(steady)}, {len(urans)}, {len(plunge)})"
        )
    return CostModel(
        float(np.median(steady)),
        float(np.median(urans)),
        float(np.median(plunge)),
        {"steady": len(steady), "urans": len(urans), "plunge": len(plunge)},
    )
