"""Nonlinear characteristics as data: piecewise-linear force curves of dampers and bump stops.

A characteristic is a table of breakpoints ``(x, F)``, linear between them and extrapolated
along its first and last segments. Its argument ``x`` is the suspension's extension rate
[m/s] (a damper) or its deflection beyond the travel limit [m] (a bump stop); ``F`` [N] is the
force that *resists* a positive argument (a damper's rebound force is positive, its
compression force negative). Curves come from the vehicle file (TOML arrays of ``[x, F]``
pairs, or a CSV file) or from parameters (`parametric_damper`: asymmetric rates with
blow-off knees).

The linear model carries each curve's tangent at the static position (`tangent`); the
simulation adds the rest, ``F(x) - tangent x``, as a correction force (`correction`), so a
curve equal to its tangent changes nothing. A passive curve never supplies energy:
``x F(x) >= 0`` everywhere, which for a piecewise-linear curve through the origin means
non-decreasing forces (`check_passive`).
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

import numpy as np

__all__ = [
    "MAX_POINTS",
    "check_passive",
    "correction",
    "damper_table",
    "idle_interval",
    "padded",
    "parametric_damper",
    "passive_table",
    "read_curve_csv",
    "secant_range",
    "spring_table",
    "stop_table",
    "tangent",
]

#: the most breakpoints a curve may have (the kernel searches them in order)
MAX_POINTS = 64


def _table(points: Sequence[Sequence[float]], key: str) -> tuple[np.ndarray, np.ndarray]:
    """``(x, F)`` of a table of ``[x, F]`` pairs; ValueError naming the rule broken."""
    try:
        arr = np.array(points, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{key} must be a list of [x, F] number pairs") from None
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 2:
        raise ValueError(f"{key} must be a list of at least two [x, F] pairs")
    if arr.shape[0] > MAX_POINTS:
        raise ValueError(f"{key} has {arr.shape[0]} points, more than {MAX_POINTS}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{key} has a NaN or infinite value")
    x, f = arr[:, 0], arr[:, 1]
    if np.any(np.diff(x) <= 0.0):
        raise ValueError(f"{key}: the first column must increase strictly")
    return x, f


def check_passive(x: np.ndarray, f: np.ndarray, key: str) -> None:
    """Refuse a curve that supplies energy somewhere: F must be 0 at x = 0 and
    non-decreasing (then ``x F(x) >= 0`` everywhere, the extrapolations included).

    Raises
    ------
    ValueError
        the rule broken, with the first offending point.
    """
    f0 = float(np.interp(0.0, x, f)) if x[0] <= 0.0 <= x[-1] else None
    if f0 is None or abs(f0) > 1e-9 * max(1.0, float(np.max(np.abs(f)))):
        raise ValueError(f"{key} must pass through [0, 0] (a passive element at rest exerts "
                         "no force)")
    bad = np.flatnonzero(np.diff(f) < 0.0)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{key} must not decrease (from {x[i]:g} to {x[i + 1]:g}): a "
                         "falling segment would supply energy")


def damper_table(points: Sequence[Sequence[float]], key: str = "damper_curve"
                 ) -> tuple[np.ndarray, np.ndarray]:
    """A damper's force-velocity curve [m/s, N], checked passive, with a point at 0."""
    return passive_table(points, key, "both compression (< 0) and rebound (> 0)")


def passive_table(points: Sequence[Sequence[float]], key: str, span: str
                  ) -> tuple[np.ndarray, np.ndarray]:
    """A table of ``[x, F]`` pairs through [0, 0], spanning both signs of its argument,
    checked passive (`check_passive`), with a point at 0 [argument unit, N].

    Parameters
    ----------
    points : sequence of [x, F]
        the table, as the vehicle file gives it.
    key : str
        its file key (for the messages).
    span : str
        what both signs of the argument are, for the message (``both compression (< 0) and
        rebound (> 0)``).

    Raises
    ------
    ValueError
        the rule broken.
    """
    x, f = _table(points, key)
    if x[0] > 0.0 or x[-1] < 0.0:
        raise ValueError(f"{key} must span {span}")
    if not np.any(x == 0.0):
        f0 = float(np.interp(0.0, x, f))
        i = int(np.searchsorted(x, 0.0))
        x, f = np.insert(x, i, 0.0), np.insert(f, i, f0)
    check_passive(x, f, key)
    return x, f


def spring_table(points: Sequence[Sequence[float]], key: str = "spring_curve"
                 ) -> tuple[np.ndarray, np.ndarray]:
    """A spring's force-travel curve from the static position [m, N] (travel: extension
    > 0; F: the change of the spring's force from its static preload, resisting the travel),
    checked passive, with a point at 0; it must rise there (the tangent is the rate)."""
    x, f = damper_table(points, key)
    if not tangent(x, f) > 0.0:
        raise ValueError(f"{key} must rise at the static position (its tangent there is the "
                         "spring rate of the linear model)")
    return x, f


