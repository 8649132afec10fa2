"""An ensemble of admissible fits of one polar, for the uncertainty band of every prediction.

A prediction made on a fitted lift curve inherits the fit's uncertainty twice over: from the
scatter of the points (a URANS polar past stall scatters by 0.1 in C_L) and from the choice of
fit (a smoothing spline, the same weighted by each point's σ, PCHIP through the points).  The
ensemble holds both:

* **the points, by a wild bootstrap** of the lift residuals of each spline's fit: each member's
  data are c_i + r_i v_i with r_i = c_i − ĉ_i and v_i = ±1 with equal odds (Rademacher), so a
  point that the curve misses by much moves by much, whatever the cause.  The residuals are the
  GCV spline's for it and for PCHIP, and the weighted spline's own for it (of the points' σ:
  Reinsch's criterion makes them so), one draw of signs per copy for all choices (the wild bootstrap
  needs no equal variances, and keeps every angle: a smoothing spline cannot take the repeated
  angles of a resampling with replacement). The perturbation goes on the points rather than on
  the fit ĉ, so that the members centre on the central fit (below). C_D is taken as measured (it
  enters only through its value, interpolated linearly), C_D,f is held at the central fit's, k_S
  follows each member's C_L through (5.17). Every spline keeps the λ of its fit to the points as
  they are: a member is then that fit plus the (linear) smoother's response to the perturbation,
  with no λ chosen anew by GCV on rougher data (which smooths more and would put the whole
  ensemble off the fit it is the band of);
* **the fit choices** admissible for the route: ``gcv``, ``weighted`` where the polar carries
  ``cl_std``, and ``pchip`` only for routes that need no C″_L,s (the finite-amplitude averaging,
  the reference models); never for the O(ε²) series.

A band is the central ``level`` of the members' predictions (percentiles): a statement about
the lift curve's uncertainty, not about the model's error.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .fits import FIT_CHOICES, PolarFit, fit_polar, suction_data
from .polar import Polar, PolarError
from .smoothing import recovered_smoothing

__all__ = ["FitEnsemble", "fit_ensemble", "admissible_fits", "band_limits"]


@dataclass(frozen=True)
class FitEnsemble:
    """The members of an ensemble of fits of one polar and how they were drawn."""

    central: PolarFit  # the fit every member perturbs (the polar set's own)
    members: tuple[PolarFit, ...]
    choices: tuple[str, ...]  # the fit choices among the members
    n_bootstrap: int
    seed: int
    level: float  # the central fraction a band spans

    def with_curvature(self) -> tuple[PolarFit, ...]:
        """The members a route that needs C″_L,s can use (all but PCHIP)."""
        return tuple(m for m in self.members if m.has_curvature)

    def band(self, values) -> tuple[np.ndarray, np.ndarray]:
        """The band of one prediction over the members: ``values`` has one row per member."""
        return band_limits(values, self.level)


def admissible_fits(polar: Polar, needs_curvature: bool) -> tuple[str, ...]:
    """The fit choices a route can use on ``polar``: the GCV spline; the weighted spline where
    the points carry ``cl_std``; PCHIP where the route needs no C″_L,s."""
    choices = ["gcv"]
    if polar.cl_std is not None:
        choices.append("weighted")
    if not needs_curvature:
        choices.append("pchip")
    return tuple(choices)


def fit_ensemble(
    central: PolarFit,
    n_bootstrap: int,
    seed: int = 0,
    level: float = 0.9,
    needs_curvature: bool = True,
    choices: tuple[str, ...] | None = None,
) -> FitEnsemble:
    """Fits of ``n_bootstrap`` wild-bootstrap copies of ``central``'s polar, each by every
    admissible fit choice (:func:`admissible_fits`, or ``choices``), each spline choice with
    the λ of its fit to the points as they are (given, or the one GCV chose there, recovered by
    :func:`rom.polars.fits.recovered_smoothing`), k_S with ``central``'s λ, C_D,f held.

    ``n_bootstrap = 0`` gives the fit choices on the points as they are; the members then span
    only the choice of fit.
    """
    if n_bootstrap < 0:
        raise ValueError(f"n_bootstrap must be >= 0, got {n_bootstrap}")
    if not 0.0 < level < 1.0:
        raise ValueError(f"the band's level must lie in (0, 1), got {level:g}")
    polar = central.polar
    choices = admissible_fits(polar, needs_curvature) if choices is None else tuple(choices)
    for c in choices:
        if c not in FIT_CHOICES:
            raise ValueError(f"fit choice {c!r}: one of {FIT_CHOICES}")
        if c == "pchip" and needs_curvature:
            raise PolarError(
                f"{polar.source}: a route that needs C″_L,s cannot take PCHIP members; "
                "leave pchip out of the ensemble's choices"
            )
    # each choice's fit to the points as they are, once: each spline keeps its smoothing (given,
    # Reinsch's, or the λ that GCV chose there), so that a member differs from it by the linear
    # smoother applied to the perturbation alone, not by a λ that GCV would choose anew on
    # rougher data (which smooths more, so that the whole ensemble would lie off the fit it is
    # the band of)
    own = {c: _fit_to_points(central, c) for c in {*choices, "gcv"}}
    smoothing = {c: _smoothing_of(own[c]) for c in choices if c != "pchip"}
    ks_data, _ = suction_data(polar, central.cd_friction)
    ks_lam = recovered_smoothing(polar.alpha, ks_data, central.ks_spline)
    # each spline's residuals from its own fit (the weighted spline's are of the points' σ, the
    # GCV spline's of its one noise level); PCHIP passes through the points and has none: it
    # takes the GCV spline's
    residual = {c: polar.cl - own["gcv" if c == "pchip" else c].cl(polar.alpha) for c in choices}
    rng = np.random.default_rng(seed)
    # one draw of signs per copy, shared by the choices: a copy is one perturbation of the
    # points, fitted every admissible way
    signs = [rng.choice((-1.0, 1.0), size=polar.cl.size) for _ in range(n_bootstrap)]
    members = []
    for v in signs or [np.zeros(polar.cl.size)]:
        for c in choices:
            # on the points, not on the fit: at a fixed λ the smoother is linear, so a member
            # is the choice's fit plus the smoother's response to r∘v, centred on that fit
            # (around the fit it would be the fit smoothed twice, less curved at a peak)
            cl = polar.cl + residual[c] * v
            members.append(
                fit_polar(
                    replace(polar, cl=cl),
                    smoothing.get(c),
                    cd_friction=central.cd_friction,
                    fit=c,
                    ks_lam=ks_lam,
                )
            )
    members = tuple(members)
    return FitEnsemble(central, members, choices, n_bootstrap, seed, level)


def _fit_to_points(central: PolarFit, choice: str) -> PolarFit:
    """The ``choice`` fit of ``central``'s points as they are: ``central`` itself if it is that
    fit (its λ kept), else the choice with its own λ, C_D,f held at ``central``'s."""
    if central.curve == choice:
        return central
    return fit_polar(central.polar, cd_friction=central.cd_friction, fit=choice)


def _smoothing_of(fit: PolarFit) -> float | None:
    """The λ of a spline fit: its own where it has one (given, or the weighted fit's by
    Reinsch's criterion), else the one GCV chose, recovered (``None``: not recovered, GCV per
    member)."""
    if not np.isnan(fit.lam_cl):
        return float(fit.lam_cl)
    return recovered_smoothing(fit.polar.alpha, fit.polar.cl, fit.cl_spline)


def band_limits(values, level: float = 0.9) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper limits of the central ``level`` of ``values`` along axis 0 (one row per
    ensemble member): the (1 − level)/2 and (1 + level)/2 percentiles, linearly interpolated."""
    v = np.asarray(values, dtype=float)
    if v.ndim == 0 or v.shape[0] == 0:
        raise ValueError("a band needs at least one member")
    tail = 50.0 * (1.0 - level)
    lo, hi = np.percentile(v, [tail, 100.0 - tail], axis=0)
    return lo, hi
