"""Controller specs: ``passive``, ``lqr[:key=value,...]``, ``hinf[:key=value,...]``.

A spec is a family name, optionally followed by ``:`` and comma-separated ``key=value`` pairs.
Families live in the registry `FAMILIES`. Each family is a `ridelab.controllers.family.Family`
(its options, their defaults and parsers, and a builder ``build(model, options) ->
Controller``) declared in its module's ``FAMILY`` dict; the registry collects the modules listed
in ``_FAMILY_MODULES`` (this module declares the linear ones below). `register_family` adds a
family from outside the package at run time.

Built-in families and their options (defaults in brackets):

``passive``
    no options: the actuators stay idle.
``lqr``
    ``feedback`` [lqg]: ``lqg`` (Kalman filter from `sensors`) or ``state`` (full state);
    ``sensors`` [study]: ``study`` (body and wheel accelerometers and travel at each corner,
    `default_sensors`) or model outputs joined by ``+``; ``force`` [1e-8]: command weight
    [1/N^2]; ``road`` [1e-3]: road-velocity intensity of the filter [m^2/s];
    ``sample_time`` [0.001] [s]; and any model output name as a weight [1/unit^2], replacing
    that output's default weight (`default_weights`; 0 drops it), e.g.
    ``lqr:body.a=1,susp.travel=1e4``.
``hinf``
    ``beta`` [0.5]: comfort (0.01) to handling (0.99) trade-off; ``method`` [auto]:
    ``auto``, ``hinfsyn`` or ``bisection``; ``actuator`` [true]: include the nominal actuator
    lag in the controller; ``sample_time`` [0.001] [s].
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, cast

from ..errors import InputError
from ..hook import Controller
from ..linear import LinearModel
from . import active_skyhook, attitude, fuzzy, mpc, pid, preview, semiactive, sliding
from .base import DEFAULT_SAMPLE_TIME, LinearController, passive
from .family import BOOLEANS, Family, Option, fraction, positive, quarter_outputs, weight
from .hinf import design_hinf
from .lqr import DEFAULT_ROAD_INTENSITY, default_sensors, default_weights, design_lqr

if TYPE_CHECKING:
    from ..vehicle import Vehicle

__all__ = [
    "FAMILIES",
    "FAMILY",
    "Controller",
    "Family",
    "Option",
    "parse_controller",
    "register_family",
    "split_spec",
]


# -- parsing ---------------------------------------------------------------------------------
def read_spec_file(path: str) -> tuple[str, dict[str, str]]:
    """A controller described in a TOML file: ``family = "lqr"`` and the family's keys.

    Example file::

        family = "lqr"
        feedback = "state"
        "susp.travel" = 3000.0

    Raises
    ------
    InputError
        the file does not parse, has no ``family`` string, or a value is a table or array.
    """
    from ..fileio import parse_toml, read_text

    where = f"controller file {path}"
    data = parse_toml(read_text(path, what="controller file"), where=where)
    family = data.pop("family", None)
    if not isinstance(family, str) or not family:
        raise InputError("key 'family' (the controller family, e.g. \"lqr\") is required",
                         where=where)
    pairs = {}
    for key, value in data.items():
        if isinstance(value, dict | list):
            raise InputError(f"key {key!r}: value must be a number, string or boolean",
                             where=where)
        pairs[key] = str(value).lower() if isinstance(value, bool) else str(value)
    return family.strip(), pairs


def split_spec(spec: str) -> tuple[str, dict[str, str]]:
    """``"lqr:force=1e-7,body.a=2"`` -> ``("lqr", {"force": "1e-7", "body.a": "2"})``; a spec
    ending in ``.toml`` names a controller file (`read_spec_file`).

    Raises
    ------
    InputError
        an empty spec, a pair without ``=``, or a key given twice.
    """
    if spec.strip().endswith(".toml"):
        return read_spec_file(spec.strip())
    where = f"controller {spec!r}"
    family, _, rest = spec.strip().partition(":")
    family = family.strip()
    if not family:
        raise InputError("empty controller spec", where=where)
    pairs: dict[str, str] = {}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, sep, value = (x.strip() for x in item.partition("="))
        if not sep or not key or not value:
            raise InputError(f"{item!r} is not key=value", where=where)
        if key in pairs:
            raise InputError(f"key {key!r} given twice", where=where)
        pairs[key] = value
    return family, pairs


def parse_controller(spec: str, model: LinearModel | Vehicle, *,
                     families: Mapping[str, Family] | None = None) -> Controller:
    """The controller a spec describes, designed for a model.

    Parameters
    ----------
    spec : str
        ``family[:key=value,...]``, e.g. ``passive``, ``lqr``, ``lqr:feedback=state``,
        ``hinf:beta=0.01`` (see the module docstring for the keys and defaults).
    model : LinearModel or Vehicle
        the vehicle (or its model) to design against; families that need the vehicle's file
        values (semi-active damping bounds, actuator limits) need the `Vehicle`.
    families : mapping, optional
        the registry to use (default `FAMILIES`).

    Returns
    -------
    Controller
        a `LinearController` for passive, lqr and hinf; what the family builds otherwise.

    Raises
    ------
    InputError
        unknown family (listing the known ones), unknown key (listing the valid ones), or bad
        value; or the design's own input errors (no actuator, unknown output).
    ComputationError
        the design failed.
    """
    registry = FAMILIES if families is None else families
    if not isinstance(spec, str):
        raise InputError(f"{spec!r} is of type {type(spec).__name__}, not a controller spec "
                         "such as 'lqr' or 'skyhook:c_sky=3000'", where="controller")
    where = f"controller {spec!r}"
    if not hasattr(model, "linear_model"):
        from ..analysis._model import as_linear_model

        model = as_linear_model(model, where=where)
    name, pairs = split_spec(spec)
    if name not in registry:
        raise InputError(f"unknown controller family {name!r} (known: "
                         f"{', '.join(sorted(registry))})", where=where)
    family = registry[name]
    vehicle: Vehicle | None = None
    if hasattr(model, "linear_model"):  # a Vehicle (or anything that builds its model)
        vehicle = cast("Vehicle", model)
        linear = vehicle.linear_model()
    else:
        linear = model
    target = vehicle if (family.wants_vehicle and vehicle is not None) else linear
    options = family.values(pairs, linear, where)
    if vehicle is not None and family.drives:
        _check_drives(name, family.drives, vehicle, None, where)
    controller = family.build(target, options)
    if vehicle is not None and family.drives:
        _check_drives(name, family.drives, vehicle, getattr(controller, "commands", ()), where)
    return controller


_UNITS = {"force": "[N]", "velocity": "[m/s]", "semi-active": "damping [N s/m]"}


def _check_drives(name: str, drives: tuple[str, ...], vehicle: Any,
                  commands: tuple[str, ...] | None, where: str) -> None:
    """Refuse a family on a vehicle whose actuators take another unit of command (before the
    design: ``commands`` None, no corner of a driven kind; after: a commanded corner that is
    not of a driven kind)."""
    kinds = {c.name: c.suspension.actuator for c in vehicle.params.corners}
    wanted = " or ".join(f"{k} {_UNITS[k]}" for k in drives)
    if commands is None:
        if not any(k in drives for k in kinds.values()):
            have = ", ".join(sorted(set(kinds.values())))
            raise InputError(f"{name} commands a {wanted} actuator, but {vehicle.name} has "
                             f"actuator {have} (suspension.actuator in the vehicle file)",
                             where=where)
        return
    catalogue = vehicle.linear_model().catalogue
    for command in commands:
        signal = catalogue.signal(command, "input")
        kind = kinds.get(signal.corner if signal is not None else "")
        if kind is not None and kind not in drives:
            raise InputError(f"{name} commands {command!r} as a {wanted} actuator, but that "
                             f"corner's actuator is {kind} "
                             f"({_UNITS.get(kind, 'no command')})",
                             where=where)


# -- built-in families -----------------------------------------------------------------------
def _build_passive(model: LinearModel, options: Mapping[str, Any]) -> LinearController:
    return passive()


def _build_lqr(target: Any, options: Mapping[str, Any]) -> Controller:
    if options["layout"] in ("corners", "corners-lqg"):
        if options["design"] != "continuous":
            raise InputError("lqr:design=sampled designs the central layout only (each "
                             "corner's design is continuous)")
        if not hasattr(target, "linear_model"):
            raise InputError("lqr:layout=corners designs on the vehicle's corners: give the "
                             "Vehicle, not only its model")
        from .decentralised import design_decentralised_lqr

        feedback = "lqg" if options["layout"] == "corners-lqg" else "state"
        text = options["sensors"]
        return design_decentralised_lqr(
            target, weights={k: v for k, v in options.items() if k not in _LQR_OPTIONS},
            force_weight=options["force"], feedback=feedback,
            sensors=None if text == "study" else tuple(text.split("+")),
            road_intensity=options["road"], sample_time=options["sample_time"])
    model = target.linear_model() if hasattr(target, "linear_model") else target
    given = {key: value for key, value in options.items() if key not in _LQR_OPTIONS}
    for key in given:
        model.output_index(key)  # a quarter-car name that this model does not have
    weights = default_weights(model) | given
    weights = {key: value for key, value in weights.items() if value > 0.0}
    sensors = None
    if options["feedback"] == "lqg":
        text = options["sensors"]
        sensors = default_sensors(model) if text == "study" else tuple(text.split("+"))
    design = design_lqr(model, weights=weights, force_weight=options["force"],
                        sensors=sensors, road_intensity=options["road"],
                        sample_time=options["sample_time"], design=options["design"])
    return design.controller


def _build_hinf(model: LinearModel, options: Mapping[str, Any]) -> LinearController:
    return design_hinf(model, beta=options["beta"], method=options["method"],
                       include_actuator=options["actuator"],
                       sample_time=options["sample_time"])


_SAMPLE_TIME = Option(DEFAULT_SAMPLE_TIME, positive, "controller sample time [s]")

_LQR_OPTIONS = {
    "feedback": Option("lqg", str, "lqg (Kalman filter from the sensors) or state",
                       ("lqg", "state")),
    "sensors": Option("study", str, "study, or model outputs joined by '+'"),
    "force": Option(1e-8, positive, "weight of each actuator command [1/N^2]"),
    "road": Option(DEFAULT_ROAD_INTENSITY, positive,
                   "road-velocity intensity of the estimator [m^2/s]"),
    "layout": Option("central", str, "central (one design for the whole car), corners "
                     "(decentralised: a quarter-car LQR per corner on its own body and wheel "
                     "motion) or corners-lqg (per corner from its own sensors); output weights "
                     "and sensors then name the quarter car's outputs",
                     ("central", "corners", "corners-lqg")),
    "design": Option("continuous", str, "continuous (the continuous optimum, emulated at the "
                     "sample time) or sampled (the sampled loop's optimum: discrete Riccati "
                     "equations at the sample time; central layout only)",
                     ("continuous", "sampled")),
    "sample_time": _SAMPLE_TIME}
_LQR = Family(
    "lqr", _build_lqr, _LQR_OPTIONS,
    "linear-quadratic regulator on weighted outputs (LQG from the study's sensors)",
    extra_keys=lambda model: (*model.outputs, *quarter_outputs()), extra_parse=weight,
    wants_vehicle=True, drives=("force", "velocity"))
_HINF = Family(
    "hinf", _build_hinf,
    {"beta": Option(0.5, fraction, "comfort (0.01) to handling (0.99) trade-off [-]"),
     "method": Option("auto", str, "synthesis method", ("auto", "hinfsyn", "bisection")),
     "actuator": Option(True, BOOLEANS.__getitem__,
                        "include the nominal actuator lag 1/(s/60 + 1)",
                        tuple(BOOLEANS)),
     "sample_time": _SAMPLE_TIME},
    "H-infinity design of the MathWorks active-suspension example", drives=("force",))

#: the spec parser's entries of this module (the linear families), by family name
FAMILY: dict[str, Family] = {
    "passive": Family("passive", _build_passive, summary="no control: the actuators stay idle"),
    "lqr": _LQR,
    "hinf": _HINF,
}

# -- the registry ----------------------------------------------------------------------------
#: the modules that declare families (``FAMILY = {name: Family}``): a new family's module is
#: added here, and nothing else registers it
_FAMILY_MODULES = (FAMILY, attitude.FAMILY, preview.FAMILY, semiactive.FAMILY, pid.FAMILY,
                   sliding.FAMILY, fuzzy.FAMILY, mpc.FAMILY, active_skyhook.FAMILY)

#: the registry of controller families, by name
FAMILIES: dict[str, Family] = {name: family for declared in _FAMILY_MODULES
                               for name, family in declared.items()}


def register_family(family: Family) -> Family:
    """Add (or replace) a family in `FAMILIES` at run time (a family outside the package); the
    package's own families are declared in their modules' ``FAMILY`` and collected above.

    Parameters
    ----------
    family : Family
    """
    FAMILIES[family.name] = family
    return family