def padded(x: np.ndarray, f: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
    """The curve with ``width`` breakpoints, extended along its last segment (the same curve
    under extrapolation), for arrays of curves of one length."""
    slope = (f[-1] - f[-2]) / (x[-1] - x[-2])
    extra = x[-1] + np.arange(1, width - x.size + 1)
    return np.concatenate([x, extra]), np.concatenate([f, f[-1] + slope * (extra - x[-1])])


def secant_range(x: np.ndarray, f: np.ndarray) -> tuple[float, float]:
    """The least and the greatest of ``F(s) / s`` over s != 0 [N per unit of s]: a passive
    curve's segment slopes bound it (the mean value theorem), the extrapolations included."""
    slopes = np.diff(f) / np.diff(x)
    return float(np.min(slopes)), float(np.max(slopes))


def stop_table(points: Sequence[Sequence[float]], key: str = "bump_stop_curve"
               ) -> tuple[np.ndarray, np.ndarray]:
    """A bump stop's force-deflection curve from contact [m, N]: starts at [0, 0], rises."""
    x, f = _table(points, key)
    if x[0] != 0.0 or f[0] != 0.0:
        raise ValueError(f"{key} must start at [0, 0] (the stop's contact)")
    if np.any(np.diff(f) < 0.0):
        raise ValueError(f"{key} must not decrease: a falling segment would supply energy")
    return x, f


def parametric_damper(rebound: float, compression: float, *,
                      rebound_knee: float | None = None, rebound_after: float | None = None,
                      compression_knee: float | None = None,
                      compression_after: float | None = None
                      ) -> tuple[np.ndarray, np.ndarray]:
    """The curve of an asymmetric linear damper with blow-off knees.

    Parameters
    ----------
    rebound, compression : float
        rates below the knees [N s/m] (extension, compression).
    rebound_knee, compression_knee : float, optional
        blow-off velocities [m/s, > 0 each way].
    rebound_after, compression_after : float, optional
        rates beyond the knees [N s/m] (the blow-off valve open).

    Returns
    -------
    (x, F) : ndarray
        breakpoints of the curve [m/s, N], extrapolated along the outer rates.
    """
    xs, fs = [0.0], [0.0]
    for sign, rate, knee, after in ((1.0, rebound, rebound_knee, rebound_after),
                                    (-1.0, compression, compression_knee, compression_after)):
        if knee is None:
            xs.append(sign * 1.0)
            fs.append(sign * rate)
        else:
            beyond = rate if after is None else after  # no rate given: no blow-off
            xs += [sign * knee, sign * (knee + 1.0)]
            fs += [sign * rate * knee, sign * (rate * knee + beyond)]
    order = np.argsort(xs)
    return np.array(xs)[order], np.array(fs)[order]


def tangent(x: np.ndarray, f: np.ndarray, at: float = 0.0) -> float:
    """The curve's slope at ``at``: the mean of its two sides at a breakpoint (a damper with
    different rebound and compression rates at rest), the segment's slope elsewhere."""
    slopes = np.diff(f) / np.diff(x)
    right = int(np.clip(np.searchsorted(x, at, side="right") - 1, 0, slopes.size - 1))
    left = int(np.clip(np.searchsorted(x, at, side="left") - 1, 0, slopes.size - 1))
    return float(0.5 * (slopes[left] + slopes[right]))


def correction(x: np.ndarray, f: np.ndarray, slope: float) -> tuple[np.ndarray, np.ndarray]:
    """The breakpoints of ``F(x) - slope x``: what the simulation adds to the linear model."""
    return x.copy(), f - slope * x


def idle_interval(x: np.ndarray, c: np.ndarray) -> tuple[float, float]:
    """The widest interval around 0 on which a correction curve ``c`` is zero (the element
    idle; ``-inf``/``inf`` where an end segment stays zero): the engagement scan runs the
    linear kernel while the argument stays inside. ``(0, 0)`` when the curve acts at once."""
    zero = np.abs(c) <= 1e-12 * max(1.0, float(np.max(np.abs(c))))
    flat = zero[:-1] & zero[1:]  # segment k, [x_k, x_k+1], is zero (the ends extrapolated)
    last = flat.size - 1
    k = int(np.clip(np.searchsorted(x, 0.0, side="right") - 1, 0, last))
    if not flat[k] and k > 0 and x[k] == 0.0 and flat[k - 1]:
        k -= 1  # 0 is the right end of a zero segment
    if not flat[k]:
        return 0.0, 0.0
    lo, hi = k, k
    while lo > 0 and flat[lo - 1]:
        lo -= 1
    while hi < last and flat[hi + 1]:
        hi += 1
    return (-np.inf if lo == 0 else float(x[lo]), np.inf if hi == last else float(x[hi + 1]))


def read_curve_csv(path: str | Path, columns: tuple[str, str]) -> list[list[float]]:
    """The ``[x, F]`` pairs of a CSV file with a header naming ``columns``.

    Raises
    ------
    ValueError
        unreadable file, missing column or a value that is not a number.
    """
    p = Path(path)
    try:
        with p.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ValueError(f"cannot read {p} ({exc})") from None
    if not rows or any(c not in rows[0] for c in columns):
        raise ValueError(f"{p} needs columns {', '.join(columns)}")
    out = []
    for n, row in enumerate(rows, start=2):
        try:
            out.append([float(row[columns[0]]), float(row[columns[1]])])
        except (TypeError, ValueError):
            raise ValueError(f"{p} row {n}: not a number") from None
    return out
