"""Route 1 — the paper's route: VOC pullback by Lie brackets, averaging, equilibrium, output means.

Steps (§5.1–5.2, Appendix A), each with ε bookkeeping (5.2):

1. Inputs u = (α̈, ḧ) of the motion (3.1); their zero-mean antiderivatives Q_j (the velocities).
   A non-zero-mean antiderivative would shift the pulled-back state and the results.
2. The pullback (5.6)/(5.8) of f along the flow of G = Σ_j g_j u_j to second order,

       F = f + Σ_j Q_j [g_j, f] + Σ_{j,l} Q_jl [g_j, [g_l, f]],

   where the iterated integral Q_jl = ∫ u_j Q_l splits into ½ Q_j Q_l plus a Lévy-area part that
   multiplies [g_j, g_l] − which vanishes for this ROM (checked, not assumed).  Third-order
   brackets are O(ε³) after scaling.
3. The pulled-back system ż = F(z, t): its kinematic part gives z_α(t) = α* + ∫Q_α, an O(ε)
   oscillation.  Its aerodynamic part is linear with a constant matrix M, so the averaged
   equilibrium (5.10)–(5.11) is z̄ = −M⁻¹ F̄_r, with the cycle mean taken *along* z_α(t) (second
   -order averaging); the oscillating part is the near-identity averaging transformation.
   ``truncation="first"`` evaluates the averaged field at z_α = α*, as the paper's first-order
   averaging does, while the output step still sees α(t): this reproduces the printed results.
4. Outputs: x = Φ_t(z) (the fast flow), and the exact cycle mean of Ψ(x[, u]) (5.12).
"""

from __future__ import annotations

from collections.abc import Mapping

import sympy as sp

from .corrections import OUTPUTS, MeanResult, from_means
from .harmonics import EXACT, TrigSeries, constant
from .identities import is_zero
from .lie import lie_bracket
from .model import ROM, SYM, ROMOptions, build_rom
from .scaling import (
    OMEGA0,
    Scaling,
    kinematics,
    lag_response,
    lift_gain,
    matrix_response,
    parameter_map,
)
from .series_evaluation import SeriesEvaluator

__all__ = ["voc_pullback", "voc_average"]

Q_SYMBOLS = {"alpha": sp.Symbol("Q_alpha", real=True), "h": sp.Symbol("Q_h", real=True)}


def voc_pullback(rom: ROM) -> tuple[sp.Matrix, sp.Matrix]:
    """Pullback F of f along the input flow to second order (5.8), and the flow map Φ − id.

    Returns
    -------
    F, displacement
        ``F(z; Q_alpha, Q_h)`` and ``Φ(z) − z`` to second order in Q, both symbolic.
    """
    x = rom.states
    g = {"alpha": rom.g_alpha, "h": rom.g_h}
    if not is_zero(lie_bracket(g["alpha"], g["h"], x)):
        raise NotImplementedError(
            "input fields do not commute: the Lévy-area term of (5.8) would be needed"
        )
    Q = Q_SYMBOLS
    F = rom.f
    disp = sp.zeros(len(x), 1)
    for j in g:
        ad_j = lie_bracket(g[j], rom.f, x)
        F = F + Q[j] * ad_j
        disp = disp + Q[j] * g[j]
        for ell in g:
            F = F + Q[j] * Q[ell] / 2 * lie_bracket(g[j], lie_bracket(g[ell], rom.f, x), x)
            disp = disp + Q[j] * Q[ell] / 2 * g[ell].jacobian(sp.Matrix(x)) * g[j]
    return F, disp


def _evaluator(env: Mapping[sp.Symbol, TrigSeries], work: int) -> SeriesEvaluator:
    return SeriesEvaluator(
        {SYM.eps: constant(1, EXACT, p=1), **env}, work, SYM.alpha_star, SYM.derivative
    )


def _lag_rows(rom: ROM, F: sp.Matrix) -> dict[sp.Symbol, tuple[sp.Expr, sp.Expr]]:
    """Each aerodynamic state outside the lift block as a first-order lag ż = −λ z + r(z_kin):
    ``{state: (λ, r)}``, λ free of the states and r of the aerodynamic states."""
    aero = set(rom.aerodynamic_states)
    out = {}
    for st in rom.aerodynamic_states:
        if st in rom.lift_states:
            continue
        row = sp.expand(F[rom.index[st]])
        rate = sp.simplify(-sp.diff(row, st))
        forcing = sp.expand(row + rate * st)
        if rate.free_symbols & set(rom.states) or forcing.free_symbols & aero:
            raise ValueError(f"the {st} row is not a lag driven by the kinematics")
        out[st] = (rate, forcing)
    return out


def _lift_split(rom: ROM, F: sp.Matrix) -> tuple[sp.Matrix, sp.Matrix]:
    """Lift rows F_c = M x_c + r: M constant, r free of x_c (r may depend on the lag states
    nonlinearly, as with a stall model; they are solved first)."""
    idx = [rom.index[s] for s in rom.lift_states]
    F_c = sp.Matrix([F[i] for i in idx])
    x_c = sp.Matrix(rom.lift_states)
    M = F_c.jacobian(x_c)
    if M.free_symbols & set(rom.states):
        raise ValueError("the lift block is not linear with constant coefficients")
    r = sp.expand(F_c - M * x_c)
    if r.free_symbols & set(rom.lift_states):
        raise ValueError("the lift block is not linear with constant coefficients")
    return M, r


