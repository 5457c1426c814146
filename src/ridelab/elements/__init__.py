"""Nonlinear element kinds, one module each, and their registry.

Each kind is a correction curve over one argument of a *mount*, the held force input it acts
through (`ridelab.elements.kind`): `bump_stop`, `spring_table` and `damper_table` on a
corner's suspension (``nl.susp.<c>.force``), `anti_roll_bar` on an axle's bar
(``nl.arb.<axle>.force``); `lift_off` is the tyres' unilateral contact (``nl.tire.<c>.force``,
the kernel's ``TYRES`` group). The model builder, the kernel's packing
(`ridelab.simulation.packing`) and statistical linearisation (`ridelab.analysis.equivalent`)
iterate over `CURVE_KINDS`; a new kind is a module here and one entry in `_KIND_MODULES`.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING

from ..catalogue import Catalogue, ElementInfo
from . import anti_roll_bar, bump_stop, damper_table, lift_off, spring_table
from .kind import Curve, CurveKind, corners_of

if TYPE_CHECKING:
    from ..params.vehicle import Corner

__all__ = ["CURVE_KINDS", "MOUNTS", "Curve", "CurveKind", "corners_of", "kinds_of",
           "placed_curves"]

#: the kinds' modules, in the order their curves are packed (a corner's stops, spring and
#: damper add their forces in this order)
_KIND_MODULES = (bump_stop, spring_table, damper_table, anti_roll_bar)
#: every curve kind
CURVE_KINDS: tuple[CurveKind, ...] = tuple(m.KIND for m in _KIND_MODULES)
#: the catalogue kinds of the elements through which the simulation applies a correction
MOUNTS: tuple[str, ...] = (lift_off.MOUNT, *dict.fromkeys(k.mount for k in CURVE_KINDS))


def kinds_of(mount: str) -> tuple[CurveKind, ...]:
    """The curve kinds acting through a mount kind, in packing order.

    Parameters
    ----------
    mount : str
        a catalogue element kind (``suspension_curve``).
    """
    return tuple(k for k in CURVE_KINDS if k.mount == mount)


def placed_curves(catalogue: Catalogue, corners: Mapping[str, Corner], *,
                  inputs: tuple[str, ...] | None = None
                  ) -> Iterator[tuple[ElementInfo, CurveKind, tuple[Corner, ...], Curve]]:
    """Every curve of a model: its mount, kind, place and correction curve, mount by mount
    (in the order of ``inputs``, default the catalogue's elements), kind by kind.

    Parameters
    ----------
    catalogue : Catalogue
        the model's (its mounts).
    corners : mapping of str to Corner
        the vehicle's corners by name.
    inputs : tuple of str, optional
        the mounts' inputs in the order wanted (the kernel's held inputs).
    """
    if inputs is None:
        mounts = [e for e in catalogue.elements if e.input]
    else:
        found = (catalogue.element_of_input(u) for u in inputs)
        mounts = [e for e in found if e is not None]
    for element in mounts:
        kinds = kinds_of(element.kind)
        if not kinds:
            continue
        place = corners_of(element, corners)
        for kind in kinds:
            curve = kind.curve(place)
            if curve is not None:
                yield element, kind, place, curve
