"""Shared by the kinds on a corner's suspension mount: the corner's parameters, updated."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..params.schema import SuspensionParams
    from ..params.vehicle import Corner


def suspension(place: tuple[Corner, ...]) -> SuspensionParams:
    """The suspension of a one-corner place."""
    (corner,) = place
    return corner.suspension


def added(place: tuple[Corner, ...], key: str, gain: float) -> tuple[Corner, ...]:
    """The place with ``gain`` added to its suspension's ``key`` (a rate)."""
    (corner,) = place
    sp = corner.suspension
    return (dataclasses.replace(corner, suspension=sp.model_copy(
        update={key: getattr(sp, key) + gain})),)