def voc_average(
    motion: str,
    scaling: Scaling | None = None,
    suction: str = "constant",
    order: int = 2,
    truncation: str = "second",
    work_order: int = 4,
    stall_model: str = "none",
) -> dict[str, MeanResult]:
    """Cycle means of lift, drag and separation to O(ε²) by VOC + averaging.

    Parameters
    ----------
    motion
        ``"plunge"``, ``"pitch"`` or ``"combined"`` (3.1).
    scaling
        Lift-dynamics and added-mass scalings (:class:`rom.engine.scaling.Scaling`).
    suction
        ``"constant"`` k_S or ``"alpha"``: k_S(α_eff) (gives the (5.18) terms).
    order
        Order n of the lift dynamics; the results do not depend on it.
    truncation
        ``"second"`` (correct to O(ε²)) or ``"first"``: the paper's first-order averaging,
        which freezes the pulled-back angle of attack at α*.
    work_order
        Working ε-order of the series (the result must be known to ε²).
    stall_model
        ``"none"`` (the paper's lift) or ``"kirchhoff"``: the lift through the lagged x_s
        (:class:`rom.engine.model.ROMOptions`).
    """
    scaling = scaling or Scaling()
    if truncation not in ("first", "second"):
        raise ValueError(f"truncation must be 'first' or 'second', got {truncation!r}")
    rom = build_rom(
        ROMOptions(order=order, tau_v=scaling.model_tau_v, suction=suction, stall_model=stall_model)
    )
    pm = parameter_map(scaling)
    F, disp = voc_pullback(rom)
    F = F.subs(pm)
    disp = disp.subs(pm)
    kin = kinematics(motion)
    s = SYM
    Qser = {
        Q_SYMBOLS["alpha"]: kin[s.u_alpha].antiderivative(OMEGA0),
        Q_SYMBOLS["h"]: kin[s.u_h].antiderivative(OMEGA0),
    }

    # 3a. the kinematic part of the pulled-back system, solved to a fixed point
    z: dict[sp.Symbol, TrigSeries] = {
        s.alpha: constant(s.alpha_star, EXACT),
        s.alphadot: constant(0, EXACT),
        s.hdot: constant(0, EXACT),
    }
    kin_states = rom.kinematic_states
    for _ in range(6):
        ev = _evaluator({**z, **Qser}, work_order)
        new = {}
        for st in kin_states:
            rate = ev(F[rom.index[st]])
            base = s.alpha_star if st == s.alpha else 0
            new[st] = rate.antiderivative(OMEGA0) + base
        if all(new[k].terms == z[k].terms for k in kin_states):
            break
        z = new
    else:  # pragma: no cover - the chain is nilpotent
        raise RuntimeError("kinematic part of the pulled-back system did not settle")

    # 3b. the aerodynamic block: first the lags driven by the kinematics (x_v, x_s), then the
    # linear lift block driven by them and the kinematics (with a stall model the lift sees
    # x_s).  First-order averaging (the paper's) evaluates the averaged field at z_α = α*.
    z_aero = dict(z)
    if truncation == "first":
        z_aero[s.alpha] = constant(s.alpha_star, EXACT)
    ev = _evaluator({**z_aero, **Qser}, work_order)
    zlin: dict[sp.Symbol, TrigSeries] = {
        st: lag_response(ev(forcing), rate, work_order)
        for st, (rate, forcing) in _lag_rows(rom, F).items()
    }
    ev = _evaluator({**z_aero, **zlin, **Qser}, work_order)
    M, r = _lift_split(rom, F)
    n = order
    A, B, C, D = rom.lift_block
    if scaling.lift_dynamics == "paper":
        rc = [ev(r[i]) for i in range(n)]
        zc = matrix_response(M, rc, work_order)
        c_xc = constant(0, EXACT)
        for i in range(n):
            if C[0, i] != 0:
                c_xc = c_xc + zc[i] * C[0, i]
    else:
        # r_c = B γ: the lift block sees the scalar γ; C x_c = (G(ink) − D) γ harmonic by harmonic
        gamma = sp.cancel(r[n - 1] / B[n - 1])
        # r ∥ B, cross-multiplied (B's last entry is nonzero, it divides above): no fractions
        if not is_zero(B[n - 1] * r - r[n - 1] * B):
            raise ValueError("lift-block forcing is not along B")
        dc = sp.simplify((-C * A.inv() * B)[0, 0])  # = 1 − D by the unit DC gain
        gser = ev(gamma)
        c_xc = gser.map_harmonics(lambda m: dc if m == 0 else lift_gain(m, scaling) - D)

    # 4. back through the fast flow: x = z + Φ displacement, then the outputs
    env = {**z, **zlin, **Qser}
    ev = _evaluator(env, work_order)
    xser: dict[sp.Symbol, TrigSeries] = {}
    for st in rom.states:
        if st in rom.lift_states:
            continue
        xser[st] = env[st] + ev(disp[rom.index[st]])
    xser[rom.lift_states[-1]] = c_xc  # outputs see x_c only through C x_c = x_cn
    xser[s.u_alpha] = kin[s.u_alpha]
    xser[s.u_h] = kin[s.u_h]
    ev = _evaluator(xser, work_order)
    outs = {}
    for name in OUTPUTS:
        expr = rom.outputs[name].subs(pm)
        extra = expr.free_symbols & set(rom.lift_states[:-1])
        if extra:
            raise ValueError(f"output {name} depends on {extra} beyond C x_c")
        outs[name] = ev(expr)
    return from_means(outs)
