"""Anti-roll bar characteristics: an axle's bar force against the travel difference.

An anti-roll bar (stabiliser) couples the two suspensions of an axle: it resists the
difference ``s = s_l - s_r`` of the left and right suspension travels (``susp.<c>.travel``,
extension > 0) with a force ``F(s)`` at each wheel, up on the wheel and down on the body at
the side that extends more, the reverse at the other side. In roll ``phi`` of the body on its
axle ``s = t phi`` (``t`` the track), so a bar of roll stiffness ``K`` [N m/rad] has the rate
``K / t^2`` [N/m] on ``s`` and adds ``K`` to the axle's roll stiffness, nothing in heave
(Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 8; Milliken & Milliken, *Race Car
Vehicle Dynamics*, 1995, ch. 16). The network assembler builds the linear bar
(``suspension.<axle>.anti_roll_bar`` [N m/rad]; `ridelab.network.Network.anti_roll_bar`).

Key ``anti_roll_bar_curve = [[s, F], ...]`` [m, N] (in ``[suspension.front]`` / ``rear``;
a CSV file with columns ``travel_difference``, ``force``): the bar's force at each wheel
against the travel difference, as measured on a rig at the drop links: free play in the
links (lash: ``F = 0`` for ``|s| <`` the play), a progressive rate (rubber bushes, a bar
that stiffens). Through [0, 0], never falling (a passive bar never supplies energy), both
signs of ``s``. ``anti_roll_bar`` is then not given: it is the curve's tangent at 0 times
``t^2``, which every linear analysis uses (zero for a bar with lash); the simulation adds
the rest, ``F(s) - (K / t^2) s``, through the axle's input ``nl.arb.<axle>.force``. The
outputs ``arb.<axle>.travel`` [m] (``s``) and ``arb.<axle>.force`` [N] (``F``, the bar's
whole force) come with a curve (``arb.travel``, ``arb.force`` on a roll half car).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from . import curves
from .kind import Builder, Curve, CurveKind

if TYPE_CHECKING:
    from ..network import Assembly
    from ..params.vehicle import Corner

__all__ = ["KEY", "KIND", "bar_table", "track"]

#: the file key of the curve ([suspension.<axle>])
KEY = "anti_roll_bar_curve"


def track(place: tuple[Corner, ...]) -> float:
    """The distance between an axle's two wheels [m].

    Parameters
    ----------
    place : tuple of Corner
        the axle's two corners.
    """
    left, right = place
    return abs(left.y - right.y)


def bar_table(points: Sequence[Sequence[float]]) -> Curve:
    """The bar's force against the travel difference [m, N] of a file's ``[s, F]`` pairs:
    through [0, 0], never falling, both signs of s, with a point at 0.

    Parameters
    ----------
    points : sequence of [s, F]
        [m, N].

    Raises
    ------
    ValueError
        the rule broken.
    """
    return curves.passive_table(points, KEY, "both signs of the travel difference (< 0 and "
                                "> 0)")


def _points(place: tuple[Corner, ...]) -> list[list[float]] | None:
    return place[0].suspension.anti_roll_bar_curve if len(place) == 2 else None


class AntiRollBar(CurveKind):
    """An axle's anti-roll bar characteristic (module docstring)."""

    name = "anti_roll_bar"
    mount = "anti_roll_bar_curve"
    argument = "travel"
    keys = (KEY,)
    files: ClassVar[Mapping[str, tuple[str, str]]] = {KEY: ("travel_difference", "force")}

    def file_rules(self, data: dict[str, Any]) -> dict[str, Any]:
        if data.get(KEY) is not None:
            if "anti_roll_bar" in data:
                raise ValueError(f"{KEY} replaces anti_roll_bar (the curve's tangent at 0 "
                                 "times the track squared is the linear roll stiffness): "
                                 "give one of them")
            bar_table(data[KEY])
        return data

    def axle_values(self, place: tuple[Corner, ...]) -> dict[str, float]:
        tables = [c.suspension.anti_roll_bar_curve for c in place]
        if all(t is None for t in tables):
            return {}
        names = " and ".join(f"suspension.{c.name or 'quarter'}.{KEY}" for c in place)
        if len(place) != 2:
            raise ValueError(f"{names}: an anti-roll bar needs an axle with two wheels "
                             "(model half-roll or full)")
        if tables[0] != tables[1] or tables[0] is None:
            raise ValueError(f"{names} differ: an anti-roll bar belongs to the axle")
        return {"anti_roll_bar": curves.tangent(*bar_table(tables[0])) * track(place) ** 2}

    def present(self, place: tuple[Corner, ...]) -> bool:
        return _points(place) is not None

    def curve(self, place: tuple[Corner, ...]) -> Curve | None:
        points = _points(place)
        return None if points is None else curves.correction(*bar_table(points),
                                                             self.rate(place))

    def rate(self, place: tuple[Corner, ...]) -> float:
        return place[0].suspension.anti_roll_bar / track(place) ** 2

    def with_gain(self, place: tuple[Corner, ...], gain: float) -> tuple[Corner, ...]:
        k = place[0].suspension.anti_roll_bar + gain * track(place) ** 2
        return tuple(dataclasses.replace(c, suspension=c.suspension.model_copy(
            update={"anti_roll_bar": k})) for c in place)

    def add_axle_mount(self, builder: Builder, axle: str, left: Corner,
                       right: Corner) -> None:
        place = (left, right)
        if not self.present(place):
            return
        s = "" if axle == "axle" else f".{axle}"
        where = "" if axle == "axle" else axle
        pl = (f"body@{left.name}", f"wheel.{left.name}.z")
        pr = (f"body@{right.name}", f"wheel.{right.name}.z")
        rate = self.rate(place)

        def travel(asm: Assembly) -> tuple[np.ndarray, np.ndarray]:
            rows = [asm.displacement(p) for p in (*pl, *pr)]
            return (rows[0][0] - rows[1][0] - rows[2][0] + rows[3][0],
                    rows[0][1] - rows[1][1] - rows[2][1] + rows[3][1])

        inp = ""
        if builder.nonlinear:  # the correction: up on the left body point, as the bar's force
            inp = builder.net.load(builder.input(f"nl.arb{s}.force", "N",
                                                 quantity="nl.arb.force", corner=where), {},
                                   points={pl[0]: 1.0, pl[1]: -1.0, pr[0]: -1.0, pr[1]: 1.0})
            builder.element(f"nl.arb{s}", self.mount, axle=left.axle, between=(*pl, *pr),
                            input=inp, reads={self.argument: f"arb{s}.travel"})

        def force(asm: Assembly) -> tuple[np.ndarray, np.ndarray]:
            cx, cw = travel(asm)
            cx, cw = rate * cx, rate * cw
            if inp:  # the correction input is minus the curve's rest
                ix, iw = asm.input_row(inp)
                cx, cw = cx - ix, cw - iw
            return cx, cw

        builder.output(f"arb{s}.travel", "m", travel, quantity="arb.travel", corner=where)
        builder.output(f"arb{s}.force", "N", force, quantity="arb.force", corner=where)


#: the kind
KIND = AntiRollBar()
