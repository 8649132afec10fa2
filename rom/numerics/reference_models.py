"""Engineering dynamic-stall models as references for the averaged theory.

Øye's model (S. Øye, "Dynamic stall, simulated as time lag of separation", Proc. 4th IEA
Symposium on the Aerodynamics of Wind Turbines, 1991), in the form of Hansen, Gaunaa & Madsen
(Risø-R-1354, 2004, §2): the lift interpolates between the attached (inviscid) and the fully
separated lift of the static polar,

    C_L = f C_L,inv(α) + (1 − f) C_L,fs(α),      df/dt = (f_st(α) − f)/τ,

with C_L,inv = C_Lα (α − α0), the static separation function from Kirchhoff's relation
f_st = (2 √(C_L,s/C_L,inv) − 1)² (clipped to [0, 1]) and C_L,fs = (C_L,s − C_L,inv f_st)/(1 − f_st)
(C_L,s/2 where f_st = 1).  Every part comes from the static polar; the one constant is the time
lag τ, published as 3–4 chords travelled (default 3 c/U: τ̂ = Uτ/b = 6).  Nothing is fitted to
the URANS it is compared with.

Hansen, Gaunaa & Madsen's model (Risø-R-1354, 2004, §2; OpenFAST's UAMod 4), a
Beddoes–Leishman-type model with four states: the attached-flow circulation lag by R.T. Jones'
two-term approximation of Wagner's function (x1, x2: α_E = α(1 − A1 − A2) + x1 + x2), a lag of
the attached lift C_L^p = C_Lα(α_E − α0) by T_p (x3, whose angle α_F = x3/C_Lα + α0 sets the
separation), and Øye's separation lag by T_f (x4 of f_st(α_F)):

    C_L = x4 C_Lα (α_E − α0) + (1 − x4) C_L,fs(α_E)    (plunge: no pitch-rate term).

Its published constants: A1 = 0.165, A2 = 0.335, b1 = 0.0455, b2 = 0.3 (Jones), T_p = 1.5 and
T_f = 6 half-chord times; nothing fitted.

Times in half chords b over U (the ROM's units): a plunge at reduced frequency k has period 2π/k.
The periodic states are exact for the linear lag equations (each solved in Fourier space over
one period: no transient is marched).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from ..kinematics import Kinematics
from ..parameters import OYE_TAU_HAT
from ..polars.fits import PchipCurve, PolarFit

Curve = PolarFit | PchipCurve  # the smoothing spline, or PCHIP through the polar's points

__all__ = [
    "OYE_TAU_HAT",
    "HGM_CONSTANTS",
    "HGMConstants",
    "OyeCurves",
    "oye_curves",
    "oye_periodic",
    "oye_plunge",
    "hgm_periodic",
    "reference_plunge",
]


@dataclass(frozen=True)
class HGMConstants:
    """The constants of Hansen, Gaunaa & Madsen's model (Risø-R-1354, 2004): Jones' Wagner
    approximation and the pressure and separation lags, in half-chord times b/U."""

    A1: float = 0.165
    A2: float = 0.335
    b1: float = 0.0455
    b2: float = 0.3
    tau_p_hat: float = 1.5
    tau_f_hat: float = 6.0


HGM_CONSTANTS = HGMConstants()  # as published


@dataclass(frozen=True)
class OyeCurves:
    """The static curves Øye's model interpolates between (angles in radians)."""

    alpha0: float
    slope: float  # C_Lα at α0, per radian

    def inviscid(self, alpha):
        return self.slope * (np.asarray(alpha) - self.alpha0)


def oye_curves(fit: Curve) -> OyeCurves:
    """α0 (zero lift, the root of C_L,s nearest 0) and the lift slope there, from the fit."""
    lo, hi = max(fit.alpha_min, np.radians(-10.0)), min(fit.alpha_max, np.radians(10.0))
    try:
        alpha0 = brentq(lambda a: float(fit.cl(a)), lo, hi)
    except ValueError:
        raise ValueError(
            f"{fit.polar.source}: C_L,s has no zero between {np.degrees(lo):.3g} and "
            f"{np.degrees(hi):.3g} deg; Øye's attached lift needs the zero-lift angle (mirror a "
            "symmetric airfoil's polar)"
        ) from None
    return OyeCurves(alpha0, float(fit.cl(alpha0, 1)))


