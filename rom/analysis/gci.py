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
# Oberkampf & Roy (2010): an observed order within 10 % of the formal one is taken as
# the formal order (factor 1.25); otherwise the factor is 3 and the order is bounded to
# [0.5, formal]
FORMAL_ORDER_AGREEMENT = 0.1
MIN_ORDER_USED = 0.5


def grid_convergence_index(
    values: list[float], ratio: float | Sequence[float], order: float | None = None
) -> dict[str, float]:
    """Roache's grid convergence index of the finest of 2 or 3 solutions (coarse → fine) whose
    mesh size or time step shrinks by ``ratio`` > 1 at each refinement (ASME V&V 20): one
    factor for all, or one per refinement (coarse → fine), as meshes built by hand refine.

    ``order`` is the scheme's formal order.  With two solutions it must be given and is used
    with the safety factor 3.  With three the observed order p̂ is solved
    (:func:`observed_order`: p̂ = ln(ε₃₂/ε₂₁)/ln r for a constant ratio) and returned as
    ``observed_p``.  Without ``order`` it is used with the factor 1.25 (Roache).  With
    ``order`` it is used only where it agrees with the formal order within 10 %, and then the
    formal order is taken with the factor 1.25.  Elsewhere the factor is 3 and the order
    min(max(0.5, p̂), formal) (Oberkampf & Roy 2010, *Verification and Validation in
    Scientific Computing*; Roache's own rule reverts to the formal order and the factor 3
    where p̂ is unreasonable).  An observed order far above
    the formal one is not taken on trust: it says the coarse solution's error is not yet the
    scheme's (a wall resolution that also changes, a solution outside the asymptotic range).

    Returns ``order`` (the one used), ``observed`` (1.0 if that is the observed order),
    ``observed_p`` (p̂; NaN for two solutions), ``safety_factor``, the
    Richardson-extrapolated value at that order, the fine solution's estimated error, ``gci``
    = factor × |error| / |fine|, and ``gci_coarser``, the same for the next-coarser solution
    (its error r^p times the fine one's, r its refinement to the finest, from the same
    extrapolation): the uncertainty of a solution at that level, e.g. the step of a case on
    another mesh.
    """
    f = [float(v) for v in values]
    ratios = [float(ratio)] * (len(f) - 1) if np.isscalar(ratio) else [float(r) for r in ratio]
    if len(f) not in (2, 3) or len(ratios) != len(f) - 1 or min(ratios) <= 1:
        raise ValueError(
            f"need 2 or 3 solutions and a refinement ratio > 1 for each refinement, got {f}, "
            f"{ratio}"
        )
    if len(f) == 2 and order is None:
        raise ValueError("two solutions: give the formal order of the scheme")
    observed_p = observed_order(f, ratios) if len(f) == 3 else float("nan")
    if len(f) == 2:
        used, safety = float(order), 3.0
    elif order is None:
        used, safety = observed_p, 1.25
    elif abs(observed_p - order) <= FORMAL_ORDER_AGREEMENT * order:
        used, safety = float(order), 1.25
    else:
        used, safety = min(max(MIN_ORDER_USED, observed_p), float(order)), 3.0
    last = ratios[-1]  # the refinement to the finest solution
    error = (f[-1] - f[-2]) / (last**used - 1)  # Richardson: fine minus the limit
    return {
        "order": used,
        "observed": float(used == observed_p),
        "observed_p": observed_p,
        "safety_factor": safety,
        "extrapolated": f[-1] + error,
        "error_fine": error,
        "gci": safety * abs(error) / abs(f[-1]),
        "gci_coarser": safety * abs(error * last**used) / abs(f[-2]),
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
