"""The motion (3.1), defined once: what a prediction, a simulation, the reference models, the
figures and the URANS cases (``cfd_cases.specs.PlungeCase``) mean by α*, H, A_eff and k.

    α(t) = α* + A_α cos θ,   h(t) = H b cos(θ + φ),   θ = ωt,   k = ωb/U,

with h positive **downward**, as in the paper's §4, so that the plunge adds
ḣ/U = −Hk sin(θ + φ) to the angle: the effective angle of attack (4.16) is

    α_eff(θ) = α(θ) + arctan(ḣ/U) = α* + A_α cos θ − arctan(Hk sin(θ + φ)),

and a pure plunge swings it by ±A_eff, A_eff = arctan(Hk) (:func:`effective_amplitude_deg`;
its inverse :func:`rom.parameters.plunge_amplitude`).  One period is T = 2π b/(kU).  The
defaults (k = 1/2, A_eff = 5°: the URANS sweep's, §6) are :mod:`rom.parameters`'s.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .parameters import DEFAULT_K, plunge_amplitude

__all__ = ["Kinematics", "effective_amplitude_deg", "effective_angle", "plunge_angle", "period"]


def effective_amplitude_deg(H, k):
    """A_eff = arctan(Hk) in degrees: how far a plunge of amplitude H (per half chord) at
    reduced frequency k swings the effective angle (the largest ḣ/U of (3.1) is Hk)."""
    out = np.degrees(np.arctan(np.multiply(H, k)))
    return float(out) if np.ndim(out) == 0 else out


def plunge_angle(theta, H, k, phase=0.0):
    """arctan(ḣ/U) = −arctan(Hk sin(θ + φ)) (radians): the angle the plunge h = H b cos(θ + φ),
    h positive downward, adds to α at phase θ = ωt.  The one place of the sign."""
    theta = np.asarray(theta, float)
    return -np.arctan(H * k * np.sin(theta + phase if phase else theta))


def effective_angle(alpha_star, theta, H=0.0, k=DEFAULT_K, pitch_amplitude=0.0, phase=0.0):
    """α_eff(θ) = α* + A_α cos θ − arctan(Hk sin(θ + φ)) (radians in, radians out): the
    effective angle of attack of the motion (3.1) at phase θ = ωt (h positive downward)."""
    theta = np.asarray(theta, float)
    alpha = alpha_star + pitch_amplitude * np.cos(theta) if pitch_amplitude else alpha_star
    return alpha + plunge_angle(theta, H, k, phase)


def period(k: float, half_chord: float = 1.0, U: float = 1.0) -> float:
    """T = 2π/ω = 2π b/(kU): one cycle of the motion (in b/U by default)."""
    return 2 * math.pi * half_chord / (k * U)


@dataclass(frozen=True)
class Kinematics:
    """The motion (3.1): α* (degrees, one or an array), plunge amplitude H (per half chord b),
    pitch amplitude A_α and plunge phase lead φ (degrees), reduced frequency k = ωb/U.

    Build a plunge from its effective-angle amplitude as the command line takes it with
    :meth:`plunge` (``Kinematics.plunge(12.0, a_eff_deg=5.0, k=0.5)``), from a workflow
    configuration's ``kinematics`` block with :meth:`from_config`."""

    alpha_deg: float | np.ndarray
    H: float = 0.0
    pitch_amplitude_deg: float = 0.0
    phase_deg: float = 0.0
    k: float = DEFAULT_K

    def __post_init__(self) -> None:
        for name in ("H", "pitch_amplitude_deg", "phase_deg", "k"):
            v = getattr(self, name)
            if not np.isfinite(v):
                raise ValueError(f"{name} = {v} is not a finite number")
        if self.k <= 0:
            raise ValueError(f"reduced frequency k must be > 0, got {self.k}")
        if self.H < 0 or self.pitch_amplitude_deg < 0:
            raise ValueError(
                "amplitudes H and pitch amplitude must be >= 0 (use the phase for sign)"
            )

    @classmethod
    def plunge(cls, alpha_deg, a_eff_deg: float, k: float = DEFAULT_K) -> Kinematics:
        """Plunging at the effective-angle amplitude A_eff = arctan(Hk) (degrees), as the
        command line's ``--plunge-aeff-deg`` gives it."""
        return cls(alpha_deg, H=plunge_amplitude(k, a_eff_deg), k=k)

    @classmethod
    def from_config(cls, kinematics: Mapping, alpha_deg) -> Kinematics:
        """The plunge of a workflow configuration's ``kinematics`` block (``k``,
        ``a_eff_deg``) at mean angle(s) ``alpha_deg``."""
        return cls.plunge(alpha_deg, kinematics["a_eff_deg"], kinematics["k"])

    @property
    def motion(self) -> str:
        if self.H > 0 and self.pitch_amplitude_deg > 0:
            return "combined"
        if self.pitch_amplitude_deg > 0:
            return "pitch"
        return "plunge"

    @property
    def plunge_a_eff_deg(self) -> float:
        """The plunge's own effective-angle amplitude arctan(Hk) (degrees)."""
        return effective_amplitude_deg(self.H, self.k)

    @property
    def a_eff(self) -> float:
        """Largest excursion of α_eff from α*: A_α + arctan(Hk) (radians)."""
        return float(np.radians(self.pitch_amplitude_deg) + np.arctan(self.H * self.k))

    @property
    def period(self) -> float:
        """One cycle, 2π/k in b/U."""
        return period(self.k)

    def alpha_eff(self, theta) -> np.ndarray:
        """α_eff(θ) of this motion (radians; :func:`effective_angle`), α* of one angle."""
        return effective_angle(
            np.radians(self.alpha_deg),
            theta,
            self.H,
            self.k,
            np.radians(self.pitch_amplitude_deg),
            np.radians(self.phase_deg),
        )
