"""`simulate`: a vehicle on a road at a speed, for a duration, under a controller."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from ..budget import step_bytes, step_count
from ..errors import InputError
from ..hook import Controller
from ..roads import Road, parse_road
from ..roads.enveloping import enveloped_inputs
from ..roads.wheels import SpeedProfile, cached_wheel_inputs
from ..units import parse_quantity
from ..vehicle import Vehicle, track_width, vehicle_wheels
from ._pool import small_pages
from .engine import chunked, simulate_inputs, time_grid
from .result import SimResult
from .sensors import Sensors, is_look_ahead, look_ahead, parse_sensors

if TYPE_CHECKING:
    from ..maneuvers import ManeuverInputs
    from .signals import Signals

__all__ = ["simulate", "step_bytes", "track_width", "vehicle_wheels"]


MAX_SPEED = 1e5
"""Fastest speed a simulation takes [m/s]."""


def _speed(speed: SpeedProfile) -> SpeedProfile:
    if speed is None or isinstance(speed, bool):
        raise InputError(f"speed={speed!r} is not a speed: give a number [m/s], a string "
                         "with a unit ('72kmh'), speeds on the time grid or v(t)",
                         where="speed")
    if isinstance(speed, str):
        speed = parse_quantity(speed, "speed", name="speed")
    if isinstance(speed, int | float) and not (speed >= 0.0 and math.isfinite(speed)):
        raise InputError(f"speed {speed!r} must be a finite number >= 0 [m/s]", where="speed")
    if isinstance(speed, int | float | np.ndarray | list | tuple):
        top = float(np.max(np.abs(np.asarray(speed, dtype=float)), initial=0.0))
        if not top <= MAX_SPEED:
            raise InputError(f"speed {top:g} m/s exceeds {MAX_SPEED:g} m/s: no road vehicle, "
                             "and a run must cover a finite distance with exact positions",
                             where="speed")
    return speed


def simulate(car: Vehicle, *, road: str | Road = "flat", speed: SpeedProfile = 20.0,
             duration: float = 10.0, dt: float = 1e-3, controller: Any = "passive",
             maneuver: str | None = None, x0: np.ndarray | None = None,
             linear: bool = False, outputs: Sequence[str] | None = None,
             sensors: str | Sensors | None = None) -> SimResult:
    """Simulate a vehicle driving over a road.

    Parameters
    ----------
    car : Vehicle
    road : str or Road
        a road spec (``"iso8608:C,seed=1"``, ``"bump:height=0.05,length=2"``, ...) or a road.
    speed : float, str, array or callable
        constant speed [m/s] (``"72kmh"`` accepted), speeds on the time grid, or v(t).
    duration : float
        [s].
    dt : float
        fixed step [s].
    controller : str or controller
        ``"passive"`` (default), a controller spec (``"lqr"``, ``"skyhook:..."``) or a designed
        controller.
    maneuver : str, optional
        a manoeuvre spec (``"brake:ax=-0.8g"``, ``"lane-change"``, ...; see
        `ridelab.maneuvers.library`): its accelerations drive ``load.ax``/``load.ay`` and its
        speed profile replaces ``speed`` (which is then the initial speed).
    x0 : ndarray, optional
        initial state of the simulation model [m, rad, m/s, rad/s: the units of its states]
        (default: static equilibrium).
    linear : bool
        ignore the nonlinear elements (tyre lift-off, bump stops): a purely linear run.
    outputs : sequence of str, optional
        compute only these outputs (default all of `conventions.md`): faster for studies that
        need a few signals.
    sensors : str or Sensors, optional
        noise and bias on what the controller reads, e.g.
        ``"noise.body.*.a=0.05,noise.road.*.ahead=2e-3,seed=1"``
        (`ridelab.simulation.sensors.parse_sensors`; default ideal sensors).

    Returns
    -------
    SimResult
    """
    with small_pages():  # the run's arrays: see `small_pages`
        _check_arguments(car, maneuver, outputs)
        if not isinstance(linear, bool | np.bool_):  # linear="no" would run linear
            raise InputError(f"linear={linear!r} must be True or False", where="linear")
        for name, seconds in (("duration", duration), ("dt", dt)):
            if isinstance(seconds, bool | np.bool_):  # True would be taken as 1 s
                raise InputError(f"{name}={seconds!r} is not a time [s]", where=name)
        model = car.linear_model() if linear else car.simulation_model()
        if x0 is not None:
            _check_state(x0, len(model.states))
        # a long passive run that asks for some outputs runs in chunks and keeps only those
        passive = controller is None or (isinstance(controller, str) and controller == "passive")
        long = (passive and outputs is not None and not isinstance(outputs, str)
                and chunked(step_count(duration, dt)))
        time = time_grid(duration, dt, bytes_per_step=step_bytes(
            car, linear=linear, keep=len(outputs) if long and outputs is not None else 0,
            history=not long))
        profile = parse_road(road)  # fitted to the car's track and the run by wheel_inputs
        loads: dict[str, np.ndarray] = {}
        driven = maneuver is not None and _is_driver(maneuver)
        if driven and car.model != "full":
            _refuse_road_plane(car, str(maneuver))
        if maneuver is not None and not driven:
            man = _maneuver(car, maneuver, time, _speed(speed))
            speed = man.speed
            known = car.linear_model().inputs  # a half car has one of the two load inputs
            loads = {k: v for k, v in man.signals().items() if k in known}
        drive_ax = None
        if driven:  # the driver's speed profile: given, or the manoeuvre's ax from a constant one
            from ..maneuvers.library import driver_speed

            speed, drive_ax = driver_speed(str(maneuver), time, _on_grid(_speed(speed), time))
        # a repeated run of the same road, speed and grid takes the first run's inputs
        inputs = cached_wheel_inputs(profile, vehicle_wheels(car), time, speed=_speed(speed))
        inputs = enveloped_inputs(inputs, vehicle_wheels(car), [c.tire.tandem_cam()
                                                                for c in car.params.corners])
        if isinstance(controller, str) and controller != "passive":
            from ..controllers import parse_controller

            controller = parse_controller(controller, car)
        noise = parse_sensors(sensors)
        ahead = _look_ahead(car, controller, inputs)
        if isinstance(controller, Controller) and controller.commands:
            from ..controllers import LinearController, closed_loop

            if isinstance(controller, LinearController):
                closed_loop(car.linear_model(), controller)  # refuses an unstable loop, naming it
        road_seen = inputs.road or profile  # the road fitted to the run (length, track width)
        meta = {"road": road_seen.spec, "seed": getattr(road_seen, "seed", None),
                "warnings": list(inputs.warnings),
                "speed": float(np.mean(inputs.speed)), "vehicle": car.name, "maneuver": maneuver,
                "travel_limit": {c.name: c.suspension.travel_limit for c in car.params.corners
                                 if c.suspension.travel_limit is not None}}
        if isinstance(outputs, str):
            raise InputError(f"outputs={outputs!r} must be a sequence of signal names, not one "
                             "string (e.g. outputs=['body.a'])", where="outputs")
        asked = None if outputs is None else list(outputs)
        if asked is not None and not asked:
            raise InputError("name at least one signal", where="outputs")
        plain = None if asked is None else [n for n in asked if n != "speed"]
        if driven:
            from ..maneuvers.road_plane import PLANE_SIGNALS
            from .coupled import simulate_driven

            wanted = None if plain is None else (
                *(o for o in plain if o not in PLANE_SIGNALS),
                *(f"tire.{c.name}.load" for c in car.params.corners))
            res = simulate_driven(car, str(maneuver), time, np.asarray(inputs.speed, float),
                                  ax=drive_ax, run=lambda exo: simulate_inputs(
                model, time, {**inputs.signals(), **ahead, **exo}, params=car.params,
                controller=controller, x0=x0, metadata=meta, outputs=wanted, sensors=noise),
                outputs=asked)
        else:
            exo = model.inputs_of_kind("road.z")[0]  # when only speed is asked
            res = simulate_inputs(model, time, {**inputs.signals(), **ahead, **loads},
                                  params=car.params, controller=controller, x0=x0, metadata=meta,
                                  outputs=None if plain is None else (plain or [exo]),
                                  sensors=noise)
        signals = cast("Signals", res.signals)  # SimResult makes its signals a Signals
        if maneuver is not None and (asked is None or "speed" in asked):
            signals.update({"speed": np.asarray(inputs.speed, float)})
            cast("dict[str, str]", res.units)["speed"] = "m/s"
        if asked is not None:  # exactly what was asked for is listed, in that order
            signals.show(asked)
        return dataclasses.replace(res, vehicle=car)


def _check_arguments(car: object, maneuver: object, outputs: object) -> None:
    """Refuse arguments of the wrong type before any work, naming the argument."""
    if not isinstance(car, Vehicle):
        name, path = (repr(car), repr(car)) if isinstance(car, str) else ("NAME", "FILE")
        raise InputError(f"{car!r} is of type {type(car).__name__}, not a Vehicle: give "
                         f"ridelab.preset({name}) or ridelab.load_vehicle({path})", where="car")
    if maneuver is not None and not isinstance(maneuver, str):
        raise InputError(f"{maneuver!r} is of type {type(maneuver).__name__}, not a manoeuvre "
                         "spec (e.g. 'brake:ax=-0.8g')", where="maneuver")
    if outputs is None or isinstance(outputs, str):
        return  # one string is refused below, with the example
    if not isinstance(outputs, Sequence | np.ndarray | set | frozenset):
        raise InputError(f"outputs={outputs!r} must be a sequence of signal names (e.g. "
                         "outputs=['body.a'])", where="outputs")
    wrong = [n for n in outputs if not isinstance(n, str)]
    if wrong:
        raise InputError(f"{wrong[0]!r} is of type {type(wrong[0]).__name__}, not a signal "
                         "name", where="outputs")


def _check_state(x0: object, size: int) -> None:
    """Refuse an initial state that is not `size` finite numbers."""
    try:
        arr = np.asarray(x0, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"x0={x0!r} is not an array of numbers", where="x0") from None
    if arr.shape != (size,):
        raise InputError(f"x0 has shape {arr.shape}; the model has {size} states (give one "
                         "value per state, in the order of its states)", where="x0")
    if not np.all(np.isfinite(arr)):
        raise InputError("x0 must be finite (NaN or inf given)", where="x0")


def _on_grid(speed: SpeedProfile, time: np.ndarray) -> np.ndarray:
    """A speed profile's values on the time grid [m/s]."""
    values = speed(time) if callable(speed) else speed
    arr = np.asarray(values, dtype=float)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape != time.shape):
        raise InputError(f"the speed profile has {arr.size} values, the run {time.size} "
                         "samples: give one per sample", where="speed")
    if not np.all(np.isfinite(arr)):
        raise InputError("the speed profile must be finite", where="speed")
    return np.broadcast_to(arr, time.shape).astype(float)


