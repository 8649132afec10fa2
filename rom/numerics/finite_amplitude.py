"""Averaging at finite amplitude (issue 15, item 3): the cycle means of the ROM (4.17) at the
actual amplitude, from its periodic response computed in the frequency domain, without time
marching and without the O(ε²) truncation of the averaged formulas (5.13)–(5.23).

With the kinematics (3.1) prescribed, the paper's ROM is linear in its aerodynamic states
y = (x_c, x_v, x_s) with a constant matrix M, driven by the static nonlinearities evaluated
along the motion (Γ0 of C_L,s(α_eff), the added-mass acceleration, x0(α_eff − τ2 α̇)):

    ẏ = M y + r(t),   r periodic.

Sampling r over one cycle at N points gives its harmonics r_n (FFT); each harmonic of the
periodic response is y_n = (i n ω I − M)⁻¹ r_n, the describing function of the static
nonlinearity along the actual α_eff(t) followed by the linear dynamics; the outputs (4.19),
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

from ..engine.model import SYM
from .simulate import Case, ModelParameters, PeriodicResult, _kinematics, _Model

__all__ = ["finite_amplitude_periodic", "NotLinearInState"]


class NotLinearInState(ValueError):
    """A ROM whose aerodynamic right-hand side is not linear in its states: the one-solve
    frequency-domain response does not apply (harmonic balance would need iterating)."""


def _forcing(model: _Model, theta: np.ndarray) -> np.ndarray:
    """r(θ) = ẏ at y = 0 along the motion, in time units: shape (na, m, N)."""
    alpha, alphadot, hdot, ua, uh = _kinematics(model.cases, theta)
    rom = model.c.rom
    x = np.zeros((model.nstate, model.m, theta.size))
    x[rom.index[SYM.alpha]] = alpha
    x[rom.index[SYM.alphadot]] = alphadot
    x[rom.index[SYM.hdot]] = hdot
    vals = {key: np.asarray(v)[:, None] for key, v in model.vals.items()}
    dx = model.c.num.rhs(x, ua, uh, vals)
    return np.broadcast_to(dx[model.c.aero], (model.na, model.m, theta.size))


def _check_linear(model: _Model, theta: np.ndarray, r: np.ndarray) -> None:
    """The premise, checked where it is used: ẏ(y) − ẏ(0) = M y at a sampled phase."""
    rng = np.random.default_rng(0)
    y = rng.standard_normal((model.na, model.m)) * model.scale().reshape(model.na, model.m)
    j = theta.size // 3
    got = model.dy_dtheta(theta[j], y.ravel()).reshape(model.na, model.m) * model.omega
    want = r[:, :, j] + np.einsum("mij,jm->im", model.M, y)
    if not np.allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(want).max()):
        raise NotLinearInState(
            "this ROM's aerodynamic states enter their own dynamics nonlinearly; the "
            "finite-amplitude response needs harmonic balance iterations, not one solve: "
            "use rom.numerics.simulate.simulate_periodic"
        )


def finite_amplitude_periodic(
    params: ModelParameters, cases: Sequence[Case], samples: int = 256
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

    Returns
    -------
    PeriodicResult
        As :func:`~rom.numerics.simulate.simulate_periodic`: one cycle of C_L, C_D, x_s on a
        uniform θ grid, their means, and the static values at α*.
    """
    if samples < 8 or samples % 2:
        raise ValueError(f"samples = {samples}: give an even number of at least 8")
    model = _Model(params, cases)
    theta = np.linspace(0.0, 2 * np.pi, samples, endpoint=False)
    r = _forcing(model, theta)
    _check_linear(model, theta, r)
    R = np.fft.rfft(r, axis=-1)  # (na, m, samples // 2 + 1)
    n = np.arange(R.shape[-1])
    eye = np.eye(model.na)
    Y = np.empty_like(R)
    for i in range(model.m):
        # (i n ω I − M) y_n = r_n for every harmonic at once
        lhs = 1j * n[:, None, None] * model.omega[i] * eye - model.M[i][None]
        Y[:, i, :] = np.linalg.solve(lhs, R[:, i, :].T[:, :, None])[:, :, 0].T
    y = np.fft.irfft(Y, n=samples, axis=-1)
    CL, CD, xs = model.outputs(theta, y)
    cl_s, cd_s, x0 = model.steady()
    return PeriodicResult(list(cases), theta, CL, CD, xs, cl_s, cd_s, x0)
