"""Route 2 — direct harmonic expansion of the periodic orbit of the original ROM (4.17).

Independent of the geometric-control route: no Lie brackets, no pullback, no averaging.  The
periodic solution of ẋ = f(x) + g_α(x) u_α + g_h(x) u_h under the inputs of (3.1) is written
as an ε-series of trigonometric polynomials and found by fixed-point iteration on the ODE
itself, harmonic by harmonic:

* the kinematic chain α̇ = α̇, d(α̇)/dt = u_α, d(ḣ)/dt = u_h is integrated with velocities of
  zero cycle mean and mean angle α*;
* the aerodynamic states are the periodic responses of their linear blocks; the lift block is
  represented by its transfer function G(s) = D + Σ_j C A^j B / s^{j+1} (Markov parameters,
  paper scaling) or by G(i n k) (convective scaling), with the steady gain G(0) = D − C A⁻¹ B
  computed from the realization.

Each sweep raises the accuracy of the series by at least one order; the iteration stops when a
sweep changes nothing, which is then the exact truncated periodic orbit.
"""

from __future__ import annotations

import sympy as sp

from .corrections import OUTPUTS, MeanResult, from_means
from .harmonics import EXACT, TrigSeries, constant
from .model import ROM, SYM, ROMOptions, build_rom
from .scaling import OMEGA0, Scaling, kinematics, lag_response, lift_gain, parameter_map
from .series_evaluation import SeriesEvaluator

__all__ = ["periodic_orbit", "orbit_average"]


def _lift_filter(rom: ROM, scaling: Scaling, work_order: int):
    """Harmonic n → the series of G(i n ω) − D (C x_c per unit Γ0 harmonic)."""
    A, B, C, D = rom.lift_block
    dc = sp.simplify(D - (C * A.inv() * B)[0, 0])  # steady-state gain, from the realization
    markov = []
    if scaling.lift_dynamics == "paper":
        Ak_B = B
        for _ in range(work_order + 4):
            markov.append(sp.expand((C * Ak_B)[0, 0]))
            Ak_B = A * Ak_B

    def filt(n: int) -> TrigSeries:
        if n == 0:
            return constant(dc - D, EXACT)
        if scaling.lift_dynamics == "convective":
            return constant(lift_gain(n, scaling) - D, EXACT)
        s0 = sp.I * n * OMEGA0
        terms = {(j + 1, 0): m / s0 ** (j + 1) for j, m in enumerate(markov)}
        return TrigSeries.make(terms, len(markov))

    return filt


def periodic_orbit(
    rom: ROM, scaling: Scaling, motion: str, work_order: int = 4, max_sweeps: int = 12
) -> dict[sp.Symbol, TrigSeries]:
    """The periodic orbit of the scaled ROM as ε-series (states, plus ``C x_c`` as x_cn).

    Parameters
    ----------
    rom, scaling, motion
        The model, its ε-scaling and the motion (3.1).
    work_order
        Working ε-order of the series.
    max_sweeps
        Upper bound on fixed-point sweeps.
    """
    s, eps = SYM, SYM.eps
    pm = parameter_map(scaling)
    kin = kinematics(motion)
    u = {s.u_alpha: kin[s.u_alpha], s.u_h: kin[s.u_h]}
    rhs = (rom.f + rom.g_alpha * s.u_alpha + rom.g_h * s.u_h).subs(pm)
    gamma = rom.gamma0.subs(pm)
    lift_filter = _lift_filter(rom, scaling, work_order)
    x_cn = rom.lift_states[-1]
    aero_lags = [st for st in rom.aerodynamic_states if st not in rom.lift_states]
    state: dict[sp.Symbol, TrigSeries] = {st: constant(0, EXACT) for st in rom.states}
    state[s.alpha] = constant(s.alpha_star, EXACT)
    for _ in range(max_sweeps):
        ev = SeriesEvaluator(
            {eps: constant(1, EXACT, p=1), **state, **u}, work_order, s.alpha_star, s.derivative
        )
        new: dict[sp.Symbol, TrigSeries] = {}
        # kinematic chain, velocities of zero cycle mean
        new[s.alpha] = ev(rhs[rom.index[s.alpha]]).antiderivative(OMEGA0) + s.alpha_star
        new[s.alphadot] = ev(rhs[rom.index[s.alphadot]]).antiderivative(OMEGA0)
        new[s.hdot] = ev(rhs[rom.index[s.hdot]]).antiderivative(OMEGA0)
        # first-order lags: ż = −rate z + (rest of the row); they see only the kinematics
        for st in aero_lags:
            row = rhs[rom.index[st]]
            rate = sp.simplify(-sp.diff(row, st))
            forcing = ev(sp.expand(row + rate * st))
            new[st] = lag_response(forcing, rate, work_order)
        # lift block through its transfer function: C x_c = (G − D) Γ0, harmonic by harmonic;
        # Γ0 of a stall model sees the lag x_s, taken from this sweep (its mean x0(α*) makes
        # the expansion of √x_s regular from the first sweep on)
        ev_lift = SeriesEvaluator(
            {eps: constant(1, EXACT, p=1), **state, **{st: new[st] for st in aero_lags}, **u},
            work_order,
            s.alpha_star,
            s.derivative,
        )
        g_ser = ev_lift(gamma)
        cx = constant(0, EXACT)
        for n in {m for (_, m) in g_ser.terms}:
            cx = cx + g_ser.harmonic_part(n) * lift_filter(n)
        new[x_cn] = cx.truncate(work_order)
        for st in rom.lift_states[:-1]:
            new[st] = constant(0, EXACT)  # not needed: outputs see x_c through C x_c only
        if all(new[k].terms == state[k].terms for k in new):
            return state
        state = new
    raise RuntimeError("harmonic expansion of the periodic orbit did not settle")


def orbit_average(
    motion: str,
    scaling: Scaling | None = None,
    suction: str = "constant",
    order: int = 2,
    work_order: int = 4,
    stall_model: str = "none",
) -> dict[str, MeanResult]:
    """Cycle means of lift, drag and separation to O(ε²) from the periodic orbit.

    Same parameters as :func:`rom.engine.averaging.voc_average`.
    """
    scaling = scaling or Scaling()
    rom = build_rom(
        ROMOptions(order=order, tau_v=scaling.model_tau_v, suction=suction, stall_model=stall_model)
    )
    orbit = periodic_orbit(rom, scaling, motion, work_order)
    kin = kinematics(motion)
    pm = parameter_map(scaling)
    env = {
        SYM.eps: constant(1, EXACT, p=1),
        **orbit,
        SYM.u_alpha: kin[SYM.u_alpha],
        SYM.u_h: kin[SYM.u_h],
    }
    ev = SeriesEvaluator(env, work_order, SYM.alpha_star, SYM.derivative)
    return from_means({name: ev(rom.outputs[name].subs(pm)) for name in OUTPUTS})