def _look_ahead(car: Vehicle, controller: Any, inputs: Any) -> dict[str, np.ndarray]:
    """The ``road.<track>.ahead`` heights the controller reads, L ahead of the front axle."""
    names = [m for m in getattr(controller, "measurements", ()) if is_look_ahead(m)]
    if not names:
        return {}
    return look_ahead(inputs, vehicle_wheels(car), float(getattr(controller, "look_ahead", 0.0)),
                      names)


def _is_driver(spec: str) -> bool:
    from ..maneuvers.library import DRIVER_KINDS, maneuver_kind

    return maneuver_kind(spec) in DRIVER_KINDS


def _refuse_road_plane(car: Vehicle, spec: str) -> None:
    raise InputError(f"manoeuvre {spec.partition(':')[0]!r} is driven in the road plane "
                     "(steering, yaw, sideslip): it needs a full car, this vehicle is model "
                     f"{car.model!r}", where="maneuver")


def _maneuver(car: Vehicle, spec: str, time: np.ndarray, speed: SpeedProfile
              ) -> ManeuverInputs:
    from ..maneuvers import chassis_geometry, maneuver_inputs

    if not isinstance(speed, int | float):
        raise InputError("a manoeuvre sets the speed profile itself: give a constant initial "
                         "speed", where="speed")
    wanted = {"brake": "load.ax", "accelerate": "load.ax"}.get(spec.partition(":")[0],
                                                               "load.ay")
    inputs = car.linear_model().inputs
    if wanted not in inputs or (spec.startswith("brake-in-turn") and "load.ax" not in inputs):
        raise InputError(f"manoeuvre {spec!r} needs a model with input {wanted!r} (a full "
                         f"car, or a half car in that plane); this is model {car.model!r}",
                         where="maneuver")
    geom = chassis_geometry(car.params) if car.model == "full" else None
    man = maneuver_inputs(spec, time, speed=float(speed), geom=geom)
    return man
