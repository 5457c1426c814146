"""The studio's design: the values a user can set, checked, and the vehicle and controller
spec they make.

A `Design` starts from a vehicle and holds the studio's fields (`Field`): spring, damper,
anti-roll bar and tyre rate per axle, each passenger's seat and body mass, the speed, the road
class and waviness, the controller family and its main gains. `Design.set` checks a typed
value with ridelab's own rules (`Vehicle.modified` validates it like a file) and returns the
message to show next to the field; `Design.vehicle` and `Design.controller` give what the
answers are computed from. Nothing here reads or writes files: `vehicle_toml` and
`controller_toml` return text for the user to save.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from ..errors import InputError, RidelabError
from ..units import parse_quantity
from ..vehicle import Vehicle

__all__ = ["CONTROLLERS", "ROAD_CLASSES", "Design", "Field", "controller_toml", "vehicle_toml"]

ROAD_CLASSES = ("A", "B", "C", "D", "E", "F", "G", "H")
#: controller families the studio offers, and the gains it shows for each
CONTROLLERS = ("passive", "skyhook", "lqr", "hinf")
#: the studio designs H-infinity by bisection: about 5 s on the sedan (the default "auto"
#: synthesis took minutes there)
HINF_METHOD = "bisection"


@dataclass(frozen=True)
class Field:
    """One value the user can set.

    Attributes
    ----------
    name : str
        the field's id in the studio (``front.damping``, ``passenger.0.body_mass``, ``speed``).
    label : str
        what the page shows, with its unit.
    default : float, str or bool
        the starting value (from the vehicle file where it has one).
    low, high : float
        the slider's range (typed values may lie outside it, within ridelab's rules).
    key : str
        the vehicle-file key it sets ("" for road, speed and controller fields).
    kind : str
        ``number``, ``choice`` or ``flag``.
    choices : tuple of str
        for ``choice`` fields.
    group : str
        where the page shows it: ``suspension``, ``passengers``, ``road`` or ``controller``.
    """

    name: str
    label: str
    default: float | str | bool
    low: float = 0.0
    high: float = 1.0
    key: str = ""
    kind: str = "number"
    choices: tuple[str, ...] = ()
    group: str = "suspension"


def _axles(car: Vehicle) -> list[tuple[str, str]]:
    """(axle name shown, file table suffix) for the per-axle fields."""
    if car.model in ("full", "half-pitch"):
        return [("front", ".front"), ("rear", ".rear")]
    return [("", "")]


def _corner_of(car: Vehicle, axle: str):
    return next(c for c in car.params.corners if not axle or c.axle == axle)


def _span(value: float, low: float = 0.25, high: float = 3.0) -> tuple[float, float]:
    """A slider range around a value."""
    return (low * value, high * value) if value > 0 else (0.0, 1.0)


def _fields(car: Vehicle) -> list[Field]:
    out: list[Field] = []
    for axle, suffix in _axles(car):
        c = _corner_of(car, axle)
        where = f"{axle} " if axle else ""
        prefix = f"{axle}." if axle else ""
        s = c.suspension
        out.append(Field(f"{prefix}stiffness", f"{where}spring [N/m]", s.stiffness,
                         *_span(s.stiffness), key=f"suspension{suffix}.stiffness"))
        out.append(Field(f"{prefix}damping", f"{where}damper [N s/m]", s.damping,
                         *_span(s.damping, 0.1, 4.0), key=f"suspension{suffix}.damping"))
        if car.model == "full":
            bar = s.anti_roll_bar
            out.append(Field(f"{prefix}anti_roll_bar", f"{where}anti-roll bar [N m/rad]", bar,
                             0.0, max(4 * bar, 40000.0), key=f"suspension{suffix}.anti_roll_bar"))
        out.append(Field(f"{prefix}tire_stiffness", f"{where}tyre [N/m]", c.tire.stiffness,
                         *_span(c.tire.stiffness, 0.5, 2.0), key=f"tire{suffix}.stiffness"))
    for i, p in enumerate(car.params.raw.get("passenger", [])):
        seat = p.get("seat", str(i))
        out.append(Field(f"passenger.{i}.seated", f"seat {seat} occupied", True, kind="flag",
                         group="passengers"))
        out.append(Field(f"passenger.{i}.body_mass", f"seat {seat} body mass [kg]",
                         float(p.get("body_mass", 75.0)), 30.0, 200.0, group="passengers"))
    out += [
        Field("speed", "speed [m/s] (or 72kmh)", 20.0, 2.0, 50.0, group="road"),
        Field("road_class", "ISO 8608 road class", "C", kind="choice", choices=ROAD_CLASSES,
              group="road"),
        Field("waviness", "waviness [-]", 2.0, 1.5, 3.0, group="road"),
        Field("controller", "controller", "passive", kind="choice", choices=CONTROLLERS,
              group="controller"),
        Field("lqr.travel", "LQR travel weight [1/m^2]", 1e3, 1e1, 1e5, group="controller"),
        Field("lqr.tire", "LQR tyre-deflection weight [1/m^2]", 1e4, 1e2, 1e6,
              group="controller"),
        Field("lqr.force", "LQR force weight [1/N^2]", 1e-8, 1e-10, 1e-6, group="controller"),
        Field("lqr.feedback", "LQR feedback", "lqg", kind="choice", choices=("lqg", "state"),
              group="controller"),
        Field("skyhook.c_sky", "skyhook gain c_sky [N s/m]", 2500.0, 0.0, 10000.0,
              group="controller"),
        Field("hinf.beta", "H-infinity beta [-] (comfort 0.01 to handling 0.99)", 0.5, 0.01,
              0.99, group="controller"),
    ]
    return out


def _number(text: Any, field: Field) -> float:
    if field.name == "speed":
        value = parse_quantity(text, "speed", name=field.label)
    else:
        try:
            value = float(text)
        except (TypeError, ValueError):
            raise InputError(f"{text!r} is not a number", where=field.label) from None
    if not math.isfinite(value):
        raise InputError(f"{text!r} must be finite", where=field.label)
    return value


def _rule(field: Field, value: float) -> None:
    """Rules of the fields that are not vehicle-file keys (those the file's rules check)."""
    if field.name == "speed" and not value > 0:
        raise InputError(f"{value:g} must be > 0 [m/s]", where=field.label)
    if field.name == "waviness" and not 1.0 <= value <= 4.0:
        raise InputError(f"{value:g} must lie between 1 and 4 (ISO 8608: 2)", where=field.label)
    if field.name == "hinf.beta" and not 0.0 < value < 1.0:
        raise InputError(f"{value:g} must lie strictly between 0 and 1", where=field.label)
    if field.name.startswith(("lqr.", "skyhook.")) and not value >= 0:
        raise InputError(f"{value:g} must be >= 0", where=field.label)
    if field.name == "lqr.force" and not value > 0:
        raise InputError(f"{value:g} must be > 0", where=field.label)


class Design:
    """A vehicle and the studio's settings on it.

    Parameters
    ----------
    car : Vehicle
        the starting vehicle (its file values are the fields' defaults).

    Examples
    --------
    >>> import ridelab
    >>> d = Design(ridelab.preset("sedan"))
    >>> "greater than or equal to 0" in d.set("front.damping", "-5")
    True
    >>> d.set("front.damping", "2000")
    ''
    >>> d.vehicle().params.corners[0].suspension.damping
    2000.0
    """

    def __init__(self, car: Vehicle) -> None:
        self.base = car
        self.fields = {f.name: f for f in _fields(car)}
        self.values: dict[str, float | str | bool] = {n: f.default for n, f in
                                                      self.fields.items()}
        self._checked: Vehicle | None = None

    # -- setting values ----------------------------------------------------------------------
    def set(self, name: str, value: Any) -> str:
        """Set a field from a typed or chosen value; returns "" or the message to show.

        A refused value leaves the design as it was.

        Parameters
        ----------
        name : str
            the field (a key of `fields`, e.g. ``"front.damping"``, ``"speed"``).
        value : str, float or bool
            the value as typed (``"1800"``; ``"72kmh"`` for the speed), chosen or ticked; a
            number is in the unit its `Field.label` shows [that unit].
        """
        field = self.fields[name]
        try:
            if field.kind == "flag":
                new: float | str | bool = bool(value)
            elif field.kind == "choice":
                if str(value) not in field.choices:
                    raise InputError(f"{value!r} must be one of {', '.join(field.choices)}",
                                     where=field.label)
                new = str(value)
            else:
                new = _number(value, field)
                _rule(field, new)
            trial = {**self.values, name: new}
            car = self._check_vehicle(trial, field) if field.key or \
                name.startswith("passenger.") else None
        except InputError as exc:
            return str(exc)
        self.values[name] = new
        self.__dict__.pop("_cached", None)
        if car is not None:  # a vehicle field: the vehicle just checked is the new one
            self._checked = car
        return ""

    def _check_vehicle(self, values: Mapping[str, Any], field: Field) -> Vehicle:
        try:
            return self._build(values)
        except InputError as exc:
            message = str(exc).split(" (modified): ", 1)[-1]
            raise InputError(f"{values[field.name]!r} breaks the vehicle file's rules: "
                             f"{message}", where=field.label) from None

    # -- what the settings make --------------------------------------------------------------
    def changes(self, values: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """The vehicle-file changes of the settings (dotted keys, as `Vehicle.modified`).

        Parameters
        ----------
        values : mapping, optional
            field values to use instead of the design's own (`values`).
        """
        values = self.values if values is None else values
        out: dict[str, Any] = {f.key: float(values[n]) for n, f in self.fields.items()
                               if f.key and values[n] != f.default}
        passengers = self.base.params.raw.get("passenger", [])
        if passengers:
            kept = []
            for i, p in enumerate(passengers):
                if not values[f"passenger.{i}.seated"]:
                    continue
                q = copy.deepcopy(dict(p))
                q["body_mass"] = float(values[f"passenger.{i}.body_mass"])
                kept.append(q)
            if kept != [dict(p) for p in passengers]:
                out["passenger"] = kept
        return out

    def _build(self, values: Mapping[str, Any]) -> Vehicle:
        changes = self.changes(values)
        return self.base.modified(changes) if changes else self.base

    @cached_property
    def _cached(self) -> Vehicle:
        car = self._checked or self._build(self.values)  # the vehicle `set` just checked
        if self.values["controller"] == "skyhook":
            from ..demo import semi_active_variant

            car = semi_active_variant(car)
        return car

    def vehicle(self) -> Vehicle:
        """The vehicle of the settings (for ``skyhook``, with semi-active dampers between 0.25
        and 3 times the set damping, as ``ridelab demo``)."""
        return self._cached

    @property
    def road(self) -> str:
        """The random road's spec."""
        w = float(self.values["waviness"])
        return f"iso8608:{self.values['road_class']}" + ("" if w == 2.0 else f",waviness={w:g}")

    @property
    def speed(self) -> float:
        """[m/s]."""
        return float(self.values["speed"])

    def controller(self) -> str:
        """The controller spec of the settings (`docs/controllers.md`)."""
        v = self.values
        family = str(v["controller"])
        if family == "skyhook":
            return f"skyhook:c_sky={float(v['skyhook.c_sky']):g}"
        if family == "hinf":
            return f"hinf:beta={float(v['hinf.beta']):g},method={HINF_METHOD}"
        if family == "lqr":
            model = self.vehicle().linear_model()
            pairs = [f"feedback={v['lqr.feedback']}", f"force={float(v['lqr.force']):g}"]
            weight = {"susp.travel": float(v["lqr.travel"]), "tire.defl": float(v["lqr.tire"])}
            for out in model.signals(tuple(weight), kind="output"):
                pairs.append(f"{out.name}={weight[out.quantity]:g}")
            return "lqr:" + ",".join(pairs)
        return "passive"

    def needs_actuators(self) -> str:
        """"" when the vehicle can take the chosen controller, else why not."""
        family = self.values["controller"]
        if family in ("lqr", "hinf"):
            kinds = {c.suspension.actuator for c in self.base.params.corners}
            if kinds != {"force"}:
                return (f"{family} needs force actuators at every corner (suspension.actuator "
                        f"= \"force\"); this vehicle has {', '.join(sorted(kinds))}")
        return ""


def _toml_value(value: Any) -> str:
    import tomli_w

    return tomli_w.dumps({"v": value}).partition("=")[2].strip()


def vehicle_toml(car: Vehicle) -> str:
    """The vehicle as a vehicle file (TOML) that `ridelab.load_vehicle` reads back.

    Parameters
    ----------
    car : Vehicle
        the vehicle (its file contents, with every change made to it).
    """
    import tomli_w

    raw = copy.deepcopy(dict(car.params.raw))
    return tomli_w.dumps(raw, multiline_strings=True)


def controller_toml(spec: str) -> str:
    """A controller spec as a controller file (``family = ...`` and its keys).

    Parameters
    ----------
    spec : str
        a controller spec, e.g. ``"lqr:body.a=1,susp.travel=1e4"``.
    """
    from ..controllers.spec import split_spec

    family, pairs = split_spec(spec)
    lines = [f"family = {_toml_value(family)}"]
    for key, text in pairs.items():
        try:
            value: Any = float(text)
        except ValueError:
            value = text
        quoted = f'"{key}"' if "." in key else key
        lines.append(f"{quoted} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


def checked(design: Design) -> str:
    """"" when the design's vehicle builds, else the reason (for the page's status line)."""
    try:
        design.vehicle().linear_model()
    except RidelabError as exc:
        return str(exc)
    return ""