def separation_functions(fit: Curve, curves: OyeCurves, alpha: np.ndarray):
    """(C_L,inv, f_st, C_L,fs) at ``alpha`` (radians), Hansen et al. (2004) eqs (9)–(11)."""
    cl = np.asarray(fit.cl(alpha), float)
    inv = curves.inviscid(alpha)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(np.abs(inv) > 1e-9, cl / inv, 1.0)
    root = 2.0 * np.sqrt(np.clip(ratio, 0.0, None)) - 1.0
    f_st = np.clip(np.where(root < 0, 0.0, root) ** 2, 0.0, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        fs = np.where(f_st < 1.0 - 1e-9, (cl - inv * f_st) / (1.0 - f_st), cl / 2.0)
    return inv, f_st, fs


def oye_periodic(
    fit: Curve, alpha_of_t: np.ndarray, period: float, tau_hat: float = OYE_TAU_HAT
) -> dict[str, np.ndarray]:
    """The periodic response of Øye's model to α(t) sampled uniformly over one ``period``
    (half-chord time units): lift C_L(t) and separation f(t)."""
    if tau_hat < 0:
        raise ValueError(f"Øye's time lag must be >= 0, got τ̂ = {tau_hat:g}")
    alpha = np.asarray(alpha_of_t, float)
    curves = oye_curves(fit)
    inv, f_st, fs = separation_functions(fit, curves, alpha)
    f = _lag(f_st, period, tau_hat)  # df/dt = (f_st − f)/τ
    return {"alpha": alpha, "f": f, "f_st": f_st, "cl": f * inv + (1.0 - f) * fs}


def _filtered(signal: np.ndarray, period: float, gain) -> np.ndarray:
    """The periodic response of a linear filter with frequency response ``gain(ω)`` to a
    signal sampled uniformly over one ``period``."""
    n = signal.size
    omega = 2 * np.pi * np.fft.rfftfreq(n, d=period / n)
    return np.fft.irfft(np.fft.rfft(signal) * gain(omega), n)


def _lag(signal: np.ndarray, period: float, tau: float) -> np.ndarray:
    """First-order lag τ ẏ + y = signal, periodic state."""
    return _filtered(signal, period, lambda w: 1.0 / (1.0 + 1j * w * tau))


def hgm_periodic(
    fit: Curve, alpha_of_t: np.ndarray, period: float, constants: HGMConstants = HGM_CONSTANTS
) -> dict[str, np.ndarray]:
    """The periodic response of Hansen, Gaunaa & Madsen's model to the quasi-steady angle
    α(t) sampled uniformly over one ``period`` (half-chord time units): lift C_L(t), the
    effective angle α_E(t) and the separation x4(t)."""
    c = constants
    alpha = np.asarray(alpha_of_t, float)
    curves = oye_curves(fit)
    # Jones' Wagner terms in half-chord time: ẋ_i = −b_i x_i + b_i A_i α
    x12 = _filtered(
        alpha, period, lambda w: c.A1 * c.b1 / (c.b1 + 1j * w) + c.A2 * c.b2 / (c.b2 + 1j * w)
    )
    alpha_e = alpha * (1.0 - c.A1 - c.A2) + x12
    cl_p = curves.inviscid(alpha_e)
    alpha_f = _lag(cl_p, period, c.tau_p_hat) / curves.slope + curves.alpha0
    _, f_st, _ = separation_functions(fit, curves, alpha_f)
    x4 = _lag(f_st, period, c.tau_f_hat)
    inv_e, _, fs_e = separation_functions(fit, curves, alpha_e)
    return {"alpha": alpha, "alpha_e": alpha_e, "f": x4, "cl": x4 * inv_e + (1.0 - x4) * fs_e}


def _plunge_alpha(fit: Curve, alpha_star_deg: float, k: float, a_eff_deg: float, samples: int):
    motion = Kinematics.plunge(alpha_star_deg, a_eff_deg, k)
    t = np.arange(samples) * motion.period / samples
    alpha = motion.alpha_eff(k * t)
    fit.check_range(float(alpha.min()), float(alpha.max()), "the oscillation α* ± A_eff")
    return motion.H, motion.period, alpha


def reference_plunge(
    model: str,
    fit: Curve,
    alpha_star_deg: float,
    k: float,
    a_eff_deg: float,
    tau_hat: float | None = None,
    samples: int = 4096,
) -> dict[str, float]:
    """Cycle-mean lift of a reference model (``oye`` or ``hgm``) for plunging h = H b cos(ωt)
    at reduced frequency k with effective-angle amplitude A_eff = arctan(Hk), on the
    quasi-steady α_eff(t).  ``tau_hat``: the separation lag Uτ/b (default: the published, 6
    for both)."""
    H, period, alpha = _plunge_alpha(fit, alpha_star_deg, k, a_eff_deg, samples)
    if model == "oye":
        tau = OYE_TAU_HAT if tau_hat is None else tau_hat
        res = oye_periodic(fit, alpha, period, tau)
    elif model == "hgm":
        constants = HGM_CONSTANTS if tau_hat is None else replace(HGM_CONSTANTS, tau_f_hat=tau_hat)
        if constants.tau_f_hat < 0:
            raise ValueError(f"the separation lag must be >= 0, got τ̂ = {tau_hat:g}")
        tau = constants.tau_f_hat
        res = hgm_periodic(fit, alpha, period, constants)
    else:
        raise ValueError(f"reference model {model!r}: oye or hgm")
    cl_s = float(fit.cl(np.radians(alpha_star_deg)))
    mean = float(res["cl"].mean())
    return {
        "model": model,
        "alpha_deg": alpha_star_deg,
        "k": k,
        "A_eff_deg": a_eff_deg,
        "H": H,
        "tau_hat": tau,
        "CL_s": cl_s,
        "CL_mean": mean,
        "dCL": mean - cl_s,
        "f_mean": float(res["f"].mean()),
    }


def oye_plunge(
    fit: Curve,
    alpha_star_deg: float,
    k: float,
    a_eff_deg: float,
    tau_hat: float = OYE_TAU_HAT,
    samples: int = 4096,
) -> dict[str, float]:
    """Øye's model for plunging (:func:`reference_plunge` with ``model="oye"``)."""
    return reference_plunge("oye", fit, alpha_star_deg, k, a_eff_deg, tau_hat, samples)
