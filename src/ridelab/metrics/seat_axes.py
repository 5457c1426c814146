"""ISO 2631-1 evaluation of a seat's three translational axes and their vector sum.

The seat-surface weightings and multiplying factors of ISO 2631-1:1997:

- comfort (clause 8.2.2, Table 1's translational seat-surface rows): x and y weighted by Wd,
  z by Wk, all with k = 1;
- health (clause 7.2.3): x and y by Wd with k = 1.4, z by Wk with k = 1.

The vibration total value is a_v = sqrt(kx² awx² + ky² awy² + kz² awz²) (eq. 9,
:func:`ridelab.metrics.comfort.vector_sum`); the comfort reactions of Annex C.2.3 apply to a_v.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from numpy.typing import ArrayLike

from ..errors import InputError
from .comfort import ComfortResult, Start, comfort_label, evaluate_comfort, vector_sum

__all__ = ["SEAT_AXES", "SeatAxesResult", "evaluate_seat_axes"]

Purpose = Literal["comfort", "health"]

SEAT_AXES: dict[str, dict[str, tuple[str, float]]] = {
    "comfort": {"x": ("Wd", 1.0), "y": ("Wd", 1.0), "z": ("Wk", 1.0)},
    "health": {"x": ("Wd", 1.4), "y": ("Wd", 1.4), "z": ("Wk", 1.0)},
}
"""Purpose -> axis -> (weighting, multiplying factor k) on the seat surface (ISO 2631-1 8.2.2
and 7.2.3)."""


@dataclass(frozen=True)
class SeatAxesResult:
    """Per-axis ISO 2631-1 evaluations and the vibration total value."""

    purpose: str
    axes: dict[str, ComfortResult]
    k: dict[str, float]
    vector_sum: float  # a_v [m/s²]
    comfort: str  # Annex C.2.3 reaction(s) for a_v

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dictionary (``conventions.md``, ``comfort --axes``)."""
        return {"purpose": self.purpose, "vector_sum": self.vector_sum,
                "comfort": self.comfort, "k_factors": dict(self.k),
                "axes": {axis: r.to_dict() for axis, r in self.axes.items()}}


def evaluate_seat_axes(x: ArrayLike, y: ArrayLike, z: ArrayLike, fs: float, *,
                       purpose: Purpose = "comfort", start: Start = "unknown"
                       ) -> SeatAxesResult:
    """Evaluate seat-surface accelerations on three axes and their vector sum.

    Parameters
    ----------
    x, y, z : array_like
        unweighted accelerations along x (forward), y (left) and z (up) [m/s²], one sample
        rate.
    fs : float
        sampling rate [Hz].
    purpose : {"comfort", "health"}
        which weightings and k factors of ISO 2631-1 apply (see the module docstring).
    start : {"unknown", "rest"}
        as in `ridelab.metrics.comfort.evaluate_comfort`: a measured record (leave out each
        weighting's settling time) or a record that starts at rest (every sample).

    Returns
    -------
    SeatAxesResult
    """
    if purpose not in SEAT_AXES:
        raise InputError(f"purpose {purpose!r} must be one of: {', '.join(SEAT_AXES)}",
                         where="purpose")
    table = SEAT_AXES[purpose]
    results = {axis: evaluate_comfort(a, fs, weighting=table[axis][0], start=start)
               for axis, a in (("x", x), ("y", y), ("z", z))}
    k = {axis: table[axis][1] for axis in table}
    total = vector_sum(results["x"].weighted_rms, results["y"].weighted_rms,
                       results["z"].weighted_rms, kx=k["x"], ky=k["y"], kz=k["z"])
    return SeatAxesResult(purpose, results, k, total, comfort_label(total))
