"""Damper characteristics: the damper's force against the suspension's extension rate.

Keys ``damper_curve`` [[m/s, N], ...], or the parametric ``damping_rebound`` /
``damping_compression`` [N s/m] with blow-off knees (`ridelab.elements.curves`); ``damping`` is
the curve's tangent at rest, which the linear model carries; the simulation adds the rest
through ``nl.susp.<c>.force``. Statistical linearisation keeps its residual (an asymmetric
damper's rectified part, `ridelab.analysis.equivalent`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, ClassVar

from . import curves
from ._suspension import added, suspension
from .kind import Curve, CurveKind

if TYPE_CHECKING:
    from ..params.vehicle import Corner

__all__ = ["CURVE_KEYS", "KIND", "table_of"]

#: the keys that give a damper curve (each replaces ``damping``)
CURVE_KEYS = ("damper_curve", "damping_rebound", "damping_compression")


def table_of(data: Mapping[str, Any]) -> Curve | None:
    """The damper curve a ``[suspension]`` table's keys describe (a table or the parametric
    rates) [m/s, N], or None.

    Parameters
    ----------
    data : mapping
        the table's keys and values (merged from its layers).

    Raises
    ------
    ValueError
        a table or parametric curve that is not passive.
    """
    if data.get("damper_curve") is not None:
        return curves.damper_table(data["damper_curve"])
    keys = ("damping_rebound", "damping_compression", "blowoff_rebound",
            "damping_rebound_blowoff", "blowoff_compression", "damping_compression_blowoff")
    values = {k: data.get(k) for k in keys}
    if values["damping_rebound"] is None or values["damping_compression"] is None or any(
            v is not None and (isinstance(v, bool) or not isinstance(v, int | float)
                               or not math.isfinite(v) or v < 0.0) for v in values.values()):
        return None  # the fields' own validation names a missing or a bad value
    for side in ("rebound", "compression"):
        knee, after = values[f"blowoff_{side}"], values[f"damping_{side}_blowoff"]
        if (knee is None) != (after is None) or knee == 0.0:
            return None  # the schema's after-validator names the rule
    x, f = curves.parametric_damper(
        float(values["damping_rebound"]), float(values["damping_compression"]),
        rebound_knee=values["blowoff_rebound"], rebound_after=values["damping_rebound_blowoff"],
        compression_knee=values["blowoff_compression"],
        compression_after=values["damping_compression_blowoff"])
    curves.check_passive(x, f, "damping_rebound")
    return x, f


class DamperTable(CurveKind):
    """The damper curve of a corner (module docstring)."""

    name = "damper"
    mount = "suspension_curve"
    argument = "rate"
    keys = ("damper_curve", "damping_rebound", "damping_compression", "blowoff_rebound",
            "blowoff_compression", "damping_rebound_blowoff", "damping_compression_blowoff")
    files: ClassVar[Mapping[str, tuple[str, str]]] = {"damper_curve": ("velocity", "force")}
    residual = True

    def file_rules(self, data: dict[str, Any]) -> dict[str, Any]:
        """``damping`` of a curve damper is the curve's tangent at rest (not given)."""
        given = [k for k in CURVE_KEYS if k in data]
        if not given:
            return data
        if "damping" in data:
            raise ValueError(f"{given[0]} replaces damping (the curve's tangent at rest is "
                             "the linear rate): give one of them")
        table = table_of(data)
        # without a curve (a bad or missing companion key) the other rules name the fault
        return {**data, "damping": 0.0 if table is None else max(0.0, curves.tangent(*table))}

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
