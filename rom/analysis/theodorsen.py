"""Theodorsen's function C(k) (4.12) and the leading-edge suction parameter of (6.1), with its
table over a plunging cycle (Fig. 12)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from scipy.special import hankel2

from ..parameters import plunge_amplitude

__all__ = ["theodorsen", "lesp_plunge", "lesp_table", "LESP_CRITICAL_NACA0012_RE5E5"]

# Narsipur et al. (2016): critical LESP of NACA 0012 at k ≈ 0.5 from 0.32 (Re 3e4) to 0.5 (Re 3e6);
# the paper interpolates 0.35 for Re 5e5 (§6.2).
LESP_CRITICAL_NACA0012_RE5E5 = 0.35


def theodorsen(k: float | np.ndarray) -> complex | np.ndarray:
    """C(k) = H1⁽²⁾(k) / (H1⁽²⁾(k) + i H0⁽²⁾(k)), eq. (4.12); k > 0."""
    k = np.asarray(k, dtype=float)
    if np.any(k <= 0):
        raise ValueError("Theodorsen's function needs a reduced frequency k > 0")
    h1 = hankel2(1, k)
    h0 = hankel2(0, k)
    out = h1 / (h1 + 1j * h0)
    return complex(out) if out.ndim == 0 else out


def lesp_plunge(
    theta: np.ndarray, alpha_star: float, H: float, k: float, phase: float = 0.0
) -> np.ndarray:
    """LESP(t) = sin α* + (ḣ/U) C(k), eq. (6.1), over the cycle θ = ωt of the motion (3.1).

    With h = H b cos(θ + φ), ḣ/U = −Hk sin(θ + φ) = Re(i H k e^{i(θ+φ)}); "(ḣ/U) C(k)" is the
    response of the filter C(k) to it, Re(C(k) i H k e^{i(θ+φ)}).
    """
    c = theodorsen(k)
    return np.sin(alpha_star) + np.real(c * 1j * H * k * np.exp(1j * (np.asarray(theta) + phase)))


def lesp_table(config: Mapping, samples: int = 201) -> pd.DataFrame:
    """LESP (6.1) over one plunging cycle at each configured α* (Fig. 12)."""
    theta = np.linspace(0, 2 * np.pi, samples)
    kin = config["kinematics"]
    H = plunge_amplitude(kin["k"], kin["a_eff_deg"])
    rows = []
    for a in config["lesp"]["alpha_star_deg"]:
        lesp = lesp_plunge(theta, np.radians(a), H, kin["k"])
        rows.append(
            pd.DataFrame({"t_over_T": theta / (2 * np.pi), "alpha_star_deg": a, "lesp": lesp})
        )
    return pd.concat(rows, ignore_index=True)
