"""Spring tables: the spring's (with its helper springs) force against the travel.

Key ``spring_curve`` [[m, N], ...] (the force's change from the static preload against the
travel from the static position, extension > 0); ``stiffness`` is its tangent there, which
the linear model carries; the simulation adds the rest through ``nl.susp.<c>.force``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, ClassVar

from . import curves
from ._suspension import added, suspension
from .kind import Curve, CurveKind

if TYPE_CHECKING:
    from ..params.vehicle import Corner

__all__ = ["KIND"]


class SpringTable(CurveKind):
    """The spring table of a corner (module docstring)."""

    name = "spring"
    mount = "suspension_curve"
    argument = "travel"
    keys = ("spring_curve",)
    files: ClassVar[Mapping[str, tuple[str, str]]] = {"spring_curve": ("travel", "force")}

    def file_rules(self, data: dict[str, Any]) -> dict[str, Any]:
        """``stiffness`` of a spring curve is its tangent at the static position (not
        given)."""
        if data.get("spring_curve") is not None:
            if "stiffness" in data:
                raise ValueError("spring_curve replaces stiffness (the curve's tangent at the "
                                 "static position is the linear rate): give one of them")
            data = {**data, "stiffness": curves.tangent(*curves.spring_table(
                data["spring_curve"]))}
        return data

    def present(self, place: tuple[Corner, ...]) -> bool:
        return suspension(place).spring_curve is not None

    def curve(self, place: tuple[Corner, ...]) -> Curve | None:
        sp = suspension(place)
        table = sp.spring_table()
        return None if table is None else curves.correction(*table, sp.stiffness)

    def rate(self, place: tuple[Corner, ...]) -> float:
        return suspension(place).stiffness

    def with_gain(self, place: tuple[Corner, ...], gain: float) -> tuple[Corner, ...]:
        return added(place, "stiffness", gain)


#: the kind
KIND = SpringTable()
