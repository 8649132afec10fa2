"""One vocabulary for the ROM's constants and the motion, with one source of defaults.

Every layer that takes the ROM's constants (the simulation, the predictions, the command line,
the workflow's ``rom`` config block) takes them under these names, with these defaults: the
paper's (§4: k_hf = 1/2, μ_v = 1, quarter-chord axis, τ̂₁ = 2, no delay, the finite added-mass
lag, lift poles fixed in dimensional time).

Lengths: the ROM works in half chords b (U = b = 1 in the ε-study); the URANS cases and the
figures in chords c = 2b.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields

__all__ = [
    "FIT_RANGE_DEG",
    "OYE_TAU_HAT",
    "AVERAGING_METHODS",
    "HALF_CHORD",
    "DEFAULT_K",
    "DEFAULT_A_EFF_DEG",
    "LIFT_DYNAMICS_CHOICES",
    "STALL_MODEL_CHOICES",
    "SUCTION_CHOICES",
    "DEFAULT_SUCTION",
    "MOTIONS",
    "TAU_V_SCALINGS",
    "OUTPUTS",
    "ROUTES",
    "TRUNCATIONS",
    "FIT_CHOICES",
    "ROMConstants",
    "plunge_amplitude",
    "rotational_circulation",
    "tau_v_scaling",
]

HALF_CHORD = 0.5  # b, in chords
# the motion's defaults (rom.kinematics): the reduced frequency and effective-angle amplitude of
# the paper's URANS sweep (§6); the config schema's defaults and the command line's are these
# (tests/test_parameters.py)
DEFAULT_K = 0.5
DEFAULT_A_EFF_DEG = 5.0
# the vocabularies of the engine, the fits and the command line, here below them so that the
# constants and the command line's parser need no sympy; the engine keeps its own (its source
# alone keys the derivation cache) and tests/test_parameters.py checks that they agree, and
# with the config schema
LIFT_DYNAMICS_CHOICES = ("paper", "convective")
STALL_MODEL_CHOICES = ("none", "kirchhoff", "oye")
# the rest of the vocabulary the command line offers (the engine's and the fits' own), here so
# that parsing it imports no sympy, scipy or pandas
SUCTION_CHOICES = ("constant", "alpha")
DEFAULT_SUCTION = "alpha"  # k_S(α) of the polar; "constant": its value at α*
MOTIONS = ("plunge", "pitch", "combined")
TAU_V_SCALINGS = ("finite", "zero", "convective")
OUTPUTS = ("lift", "drag", "separation")
ROUTES = ("voc", "orbit")
TRUNCATIONS = ("second", "first")
# how the static lift curve is fitted: the GCV smoothing spline (the default), a spline weighted
# by each point's uncertainty (the polar's ``cl_std``), or PCHIP through the points
# (shape-preserving, no second derivative: for the routes that need none)
FIT_CHOICES = ("gcv", "weighted", "pchip")
# the window of a polar that is fitted unless a polar set's fit_range_deg or `rom fit
# --fit-range-deg` says otherwise: the paper's oscillations stay within ±30°, and a table to
# ±180° (Sheldahl & Klimas) has its bluff-body branch outside it
FIT_RANGE_DEG = (-30.0, 30.0)
# Uτ/b of the separation lag of Øye's reference model (rom.numerics.reference_models): 3 chords
# travelled, as published (Øye 1991; Hansen, Gaunaa & Madsen 2004 give 3–4 c/U)
OYE_TAU_HAT = 6.0
# how a cycle mean is averaged: the derived O(ε²) series (the paper's) or at the actual
# amplitude (the ROM's periodic response harmonic by harmonic, rom.numerics.finite_amplitude)
AVERAGING_METHODS = ("series", "finite")


def plunge_amplitude(k: float, a_eff_deg: float) -> float:
    """H (per half chord) of a plunge whose effective angle swings by ±A_eff: the largest
    ḣ/U of (3.1) is Hk, so A_eff = arctan(Hk) and H = tan(A_eff)/k."""
    if not 0 <= a_eff_deg < 90:
        raise ValueError(
            f"the effective-angle amplitude must be in [0, 90) deg, got {a_eff_deg:g}: it is "
            "arctan(Hk), the largest angle the plunge adds"
        )
    if k <= 0:
        raise ValueError(f"the reduced frequency k must be > 0, got {k:g}")
    return math.tan(math.radians(a_eff_deg)) / k


def rotational_circulation(hinge_a: float) -> float:
    """k_α̇ of potential flow, π(1 − 2a): Theodorsen's 2πb²(1/2 − a) α̇ term of (4.3)."""
    return math.pi * (1 - 2 * hinge_a)


