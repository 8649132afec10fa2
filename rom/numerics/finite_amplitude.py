"""Averaging at finite amplitude: the cycle means of the ROM (4.17) at the
actual amplitude, from its periodic response computed in the frequency domain, without time
marching and without the O(ε²) truncation of the averaged formulas (5.13)–(5.23).

With the kinematics (3.1) prescribed, the paper's ROM is linear in its aerodynamic states
y = (x_c, x_v, x_s) with a constant matrix M, driven by the static nonlinearities evaluated
along the motion (Γ0 of C_L,s(α_eff), the added-mass acceleration, x0(α_eff − τ2 α̇)):

    ẏ = M y + r(t),   r periodic.

Sampling r over one cycle at N points gives its harmonics r_n (FFT); each harmonic of the
periodic response is y_n = (i n ω I − M)⁻¹ r_n, the describing function of the static
nonlinearity along the actual α_eff(t) followed by the linear dynamics (a model whose states
also enter nonlinearly is balanced by fixed-point sweeps: the part that is not M y is
re-evaluated on the last response until it no longer changes); the outputs (4.19),
quadratic in the circulation through the suction, are evaluated on the sampled response and
averaged.  For a smooth lift curve the harmonics decay geometrically, so the result is the
periodic orbit of :func:`rom.numerics.simulate.simulate_periodic` to round-off once N
resolves them, at a fraction of the cost; where x0 is clipped to [0, 1] (a kink) they decay
algebraically, and the default N = 256 (the shooting's own sampling of its means) puts the
cycle means of the URANS polar's cases within 3e-9 in C_L, C_D and 3e-6 in x_s of N = 2048.
As the amplitude goes to zero it reduces to the averaged theory (its O(ε²) terms; tested at
the order of the neglected ones, O(ε³)).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .compiled import _Model
from .problem import Case, ModelParameters, PeriodicResult

__all__ = ["finite_amplitude_periodic", "NotConverged"]


class NotConverged(ValueError):
    """The harmonic balance's fixed-point sweeps did not settle (a ROM whose states enter
    their own dynamics too nonlinearly for them)."""


def _state_part(model: _Model, theta: np.ndarray, y: np.ndarray) -> np.ndarray:
    """ẏ(y) − M y along the motion: the forcing, plus whatever of the states the constant
    matrix M does not carry (zero for the paper's ROM), shape (na, m, N)."""
    x, ua, uh = model.states_on_grid(theta, y)
    dx = model.num.rhs(x, ua, uh, model.grid_values)[model.c.aero]
    dx = np.broadcast_to(dx, y.shape)
    return dx - np.einsum("mij,jmn->imn", model.M, y)


def finite_amplitude_periodic(
    params: ModelParameters,
    cases: Sequence[Case],
    samples: int = 256,
    tol: float = 1e-13,
    max_iterations: int = 50,
) -> PeriodicResult:
    """The periodic orbit of the ROM for each case, harmonic by harmonic (no time marching).

    Parameters
    ----------
    params
        Model numbers and curves (as :func:`rom.numerics.simulate.simulate_periodic`).
    cases
        Motions (3.1), at any amplitude the polar covers.
    samples
        Points per cycle: harmonics up to ``samples // 2`` of the forcing are kept.
    tol, max_iterations
        The harmonic balance's fixed-point sweeps: each solves the constant-matrix part
        exactly and re-evaluates the rest on the last response; they stop when the states
        change by less than ``tol`` of their scale.  The paper's ROM, linear in its states,
        needs one sweep (and one to confirm).

    Returns
    -------
    PeriodicResult
        As :func:`~rom.numerics.simulate.simulate_periodic`: one cycle of C_L, C_D, x_s on a
        uniform θ grid, their means, and the static values at α*.
    """
    if samples < 8 or samples % 2:
        raise ValueError(f"samples = {samples}: give an even number of at least 8")
    model = _Model(params, cases)
    model.with_repeated_curves()  # every sweep evaluates the curves along the same motion
    theta = np.linspace(0.0, 2 * np.pi, samples, endpoint=False)
    n = np.arange(samples // 2 + 1)
    eye = np.eye(model.na)
    # (i n ω I − M)⁻¹ per case and harmonic, shape (m, harmonics, na, na), inverted once for
    # every sweep (it does not change), each sweep's solves one batched product
    resolvent = np.linalg.inv(
        1j * (model.omega[:, None] * n[None, :])[:, :, None, None] * eye - model.M[:, None]
    )
    y = np.zeros((model.na, model.m, samples))
    scale = model.scale().reshape(model.na, model.m)[:, :, None]
    change = np.inf
    for _ in range(max_iterations):
        R = np.fft.rfft(_state_part(model, theta, y), axis=-1)  # (na, m, harmonics)
        Y = np.einsum("mhij,jmh->imh", resolvent, R)
        new = np.fft.irfft(Y, n=samples, axis=-1)
        with np.errstate(invalid="ignore", over="ignore"):
            change = float(np.max(np.abs(new - y) / scale))
        y = new
        if not np.isfinite(change) or change <= tol:
            break
    if not change <= tol:  # diverged (not finite) or not settled
        raise NotConverged(
            f"the harmonic balance did not settle in {max_iterations} iterations (last change "
            f"{change:.2g}): the states enter too nonlinearly for a fixed-point sweep; "
            "use rom.numerics.simulate.simulate_periodic"
        )
    CL, CD, xs = model.outputs(theta, y)
    cl_s, cd_s, x0 = model.steady()
    return PeriodicResult(list(cases), theta, CL, CD, xs, cl_s, cd_s, x0)
