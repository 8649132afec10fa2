"""Engineering dynamic-stall models as references for the averaged theory (issue 15).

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

Times in half chords b over U (the ROM's units): a plunge at reduced frequency k has period 2π/k.
The periodic state is exact for the linear lag equation (solved in Fourier space over one
period: no transient is marched).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..parameters import OYE_TAU_HAT, plunge_amplitude
from ..polars.fits import PchipCurve, PolarFit

Curve = PolarFit | PchipCurve  # the smoothing spline, or PCHIP through the polar's points

__all__ = ["OYE_TAU_HAT", "OyeCurves", "oye_curves", "oye_periodic", "oye_plunge"]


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
    n = alpha.size
    omega = 2 * np.pi * np.fft.rfftfreq(n, d=period / n)
    f = np.fft.irfft(np.fft.rfft(f_st) / (1.0 + 1j * omega * tau_hat), n)  # df/dt = (f_st − f)/τ
    return {"alpha": alpha, "f": f, "f_st": f_st, "cl": f * inv + (1.0 - f) * fs}


def oye_plunge(
    fit: Curve,
    alpha_star_deg: float,
    k: float,
    a_eff_deg: float,
    tau_hat: float = OYE_TAU_HAT,
    samples: int = 4096,
) -> dict[str, float]:
    """Cycle-mean lift of Øye's model for plunging h = H b cos(ωt) at reduced frequency k with
    effective-angle amplitude A_eff = arctan(Hk), on the quasi-steady α_eff(t)."""
    H = plunge_amplitude(k, a_eff_deg)
    period = 2 * np.pi / k
    t = np.arange(samples) * period / samples
    alpha = np.radians(alpha_star_deg) + np.arctan(H * k * np.sin(k * t))
    fit.check_range(float(alpha.min()), float(alpha.max()), "the oscillation α* ± A_eff")
    res = oye_periodic(fit, alpha, period, tau_hat)
    cl_s = float(fit.cl(np.radians(alpha_star_deg)))
    mean = float(res["cl"].mean())
    return {
        "model": "oye",
        "alpha_deg": alpha_star_deg,
        "k": k,
        "A_eff_deg": a_eff_deg,
        "H": H,
        "tau_hat": tau_hat,
        "CL_s": cl_s,
        "CL_mean": mean,
        "dCL": mean - cl_s,
        "f_mean": float(res["f"].mean()),
    }
