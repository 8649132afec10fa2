"""What a simulation of the ROM (4.17) is asked: its lift dynamics (the transfer function of (4.4)),
its parameters (the ROM's constants and the steady curves), the motions (3.1) as cases, and the
periodic result it returns.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..engine.model import ROMOptions
from ..kinematics import Kinematics
from ..parameters import DEFAULT_K, ROMConstants

__all__ = [
    "LiftDynamics",
    "JONES_WAGNER",
    "jones_wagner",
    "ModelParameters",
    "Case",
    "PeriodicResult",
]


Curve = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class LiftDynamics:
    """Non-dimensional lift transfer function (4.9) with unit DC gain.

    Ĝ(p) = (k_hf p^n + b_{n−1} p^{n−1} + … + b_0) / (p^n + a_{n−1} p^{n−1} + … + a_0), b_0 = a_0.
    """

    a: tuple[float, ...]
    b: tuple[float, ...]
    k_hf: float

    def __post_init__(self) -> None:
        if len(self.a) != len(self.b) or not self.a:
            raise ValueError("lift dynamics need n >= 1 denominator and numerator coefficients")
        if not np.isclose(self.a[0], self.b[0]):
            raise ValueError("unit DC gain needs b_0 = a_0")

    @property
    def order(self) -> int:
        return len(self.a)

    def transfer(self, p: complex | np.ndarray) -> complex | np.ndarray:
        """Ĝ(p)."""
        n = self.order
        num = self.k_hf * p**n + sum(self.b[i] * p**i for i in range(n))
        den = p**n + sum(self.a[i] * p**i for i in range(n))
        return num / den

    def with_high_frequency_gain(self, k_hf: float) -> LiftDynamics:
        """Ĝ' = k_hf + (1 − k_hf)(Ĝ − Ĝ(∞))/(1 − Ĝ(∞)): same poles, G'(0) = 1, G'(∞) = k_hf."""
        if np.isclose(k_hf, self.k_hf):
            return self
        g = (1 - k_hf) / (1 - self.k_hf)
        b = tuple(
            k_hf * ai + g * (bi - self.k_hf * ai) for ai, bi in zip(self.a, self.b, strict=True)
        )
        return LiftDynamics(self.a, b, k_hf)


# R.T. Jones (1938): Wagner's function φ(s) ≈ 1 − 0.165 e^{−0.0455 s} − 0.335 e^{−0.3 s}, so
# Ĝ(p) = p L[φ](p) = 1 − 0.165 p/(p + 0.0455) − 0.335 p/(p + 0.3).
JONES_WAGNER = LiftDynamics(
    a=(0.0455 * 0.3, 0.0455 + 0.3),
    b=(0.0455 * 0.3, 0.0455 + 0.3 - 0.165 * 0.3 - 0.335 * 0.0455),
    k_hf=0.5,
)


def jones_wagner(k_hf: float) -> LiftDynamics:
    """R.T. Jones' Wagner approximation with the high-frequency gain ``k_hf`` (the ROM's lift
    dynamics unless another Ĝ is given)."""
    return JONES_WAGNER.with_high_frequency_gain(k_hf)


@dataclass(frozen=True, kw_only=True)
class ModelParameters(ROMConstants):
    """Numbers and curves of one ROM: its constants (:class:`rom.parameters.ROMConstants`, the
    paper's by default) with the steady curves, the suction and the lift transfer function.

    Parameters
    ----------
    lift_curve, separation_curve
        C_L,s(α) and x0(α), vectorised callables (α in radians).
    suction
        Constant k_S or a callable k_S(α_eff).
    lift_transfer
        Ĝ(p) of (4.9); ``None``: R.T. Jones' Wagner approximation with the high-frequency gain
        ``k_hf``.  Given, its own gain must be ``k_hf``.

    With a stall model (``kirchhoff``, ``oye``: the lift through the lagged x_s) the ROM is
    nonlinear in its states: its periodic orbit is found by Newton shooting.
    """

    lift_curve: Curve
    separation_curve: Curve
    suction: float | Curve = 2 * np.pi
    lift_transfer: LiftDynamics | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.lift_transfer is not None and not np.isclose(self.lift_transfer.k_hf, self.k_hf):
            raise ValueError(
                f"the lift transfer function's high-frequency gain {self.lift_transfer.k_hf:g} "
                f"is not k_hf = {self.k_hf:g}; give one of them"
            )

    @property
    def transfer(self) -> LiftDynamics:
        """Ĝ(p): the given one, else Jones' Wagner approximation with ``k_hf``."""
        if self.lift_transfer is not None:
            return self.lift_transfer
        return jones_wagner(self.k_hf)

    @property
    def options(self) -> ROMOptions:
        return ROMOptions(
            order=self.transfer.order,
            tau_v="zero" if self.tau_v_hat == 0 else "finite",
            suction="alpha" if callable(self.suction) else "constant",
            stall_model=self.stall_model,
        )


@dataclass(frozen=True)
class Case:
    """One motion (3.1): α = α* + A_α cos ωt, h = H b cos(ωt + φ), at speed U (k = ωb/U)."""

    alpha_star: float
    A_alpha: float = 0.0
    H: float = 0.0
    phase: float = 0.0
    k: float = DEFAULT_K
    U: float = 1.0

    @classmethod
    def from_kinematics(cls, kin: Kinematics, alpha_star: float, U: float = 1.0) -> Case:
        """The motion ``kin`` (degrees) at one mean angle ``alpha_star`` (radians), speed U."""
        return cls(
            float(alpha_star),
            np.radians(kin.pitch_amplitude_deg),
            kin.H,
            np.radians(kin.phase_deg),
            kin.k,
            U,
        )


@dataclass
class PeriodicResult:
    """Cycle means (and one period of history) of the periodic orbit, per case."""

    cases: list[Case]
    theta: np.ndarray
    CL: np.ndarray  # (m, N) over one period, θ = ωt
    CD: np.ndarray
    xs: np.ndarray
    CL_s: np.ndarray
    CD_s: np.ndarray
    xs_0: np.ndarray

    @property
    def CL_mean(self) -> np.ndarray:
        return self.CL.mean(axis=1)

    @property
    def CD_mean(self) -> np.ndarray:
        return self.CD.mean(axis=1)

    @property
    def xs_mean(self) -> np.ndarray:
        return self.xs.mean(axis=1)
