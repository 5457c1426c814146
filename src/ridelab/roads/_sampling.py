"""A uniform cubic spline's value and slope at many positions, as one compiled loop.

The loop repeats `ridelab.roads.iso8608._UniformSpline.value_and_slope` operation for
operation (interval ``floor(x / h)`` by truncation, clipped to the table; the offset from the
breakpoint; Horner's rule for the value and for the derivative, the same products and sums in
the same order; no fused multiply-add, numba compiles without ``fastmath``), so it gives the
same numbers to the last bit (`tests/roads/test_iso8608.py` checks it). It reads each
interval's four coefficients once instead of gathering four arrays, about 2.5 times faster
for the 20,001 samples of a 20 s run.

A position at or beyond one period (or at or below minus one) is folded into the period first,
``x mod period`` as `numpy.mod` (exact for x ≥ 0); positions in (−period, 0) are left as they
are, the flat lead-in the caller zeroes.

numba is imported here: `ridelab.roads.iso8608` uses this loop only in a process that has
already loaded numba (every simulation), and the numpy path otherwise, so a road on its own
(``ridelab road``, ``rms``) starts without the compiler. `warm_up` compiles it with the
linear kernel group (`ridelab.simulation.warmup`).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ._base import FloatArray

__all__ = ["spline_profile", "warm_up"]


@nb.njit(cache=True, nogil=True)
def _profile(c3, c2, c1, c0, h, period, x, z, d):  # pragma: no cover - compiled
    inv = 1.0 / h
    last = c0.size - 1
    for k in range(x.size):
        xk = x[k]
        if xk >= period or xk <= -period:
            xk = xk % period
        i = int(xk * inv)  # truncation: the floor for x >= 0
        if i < 0:
            i = 0
        elif i > last:
            i = last
        t = xk - i * h
        b = c3[i]
        zz = b * t
        dd = 3.0 * zz
        b = c2[i]
        zz = (zz + b) * t
        dd = (dd + 2.0 * b) * t
        b = c1[i]
        zz = (zz + b) * t
        d[k] = dd + b
        z[k] = zz + c0[i]


def spline_profile(c3: FloatArray, c2: FloatArray, c1: FloatArray, c0: FloatArray, h: float,
                   period: float, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Value and first derivative of a periodic cubic spline on breakpoints ``k h``.

    Parameters
    ----------
    c3, c2, c1, c0 : ndarray, shape (n,)
        each interval's polynomial coefficients, highest power first (``CubicSpline.c``)
        [m / m^3, m / m^2, -, m].
    h : float
        breakpoint spacing [m]; ``n h`` is the period.
    period : float
        the spline's period [m].
    x : ndarray, shape (m,)
        positions [m], C-contiguous float64.

    Returns
    -------
    value, slope : ndarray, shape (m,)
        [m] and [-].
    """
    z, d = np.empty_like(x), np.empty_like(x)
    _profile(c3, c2, c1, c0, float(h), float(period), x, z, d)
    return z, d


def warm_up() -> None:
    """Compile the loop (or load it from numba's cache) for the types a road passes."""
    c = np.zeros(2)
    spline_profile(c, c, c, c, 1.0, 2.0, np.zeros(3))
