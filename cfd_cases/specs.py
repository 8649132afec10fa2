"""What a case is: the flow, a static case and a plunging case, checked on construction.

Writing OpenFOAM cases: a static airfoil (steady simpleFoam or transient pimpleFoam URANS) and a
rigidly plunging airfoil (pimpleFoam on a moving mesh), k-ω SST, with force coefficients.

Units: chord c = 1, free stream U = 1 (so ν = 1/Re), half chord b = 1/2.  The angle of attack is
set by the direction of the free stream, not by rotating the mesh; lift and drag directions of
``forceCoeffs`` follow it.  The plunge (3.1) is h(t) = H b cos(ωt + φ) with h positive
downward, normal to the free stream, so the mesh moves by −(h(t) − h(0)) along
(−sin α*, cos α*); it starts at rest (for φ ≠ 0 the amplitude ramps up over the first cycle)
because an impulsive start diverged on this machine.  Transient runs adapt the time step to a
Courant limit (never above the nominal step), so force histories are not uniformly sampled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rom.kinematics import Kinematics, effective_amplitude_deg, period
from rom.parameters import DEFAULT_A_EFF_DEG, DEFAULT_K, HALF_CHORD, plunge_amplitude

from .geometry import naca4
from .mesh import LEVELS, MeshLevel

OPENFOAM_VERSION = "v1912 (Debian openfoam 1912.200626)"


class CaseError(ValueError):
    """A case that cannot be written as asked, with the value at fault and the fix."""


@dataclass(frozen=True)
class Flow:
    """Free stream and turbulence (k-ω SST) of a case."""

    airfoil: str = "NACA 0012"
    reynolds: float = 5e5
    alpha_deg: float = 0.0
    turbulence_intensity: float = 0.001
    viscosity_ratio: float = 1.0

    def __post_init__(self) -> None:
        naca4(self.airfoil, 5)  # refuses what the mesh generator cannot make
        if not math.isfinite(self.reynolds) or self.reynolds <= 0:
            raise CaseError(f"Reynolds number {self.reynolds} must be positive")
        if not -30.0 <= self.alpha_deg <= 30.0:
            raise CaseError(
                f"angle of attack {self.alpha_deg} deg: the C-grid serves |α| <= 30 deg "
                "(the free stream must leave through the outlet side)"
            )

    @property
    def nu(self) -> float:
        return 1.0 / self.reynolds

    @property
    def k_inf(self) -> float:
        return 1.5 * self.turbulence_intensity**2

    @property
    def omega_inf(self) -> float:
        return self.k_inf / (self.viscosity_ratio * self.nu)


def _check_transient(outer_correctors: int, courant_limit: float) -> None:
    if outer_correctors < 1:
        raise CaseError(f"outer_correctors = {outer_correctors}: need at least 1 PIMPLE iteration")
    if not math.isfinite(courant_limit) or courant_limit <= 0:
        raise CaseError(f"courant_limit = {courant_limit} must be a positive number")


def _check_run(processes: int) -> None:
    if not isinstance(processes, int) or processes < 1:
        raise CaseError(
            f"processes = {processes}: need at least 1 (one serial solver); fix: --processes 1 "
            "(cfd.processes) or more"
        )


def check_error_target(
    value: float | None, flag: str, key: str, until: str, otherwise: str
) -> None:
    """Refuse a standard-error target (a static URANS's ``--mean-uncertainty``, a plunge's
    ``--stationary-tolerance``) that no record can meet: ``None`` (no such test) or a positive
    number.  A zero or negative one would run the case on to its limit, ``until``, hours of a
    core, only to refuse it; ``otherwise`` says what having none means."""
    if value is not None and not (math.isfinite(value) and value > 0):
        raise CaseError(
            f"{flag} {value:g} ({key}): no standard error reaches a target that is not "
            f"positive, so the case would run on to {until} and be refused; fix: a positive "
            f"target in C_L, e.g. 0.01, or none ({otherwise})"
        )


# where the command line and the workflow set a static case's length and step
_STATIC_FLAGS = {
    "end_time": "--urans-time, cfd.urans_time",
    "delta_t": "--urans-dt, cfd.urans_dt",
    "write_every": "the case's write interval",
}


def _check_static_length(iterations, end_time, delta_t, write_every) -> None:
    """A static case's length and step: what a solver given them would run, or crash on (a
    zero time step is a floating-point exception in pimpleFoam's first step)."""
    if not isinstance(iterations, int) or iterations < 1:
        raise CaseError(
            f"iterations = {iterations}: need at least 1 steady iteration; fix: a positive "
            "--iterations (cfd.iterations), e.g. 2500"
        )
    for name, value in (("end_time", end_time), ("delta_t", delta_t), ("write_every", write_every)):
        if not math.isfinite(value) or value <= 0:
            raise CaseError(
                f"{name} = {value} (c/U) must be a positive number; fix: a positive "
                f"{_STATIC_FLAGS[name]}"
            )
    if delta_t > end_time:
        raise CaseError(
            f"delta_t = {delta_t} is longer than the run, end_time = {end_time} c/U; fix: a "
            f"shorter step ({_STATIC_FLAGS['delta_t']})"
        )


TIME_SCHEMES = ("Euler", "backward", "CrankNicolson <psi>")


