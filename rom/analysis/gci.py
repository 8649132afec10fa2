"""Roache's grid convergence index (ASME V&V 20) of two or three solutions refined by known
ratios, and the observed order of three."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.optimize import brentq

__all__ = ["grid_convergence_index", "observed_order", "MAX_OBSERVED_ORDER"]

# an observed order past this is no discretisation error of the campaign's schemes (second
# order at most): the search for it stops there, long before r^p overflows
MAX_OBSERVED_ORDER = 64


def grid_convergence_index(
    values: list[float], ratio: float | Sequence[float], order: float | None = None
) -> dict[str, float]:
    """Roache's grid convergence index of the finest of 2 or 3 solutions (coarse → fine) whose
    mesh size or time step shrinks by ``ratio`` > 1 at each refinement (ASME V&V 20): one
    factor for all, or one per refinement (coarse → fine), as meshes built by hand refine.

    With three solutions and no ``order`` the observed order p is used (:func:`observed_order`:
    p = ln(ε₃₂/ε₂₁)/ln r for a constant ratio) with the safety factor 1.25; with two, the
    formal ``order`` must be given and the factor is 3.  Returns ``order``, ``observed`` (1.0 if
    p was observed), the Richardson-extrapolated value, the fine solution's estimated error,
    ``gci`` = factor × |error| / |fine|, and ``gci_coarser``, the same for the next-coarser
    solution (its error r^p times the fine one's, r its refinement to the finest, from the
    same extrapolation): the uncertainty of a solution at that level, e.g. the step of a case
    on another mesh.
    """
    f = [float(v) for v in values]
    ratios = [float(ratio)] * (len(f) - 1) if np.isscalar(ratio) else [float(r) for r in ratio]
    if len(f) not in (2, 3) or len(ratios) != len(f) - 1 or min(ratios) <= 1:
        raise ValueError(
            f"need 2 or 3 solutions and a refinement ratio > 1 for each refinement, got {f}, "
            f"{ratio}"
        )
    observed = len(f) == 3 and order is None
    if observed:
        order = observed_order(f, ratios)
    if order is None:
        raise ValueError("two solutions: give the formal order of the scheme")
    last = ratios[-1]  # the refinement to the finest solution
    error = (f[-1] - f[-2]) / (last**order - 1)  # Richardson: fine minus the limit
    safety = 1.25 if len(f) == 3 else 3.0
    return {
        "order": order,
        "observed": float(observed),
        "extrapolated": f[-1] + error,
        "error_fine": error,
        "gci": safety * abs(error) / abs(f[-1]),
        "gci_coarser": safety * abs(error * last**order) / abs(f[-2]),
    }


def observed_order(values: Sequence[float], ratios: Sequence[float]) -> float:
    """The order p of three solutions f₃, f₂, f₁ (coarse → fine, ``values``) with f = f* + C hᵖ
    exactly, their refinement ratios r₃₂, r₂₁ (``ratios``, > 1) taken as exact.

    With h₁ = 1, h₂ = r₂₁, h₃ = r₃₂ r₂₁ the changes' ratio is
    (f₂ − f₃)/(f₁ − f₂) = r₂₁ᵖ (r₃₂ᵖ − 1)/(r₂₁ᵖ − 1): increasing in p from ln r₃₂/ln r₂₁ at
    p → 0 (Celik et al. 2008, J. Fluids Eng. 130, 078001, eq. 3, solved as one root), and
    r^p for a constant ratio r.  Refused (``ValueError``) where the changes alternate in sign
    (no monotone convergence) or do not shrink fast enough for any p > 0 (the solutions are
    not in the asymptotic range: refine further).
    """
    f3, f2, f1 = (float(v) for v in values)
    r32, r21 = (float(r) for r in ratios)
    e32, e21 = f2 - f3, f1 - f2
    if e21 == 0 or e32 / e21 <= 0:
        raise ValueError(
            f"solutions {[f3, f2, f1]} do not converge monotonically: no observed order; give "
            "the formal order or refine further"
        )
    if r32 == r21:
        p = float(np.log(e32 / e21) / np.log(r21))
    else:
        target = np.log(e32 / e21)

        def changes(p: float) -> float:  # ln of the changes' ratio at order p
            return p * np.log(r21) + np.log(np.expm1(p * np.log(r32)) / np.expm1(p * np.log(r21)))

        p = 0.0  # at or below the p → 0 limit: no positive order
        if target > np.log(np.log(r32) / np.log(r21)):
            hi = 1.0
            while changes(hi) < target:
                hi *= 2
                if hi > MAX_OBSERVED_ORDER:
                    raise ValueError(
                        f"solutions {[f3, f2, f1]}: the coarser change is "
                        f"{e32 / e21:.3g} times the finer, an observed order above "
                        f"{MAX_OBSERVED_ORDER}: not a discretisation error (a coarse solution "
                        "of another flow state?); check the cases or refine further"
                    )
            p = float(brentq(lambda q: changes(q) - target, 1e-9, hi, xtol=1e-14, rtol=1e-14))
    if p <= 0:
        raise ValueError(
            f"solutions {[f3, f2, f1]} (refinement ratios {[r32, r21]}) change more at the finer "
            "refinement than at the coarser: no positive observed order, not in the asymptotic "
            "range; refine further"
        )
    return p
