"""The recursion of a purely linear run in modal coordinates, mode groups in parallel (numba).

When nothing is held over a step (no nonlinear element, no commanded actuator), the run is
``xi[k+1] = Phi xi[k] + Ga e[k] + Gb e[k+1]`` with ``Phi`` block diagonal: the modes are
independent, so groups of them run on separate cores, each computing its own forcing a block
of steps at a time. `ridelab.simulation.kernel.run` handles every other run.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .kernel import BLOCK, block_values, forcing_block

__all__ = ["groups_of", "linear_history", "run_linear"]


@nb.njit(cache=True)
def _sweep(diag, off, partner, lo, hi, g, E, x0, z_out):  # pragma: no cover - compiled
    """States ``lo .. hi - 1`` (whole 2 x 2 blocks) over every step."""
    nt, ne = E.shape
    n = hi - lo
    gs = np.ascontiguousarray(g[:, lo:hi])
    pairs = np.zeros((BLOCK, 2 * ne))
    forcing = np.zeros((BLOCK, n))
    x = x0[lo:hi].copy()
    xn = np.zeros(n)
    d = diag[lo:hi].copy()
    o = off[lo:hi].copy()
    first = np.zeros(n, np.bool_)  # the first state of a 2 x 2 block (coupled to the next)
    for i in range(n - 1):
        first[i] = partner[lo + i] == lo + i + 1
    for k in range(nt):
        row = z_out[k]
        for i in range(n):
            row[lo + i] = x[i]
        if k + 1 == nt:
            break
        b = k % BLOCK
        if b == 0 and ne > 0:
            forcing_block(E, k, gs, pairs, forcing)
        f = forcing[b]
        for i in range(n):
            xn[i] = f[i] + d[i] * x[i]
        for i in range(n - 1):
            if first[i]:
                xn[i] += o[i] * x[i + 1]
                xn[i + 1] += o[i + 1] * x[i]
        x, xn = xn, x


def groups_of(partner: np.ndarray, threads: int) -> np.ndarray:
    """Cut the states into ``threads`` groups (at least 8 states each), never inside a 2 x 2
    block: the group boundaries, from 0 to nx."""
    nx = partner.size
    groups = max(1, min(threads, nx // 8))
    cuts = [0]
    for c in range(1, groups):
        cut = c * nx // groups
        cuts.append(max(cut + 1 if partner[cut - 1] == cut else cut, cuts[-1]))
    return np.array([*cuts, nx], dtype=np.int64)


@nb.njit(cache=True)
def _first_outside(z_out, rows, lo, hi, k0, k1):  # pragma: no cover - compiled
    """The first step in k0 .. k1 - 1 at which a row's value leaves its interval, or -1;
    the values of BLOCK steps at a time from one small product."""
    n = rows.shape[0]
    if n == 0:
        return -1
    rows_t = np.ascontiguousarray(rows.T)
    values = np.empty((BLOCK, n))
    for b in range(k0, k1, BLOCK):
        m = min(BLOCK, k1 - b)
        block = block_values(z_out, b, m, rows_t, values)
        for k in range(m):
            for i in range(n):
                if block[k, i] < lo[i] or block[k, i] > hi[i]:
                    return b + k
    return -1


@nb.njit(cache=True)
def _modal_parts(phi, partner, ga, gb):  # pragma: no cover - compiled
    """Each state's own and partner coefficient of ``phi``, and the stacked forcing matrix."""
    nx = phi.shape[0]
    diag = np.zeros(nx)
    off = np.zeros(nx)
    for i in range(nx):
        diag[i] = phi[i, i]
        off[i] = phi[i, partner[i]] if partner[i] != i else 0.0
    return diag, off, np.vstack((ga, gb))


@nb.njit(cache=True)
def _inputs_into(z_out, E, nx, k0, k1):  # pragma: no cover - compiled
    """Steps k0 .. k1 - 1 of the history's input columns: ``E``, then zero held inputs."""
    ne = E.shape[1]
    for k in range(k0, k1):
        for j in range(ne):
            z_out[k, nx + j] = E[k, j]
        for j in range(nx + ne, z_out.shape[1]):
            z_out[k, j] = 0.0


@nb.njit(cache=True)
def _first_non_finite(z_out, nx):  # pragma: no cover - compiled
    """The first step whose state is not finite, or -1 (a linear recursion that leaves the
    finite numbers never returns: the last step shows whether it did)."""
    nt = z_out.shape[0]
    for i in range(nx):
        if not np.isfinite(z_out[nt - 1, i]):
            for k in range(nt):
                for j in range(nx):
                    if not np.isfinite(z_out[k, j]):
                        return k
    return -1


@nb.njit(cache=True)
def linear_history(phi, partner, ga, gb, E, x0, rows, lo, hi,
                   z_out):  # pragma: no cover - compiled
    """`run_linear` on one thread (for callers that run many variants in parallel)."""
    nt = E.shape[0]
    nx = phi.shape[0]
    diag, off, g = _modal_parts(phi, partner, ga, gb)
    _sweep(diag, off, partner, 0, nx, g, E, x0, z_out)
    _inputs_into(z_out, E, nx, 0, nt)
    return _first_non_finite(z_out, nx), _first_outside(z_out, rows, lo, hi, 0, nt)


@nb.njit(parallel=True, cache=True)
def run_linear(phi, partner, cuts, ga, gb, E, x0, rows, lo, hi,
               z_out):  # pragma: no cover - compiled
    """Fill ``z_out[:, :nx]`` with the states of a linear run in modal coordinates (``phi``
    block diagonal, ``partner`` pairing each complex mode's states; the groups of states
    between ``cuts`` run in parallel), ``z_out[:, nx:nx+ne]`` with ``E`` and the rest with
    zeros (idle held inputs); then scan the history for the first step at which one of the
    ``rows`` (on the history, shape (n, nz)) leaves its interval ``lo .. hi``: where a
    nonlinear element engages and the linear run stops being the answer.

    Returns ``(first non-finite step, first step outside)``, each -1 for none.
    """
    nt = E.shape[0]
    nx = phi.shape[0]
    diag, off, g = _modal_parts(phi, partner, ga, gb)
    groups = cuts.size - 1
    for c in nb.prange(groups):
        if cuts[c + 1] > cuts[c]:
            _sweep(diag, off, partner, cuts[c], cuts[c + 1], g, E, x0, z_out)
        _inputs_into(z_out, E, nx, c * nt // groups, (c + 1) * nt // groups)
    bad = _first_non_finite(z_out, nx)
    found = np.full(groups, -1, np.int64)
    for c in nb.prange(groups):
        found[c] = _first_outside(z_out, rows, lo, hi, c * nt // groups,
                                  (c + 1) * nt // groups)
    for c in range(groups):
        if found[c] >= 0:
            return bad, found[c]
    return bad, -1