def tau_v_scaling(tau_v_hat: float | None) -> str:
    """How the added-mass lag scales in the limit (5.2), from its value: ``None`` the paper's
    finite lag (τ_v fixed in dimensional time: ``finite``), ``0`` the algebraic law (4.5)
    (``zero``), a positive τ̂_v = Uτ_v/b a lag fixed in convective time (``convective``)."""
    if tau_v_hat is None:
        return "finite"
    if tau_v_hat < 0:
        raise ValueError(f"tau_v_hat must be >= 0 or None, got {tau_v_hat}")
    return "zero" if tau_v_hat == 0 else "convective"


@dataclass(frozen=True)
class ROMConstants:
    """The ROM's constants (4.17)–(4.19), the paper's values by default.

    Parameters
    ----------
    k_hf
        High-frequency gain of the lift dynamics (1/2 in potential flow).
    lift_dynamics
        ``paper``: poles fixed in dimensional time (only k_hf survives the limit);
        ``convective``: poles scaled with U/b (G(ik) at the reduced frequency appears).
    hinge_a
        Pitch axis at a·b behind mid-chord (−1/2: quarter chord).
    k_alphadot
        Rotational-circulation coefficient of (4.3); ``None``: :func:`rotational_circulation`.
    mu_v
        Added mass over its potential-flow value πρb².
    tau_v_hat
        Added-mass lag: see :func:`tau_v_scaling`.
    tau1_hat, tau2_hat
        Goman–Khrabrov lag and delay, τ = τ̂ b/U.
    stall_model
        How the circulatory lift sees separation (:data:`rom.engine.model.STALL_MODEL_CHOICES`):
        ``none``, the paper's C_L,s(α_eff); ``kirchhoff`` or ``oye``, through the lagged x_s.
    """

    k_hf: float = 0.5
    lift_dynamics: str = "paper"
    hinge_a: float = -0.5
    k_alphadot: float | None = None
    mu_v: float = 1.0
    tau_v_hat: float | None = None
    tau1_hat: float = 2.0
    tau2_hat: float = 0.0
    stall_model: str = "none"

    def __post_init__(self) -> None:
        if self.stall_model not in STALL_MODEL_CHOICES:
            raise ValueError(
                f"stall_model must be one of {STALL_MODEL_CHOICES}, got {self.stall_model!r}"
            )
        if self.lift_dynamics not in LIFT_DYNAMICS_CHOICES:
            raise ValueError(
                f"lift_dynamics must be one of {LIFT_DYNAMICS_CHOICES}, got {self.lift_dynamics!r}"
            )
        tau_v_scaling(self.tau_v_hat)  # refuses a negative lag
        if self.tau1_hat <= 0:
            raise ValueError(f"tau1_hat must be > 0, got {self.tau1_hat}")
        # each a physical magnitude: a negative one computes a number, but of no flow
        for name, why in (
            ("k_hf", "the lift's high-frequency gain D of (4.8): negative turns the lift against "
             "the angle"),
            ("mu_v", "the added mass over πρb²: negative is no fluid's"),
            ("tau2_hat", "the Goman–Khrabrov delay, x0 at α − τ₂α̇: negative is an advance, "
             "the separation ahead of its cause"),
        ):  # fmt: skip
            if getattr(self, name) < 0:
                raise ValueError(
                    f"{name} must be >= 0 ({why}), got {getattr(self, name)}; fix: give a "
                    f"non-negative {name} (the paper's: {getattr(ROMConstants, name)})"
                )

    @property
    def k_ad(self) -> float:
        """k_α̇: the given value, else potential flow's π(1 − 2a)."""
        return rotational_circulation(self.hinge_a) if self.k_alphadot is None else self.k_alphadot

    @property
    def tau_v_scaling(self) -> str:
        return tau_v_scaling(self.tau_v_hat)

    @classmethod
    def names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(ROMConstants))

    @classmethod
    def from_config(cls, block: Mapping, **changes) -> ROMConstants:
        """From the workflow's ``rom`` config block (its keys are these names)."""
        return cls(**{**{n: block[n] for n in ROMConstants.names()}, **changes})

    def constants(self) -> dict:
        """The constants alone, by name (as the ``rom`` config block holds them)."""
        return {n: getattr(self, n) for n in ROMConstants.names()}
