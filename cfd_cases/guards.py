"""Refusing a diverged run: the live guards of a solver run (its Courant number, its adaptive step,
its force coefficients), the checks of its log after it, and the record a diverged run leaves
so that a rerun with the same guards refuses at once.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

from . import solver_log
from .directories import solver_application

__all__ = ["CaseDiverged", "CaseTimedOut", "DIVERGED", "Guards", "case_guards", "check_log"]

_NUM = solver_log.NUM


class CaseDiverged(RuntimeError):
    """A run that failed or diverged, naming the case, the time and what went wrong."""


class CaseTimedOut(CaseDiverged):
    """A run stopped for running past its time limit: refused as a failed run, but not
    recorded as diverged (another attempt, given more time, may finish)."""


# A solver run that diverged leaves this record in its case; a rerun with the same guards
# refuses at once with the recorded reason instead of spending the CPU to diverge again from
# the last written time (the solver is deterministic: it would, at the same time).
DIVERGED = "diverged.json"


def case_guards(manifest: dict, max_courant: float = 200.0, max_coefficient: float = 50.0):
    """The live divergence guards of a case's solver run (:class:`Guards`): a transient run's
    step may not fall below 1/100 of its nominal one."""
    nominal = manifest.get("facts", {}).get("delta_t") or manifest.get("delta_t") or 0.0
    steady = solver_application(manifest) == "simpleFoam"
    return Guards(max_courant, 0.0 if steady else nominal / 100, max_coefficient)


def recorded_divergence(case: Path, guards: dict) -> None:
    """Raise the divergence a previous run of ``case`` with the same ``guards`` recorded."""
    record = case / DIVERGED
    if record.is_file():
        previous = json.loads(record.read_text())
        if previous.get("guards") == guards:
            raise CaseDiverged(
                f"{previous['message']} [recorded by an earlier run in {record}: delete it "
                "to run the case again]"
            )


@dataclass(frozen=True)
class Guards:
    """Live divergence tests of a transient run.

    A fixed step diverges with a growing Courant number; an adaptive step (Courant-limited)
    hides that by shrinking the step instead, so a step far below the nominal one and force
    coefficients out of any physical range count as divergence too.
    """

    max_courant: float = 200.0
    min_delta_t: float = 0.0
    max_coefficient: float = 50.0

    def check(self, text: str) -> str | None:
        """What in this piece of solver output says the run diverged, or None."""
        co = solver_log.courant_max(text)
        bad = [c for c in co if not math.isfinite(c) or c > self.max_courant]
        if bad:
            return f"Courant number {bad[0]:.3g} above {self.max_courant:g}"
        dts = solver_log.time_steps(text)
        small = [d for d in dts if not d >= self.min_delta_t]
        if small:
            return f"time step {small[0]:.3g} below {self.min_delta_t:.3g} (1/100 of nominal)"
        cl = [float(c) for c in re.findall(r"^\s+C[ld]\s+: (" + _NUM + r")", text, re.M)]
        big = [c for c in cl if not abs(c) <= self.max_coefficient]
        if big:
            return f"force coefficient {big[0]:.3g} beyond ±{self.max_coefficient:g}"
        return None


def check_log(
    text: str,
    case: Path,
    max_residual: float = 1e3,
    max_courant: float = 200.0,
    skip_steps: int = 5,
) -> dict:
    """Scan a solver log; raise :class:`CaseDiverged` on NaN/inf, huge residuals or Courant."""
    times = solver_log.times(text)
    last_time = float(times[-1]) if times else None
    fatal = re.search(r"FOAM FATAL(?: IO)? ERROR:\s*\n(.+)", text)
    if fatal or re.search(r"sigFpe::sigHandler|Floating point exception \(core", text):
        where = f" near t = {last_time:g}" if last_time is not None else ""
        what = f"fatal error: {fatal.group(1).strip()}" if fatal else "floating point exception"
        raise CaseDiverged(
            f"{case}: the solver stopped{where} ({what}); a floating point "
            "exception means divergence: reduce the time step or smooth the mesh"
        )
    courants = solver_log.courant_max(text)
    residuals = re.findall(r"Solving for (\w+), Initial residual = (" + _NUM + r")", text)
    for name, val in residuals:
        if val.lower() in ("nan", "inf", "-inf"):
            raise CaseDiverged(
                f"{case}: {name} residual is {val} near t = {last_time}; the run "
                "diverged (reduce the time step, check the mesh)"
            )
    if any(not math.isfinite(c) for c in courants):
        raise CaseDiverged(f"{case}: Courant number is not finite near t = {last_time}")
    if courants[skip_steps:] and max(courants[skip_steps:]) > max_courant:
        raise CaseDiverged(
            f"{case}: Courant number {max(courants):.3g} above {max_courant:g} "
            f"near t = {last_time}; the run is diverging (reduce the time step)"
        )
    late = [float(v) for _, v in residuals[skip_steps * 4 :]]
    if late and max(late) > max_residual:
        raise CaseDiverged(
            f"{case}: a residual reached {max(late):.3g} (> {max_residual:g}) near "
            f"t = {last_time}; the run diverged"
        )
    return {"end_time": last_time, "courant_max": max(courants) if courants else None}


def check_forces(case: Path, limit: float) -> None:
    """A run whose force coefficients explode diverged, even if the solver kept going."""
    from .forces import ForceError, read_force_coefficients

    try:
        df = read_force_coefficients(case, to_latest_time=False)  # its forces, however far
    except ForceError:
        return
    big = df[(df["Cl"].abs() > limit) | (df["Cd"].abs() > limit)]
    if len(big):
        t = float(big["Time"].iloc[0])
        raise CaseDiverged(
            f"{case}: force coefficients exceed {limit:g} from t = {t:g} "
            f"(C_L = {big['Cl'].iloc[0]:.3g}); the run diverged: reduce the time step or "
            "relaxation, or use a smoother mesh"
        )
