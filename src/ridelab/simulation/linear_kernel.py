"""The recursion of a purely linear run in modal coordinates, and the run's checks (numba).

When nothing is held over a step (no nonlinear element, no commanded actuator), the run is
``xi[k+1] = Phi xi[k] + Ga e[k] + Gb e[k+1]`` with ``Phi`` block diagonal: each state couples
with its partner in a 2 x 2 block at most, and the forcing of a block of steps is one small
product over the inputs that are not zero. `linear_pass` does it in one pass over the
history, on one thread: each block of steps is written (states, inputs, zero held inputs),
then checked while it is in the cache (where a nonlinear element would engage, a non-finite
state) and folded into the run's plausibility and lift-off checks (`scan_steps`).
`ridelab.simulation.kernel.run` handles every other run.

One thread, no parallel region: a run of the sedan (46 states, 20 s at 1 kHz) is about 2 ms,
less than what waking and joining a second thread costs on a busy machine (a time slice), and
a parallel region's spinning threads stalled the next run by 30-40 ms (issue 12). Batches run
their variants in parallel instead.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .kernel import BLOCK, block_values

__all__ = ["SCAN_STRIDE", "linear_history", "linear_pass", "scan_steps"]

SCAN_STRIDE = 16  # steps between the plausibility check's samples (a runaway lasts longer)


@nb.njit(cache=True)
def scan_steps(z_out, k0, k1, origin, counted_t, floor, sampled_t, count,
               peak):  # pragma: no cover - compiled
    """Fold the steps ``k0 .. k1 - 1`` of the history into the run's checks: ``count[i]``
    gains the steps at which row i of ``counted_t`` (nz, n) is <= ``floor[i]``; ``peak[j]``
    is the largest ``|value|`` of row j of ``sampled_t`` (nz, m) over the steps that are
    multiples of `SCAN_STRIDE` (a NaN stays: the run failed); row 0 of ``z_out`` is step
    ``origin`` of the run (a chunk of a long run)."""
    n, m = counted_t.shape[1], sampled_t.shape[1]
    nz = z_out.shape[1]
    values = np.empty((BLOCK if n > 0 else 0, n))
    for b in range(k0, k1, BLOCK):
        steps = min(BLOCK, k1 - b)
        if n > 0:
            block = block_values(z_out, b, steps, counted_t, values)
            for k in range(steps):
                for i in range(n):
                    if block[k, i] <= floor[i]:
                        count[i] += 1
    if m == 0:
        return
    first = (k0 + origin + SCAN_STRIDE - 1) // SCAN_STRIDE * SCAN_STRIDE - origin
    if first >= k1:
        return
    # the sampled steps, gathered for one product (a small buffer: a block's 16 steps when
    # called a block at a time)
    size = min(BLOCK, (k1 - first + SCAN_STRIDE - 1) // SCAN_STRIDE)
    picked = np.empty((size, nz))
    found = np.empty((size, m))
    for b in range(first, k1, size * SCAN_STRIDE):
        steps = 0
        for k in range(b, min(b + size * SCAN_STRIDE, k1), SCAN_STRIDE):
            picked[steps] = z_out[k]
            steps += 1
        block = block_values(picked, 0, steps, sampled_t, found)
        for k in range(steps):
            for j in range(m):
                a = abs(block[k, j])
                peak[j] = a if (a > peak[j] or a != a) else peak[j]


@nb.njit(cache=True)
def _first_non_finite_row(z_out, nx, k0, k1):  # pragma: no cover - compiled
    """The first step in k0 .. k1 - 1 whose state is not finite, or -1."""
    for k in range(k0, k1):
        for j in range(nx):
            if not np.isfinite(z_out[k, j]):
                return k
    return -1


@nb.njit(cache=True)
def linear_pass(phi, partner, ga, gb, E, cols, x0, rows, lo, hi, counted_t, floor, sampled_t,
                count, peak, origin, fold_from, z_out):  # pragma: no cover - compiled
    """Fill ``z_out`` (nt, nz) with ``[x, e, 0]`` of a linear run in modal coordinates
    (``phi`` block diagonal, ``partner`` pairing each complex mode's states; ``cols`` the
    columns of ``E`` that are not all zero: the others add nothing to the forcing), a block
    of steps at a time, until one of the ``rows`` (on the history, shape (n, nz)) leaves its
    interval ``lo .. hi`` (a nonlinear element engages there and the linear run stops being
    the answer) or the state stops being finite. The steps from ``fold_from`` up to that one
    are folded into the checks (`scan_steps`: ``count``, ``peak``; row 0 is step ``origin``
    of the run).

    Returns ``(first non-finite step, first step outside)``, each -1 for none; the history
    is written up to the end of the block holding the returned step.
    """
    nt, ne = E.shape
    nx = phi.shape[0]
    nz = z_out.shape[1]
    nc = cols.size
    diag = np.zeros(nx)
    off = np.zeros(nx)
    for i in range(nx):
        diag[i] = phi[i, i]
        off[i] = phi[i, partner[i]] if partner[i] != i else 0.0
    first = np.zeros(nx, np.bool_)  # the first state of a 2 x 2 block (coupled to the next)
    for i in range(nx - 1):
        first[i] = partner[i] == i + 1
    g = np.empty((2 * nc, nx))
    for j in range(nc):
        g[j] = ga[cols[j]]
        g[nc + j] = gb[cols[j]]
    pairs = np.zeros((BLOCK, 2 * nc))
    forcing = np.zeros((BLOCK, nx))
    x = x0.copy()
    xn = np.zeros(nx)
    n_rows = rows.shape[0]
    rows_t = np.ascontiguousarray(rows.T)
    values = np.empty((BLOCK, n_rows))
    for b0 in range(0, nt, BLOCK):
        steps = min(BLOCK, nt - b0)
        if nc > 0:
            for r in range(min(BLOCK, nt - 1 - b0)):
                for j in range(nc):
                    pairs[r, j] = E[b0 + r, cols[j]]
                    pairs[r, nc + j] = E[b0 + r + 1, cols[j]]
            np.dot(pairs, g, forcing)
        for r in range(steps):
            k = b0 + r
            row = z_out[k]
            for i in range(nx):
                row[i] = x[i]
            for j in range(ne):
                row[nx + j] = E[k, j]
            for j in range(nx + ne, nz):
                row[j] = 0.0
            if k + 1 < nt:
                f = forcing[r]
                for i in range(nx):
                    xn[i] = f[i] + diag[i] * x[i]
                for i in range(nx - 1):
                    if first[i]:
                        xn[i] += off[i] * x[i + 1]
                        xn[i + 1] += off[i + 1] * x[i]
                x, xn = xn, x
        end = b0 + steps
        total = 0.0
        for i in range(nx):
            total += z_out[end - 1, i]
        # a linear recursion that leaves the finite numbers never returns
        bad = _first_non_finite_row(z_out, nx, b0, end) if not np.isfinite(total) else -1
        outside = -1
        if n_rows > 0:  # where an element would engage: the block's values, one product
            block = block_values(z_out, b0, steps, rows_t, values)
            for k in range(steps):
                for i in range(n_rows):
                    if block[k, i] < lo[i] or block[k, i] > hi[i]:
                        outside = b0 + k
                        break
                if outside >= 0:
                    break
        start = max(b0, fold_from)
        if outside >= 0 and (bad < 0 or outside <= bad):
            scan_steps(z_out, start, outside, origin, counted_t, floor, sampled_t, count, peak)
            return -1, outside
        if bad >= 0:
            return bad, -1
        scan_steps(z_out, start, end, origin, counted_t, floor, sampled_t, count, peak)
    return -1, -1


@nb.njit(cache=True)
def linear_history(phi, partner, ga, gb, E, x0, rows, lo, hi,
                   z_out):  # pragma: no cover - compiled
    """`linear_pass` over every input column and without the checks (a batch's variant)."""
    nz = z_out.shape[1]
    cols = np.arange(E.shape[1])
    none = np.zeros((nz, 0))
    return linear_pass(phi, partner, ga, gb, E, cols, x0, rows, lo, hi, none, np.zeros(0),
                       none, np.zeros(0, np.int64), np.zeros(0), 0, 0, z_out)
