"""The typed catalogue of a model: every signal and element, with what it is and where it acts.

Signal names (`docs/nomenclature.md`) are a contract for users; inside ridelab nothing parses
them. The model builder (`ridelab.models.parts.ModelBuilder`) emits a `Signal` for each input
and output it makes (its quantity such as ``tire.load``, its corner or seat, its unit) and an
`ElementInfo` for each element (tyre, spring, damper, actuator, anti-roll bar, the nonlinear
corrections), and `LinearModel.catalogue` carries them; metrics, reports, sweeps and the engine
ask it (``model.signals(quantity="tire.load", corner="fl")``).

The signals a simulation derives from the model's outputs are stated once, in `DERIVED`: a new
derived signal is one `Derivation` there (and its line in `docs/nomenclature.md`).

A model made by hand (a `LinearModel` of given matrices and names) gets its catalogue from its
names by `describe`, the one place that reads a name's layout: ``<part>[.<location>].<quantity>``
with the body's corner points ``body.<z|v|a>.<corner>`` and the passengers' masses
``pass.<seat>.<mass>.z``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

__all__ = [
    "DERIVED",
    "EXOGENOUS_PARTS",
    "Catalogue",
    "Derivation",
    "ElementInfo",
    "Signal",
    "SignalKind",
    "describe",
    "signal_name",
]

SignalKind = Literal["output", "input", "derived"]

#: the parts of the exogenous inputs, given as histories (first-order hold in the simulation):
#: road heights and velocities, the manoeuvre's inertial loads, sensor noise
#: (`ridelab.simulation.sensors`); the other inputs (actuators, the elements' corrections)
#: are held over a step
EXOGENOUS_PARTS = ("road", "load", "sensor")

#: parts whose location is a seat (a passenger's name), not a corner
_SEAT_PARTS = ("seat", "head", "floor", "pass")
#: the quantities whose names put the location last: the body's corner points
#: (``body.a.fl``) and the axles' jacking forces (``load.jack.front``)
_BODY_POINT = ("body.z", "body.v", "body.a", "load.jack")


@dataclass(frozen=True)
class Signal:
    """One signal of a model.

    Attributes
    ----------
    name : str
        its name (`docs/nomenclature.md`): ``tire.fl.load``.
    quantity : str
        what it measures, without the location: ``tire.load``, ``body.a``, ``seat.a``,
        ``road.z``, ``act.force``, ``nl.tire.force``.
    unit : str
        ``N``, ``m/s^2``, ...
    kind : {"output", "input", "derived"}
        a model output (linear in states and inputs), a model input, or a signal a simulation
        derives from outputs (`DERIVED`).
    corner : str
        the corner (``fl``, ``f``, ``l`` ...; an axle ``front`` for the road plane's axle
        signals); ``""`` at the body's CG, for a one-corner model or a seat signal.
    seat : str
        the passenger's seat (``fl``, ``driver``), ``""`` otherwise.
    member : str
        the part of a seated body (``m0`` ... ``m3``), ``""`` otherwise.
    sources : tuple of str
        a derived signal's sources (output names, in the order its rule takes them).
    rule : str
        a derived signal's rule: ``product`` (of the sources), ``integral`` (running, over
        time), ``plus_static`` (the source plus the static value `static`).
    static : str
        the key of `LinearModel.static` a ``plus_static`` signal adds.
    """

    name: str
    quantity: str
    unit: str = ""
    kind: SignalKind = "output"
    corner: str = ""
    seat: str = ""
    member: str = ""
    sources: tuple[str, ...] = ()
    rule: str = ""
    static: str = ""

    @property
    def part(self) -> str:
        """The part of the vehicle: ``tire``, ``body``, ``act``, ``nl.tire`` ..."""
        return self.quantity.rpartition(".")[0] or self.quantity


@dataclass(frozen=True)
class ElementInfo:
    """One element of a model, as the simulation packs it and reports describe it.

    Attributes
    ----------
    name : str
        the element's name in the network: ``susp.fl``, ``tire.fl``, ``act.fl``, ``arb.front``.
    kind : str
        ``tyre``, ``spring``, ``damper``, ``force_actuator``, ``velocity_actuator``,
        ``semi_active_damper``, ``anti_roll_bar``, ``seat`` (a seat's spring and damper),
        ``body_link`` (between a seated body's masses); the nonlinear corrections the
        simulation applies through an input (the mounts of `ridelab.elements`): ``lift_off``
        (a tyre's unilateral contact), ``suspension_curve`` (bump stops, spring and damper
        characteristics) and ``anti_roll_bar_curve`` (an anti-roll bar's characteristic).
    corner : str
        the corner it belongs to (``""``: one-corner model, or none).
    seat : str
        the seat it belongs to (``""``: none).
    axle : str
        the axle it belongs to (``front``, ``rear``; ``""``: none or a one-axle model).
    between : tuple of str
        the network points it acts between (force up on the first).
    values : mapping of str to float
        its linear parameters: ``stiffness`` [N/m], ``damping`` [N s/m], ``roll_stiffness``
        [N m/rad].
    input : str
        the model input it acts through (``act.fl.force``, ``nl.tire.fl.force``), ``""`` for a
        passive linear element.
    reads : mapping of str to str
        what its characteristic is a function of: argument -> output name (``{"load":
        "tire.fl.load"}``, ``{"travel": "susp.fl.travel", "rate": "susp.fl.rate"}``).
    """

    name: str
    kind: str
    corner: str = ""
    seat: str = ""
    axle: str = ""
    between: tuple[str, ...] = ()
    values: Mapping[str, float] = field(default_factory=dict)
    input: str = ""
    reads: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Derivation:
    """How a simulation derives one quantity from others at the same location.

    Attributes
    ----------
    quantity : str
        the derived quantity: ``act.power``.
    unit : str
        its unit.
    sources : tuple of str
        the quantities it is made from, at the same corner (or seat).
    rule : str
        ``product``, ``integral`` or ``plus_static`` (see `Signal.rule`).
    static : str
        the static quantity a ``plus_static`` rule adds (``tire.static_load``).
    """

    quantity: str
    unit: str
    sources: tuple[str, ...]
    rule: str
    static: str = ""


#: the signals a simulation derives, in the order they are derived (a derivation may use an
#: earlier one)
DERIVED: tuple[Derivation, ...] = (
    Derivation("act.power", "W", ("act.force", "act.velocity"), "product"),
    Derivation("act.energy", "J", ("act.power",), "integral"),
    Derivation("tire.total_load", "N", ("tire.load",), "plus_static", "tire.static_load"),
    Derivation("susp.power", "W", ("susp.force", "susp.rate"), "product"),
)


def signal_name(quantity: str, *, corner: str = "", seat: str = "", member: str = "") -> str:
    """The name of a quantity at a location (the inverse of `describe`).

    Parameters
    ----------
    quantity : str
        ``tire.load``, ``body.a``, ``seat.a``, ``pass.z`` ...
    corner, seat, member : str
        the location (empty: none).

    Examples
    --------
    >>> signal_name("tire.load", corner="fl"), signal_name("body.a", corner="fl")
    ('tire.fl.load', 'body.a.fl')
    """
    part, _, what = quantity.rpartition(".")
    where = seat or corner
    if not where:
        return quantity
    if quantity in _BODY_POINT:
        return f"{quantity}.{where}"
    if member:
        return f"{part}.{where}.{member}.{what}"
    return f"{part}.{where}.{what}"


def describe(name: str, unit: str = "", kind: SignalKind = "output") -> Signal:
    """The `Signal` a name stands for, read from the name's layout (for models made by hand;
    the model builder states its signals).

    Parameters
    ----------
    name : str
        a signal name of `docs/nomenclature.md`.
    unit : str
        its unit.
    kind : {"output", "input", "derived"}
    """
    parts = name.split(".")
    if parts[0] == "sensor" and len(parts) >= 3:  # sensor.<measured signal>.<noise|bias>
        inner = describe(".".join(parts[1:-1]), unit, kind)
        return Signal(name, f"sensor.{parts[-1]}", unit, kind, inner.corner, inner.seat)
    if parts[0] == "nl" and len(parts) >= 3:
        inner = describe(".".join(parts[1:]), unit, kind)
        return Signal(name, f"nl.{inner.quantity}", unit, kind, inner.corner)
    if len(parts) == 3 and f"{parts[0]}.{parts[1]}" in _BODY_POINT:
        return Signal(name, f"{parts[0]}.{parts[1]}", unit, kind, corner=parts[2])
    if parts[0] == "pass" and len(parts) == 4:
        return Signal(name, f"pass.{parts[3]}", unit, kind, seat=parts[1], member=parts[2])
    if len(parts) == 3:
        quantity = f"{parts[0]}.{parts[2]}"
        if parts[0] in _SEAT_PARTS:
            return Signal(name, quantity, unit, kind, seat=parts[1])
        return Signal(name, quantity, unit, kind, corner=parts[1])
    return Signal(name, name, unit, kind)


class Catalogue:
    """The signals and elements of one model (see the module docstring).

    Parameters
    ----------
    signals : iterable of Signal
        inputs and outputs (derived signals are added by `with_derived`).
    elements : iterable of ElementInfo
    """

    def __init__(self, signals: Iterable[Signal], elements: Iterable[ElementInfo] = ()) -> None:
        self.signals: tuple[Signal, ...] = tuple(signals)
        self.elements: tuple[ElementInfo, ...] = tuple(elements)
        self._by_name: dict[tuple[str, str], Signal] = {(s.kind, s.name): s
                                                        for s in self.signals}

    def __repr__(self) -> str:
        return f"Catalogue({len(self.signals)} signals, {len(self.elements)} elements)"

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Catalogue) and self.signals == other.signals
                and self.elements == other.elements)

    __hash__ = None  # type: ignore[assignment]  # mutable-looking container: not hashable

    # -- queries -----------------------------------------------------------------------------
    def find(self, quantity: str | Sequence[str] | None = None, *,
             kind: SignalKind | None = None, corner: str | None = None,
             seat: str | None = None, part: str | None = None) -> tuple[Signal, ...]:
        """The signals matching every criterion given, in the model's order.

        Parameters
        ----------
        quantity : str or sequence of str, optional
            ``tire.load`` (or several).
        kind : {"output", "input", "derived"}, optional
        corner, seat : str, optional
            the location (``""``: none).
        part : str, optional
            the part (``body``, ``tire``, ``act``, ``nl.tire`` ...).
        """
        wanted = (quantity,) if isinstance(quantity, str) else quantity
        return tuple(s for s in self.signals
                     if (wanted is None or s.quantity in wanted)
                     and (kind is None or s.kind == kind)
                     and (corner is None or s.corner == corner)
                     and (seat is None or s.seat == seat)
                     and (part is None or s.part == part))

    def names(self, quantity: str | Sequence[str] | None = None, *,
              kind: SignalKind | None = None, corner: str | None = None,
              seat: str | None = None, part: str | None = None) -> tuple[str, ...]:
        """The names of the signals `find` returns (same criteria).

        Parameters
        ----------
        quantity : str or sequence of str, optional
        kind : {"output", "input", "derived"}, optional
        corner, seat, part : str, optional
        """
        return tuple(s.name for s in self.find(quantity, kind=kind, corner=corner, seat=seat,
                                               part=part))

    def signal(self, name: str, kind: SignalKind | None = None) -> Signal | None:
        """The signal of that name (an output before an input of the same name, then a derived
        signal), or None.

        Parameters
        ----------
        name : str
        kind : {"output", "input", "derived"}, optional
        """
        for k in ((kind,) if kind else ("output", "input", "derived")):
            found = self._by_name.get((k, name))
            if found is not None:
                return found
        return None

    def exogenous(self) -> tuple[str, ...]:
        """The exogenous inputs (`EXOGENOUS_PARTS`), in the model's order."""
        return tuple(s.name for s in self.signals
                     if s.kind == "input" and s.part in EXOGENOUS_PARTS)

    def corners(self) -> tuple[str, ...]:
        """The corners with a tyre, in the model's order (``("",)`` for a one-corner model)."""
        return tuple(dict.fromkeys(e.corner for e in self.elements if e.kind == "tyre"))

    def elements_of(self, kind: str | Sequence[str] | None = None, *,
                    corner: str | None = None) -> tuple[ElementInfo, ...]:
        """The elements of a kind (or kinds), at a corner.

        Parameters
        ----------
        kind : str or sequence of str, optional
        corner : str, optional
        """
        wanted = (kind,) if isinstance(kind, str) else kind
        return tuple(e for e in self.elements if (wanted is None or e.kind in wanted)
                     and (corner is None or e.corner == corner))

    def element_of_input(self, name: str) -> ElementInfo | None:
        """The element acting through a model input, or None.

        Parameters
        ----------
        name : str
            an input name.
        """
        return next((e for e in self.elements if e.input == name), None)

    # -- derived views -----------------------------------------------------------------------
    def restricted(self, inputs: Sequence[str] | None = None,
                   outputs: Sequence[str] | None = None) -> Catalogue:
        """The catalogue of the same model with only these inputs and outputs, in that order
        (None: all), and the elements still acting through a kept input (or through none).

        Parameters
        ----------
        inputs, outputs : sequence of str, optional
        """
        def pick(kind: SignalKind, names: Sequence[str] | None) -> list[Signal]:
            if names is None:
                return [s for s in self.signals if s.kind == kind]
            return [self._by_name.get((kind, n)) or describe(n, kind=kind) for n in names]

        kept_inputs = pick("input", inputs)
        names = {s.name for s in kept_inputs}
        elements = [e for e in self.elements if not e.input or e.input in names]
        return Catalogue([*pick("output", outputs), *kept_inputs], elements)

    def extended(self, signals: Iterable[Signal]) -> Catalogue:
        """This catalogue with more signals (outputs added to the model, say).

        Parameters
        ----------
        signals : iterable of Signal
        """
        return Catalogue([*self.signals, *signals], self.elements)

    def with_derived(self, static: Mapping[str, float] | None = None) -> Catalogue:
        """This catalogue with the signals a simulation derives (`DERIVED`), each made from
        the outputs at its location; a ``plus_static`` signal only where its static value is
        known.

        Parameters
        ----------
        static : mapping, optional
            `LinearModel.static` [each in its quantity's unit: N, m].
        """
        known = dict(self._by_name)
        extra: list[Signal] = []
        for rule in DERIVED:
            first = [s for (k, _), s in known.items()
                     if s.quantity == rule.sources[0] and k in ("output", "derived")]
            for src in first:
                loc = {"corner": src.corner, "seat": src.seat}
                sources = tuple(signal_name(q, **loc) for q in rule.sources)
                if not all(("output", n) in known or ("derived", n) in known for n in sources):
                    continue
                key = signal_name(rule.static, **loc) if rule.static else ""
                if rule.static and (static is None or key not in static):
                    continue
                name = signal_name(rule.quantity, **loc)
                if ("derived", name) in known or ("output", name) in known:
                    continue
                made = Signal(name, rule.quantity, rule.unit, "derived", src.corner, src.seat,
                              sources=sources, rule=rule.rule, static=key)
                known[("derived", name)] = made
                extra.append(made)
        return Catalogue([*self.signals, *extra], self.elements)

    @classmethod
    def of_names(cls, inputs: Sequence[str], outputs: Sequence[str],
                 units: Mapping[str, str] | None = None,
                 elements: Iterable[ElementInfo] = ()) -> Catalogue:
        """The catalogue of a model made by hand, from its names (`describe`).

        Parameters
        ----------
        inputs, outputs : sequence of str
        units : mapping, optional
            name -> unit.
        elements : iterable of ElementInfo, optional
        """
        units = units or {}
        return cls([*(describe(n, units.get(n, ""), "output") for n in outputs),
                    *(describe(n, units.get(n, ""), "input") for n in inputs)], elements)

