"""The compiled fixed-step recursion (numba).

One kernel runs every simulation: ``x[k+1] = Phi x[k] + Ga e[k] + Gb e[k+1] + Gh h[k]`` where
``e`` are the exogenous inputs (roads and loads, first-order hold) and ``h`` the held inputs
(zero-order hold over one step): actuator forces or velocities, and the correction forces of
the nonlinear elements (unilateral tyres; the suspension's characteristics: bump stops, damper
curves, each a piecewise-linear correction curve of a travel or a travel rate), these averaged
with their value at the predicted next state (trapezoidal, second order in the step). Each
actuator follows its command through a dead time (whole steps), a first-order lag, a rate
limit and a saturation, in that order; a semi-active damper's command is its damping
coefficient. The controller is called at its own sample rate on the measurements it declares;
its law is chosen by an integer (`ridelab.simulation.laws`), so the compiled kernel is cached
on disk once for all controllers.

All arrays are C-contiguous float64 (int64 for indices), prepared by
`ridelab.simulation.engine.prepare`.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .laws import step as _law_step

__all__ = ["ACT_FORCE", "ACT_SEMI", "ACT_VELOCITY", "BLOCK", "block_values", "curve_value",
           "forcing_block", "run"]

ACT_FORCE, ACT_VELOCITY, ACT_SEMI = 0, 1, 2
BLOCK = 256  # steps computed together by one small product (forcing, signal values)
_CHECK_EVERY = 32  # steps between checks that the state is finite
_REASSOC = {"reassoc", "contract"}  # vectorised sums; NaN and Inf keep their meaning


@nb.njit(cache=True)
def forcing_block(E, k, g, pairs, forcing):  # pragma: no cover - compiled
    """First-order-hold forcing of the steps from k on, as many as ``forcing`` has rows (fewer
    at the end): ``forcing[r] = [E[k + r], E[k + r + 1]] @ g``, one small product."""
    ne = E.shape[1]
    for r in range(min(pairs.shape[0], E.shape[0] - 1 - k)):
        for j in range(ne):
            pairs[r, j] = E[k + r, j]
            pairs[r, ne + j] = E[k + r + 1, j]
    np.dot(pairs, g, forcing)


@nb.njit(cache=True)
def block_values(Z, k0, n, rows_t, out):  # pragma: no cover - compiled
    """Values of the rows ``rows_t`` (nz, m) on the history steps ``k0 .. k0 + n - 1``: one
    small product, into ``out`` (BLOCK, m) for a whole block, else a new (n, m) array."""
    if n == out.shape[0]:
        np.dot(Z[k0: k0 + n], rows_t, out)
        return out
    return np.dot(Z[k0: k0 + n], rows_t)


@nb.njit(cache=True, inline="always")
def _store(row, x, e, h):  # pragma: no cover - compiled
    """One step of the history: ``row = [x, e, h]``."""
    nx, ne = x.size, e.size
    for i in range(nx):
        row[i] = x[i]
    for j in range(ne):
        row[nx + j] = e[j]
    for j in range(h.size):
        row[nx + ne + j] = h[j]


@nb.njit(cache=True)
def _diverged(z_out, x, E, h, nx, k, back):  # pragma: no cover - compiled
    """Store step k's state ``x`` (not finite), fill later steps with NaN, and return the first
    of the steps ``k - back + 1 .. k`` whose state is not finite."""
    _store(z_out[k], x, E[k], h)
    z_out[k + 1:] = np.nan
    for kk in range(max(0, k - back + 1), k + 1):
        for i in range(nx):
            if not np.isfinite(z_out[kk, i]):
                return kk
    return k


@nb.njit(cache=True, fastmath=_REASSOC)
def _dot(a, b):  # pragma: no cover - compiled
    """Dot product of two short vectors (a loop: numba's ``@`` calls BLAS, ~100 ns a call;
    reassociated, so the sum is vectorised)."""
    acc = 0.0
    for i in range(a.size):
        acc += a[i] * b[i]
    return acc


@nb.njit(cache=True)
def _clip(v, lo, hi):  # pragma: no cover - compiled
    return lo if v < lo else (hi if v > hi else v)


@nb.njit(cache=True)
def curve_value(xs, fs, s):  # pragma: no cover - compiled
    """A piecewise-linear curve through the breakpoints ``(xs, fs)`` at ``s``, extrapolated
    along its end segments (found by a scan from the first segment: curves are short)."""
    m = xs.size
    j = 0
    while j < m - 2 and s >= xs[j + 1]:
        j += 1
    return fs[j] + (fs[j + 1] - fs[j]) * (s - xs[j]) / (xs[j + 1] - xs[j])


@nb.njit(cache=True, inline="always")
def _element_forces(h, x, e, tyres, curves):  # pragma: no cover - compiled
    """Correction forces of the unilateral tyres and the suspension's curves at state x,
    inputs e (the groups `ridelab.simulation.packing.TYRES` and ``CURVES``). Several curves
    may act through one input (a corner's stops and damper): their forces add.

    Inlined: called as a function with its two tuples of arrays it cost the general kernel
    +3 to +6 % (CPU minimum of alternating runs, sedan 20 s: 11.65-11.96 ms against
    11.15-11.34 ms inlined and 11.69-11.76 ms for a8ebda5's kernel, load 10-11)."""
    tyre_rows, tyre_de, tyre_static, tyre_on, tyre_h = tyres
    bs_rows, bs_de, bs_x, bs_f, bs_h = curves
    for i in range(tyre_h.size):
        f = _dot(tyre_rows[i], x) + _dot(tyre_de[i], e)
        h[tyre_h[i]] = -(tyre_static[i] + f) if (tyre_on[i] and tyre_static[i] + f < 0.0) \
            else 0.0
    for i in range(bs_h.size):
        h[bs_h[i]] = 0.0
    for i in range(bs_h.size):
        s = _dot(bs_rows[i], x) + _dot(bs_de[i], e)
        h[bs_h[i]] -= curve_value(bs_x[i], bs_f[i], s)


@nb.njit(cache=True)
def run(phi, partner, gh, ga, gb, E, x0, tyres, curves, actuators, control,
        z_out):  # pragma: no cover - compiled
    """Run the recursion; fill ``z_out`` (nt, nx + ne + nh) with ``[x[k], e[k], h[k]]``.

    ``tyres``, ``curves``, ``actuators`` and ``control`` are the tuples of arrays of
    `ridelab.simulation.packing` (``TYRES``, ``CURVES``, ``ACTUATORS``, ``CONTROL``, in that
    order of names).

    ``E`` (nt, ne) holds the exogenous inputs; ``ga``, ``gb`` (ne, nx) are the transposed
    first-order-hold matrices ``G1 - G2`` and ``G2``; the ``*_de`` rows read ``E``. With a
    non-empty ``partner`` (modal coordinates) ``phi`` is block diagonal: state i couples only
    with ``partner[i]`` (itself for a real eigenvalue), two multiplications per state and step.

    Returns the first step whose state is not finite, or -1 when every step is finite.
    """
    tyre_h = tyres[4]
    bs_h = curves[4]
    (act_kind, act_h, act_alpha, act_rate, act_lo, act_hi, act_cnom, act_vrows, act_vde,
     act_init, act_delay) = actuators
    meas_rows, meas_de, meas_h, ctrl_every, ctrl_kind, ctrl_p, xc0, cmd_act = control
    nt, ne = E.shape
    nx, nh = gh.shape
    phi_t = np.ascontiguousarray(phi.T)
    gh_t = np.ascontiguousarray(gh.T)
    modal = partner.size > 0
    diag = np.zeros(nx)
    off = np.zeros(nx)
    n_blocks = 0
    for i in range(partner.size):
        diag[i] = phi[i, i]
        off[i] = phi[i, partner[i]] if partner[i] != i else 0.0
        n_blocks += partner[i] == i + 1
    firsts = np.empty(n_blocks, np.int64)  # each 2 x 2 block's first state
    n_blocks = 0
    for i in range(partner.size):
        if partner[i] == i + 1:
            firsts[n_blocks] = i
            n_blocks += 1
    x = x0.copy()
    xn = np.zeros(nx)
    h = np.zeros(nh)
    xc = xc0.copy()
    y = np.zeros(meas_rows.shape[0])
    cmd = np.zeros(cmd_act.size)
    act = act_init.copy()
    target = act_init.copy()
    elements = np.unique(np.concatenate((tyre_h, bs_h)))
    n_elements = elements.size
    h_next = np.zeros(nh)
    # the forcing ga e[k] + gb e[k+1] of BLOCK steps at a time, one matrix product each
    g = np.vstack((ga, gb))
    pairs = np.zeros((BLOCK, 2 * ne))
    forcing = np.zeros((BLOCK, nx))
    reuse = False
    commanded = cmd_act.size > 0
    ring = 1 + (act_delay.max() if act_delay.size else 0)
    pending = np.empty((ring, act_init.size))  # commands waiting out the dead time
    for k in range(nt):
        if k % ctrl_every == 0 and cmd_act.size > 0:
            for i in range(y.size):
                y[i] = _dot(meas_rows[i], x) + _dot(meas_de[i], E[k]) + _dot(meas_h[i], h)
            _law_step(ctrl_kind, y, xc, ctrl_p, cmd)
            for i in range(cmd_act.size):
                target[cmd_act[i]] = cmd[i]
        for i in range(act.size if commanded else 0):  # idle actuators stay at zero force
            pending[k % ring, i] = target[i]
            goal = pending[(k - act_delay[i]) % ring, i] if k >= act_delay[i] else act_init[i]
            step = act_alpha[i] * (goal - act[i])
            step = _clip(step, -act_rate[i], act_rate[i])
            act[i] = _clip(act[i] + step, act_lo[i], act_hi[i])
            if act_kind[i] == ACT_SEMI:
                v = _dot(act_vrows[i], x) + _dot(act_vde[i], E[k])
                h[act_h[i]] = -(act[i] - act_cnom[i]) * v
            else:
                h[act_h[i]] = act[i]
        if reuse:  # the prediction made at the last step is this step's state exactly
            for j in elements:
                h[j] = h_next[j]
        elif n_elements:
            _element_forces(h, x, E[k], tyres, curves)
        reuse = False
        _store(z_out[k], x, E[k], h)
        if k + 1 < nt:
            # x_next = phi x + ga e[k] + gb e[k+1] + gh h
            b = k % BLOCK
            if b == 0 and ne > 0:
                forcing_block(E, k, g, pairs, forcing)
            f = forcing[b]
            if modal:  # phi couples each state with one partner at most
                for i in range(nx):
                    xn[i] = f[i] + diag[i] * x[i]
                for i in firsts:  # the couplings within each 2 x 2 block
                    xn[i] += off[i] * x[i + 1]
                    xn[i + 1] += off[i + 1] * x[i]
            else:  # dense, column by column (contiguous: phi_t = phi.T)
                for i in range(nx):
                    xn[i] = f[i]
                for j in range(nx):
                    xj = x[j]
                    for i in range(nx):
                        xn[i] += phi_t[j, i] * xj
            for j in range(nh):
                hj = h[j]
                if hj != 0.0:
                    for i in range(nx):
                        xn[i] += gh_t[j, i] * hj
            if n_elements:  # trapezoidal element forces: average with the predicted next ones
                _element_forces(h_next, xn, E[k + 1], tyres, curves)
                reuse = True
                for j in elements:
                    d = 0.5 * (h_next[j] - h[j])
                    if d != 0.0:
                        reuse = False
                        for i in range(nx):
                            xn[i] += gh_t[j, i] * d
            x, xn = xn, x
            if (k + 1) % _CHECK_EVERY == 0 or k + 2 == nt:
                total = 0.0
                for i in range(nx):
                    total += x[i]
                if not np.isfinite(total):  # non-finite stays non-finite: find the first
                    return _diverged(z_out, x, E, h, nx, k + 1, _CHECK_EVERY)
    return -1
