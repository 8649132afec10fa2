"""What an OpenFOAM solver log says, line by line: the numbers the live guards
(:mod:`cfd_cases.guards`) and the progress line (:mod:`cfd_cases.progress`) both read."""

from __future__ import annotations

import re

__all__ = ["NUM", "times", "courant_max", "time_steps"]

NUM = r"[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|nan|inf)"  # nan/inf too: a diverged run prints them
_TIME = re.compile(r"^Time = (" + NUM + r")", re.M)
_COURANT = re.compile(r"Courant Number mean: " + NUM + r" max: (" + NUM + r")")
_DELTA_T = re.compile(r"^deltaT = (" + NUM + r")", re.M)


def times(text: str) -> list[str]:
    """The ``Time = …`` values as printed (the last one names where a run stopped)."""
    return _TIME.findall(text)


def courant_max(text: str) -> list[float]:
    return [float(c) for c in _COURANT.findall(text)]


def time_steps(text: str) -> list[float]:
    return [float(d) for d in _DELTA_T.findall(text)]
