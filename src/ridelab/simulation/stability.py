"""Stability of the sampled closed loop, checked before a run.

The kernel (`ridelab.simulation.kernel.run`) advances the plant by ``x' = Phi x + Gh h`` at the
simulation step ``dt``, holds each command over the controller's sample time ``Ts = N dt``
(zero-order hold), and passes the commands through each actuator's dead time (whole steps) and
first-order lag. Around static equilibrium (tyres on the ground, bump stops idle, no
saturation) that is a linear, ``N``-step periodic system. Its monodromy matrix over one sample
period (over ``P`` periods for a law whose step depends on the sample count, e.g. a ring of
delayed commands) has spectral radius ``rho``: the sampled loop is asymptotically stable
when ``rho < 1``, marginal at ``rho = 1`` (a PID's integral of a velocity keeps any constant),
and a run grows without bound when ``rho > 1``: those loops are refused.

The law's part is its Jacobian at the origin: exact for ``LAW_LINEAR`` (the packed matrices),
central differences of the compiled step for the other laws (they are piecewise linear, with
the origin inside a linear piece or at a kink whose two slopes are averaged). Semi-active
dampers are skipped: a damping command between non-negative bounds cannot supply energy.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import ComputationError
from ..hook import KernelController
from .kernel import ACT_SEMI
from .laws import LAW_FUZZY, LAW_LINEAR, LAW_PASSIVE, LAW_SEMIACTIVE, step

__all__ = ["STABLE_RADIUS", "check_sampled_loop", "law_jacobian", "sampled_radius"]

#: a sampled loop whose monodromy has a spectral radius above this is refused [-]
#: (a marginal mode, such as the constant of an integrated velocity, neither grows nor decays;
#: 1e-6 a sample is an e-fold in 10^6 samples, far beyond round-off of the Jacobians)
STABLE_RADIUS = 1.0 + 1e-6

#: leading controller states that are sample counters, not dynamics, by law
_COUNTERS = {LAW_FUZZY: 1}
_MAX_PERIODS = 64  # longest law period (in samples) searched for; dead-time rings are shorter
_EPS = 1e-6  # central-difference step of the nonlinear laws [unit of y and xc]


def law_jacobian(ctrl: KernelController, k: int = 0) -> tuple[np.ndarray, np.ndarray,
                                                             np.ndarray, np.ndarray]:
    """``(Juy, Jux, Jxy, Jxx)`` of one controller step at the origin, at sample ``k``.

    The step maps measurements ``y`` and the state ``xc`` to commands ``u = Juy y + Jux xc``
    and the next state ``xc' = Jxy y + Jxx xc``. Counter states (`_COUNTERS`) are held at
    ``k`` and left out of ``xc``.
    """
    ny, nu = len(ctrl.measurements), len(ctrl.commands)
    p = np.ascontiguousarray(ctrl.params, dtype=float)
    if ctrl.law == LAW_LINEAR:
        nc = int(p[0])
        o = 3
        ad = p[o: o + nc * nc].reshape(nc, nc)
        o += nc * nc
        bd = p[o: o + nc * ny].reshape(nc, ny)
        o += nc * ny
        cd = p[o: o + nu * nc].reshape(nu, nc)
        o += nu * nc
        dd = p[o: o + nu * ny].reshape(nu, ny)
        return dd, cd, bd, ad
    skip = _COUNTERS.get(ctrl.law, 0)
    base = np.ascontiguousarray(ctrl.state0, dtype=float).copy()
    base[:skip] = float(k)
    nc = base.size - skip

    def call(y: np.ndarray, xc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        state = base.copy()
        state[skip:] = xc
        u = np.zeros(nu)
        step(ctrl.law, y, state, p, u)
        return u, state[skip:]

    juy, jxy = np.zeros((nu, ny)), np.zeros((nc, ny))
    jux, jxx = np.zeros((nu, nc)), np.zeros((nc, nc))
    x0 = base[skip:]
    for j in range(ny):
        d = np.zeros(ny)
        d[j] = _EPS
        (up, xp), (um, xm) = call(d, x0), call(-d, x0)
        juy[:, j], jxy[:, j] = (up - um) / (2 * _EPS), (xp - xm) / (2 * _EPS)
    for j in range(nc):
        d = np.zeros(nc)
        d[j] = _EPS
        (up, xp), (um, xm) = call(np.zeros(ny), x0 + d), call(np.zeros(ny), x0 - d)
        jux[:, j], jxx[:, j] = (up - um) / (2 * _EPS), (xp - xm) / (2 * _EPS)
    return juy, jux, jxy, jxx


def _period(ctrl: KernelController) -> int:
    """Samples after which the law's Jacobian repeats (1 for a time-invariant law)."""
    if ctrl.law not in _COUNTERS:
        return 1
    k0 = 10_000 * 2 * 3 * 5 * 7  # well past any start-up, a multiple of short periods
    first = np.concatenate([m.ravel() for m in law_jacobian(ctrl, k0)])
    for period in range(1, _MAX_PERIODS + 1):
        again = np.concatenate([m.ravel() for m in law_jacobian(ctrl, k0 + period)])
        if np.allclose(again, first, rtol=1e-9, atol=1e-12):
            return period
    return _MAX_PERIODS


