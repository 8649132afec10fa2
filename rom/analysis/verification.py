"""The ε → 0 verification study: simulated cycle means against derived and printed formulas.

For ε in a decreasing sequence the motion is scaled as (5.2): U = U0/ε, ω = ω0/ε, A_α = ε A0,
H = ε H0 (U0 = b = 1, k = ω0 b/U0 fixed).  For each analytic steady curve, motion and model
option the study records the simulated change of the mean, (mean − steady), the derived and the
printed predictions, and the observed order p of |simulated − predicted| between successive ε:
a correct O(ε²) result leaves an O(ε³) (or smaller) error, p ≥ 3; a wrong O(ε²) coefficient
leaves p ≈ 2.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import sympy as sp

from ..engine.derive import DeriveOptions, derive
from ..engine.numeric import numpy_function
from ..files import replacing
from ..numerics.evaluate import evaluate, formula_values
from ..numerics.problem import Case, ModelParameters
from ..numerics.simulate import simulate_periodic
from ..parameters import DEFAULT_K
from .paper import printed_prediction

__all__ = [
    "AnalyticCurve",
    "CURVES",
    "StudyConfig",
    "run_study",
    "study",
    "observed_orders",
    "EPS",
]

EPS = (0.2, 0.1, 0.05, 0.025, 0.0125)
# one case group of the study: the ε-sequence of one curve, motion, model variant and output
CASE_GROUP = [
    "curve",
    "motion",
    "phase_deg",
    "suction",
    "tau_v",
    "lift_dynamics",
    "stall_model",
    "output",
]
ORDER_PAIR = (0.05, 0.025)  # the pair the verdicts use (unless the error changes sign there)
_x = sp.Symbol("x", real=True)


@dataclass(frozen=True)
class AnalyticCurve:
    """Steady curves with exact derivatives: C_L,s(α), x0(α), k_S(α), and the α* to test at."""

    name: str
    lift: sp.Expr
    separation: sp.Expr
    suction: sp.Expr
    alpha_star: float

    def derivatives(self, which: str, upto: int = 4) -> list[float]:
        expr = {"C_Ls": self.lift, "x_0": self.separation, "k_S": self.suction}[which]
        return [float(sp.diff(expr, _x, j).subs(_x, self.alpha_star)) for j in range(upto + 1)]

    def function(self, which: str):
        expr = {"C_Ls": self.lift, "x_0": self.separation, "k_S": self.suction}[which]
        return numpy_function(_x, expr)


CURVES = {
    # C'' < 0 at α*: a stall-peak-like lift curve (peak at α = 0.26 rad ≈ 15°)
    "peak": AnalyticCurve(
        "peak",
        1.25 * sp.sin(sp.pi * _x / 0.52),
        1 / (1 + sp.exp((_x - 0.28) / 0.04)),
        2 * sp.pi * (1 + 0.6 * sp.sin(4 * _x)),
        0.26,
    ),
    # C'' > 0 at α*: a post-stall trough (minimum at α = 0.35 rad ≈ 20°)
    "trough": AnalyticCurve(
        "trough",
        0.9 - 0.25 * sp.cos(6 * (_x - 0.35)),
        0.2 + 0.15 * sp.cos(5 * (_x - 0.35)) ** 2,
        2 * sp.pi * (0.7 + 0.5 * sp.cos(3 * _x)),
        0.35,
    ),
    # the potential-flow line: Garrick's regime (C'' = 0, k_S = 2π)
    "potential": AnalyticCurve(
        "potential",
        2 * sp.pi * _x,
        1 - 0.5 * _x**2,
        2 * sp.pi + 0 * _x,
        0.05,
    ),
}


@dataclass(frozen=True)
class StudyConfig:
    """Amplitudes at ε = 1 and the fixed non-dimensional constants of the study."""

    A0: float = 0.25
    H0: float = 0.5
    k: float = DEFAULT_K
    hinge_a: float = -0.5
    mu_v: float = 1.0
    tau_v_hat: float = 0.8  # for the convective added-mass lag
    tau1_hat: float = 2.0
    tau2_hat: float = 0.5


MOTION_SET = (("plunge", 0.0), ("pitch", 0.0), ("combined", 0.0), ("combined", np.pi / 2))


def study_case(alpha_star: float, motion: str, phase: float, eps: float, cfg: StudyConfig) -> Case:
    """The motion of one study case: the amplitudes of ``cfg`` scaled by ε (those ``motion``
    moves: pitch, plunge or both), at the frequency ω = 1/ε (k fixed, U = 1/ε)."""
    return Case(
        alpha_star,
        eps * cfg.A0 if motion in ("pitch", "combined") else 0.0,
        eps * cfg.H0 if motion in ("plunge", "combined") else 0.0,
        phase,
        cfg.k,
        1.0 / eps,
    )


def _parameters(
    curve: AnalyticCurve, suction: str, tau_v: str, lift: str, cfg: StudyConfig, stall: str
):
    tv = {"zero": 0.0, "finite": None, "convective": cfg.tau_v_hat}[tau_v]
    ks = curve.function("k_S") if suction == "alpha" else 2 * np.pi
    return ModelParameters(
        lift_curve=curve.function("C_Ls"),
        separation_curve=curve.function("x_0"),
        suction=ks,
        lift_dynamics=lift,
        hinge_a=cfg.hinge_a,
        mu_v=cfg.mu_v,
        tau_v_hat=tv,
        tau1_hat=cfg.tau1_hat,
        tau2_hat=cfg.tau2_hat,
        stall_model=stall,
    )


def _values(
    curve: AnalyticCurve, suction: str, case: Case, cfg: StudyConfig, params: ModelParameters
) -> dict[str, object]:
    g = complex(params.transfer.transfer(1j * cfg.k))
    derivatives = {name: list(curve.derivatives(name)) for name in ("C_Ls", "x_0", "k_S")}
    if suction == "constant":
        derivatives["k_S"][:3] = [2 * np.pi, 0.0, 0.0]
    return formula_values(
        alpha_star=case.alpha_star,
        A_alpha=case.A_alpha,
        H=case.H,
        k=case.k,
        phi=case.phase,
        k_hf=params.k_hf,
        k_alphadot=params.k_ad,
        hinge_a=cfg.hinge_a,
        mu_v=cfg.mu_v,
        tau1_hat=cfg.tau1_hat,
        tau2_hat=cfg.tau2_hat,
        tau_v_hat=cfg.tau_v_hat,
        transfer=g,
        k_S=2 * np.pi,
        derivatives=derivatives,
    )


QUICK_STUDY = {  # a small subset of the study (two curves, three motions): CI, `rom verify --quick`
    "curves": ("peak", "trough"),
    "motions": (("plunge", 0.0), ("pitch", 0.0), ("combined", np.pi / 2)),
    "suctions": ("alpha",),
    "tau_vs": ("zero", "finite"),
    "lifts": ("convective",),
}
# the stall models on the pure motions: their combined-motion series cost minutes
# to derive (Kirchhoff's √x_s), the pure motions seconds
STALL_STUDY = {
    "motions": (("plunge", 0.0), ("pitch", 0.0)),
    "stall_models": ("kirchhoff", "oye"),
}
QUICK_STALL_STUDY = {
    **STALL_STUDY,
    "curves": ("peak", "trough"),
    "suctions": ("alpha",),
    "tau_vs": ("finite",),
    "lifts": ("convective",),
}


def study(quick: bool = False) -> pd.DataFrame:
    """The verification study of ``rom verify`` and the workflow: the paper's ROM in every
    option set (``quick``: :data:`QUICK_STUDY`) and the stall models on the pure
    motions, in one table."""
    parts = (QUICK_STUDY, QUICK_STALL_STUDY) if quick else ({}, STALL_STUDY)
    return pd.concat([run_study(**p) for p in parts], ignore_index=True)


def run_study(
    curves: Iterable[str] = CURVES,
    motions: Sequence[tuple[str, float]] = MOTION_SET,
    suctions: Sequence[str] = ("constant", "alpha"),
    tau_vs: Sequence[str] = ("zero", "finite", "convective"),
    lifts: Sequence[str] = ("paper", "convective"),
    eps: Sequence[float] = EPS,
    cfg: StudyConfig | None = None,
    stall_models: Sequence[str] = ("none",),
) -> pd.DataFrame:
    """Run the study; one row per (curve, motion, phase, option set, output, ε).  The paper
    prints formulas for its own ROM only: a stall model's rows have no printed prediction
    (NaN)."""
    cfg = cfg or StudyConfig()
    rows = []
    for cname, suction, tau_v, lift, stall in itertools.product(
        curves, suctions, tau_vs, lifts, stall_models
    ):
        curve = CURVES[cname]
        params = _parameters(curve, suction, tau_v, lift, cfg, stall)
        cases, keys = [], []
        for (motion, phase), e in itertools.product(motions, eps):
            cases.append(study_case(curve.alpha_star, motion, phase, e, cfg))
            keys.append((motion, phase, e))
        sim = simulate_periodic(params, cases)
        print(
            f"simulated {cname}, k_S {suction}, tau_v {tau_v}, {lift} lift dynamics, "
            f"stall model {stall}: {len(cases)} cases",
            flush=True,
        )
        for i, (motion, phase, e) in enumerate(keys):
            opts = DeriveOptions(motion, lift, tau_v, suction, stall_model=stall)
            derived = derive(opts)
            vals = _values(curve, suction, cases[i], cfg, params)
            for out, mean, steady in (
                ("lift", sim.CL_mean[i], sim.CL_s[i]),
                ("drag", sim.CD_mean[i], sim.CD_s[i]),
                ("separation", sim.xs_mean[i], sim.xs_0[i]),
            ):
                d = evaluate(derived[out].correction, vals)
                tv_printed = "zero" if tau_v == "zero" else "finite"
                pr = (
                    evaluate(printed_prediction(motion, out, tv_printed, suction), vals)
                    if stall == "none"
                    else np.nan
                )
                change = mean - steady
                rows.append(
                    {
                        "curve": cname,
                        "motion": motion,
                        "phase_deg": round(np.degrees(phase)),
                        "suction": suction,
                        "tau_v": tau_v,
                        "lift_dynamics": lift,
                        "stall_model": stall,
                        "output": out,
                        "eps": e,
                        "sim_change_over_eps2": change / e**2,
                        "derived_over_eps2": d / e**2,
                        "printed_over_eps2": pr / e**2,
                        "err_derived": change - d,
                        "err_printed": change - pr,
                    }
                )
    return observed_orders(pd.DataFrame(rows))


NOISE = 1e-11  # below this an error is round-off of the simulation (rtol 1e-11), not a trend


def observed_orders(df: pd.DataFrame) -> pd.DataFrame:
    """Add the observed orders p = log|e_i/e_j| / log(ε_i/ε_j) of the signed errors e.

    ``order_*`` is p between successive ε; ``verdict_order_*`` is p on :data:`ORDER_PAIR`, or,
    where the error changes sign across that pair or the one before it (an accidental
    cancellation of two error terms, which makes a two-point order meaningless), on the next
    smaller pair; ``verdict_pair_*`` names the pair used.  Errors below :data:`NOISE` at both
    ends count as exact (p = inf).
    """
    df = df.sort_values(CASE_GROUP + ["eps"], ascending=[True] * len(CASE_GROUP) + [False])
    df = df.reset_index(drop=True)
    groups = [df[c] for c in CASE_GROUP]
    for col in ("derived", "printed"):
        err = df[f"err_{col}"]
        prev_err = err.groupby(groups).shift(1)
        prev_eps = df["eps"].groupby(groups).shift(1)
        with np.errstate(divide="ignore", invalid="ignore"):
            p = np.log(np.abs(prev_err / err)) / np.log(prev_eps / df["eps"])
        p[(err.abs() < NOISE) & (prev_err.abs() < NOISE)] = np.inf
        df[f"order_{col}"] = p
    verdict_rows = []
    eps_list = sorted(df["eps"].unique(), reverse=True)
    for key, g in df.groupby(CASE_GROUP, sort=False):
        g = g.set_index("eps")
        row = dict(zip(CASE_GROUP, key, strict=True))
        for col in ("derived", "printed"):
            e = g[f"err_{col}"]
            o = g[f"order_{col}"]
            i = eps_list.index(ORDER_PAIR[1])
            pair = ORDER_PAIR
            crossing = np.sign(e[eps_list[i - 2]]) != np.sign(e[eps_list[i - 1]]) or np.sign(
                e[eps_list[i - 1]]
            ) != np.sign(e[eps_list[i]])
            noisy = abs(e[eps_list[i]]) < NOISE
            if crossing and not noisy and i + 1 < len(eps_list):
                pair = (eps_list[i], eps_list[i + 1])
            row[f"verdict_order_{col}"] = o[pair[1]]
            row[f"verdict_pair_{col}"] = f"{pair[0]:g}-{pair[1]:g}"
            row[f"crossing_{col}"] = bool(crossing and not noisy)
            # E(ε) = c2 ε² + c3 ε³ + c4 ε⁴ through the three smallest ε: c2 is the error of the
            # O(ε²) coefficient itself (≈ 0 for a correct formula, up to c5 ε³ leakage)
            small = eps_list[-3:]
            V = np.array([[x**2, x**3, x**4] for x in small])
            row[f"c2_{col}"] = float(np.linalg.solve(V, e[small].to_numpy())[0])
        verdict_rows.append(row)
    return df.merge(pd.DataFrame(verdict_rows), on=CASE_GROUP)


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """One row per case group: coefficients, observed orders and fitted ε² residuals."""
    cols = CASE_GROUP + [
        "derived_over_eps2",
        "printed_over_eps2",
        "verdict_order_derived",
        "verdict_pair_derived",
        "crossing_derived",
        "c2_derived",
        "verdict_order_printed",
        "verdict_pair_printed",
        "crossing_printed",
        "c2_printed",
    ]
    out = table.drop_duplicates(CASE_GROUP)[cols].reset_index(drop=True)
    return out.rename(
        columns={
            "derived_over_eps2": "derived_coefficient",
            "printed_over_eps2": "printed_coefficient",
        }
    )


def write_study(out_dir, table: pd.DataFrame) -> list:
    """Write the table and its summary (CSV) under ``out_dir`` (the figure is
    :func:`rom.plots.verification.verification_figure`'s, drawn apart, so that a plot change reruns
    no simulation)."""
    from pathlib import Path

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, df in (("verification.csv", table), ("verification_summary.csv", summary(table))):
        with replacing(out_dir / name) as tmp:
            df.to_csv(tmp, index=False)
        paths.append(out_dir / name)
    return paths
