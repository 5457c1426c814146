"""Bump stops: a correction curve over the suspension travel beyond ``travel_limit``.

Keys ``travel_limit`` [m each way], ``bump_stop_stiffness`` [N/m, default 10 x the spring
rate] or ``bump_stop_curve`` [[m, N], ...] (the stops' force against their deflection from
contact). The linear model has no stops (the curve is zero within the travel limit); the
simulation adds the curve beyond it each way, through the corner's ``nl.susp.<c>.force``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from ._suspension import added, suspension
from .kind import Curve, CurveKind

if TYPE_CHECKING:
    from ..params.schema import SuspensionParams
    from ..params.vehicle import Corner

__all__ = ["KIND", "stop_curve"]


def stop_curve(sp: SuspensionParams) -> Curve:
    """The bump stops' correction curve over the travel [m, N]: zero within the travel limit,
    the stop's curve (or its linear rate) beyond it each way.

    Parameters
    ----------
    sp : SuspensionParams
        a suspension with a ``travel_limit``.
    """
    if sp.travel_limit is None:
        raise ValueError("bump stops need a travel_limit")
    limit = float(sp.travel_limit)
    table = sp.stop_table()
    if table is None:
        k = sp.bump_stop_stiffness or 10.0 * sp.stiffness
        d, f = np.array([0.0, 1.0]), np.array([0.0, k])
    else:
        d, f = table
    return (np.concatenate([-(limit + d[::-1]), limit + d]),
            np.concatenate([-f[::-1], f]))


class BumpStop(CurveKind):
    """The bump stops of a corner (module docstring)."""

    name = "stop"
    mount = "suspension_curve"
    argument = "travel"
    keys = ("travel_limit", "bump_stop_stiffness", "bump_stop_curve")
    files: ClassVar[Mapping[str, tuple[str, str]]] = {"bump_stop_curve": ("deflection", "force")}

    def present(self, place: tuple[Corner, ...]) -> bool:
        return suspension(place).travel_limit is not None

    def curve(self, place: tuple[Corner, ...]) -> Curve | None:
        sp = suspension(place)
        return None if sp.travel_limit is None else stop_curve(sp)

    def rate(self, place: tuple[Corner, ...]) -> float:
        return suspension(place).stiffness

    def with_gain(self, place: tuple[Corner, ...], gain: float) -> tuple[Corner, ...]:
        return added(place, "stiffness", gain)

    def reach(self, place: tuple[Corner, ...]) -> float | None:
        limit = suspension(place).travel_limit
        return None if limit is None else float(limit)


#: the kind
KIND = BumpStop()
