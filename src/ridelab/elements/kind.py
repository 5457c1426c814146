"""What a nonlinear element kind states, and where its correction acts.

A nonlinear element kind is a piecewise-linear *correction curve* (`ridelab.elements.curves`)
over one argument, applied by the simulation through a held force input of the model: its
*mount*. A mount is an element of the model's catalogue (`ridelab.catalogue.ElementInfo`) of a
mount kind (``suspension_curve``: the force ``nl.susp.<c>.force`` between a corner's body
point and wheel, reading ``susp.<c>.travel`` and ``susp.<c>.rate``; ``anti_roll_bar_curve``:
an axle's force pair ``nl.arb.<axle>.force``, reading ``arb.<axle>.travel``), and several
kinds may share one (a corner's stops, spring table and damper table add their forces).

A `CurveKind` states, from the vehicle's parameters at its place (one corner, or the two of
an axle): its correction curve (what the simulation adds to the linear model's tangent,
`curve`), the linear rate its equivalent-linearisation gain adds to (`rate`, `with_gain`),
whether the linearisation keeps its residual (`residual`), a travel bound for the run's
plausibility scan (`reach`) and, for a mount of its own, how the model builder makes it
(`add_axle_mount`). Its file keys are declared in `ridelab.params.schema` (pydantic), named
in `keys`. The kernel needs nothing of a new curve kind: its rows and breakpoints join the
``CURVES`` group (`ridelab.simulation.packing`), and the engagement scan reads its idle
interval off the curve (`ridelab.elements.curves.idle_interval`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

import numpy as np

from ..catalogue import ElementInfo

if TYPE_CHECKING:
    from ..network import Assembly, Network
    from ..params.vehicle import Corner

__all__ = ["Builder", "Curve", "CurveKind", "corners_of"]

#: breakpoints ``(x, F)`` of a piecewise-linear curve [argument unit, N]
Curve = tuple[np.ndarray, np.ndarray]


class Builder(Protocol):
    """What an element kind uses of the model builder (`ridelab.models.parts.ModelBuilder`)
    to make a mount of its own."""

    nonlinear: bool
    net: Network

    def output(self, name: str, unit: str,
               rows: Callable[[Assembly], tuple[np.ndarray, np.ndarray]], *,
               quantity: str | None = None, corner: str = "", seat: str = "",
               member: str = "") -> None:
        """Register an output (`ModelBuilder.output`)."""

    def input(self, name: str, unit: str, *, quantity: str | None = None,
              corner: str = "") -> str:
        """Record an input (`ModelBuilder.input`)."""

    def element(self, name: str, kind: str, *, corner: str = "", seat: str = "",
                axle: str = "", between: tuple[str, ...] = (), input: str = "",
                reads: Mapping[str, str] | None = None, **values: float) -> None:
        """Record an element (`ModelBuilder.element`)."""


class CurveKind:
    """A nonlinear element kind: a correction curve over one argument of a mount.

    Attributes
    ----------
    name : str
        the kind, as `ridelab.analysis.equivalent_rms` reports it (``details.equivalent``).
    mount : str
        the catalogue kind of the mount it acts through (``suspension_curve``).
    argument : str
        which of the mount's ``reads`` it is a curve of (``travel``, ``rate``).
    keys : tuple of str
        its file keys (declared in `ridelab.params.schema`).
    files : mapping of str to (str, str)
        its curve keys that may name a CSV file, and the file's two columns.
    residual : bool
        statistical linearisation keeps its residual as an excitation (the dampers).
    """

    name: str = ""
    mount: str = "suspension_curve"
    argument: str = "travel"
    keys: tuple[str, ...] = ()
    files: ClassVar[Mapping[str, tuple[str, str]]] = {}
    residual: bool = False

    def file_rules(self, data: dict[str, Any]) -> dict[str, Any]:
        """A ``[suspension]`` table's keys (merged from its layers) checked and completed by
        this kind's rules before validation (default: unchanged); ValueError naming a rule.

        Parameters
        ----------
        data : dict
            the table's keys and values.
        """
        return data

    def axle_values(self, place: tuple[Corner, ...]) -> dict[str, float]:
        """Suspension values an axle's corners get from this kind's keys (default none);
        ValueError naming a rule the two corners break.

        Parameters
        ----------
        place : tuple of Corner
            the corners at one axle position (one for a quarter or pitch half car).
        """
        return {}

    def present(self, place: tuple[Corner, ...]) -> bool:
        """Whether the place has this element (default: it has a curve).

        Parameters
        ----------
        place : tuple of Corner
            the corner, or the two corners of an axle (left first).
        """
        return self.curve(place) is not None

    def curve(self, place: tuple[Corner, ...]) -> Curve | None:
        """The correction curve over the linear model's tangent [argument unit, N], or None.

        Parameters
        ----------
        place : tuple of Corner
        """
        raise NotImplementedError

    def rate(self, place: tuple[Corner, ...]) -> float:
        """The linear rate its equivalent gain adds to [N per argument unit] (the scale of
        the linearisation's convergence test).

        Parameters
        ----------
        place : tuple of Corner
        """
        raise NotImplementedError

    def with_gain(self, place: tuple[Corner, ...], gain: float) -> tuple[Corner, ...]:
        """The place's corners with ``gain`` added to the linear rate (the equivalent rate).

        Parameters
        ----------
        place : tuple of Corner
        gain : float
            [N per argument unit].
        """
        raise NotImplementedError

    def reach(self, place: tuple[Corner, ...]) -> float | None:
        """A travel the argument stays within unless the run has gone through the element
        (the bump stops' travel limit) [m], or None.

        Parameters
        ----------
        place : tuple of Corner
        """
        return None

    def add_axle_mount(self, builder: Builder, axle: str, left: Corner,
                       right: Corner) -> None:
        """Make a mount of this kind's own on an axle (default: none; the corner mounts are
        the builder's).

        Parameters
        ----------
        builder : Builder
        axle : str
            ``front``, ``rear``, or ``axle`` (the roll half car).
        left, right : Corner
        """


def corners_of(element: ElementInfo, corners: Mapping[str, Corner]) -> tuple[Corner, ...]:
    """The place of a mount: its corner, or the corners of its axle (left first).

    Parameters
    ----------
    element : ElementInfo
        a mount of the model's catalogue.
    corners : mapping of str to Corner
        the vehicle's corners by name.
    """
    if element.corner in corners:
        return (corners[element.corner],)
    return tuple(sorted((c for c in corners.values() if c.axle == element.axle),
                        key=lambda c: -c.y))
