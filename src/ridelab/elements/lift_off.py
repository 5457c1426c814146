"""Tyre lift-off: the unilateral contact of a corner's tyre.

Key ``[tire] lift_off`` (default true). The linear tyre pulls the wheel down when its load
falls below zero; the simulation cancels that pull through ``nl.tire.<c>.force`` (up on the
wheel) while the total load ``tire.<c>.load`` + static load is negative. Its arrays are the
kernel's ``TYRES`` group (`ridelab.simulation.packing`), not a curve: the correction is a
function of the load *and* the static load. The engagement scan runs the linear kernel while
the dynamic load stays above minus the static load. Linear analyses take the tyre as never
lifting off.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..params.vehicle import Corner

__all__ = ["ARGUMENT", "KEYS", "MOUNT", "on"]

#: the catalogue kind of its input's element
MOUNT = "lift_off"
#: what it reads (``reads`` of the element): the tyre's dynamic load
ARGUMENT = "load"
#: its file keys ([tire])
KEYS = ("lift_off",)


def on(corner: Corner) -> bool:
    """Whether the corner's tyre may lift off (``[tire] lift_off``).

    Parameters
    ----------
    corner : Corner
    """
    return bool(corner.tire.lift_off)