def _check_scheme(time_scheme: str) -> None:
    """Euler (1st order), backward (2nd) or Crank–Nicolson with off-centring ψ in [0, 1]
    (``CrankNicolson 0.9``: ψ = 1 is 2nd-order Crank–Nicolson, 0 is Euler)."""
    name, *rest = time_scheme.split()
    ok = (name in ("Euler", "backward") and not rest) or (
        name == "CrankNicolson" and len(rest) == 1 and _unit_number(rest[0])
    )
    if not ok:
        raise CaseError(
            f"time_scheme {time_scheme!r}: choose Euler, backward or CrankNicolson ψ (0 <= ψ <= 1)"
        )


def _unit_number(text: str) -> bool:
    try:
        return 0.0 <= float(text) <= 1.0
    except ValueError:
        return False


@dataclass(frozen=True)
class StaticCase:
    """A static angle of attack: ``steady`` (simpleFoam iterations) or transient (pimpleFoam)."""

    flow: Flow
    mesh: str | MeshLevel = "coarse"
    steady: bool = True
    iterations: int = 2000
    end_time: float = 40.0  # transient: convective units c/U
    delta_t: float = 0.005
    write_every: float = 5.0
    processes: int = 1
    outer_correctors: int = 2
    courant_limit: float = 30.0
    time_scheme: str = "backward"
    kind: str = field(default="static", init=False)

    def __post_init__(self) -> None:
        _check_transient(self.outer_correctors, self.courant_limit)
        _check_scheme(self.time_scheme)
        _check_run(self.processes)
        _check_static_length(self.iterations, self.end_time, self.delta_t, self.write_every)


@dataclass(frozen=True)
class PlungeCase:
    """Rigid plunging h(t) = H b cos(ωt + φ) at reduced frequency k = ωb/U (3.1)."""

    flow: Flow
    k: float = DEFAULT_K
    H: float = plunge_amplitude(DEFAULT_K, DEFAULT_A_EFF_DEG)
    phase_deg: float = 0.0
    mesh: str | MeshLevel = "coarse"
    steps_per_cycle: int = 430
    cycles: int = 8
    snapshots_per_cycle: int = 8
    processes: int = 1
    outer_correctors: int = 10  # fewer let spurious suction bursts through (docs/decisions.md D3)
    courant_limit: float = 30.0  # D5
    time_scheme: str = "Euler"  # backward diverged at this step (D2)
    kind: str = field(default="plunge", init=False)

    def __post_init__(self) -> None:
        _check_transient(self.outer_correctors, self.courant_limit)
        _check_scheme(self.time_scheme)
        if not math.isfinite(self.k) or self.k <= 0 or self.k > 10:
            raise CaseError(f"reduced frequency k = {self.k} must lie in (0, 10]")
        if not math.isfinite(self.H) or self.H <= 0 or self.H * HALF_CHORD > 2.0:
            raise CaseError(
                f"plunge amplitude H = {self.H} (per half chord) must be positive and the "
                "displacement H b at most 2 chords"
            )
        if effective_amplitude_deg(self.H, self.k) > 30:
            raise CaseError(
                f"arctan(Hk) = {effective_amplitude_deg(self.H, self.k):.1f} deg: the "
                "effective-angle amplitude must stay below 30 deg"
            )
        if self.steps_per_cycle < 20 or self.cycles < 1:
            raise CaseError("need at least 20 steps per cycle and 1 cycle")
        if self.snapshots_per_cycle < 1:
            raise CaseError(f"snapshots_per_cycle = {self.snapshots_per_cycle}: need at least 1")
        _check_run(self.processes)

    @property
    def motion(self) -> Kinematics:
        """The case's motion (3.1) in :mod:`rom.kinematics`' terms (α* the flow's angle)."""
        return Kinematics(self.flow.alpha_deg, H=self.H, phase_deg=self.phase_deg, k=self.k)

    @property
    def period(self) -> float:
        """T = 2π/ω with ω = kU/b, U = 1, b = 1/2."""
        return period(self.k, HALF_CHORD)

    @property
    def delta_t(self) -> float:
        return self.period / self.steps_per_cycle

    def displacement(self, t: np.ndarray) -> np.ndarray:
        """Mesh displacement −(h(t) − h(0)) normal to the free stream (up positive) for
        h(t) = H b cos(ωt + φ), h down positive."""
        w = 2 * math.pi / self.period
        phi = math.radians(self.phase_deg)
        hb = self.H * HALF_CHORD
        if abs(math.sin(phi)) < 1e-12:
            return -hb * (np.cos(w * t + phi) - math.cos(phi))
        # start at rest: ramp s(t) = (1 − cos(π t/T))/2 over the first cycle
        s = np.where(t < self.period, 0.5 * (1 - np.cos(np.pi * t / self.period)), 1.0)
        return -hb * s * (np.cos(w * t + phi) - math.cos(phi))


def mesh_level(mesh: str | MeshLevel) -> MeshLevel:
    if isinstance(mesh, MeshLevel):
        return mesh
    try:
        return LEVELS[mesh]
    except KeyError:
        raise CaseError(f"mesh level {mesh!r}: choose one of {sorted(LEVELS)}") from None
