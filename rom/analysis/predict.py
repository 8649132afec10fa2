"""Cycle-mean predictions for a fitted polar and a motion: by the derived O(ε²) formulas
(:func:`averaged`, §5) or by time-marching the full ROM to its periodic orbit (:func:`simulated`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..engine.derive import DeriveOptions, derive, thrust_control_parameter
from ..kinematics import Kinematics
from ..numerics.evaluate import evaluate, formula_values
from ..numerics.finite_amplitude import finite_amplitude_periodic
from ..numerics.problem import Case, ModelParameters, jones_wagner
from ..parameters import AVERAGING_METHODS, DEFAULT_SUCTION, ROMConstants
from ..polars.kirchhoff import kirchhoff_derivatives

__all__ = [
    "Kinematics",
    "ROMSettings",
    "averaged",
    "averaged_bands",
    "averaged_each",
    "simulated",
    "BANDED",
]


@dataclass(frozen=True)
class ROMSettings(ROMConstants):
    """The ROM's constants of a prediction (:class:`rom.parameters.ROMConstants`, the paper's
    by default) and how its suction is taken: k_S(α) of the polar (``alpha``) or a constant
    (``constant``: ``k_S_constant``, or k_S at α* if that is ``None``)."""

    suction: str = DEFAULT_SUCTION
    k_S_constant: float | None = None

    def lift_transfer(self):
        return jones_wagner(self.k_hf)


def _context(kin: Kinematics, settings: ROMSettings) -> dict[str, object]:
    """The motion and model options a prediction was made for (part of every record)."""
    return {
        "motion": kin.motion,
        "k": kin.k,
        "H": kin.H,
        "pitch_amplitude_deg": kin.pitch_amplitude_deg,
        "phase_deg": kin.phase_deg,
        "A_eff_deg": float(np.degrees(kin.a_eff)),
        "lift_dynamics": settings.lift_dynamics,
        "tau_v": settings.tau_v_scaling,
        "suction_model": settings.suction,
        # named where it is not the paper's (the records of the paper's ROM keep their keys)
        **({"stall_model": settings.stall_model} if settings.stall_model != "none" else {}),
    }


def averaged(
    fit,
    kin: Kinematics,
    settings: ROMSettings | None = None,
    formulas=None,
    method: str = "series",
) -> dict[str, object]:
    """Cycle-mean lift, drag and separation of the paper's analysis for a fitted polar.

    ``method="series"`` (the paper's): evaluates the engine's derived O(ε²) corrections
    (``rom.engine.derive``) with the fitted C_L,s, k_S and Kirchhoff x0 and their derivatives
    at α*.  ``kin.alpha_deg`` may be an array.  ``formulas`` (a
    :class:`rom.analysis.formulas.DerivedFormulas`, e.g. the workflow's ``derived.json``) gives
    the corrections; by default they are derived (or read from the engine's cache).

    ``method="finite"``: averaging at the actual amplitude, without the O(ε²) truncation: the
    cycle means of the ROM's periodic response computed harmonic by harmonic
    (:func:`rom.numerics.finite_amplitude.finite_amplitude_periodic`; no time marching), the
    static nonlinearities taken along the actual α_eff(t).  It needs no derivative of the
    polar at α*, so it holds where A_eff spans the stall drop.  Same keys.

    Returns
    -------
    dict
        ``CL_s, CL_mean, CD_s, CD_mean, chi_T`` (plunging only, else ``None``), ``xs_0,
        xs_mean, dCL_dalpha, d2CL_dalpha2`` (per radian), ``k_S`` at α*, and context.
    """

    settings = settings or ROMSettings()
    if method not in AVERAGING_METHODS:
        raise ValueError(f"method {method!r}: one of {', '.join(AVERAGING_METHODS)}")
    if method == "finite":
        return _finite_amplitude(fit, kin, settings)
    fit.check_curvature()
    scalar = np.ndim(kin.alpha_deg) == 0
    alpha = np.atleast_1d(np.radians(np.asarray(kin.alpha_deg, dtype=float)))
    lo, hi = float(np.min(alpha)) - kin.a_eff, float(np.max(alpha)) + kin.a_eff
    fit.check_range(lo, hi, what="the oscillation α* ± A_eff")
    opts = DeriveOptions(
        kin.motion,
        settings.lift_dynamics,
        settings.tau_v_scaling,
        settings.suction,
        stall_model=settings.stall_model,
    )
    res = formulas(opts) if formulas is not None else derive(opts)
    g = complex(settings.lift_transfer().transfer(1j * kin.k))
    x0d = kirchhoff_derivatives(fit, alpha)
    vals = formula_values(
        alpha_star=alpha,
        A_alpha=np.radians(kin.pitch_amplitude_deg),
        H=kin.H,
        k=kin.k,
        phi=np.radians(kin.phase_deg),
        k_hf=settings.k_hf,
        k_alphadot=settings.k_ad,
        hinge_a=settings.hinge_a,
        mu_v=settings.mu_v,
        tau1_hat=settings.tau1_hat,
        tau2_hat=settings.tau2_hat,
        tau_v_hat=settings.tau_v_hat or 0.0,
        transfer=g,
        k_S=fit.ks(alpha) if settings.k_S_constant is None else settings.k_S_constant,
        derivatives={
            "C_Ls": [fit.cl(alpha, j) for j in range(5)],
            "k_S": [fit.ks(alpha, j) for j in range(5)],
            # Kirchhoff's x0 of the fit to its second derivative (5.21); the rest vanish
            "x_0": [*x0d[:3], np.zeros_like(alpha), np.zeros_like(alpha)],
        },
    )
    d_lift = evaluate(res["lift"].correction, vals)
    d_drag = evaluate(res["drag"].correction, vals)
    d_sep = evaluate(res["separation"].correction, vals)
    # the model's own steady lift: C_L,s, or with a stall model (4.15) at x0(α*); C_D keeps the
    # polar's (friction included) and adds the model's change
    cl_s = fit.cl(alpha) if settings.stall_model == "none" else evaluate(res["lift"].steady, vals)
    cd_s, xs0 = fit.cd(alpha), x0d[0]
    chi = None
    if kin.motion == "plunge" and kin.H > 0:
        chi = evaluate(thrust_control_parameter(res["drag"].correction, "plunge"), vals)

    def out(v):
        v = np.broadcast_to(np.asarray(v, dtype=float), alpha.shape)
        return float(v[0]) if scalar else np.array(v)

    return {
        "alpha_deg": kin.alpha_deg if scalar else np.asarray(kin.alpha_deg, float),
        **_context(kin, settings),
        "CL_s": out(cl_s),
        "CL_mean": out(cl_s + d_lift),
        "CD_s": out(cd_s),
        "CD_mean": out(cd_s + d_drag),
        "chi_T": None if chi is None else out(chi),
        "xs_0": out(xs0),
        "xs_mean": out(xs0 + d_sep),
        "xs_0_clipped": bool(np.any(fit.x0_flags(alpha))) if scalar else fit.x0_flags(alpha),
        "dCL_dalpha": out(fit.cl(alpha, 1)),
        "d2CL_dalpha2": out(fit.cl(alpha, 2)),
        "k_S": out(fit.ks(alpha)),
        "cd_friction": fit.cd_friction,
    }


# the cycle means of a record (what :func:`averaged_each` fills with NaN where refused)
MEANS = ("CL_s", "CL_mean", "CD_s", "CD_mean", "chi_T", "xs_0", "xs_mean")


def averaged_each(fit, kin: Kinematics, settings: ROMSettings | None = None, **kwargs):
    """:func:`averaged` over ``kin.alpha_deg`` that refuses angles, not the whole grid.

    Every angle at once; where that is refused (the oscillation leaves the polar, Kirchhoff's
    x0 is undefined on part of it, the harmonic balance does not settle), angle by angle.
    Returns ``(record, refused)``: the record with ``NaN`` in its means (:data:`MEANS`) at a
    refused angle (``None`` for a single α* that is refused), and per angle the reason, or
    ``None`` where it was not refused.
    """
    from ..polars.polar import PolarError

    refusals = (PolarError, ValueError, ArithmeticError)
    if np.ndim(kin.alpha_deg) == 0:
        try:
            return averaged(fit, kin, settings, **kwargs), [None]
        except refusals as err:
            return None, [str(err)]
    try:
        return averaged(fit, kin, settings, **kwargs), [None] * np.size(kin.alpha_deg)
    except refusals:
        pass
    alphas = np.asarray(kin.alpha_deg, float)
    rows, refused = [], []
    for a in alphas:
        try:
            rows.append(averaged(fit, replace(kin, alpha_deg=float(a)), settings, **kwargs))
            refused.append(None)
        except refusals as err:
            rows.append(None)
            refused.append(str(err))
    good = next((r for r in rows if r is not None), None)
    if good is None:
        nan = np.full(alphas.shape, np.nan)
        return {"alpha_deg": alphas, **{k: nan for k in MEANS}}, refused
    record = {k: (np.asarray(v) if k == "alpha_deg" else v) for k, v in good.items()}
    record["alpha_deg"] = alphas
    for key in MEANS:
        if good.get(key) is None:
            continue
        record[key] = np.array([np.nan if r is None else r[key] for r in rows], dtype=float)
    return record, refused


# the keys of :func:`averaged` that get a band over an ensemble of fits (ΔC̄_L = C̄_L − C_L,s
# per member: the band of the difference, not the difference of the bands)
BANDED = ("CL_s", "CL_mean", "dCL", "CD_mean", "chi_T", "xs_mean", "k_S")


def averaged_bands(
    ensemble,
    kin: Kinematics,
    settings: ROMSettings | None = None,
    formulas=None,
    method: str = "series",
) -> dict[str, tuple[object, object]]:
    """The band of each of :data:`BANDED` over an ensemble of fits
    (:class:`rom.polars.ensemble.FitEnsemble`): :func:`averaged` on every member the method can
    use (the series: the splines; ``finite``: all), then the ensemble's percentiles.  Keys the
    motion has no value for (χ_T of a pitch) are left out.  ``{key: (lo, hi)}``, each a float
    or an array over ``kin.alpha_deg``."""
    members = ensemble.with_curvature() if method == "series" else ensemble.members
    runs = [averaged(m, kin, settings, formulas, method) for m in members]
    scalar = np.ndim(kin.alpha_deg) == 0
    out = {}
    for key in BANDED:
        if key == "dCL":
            values = [np.asarray(r["CL_mean"]) - np.asarray(r["CL_s"]) for r in runs]
        elif runs[0].get(key) is None:
            continue
        else:
            values = [r[key] for r in runs]
        lo, hi = ensemble.band(values)
        out[key] = (float(lo), float(hi)) if scalar else (lo, hi)
    return out


_PARAMETERS: dict[tuple, tuple[object, ModelParameters]] = {}


def _model_parameters(fit, settings: ROMSettings, suction) -> ModelParameters:
    """One :class:`ModelParameters` per fit and settings, so that the compiled model (cached
    per parameters object in ``rom.numerics.simulate``) is built once, not at every call."""
    key = (id(fit), settings, suction)
    hit = _PARAMETERS.get(key)
    if hit is None or hit[0] is not fit:
        params = ModelParameters(
            **settings.constants(),
            lift_curve=fit.cl_spline,
            separation_curve=lambda a: fit.x0(a, strict=False),
            suction=fit.ks_spline if suction == "alpha" else suction,
        )
        if len(_PARAMETERS) > 64:  # a long-lived process fitting many polars
            _PARAMETERS.clear()
        hit = _PARAMETERS[key] = (fit, params)
    return hit[1]


def _periodic_model(fit, kin: Kinematics, settings: ROMSettings, alphas, eps: float = 1.0):
    """The ROM (4.17) on a fitted polar and one motion per mean angle: the model numbers and
    the cases (U = 1/ε, b = 1), after refusing an oscillation off the polar or its x0."""
    for alpha in alphas:
        fit.check_range(alpha - kin.a_eff, alpha + kin.a_eff, what="the oscillation α* ± A_eff")
    # an undefined x0 anywhere on the oscillations: refused now, every angle's in one call
    fit.x0(np.linspace(np.subtract(alphas, kin.a_eff), np.add(alphas, kin.a_eff), 41).ravel())
    suction = (
        "alpha"
        if settings.suction == "alpha"
        else float(fit.ks(alphas[0]) if settings.k_S_constant is None else settings.k_S_constant)
    )
    params = _model_parameters(fit, settings, suction)
    cases = [Case.from_kinematics(kin, alpha, 1.0 / eps) for alpha in alphas]
    return params, cases


def _case_means(r, i: int) -> dict[str, float]:
    """Case ``i`` of a :class:`rom.numerics.simulate.PeriodicResult`: its cycle means and the
    static values at α*."""
    names = ("CL_mean", "CD_mean", "xs_mean", "CL_s", "CD_s", "xs_0")
    return {n: float(getattr(r, n)[i]) for n in names}


def _means(fit, kin: Kinematics, m: dict[str, float], alpha: float) -> dict[str, float | None]:
    """The ROM's cycle means ``m`` (:func:`_case_means`) in the keys of :func:`averaged`. C_D
    adds the polar's skin friction: the ROM's drag is C_D − C_D,f by the definition
    (5.16)–(5.17) of k_S."""
    cd_s = float(fit.cd(alpha))
    d_drag = m["CD_mean"] - m["CD_s"]
    chi = None
    if kin.motion == "plunge" and kin.H > 0:
        chi = -d_drag / (kin.H**2 * kin.k**2 / 4)  # (6.2) with the sign of χ_T
    return {
        "CL_s": m["CL_s"],
        "CL_mean": m["CL_mean"],
        "CD_s": cd_s,
        "CD_mean": cd_s + d_drag,
        "chi_T": chi,
        "xs_0": m["xs_0"],
        "xs_mean": m["xs_mean"],
    }


def _finite_amplitude(fit, kin: Kinematics, settings: ROMSettings) -> dict[str, object]:
    """:func:`averaged` with ``method="finite"``: every mean angle in one vectorised solve."""
    scalar = np.ndim(kin.alpha_deg) == 0
    alpha = np.atleast_1d(np.radians(np.asarray(kin.alpha_deg, dtype=float)))
    if settings.suction == "alpha" or settings.k_S_constant is not None:
        params, cases = _periodic_model(fit, kin, settings, alpha)  # one model, every α*
        r = finite_amplitude_periodic(params, cases)
        rows = [_means(fit, kin, _case_means(r, i), a) for i, a in enumerate(alpha)]
    else:  # k_S frozen at each α*: a model per angle
        rows = []
        for a in alpha:
            params, cases = _periodic_model(fit, kin, settings, [a])
            r = finite_amplitude_periodic(params, cases)
            rows.append(_means(fit, kin, _case_means(r, 0), a))
    keys = ("CL_s", "CL_mean", "CD_s", "CD_mean", "chi_T", "xs_0", "xs_mean")

    def out(key):
        v = [row[key] for row in rows]
        if v[0] is None:
            return None
        return v[0] if scalar else np.array(v, dtype=float)

    return {
        "alpha_deg": kin.alpha_deg if scalar else np.asarray(kin.alpha_deg, float),
        **_context(kin, settings),
        **{key: out(key) for key in keys},
        "xs_0_clipped": bool(np.any(fit.x0_flags(alpha))) if scalar else fit.x0_flags(alpha),
        "dCL_dalpha": _per_angle(fit.cl(alpha, 1), scalar),
        "d2CL_dalpha2": _per_angle(fit.cl(alpha, 2), scalar),
        "k_S": _per_angle(fit.ks(alpha), scalar),
        "cd_friction": fit.cd_friction,
    }


def _per_angle(v, scalar: bool):
    v = np.asarray(v, dtype=float)
    return float(v[0]) if scalar else v


def simulated(fit, kin: Kinematics, settings: ROMSettings | None = None, eps: float = 1.0):
    """Cycle means of the ROM's periodic orbit for a fitted polar (same keys as :func:`averaged`).

    The model is (4.17) with the fitted C_L,s, Kirchhoff x0 and k_S(α) (or its value at α*), at
    the given finite amplitudes, with U = 1/ε and b = 1, integrated over one period by shooting
    (:func:`rom.numerics.simulate.simulate_periodic`; Newton shooting with a stall model).
    """

    settings = settings or ROMSettings()
    if np.ndim(kin.alpha_deg) != 0:
        raise ValueError("simulated() takes one mean angle at a time")
    alpha = float(np.radians(kin.alpha_deg))
    params, cases = _periodic_model(fit, kin, settings, [alpha], eps)
    # time integration (SciPy's integrators) only here: the formulas and the finite route
    # need none of it, and a prediction loads none of it
    from ..numerics.simulate import simulate_periodic

    means = _case_means(simulate_periodic(params, cases), 0)
    return {
        "alpha_deg": kin.alpha_deg,
        **_context(kin, settings),
        "eps": eps,
        **_means(fit, kin, means, alpha),
        "dCL_dalpha": float(fit.cl(alpha, 1)),
        "d2CL_dalpha2": float(fit.cl(alpha, 2)),
        "k_S": float(fit.ks(alpha)),
        "cd_friction": fit.cd_friction,
    }