def sampled_radius(phi: np.ndarray, gh: np.ndarray, arrays: Mapping[str, Any],
                   ctrl: KernelController, dt: float) -> float:
    """Spectral radius of the sampled closed loop's monodromy over one sample period [-].

    Parameters
    ----------
    phi, gh : ndarray
        the plant's one-step transition and held-input matrices at ``dt``.
    arrays : mapping
        the kernel's arrays (`ridelab.simulation.engine.prepare`): measurement rows, the
        actuators' lag, dead time and input columns, the commanded actuators.
    ctrl : KernelController
        the controller, run every ``round(ctrl.sample_time / dt)`` steps.
    dt : float
        simulation step [s].
    """
    nx = phi.shape[0]
    every = int(arrays["ctrl_every"])
    cmd = np.asarray(arrays["cmd_act"], dtype=np.int64)
    na = cmd.size
    cols = np.asarray(arrays["act_h"])[cmd]
    alpha = np.asarray(arrays["act_alpha"])[cmd]
    delay = np.asarray(arrays["act_delay"])[cmd]
    depth = int(delay.max()) + 1 if na else 1
    mx = np.asarray(arrays["meas_rows"])
    mh = np.asarray(arrays["meas_h"])[:, cols] if mx.shape[0] else np.zeros((0, na))
    period = _period(ctrl)
    jacobians = [law_jacobian(ctrl, k) for k in range(10_000 * 210, 10_000 * 210 + period)]
    nc = jacobians[0][3].shape[0]
    # state z = [x, xc, act, R], R[:, j] = the targets of j + 1 steps ago (j = 0 .. depth-1)
    ix, ic, ia = slice(0, nx), slice(nx, nx + nc), slice(nx + nc, nx + nc + na)
    r0 = nx + nc + na
    n = r0 + na * depth

    def reg(i: int, j: int) -> int:
        return r0 + j * na + i

    def one_step(target: np.ndarray, xc_next: np.ndarray) -> np.ndarray:
        """The step's map from z, given the target's and the next xc's rows over z."""
        S = np.zeros((n, n))
        S[ic] = xc_next
        goal = np.zeros((na, n))
        for i in range(na):
            goal[i] = target[i] if delay[i] == 0 else np.eye(n)[reg(i, int(delay[i]) - 1)]
        act = (1.0 - alpha)[:, None] * np.eye(n)[ia] + alpha[:, None] * goal
        S[ia] = act
        S[ix] = np.hstack([phi, np.zeros((nx, n - nx))]) + gh[:, cols] @ act
        for i in range(na):
            S[reg(i, 0)] = target[i]
            for j in range(1, depth):
                S[reg(i, j), reg(i, j - 1)] = 1.0
        return S

    eye = np.eye(n)
    hold = one_step(np.array([eye[reg(i, 0)] for i in range(na)]).reshape(na, n), eye[ic])
    between = np.linalg.matrix_power(hold, every - 1)
    M = np.eye(n)
    for juy, jux, jxy, jxx in jacobians:
        y = np.hstack([mx, np.zeros((mx.shape[0], nc)), mh, np.zeros((mx.shape[0], n - r0))])
        xc = np.hstack([np.zeros((nc, nx)), jxx, np.zeros((nc, n - nx - nc))])
        u = np.hstack([np.zeros((na, nx)), jux, np.zeros((na, n - nx - nc))])
        M = between @ one_step(juy @ y + u, jxy @ y + xc) @ M
    radius = float(np.max(np.abs(np.linalg.eigvals(M)), initial=0.0))
    return float(radius ** (1.0 / period))


def check_sampled_loop(phi: np.ndarray, gh: np.ndarray, arrays: Mapping[str, Any],
                       ctrl: KernelController, dt: float) -> None:
    """Refuse a controller whose sampled closed loop is unstable (see `sampled_radius`).

    Raises
    ------
    ComputationError
        the spectral radius is above `STABLE_RADIUS`; the message names the controller, its
        sample time and the radius.
    """
    cmd = np.asarray(arrays["cmd_act"], dtype=np.int64)
    if ctrl.law in (LAW_PASSIVE, LAW_SEMIACTIVE) or cmd.size == 0 or np.any(
            np.asarray(arrays["act_kind"])[cmd] == ACT_SEMI):
        return
    radius = sampled_radius(phi, gh, arrays, ctrl, dt)
    if not radius <= STABLE_RADIUS:
        raise ComputationError(
            f"controller {ctrl.name!r} at sample time {ctrl.sample_time:g} s: the sampled "
            f"closed loop is unstable (spectral radius {radius:.4g} > 1 with the zero-order "
            "hold and the actuator dynamics); lower the gains or the sample time")
