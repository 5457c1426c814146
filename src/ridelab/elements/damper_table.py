"""Damper characteristics: the damper's force against the suspension's extension rate.

Keys ``damper_curve`` [[m/s, N], ...], or the parametric ``damping_rebound`` /
``damping_compression`` [N s/m] with blow-off knees (`ridelab.elements.curves`); ``damping`` is
the curve's tangent at rest, which the linear model carries; the simulation adds the rest
through ``nl.susp.<c>.force``. Statistical linearisation keeps its residual (an asymmetric
damper's rectified part, `ridelab.analysis.equivalent`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, ClassVar

from . import curves
from ._suspension import added, suspension
from .kind import Curve, CurveKind

if TYPE_CHECKING:
    from ..params.vehicle import Corner

__all__ = ["KIND"]


class DamperTable(CurveKind):
    """The damper curve of a corner (module docstring)."""

    name = "damper"
    mount = "suspension_curve"
    argument = "rate"
    keys = ("damper_curve", "damping_rebound", "damping_compression", "blowoff_rebound",
            "blowoff_compression", "damping_rebound_blowoff", "damping_compression_blowoff")
    files: ClassVar[Mapping[str, tuple[str, str]]] = {"damper_curve": ("velocity", "force")}
    residual = True

    def curve(self, place: tuple[Corner, ...]) -> Curve | None:
        sp = suspension(place)
        table = sp.damper_table()
        return None if table is None else curves.correction(*table, sp.damping)

    def rate(self, place: tuple[Corner, ...]) -> float:
        return suspension(place).damping

    def with_gain(self, place: tuple[Corner, ...], gain: float) -> tuple[Corner, ...]:
        return added(place, "damping", gain)


#: the kind
KIND = DamperTable()
