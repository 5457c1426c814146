"""The manoeuvre library: longitudinal and lateral acceleration histories for the full car.

A manoeuvre gives ``a_x(t)`` [m/s^2, + forward, braking < 0] and ``a_y(t)`` [m/s^2, + toward the
left] on a time grid, and the speed profile they imply (``v' = a_x``, never below zero). They
drive the full car through its inputs ``load.ax`` and ``load.ay`` (the inertial loads of the body
and wheels, see ``models.parts.ModelBuilder.add_inertial_loads``) and can be combined with any
road.

The accelerations follow the speed they produce: a car that has braked to a stop has no
longitudinal acceleration (it stays at rest, its brakes hold it), and a lateral acceleration
belongs to a path: ``a_y = v^2 / R``. A prescribed ``ay`` sets the radius at the speed the turn
is entered with, ``R = v_0^2 / a_y``; when the car brakes in the turn the driver holds that
radius, so ``a_y`` falls with ``v^2`` and is zero at rest. The steered manoeuvres run at
constant speed. Every manoeuvre but braking and accelerating needs a speed > 0.

Specs (``kind:key=value,...``; accelerations accept ``g``, angles ``deg``, times ``s``):

* ``brake:ax=-0.8g,start=1,ramp=0.3[,hold=..]`` — straight braking (``ax`` < 0);
* ``accelerate:ax=0.3g,start=1,ramp=0.5[,hold=..]`` — straight acceleration;
* ``step-steer:angle=2deg,start=1`` — a front-wheel angle step through the single-track model;
  or ``step-steer:ay=0.4g,start=1,ramp=0.3`` — a lateral acceleration step given directly;
* ``sine-steer:angle=2deg,frequency=0.5,cycles=1,start=1`` — sinusoidal wheel angle through the
  single-track model;
* ``lane-change:offset=3.5,start=1`` — ISO 3888-1 double lane change: the path (15 m entry, 30 m
  transition, 25 m side lane, 25 m transition, exit) followed by a driver who keeps the car on
  it; its lateral acceleration is ``v^2`` times the path curvature, smoothed by a first-order
  vehicle/driver lag ``lag=0.25`` s (a simple driver model: the path is followed exactly);
* ``brake-in-turn:ay=0.4g,ax=-0.4g,start=1,brake=2`` — steady cornering on the radius
  ``v_0^2 / ay``, braking from ``brake`` on that radius (``a_y = v^2 / R``) until the car stops.

``ramp`` is the rise time of a smooth (half-cosine) onset; ``hold`` ends the manoeuvre.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..units import G, parse_quantity
from .loads import ChassisGeometry
from .single_track import lateral_response

if TYPE_CHECKING:
    from .road_plane import DriverInput

__all__ = [
    "DRIVER_KINDS",
    "MANEUVER_KINDS",
    "ManeuverInputs",
    "driver_input",
    "driver_speed",
    "maneuver_inputs",
    "maneuver_kind",
]

#: a driver manoeuvre's speed profile: a_x [m/s^2, braking < 0] from ax_start [s], over ax_ramp
_SPEED_KEYS: dict[str, tuple[str, float | None]] = {
    "ax": ("acceleration", 0.0), "ax_start": ("time", 2.0), "ax_ramp": ("time", 0.3)}
#: kind -> {key: (quantity kind, default)}
_KEYS: dict[str, dict[str, tuple[str, float | None]]] = {
    "brake": {"ax": ("acceleration", -0.8 * G), "start": ("time", 1.0),
              "ramp": ("time", 0.3), "hold": ("time", None)},
    "accelerate": {"ax": ("acceleration", 0.3 * G), "start": ("time", 1.0),
                   "ramp": ("time", 0.5), "hold": ("time", None)},
    "step-steer": {"angle": ("angle", None), "ay": ("acceleration", None),
                   "start": ("time", 1.0), "ramp": ("time", 0.2)},
    "sine-steer": {"angle": ("angle", math.radians(2.0)), "frequency": ("frequency", 0.5),
                   "cycles": ("number", 1.0), "start": ("time", 1.0)},
    "lane-change": {"offset": ("length", 3.5), "start": ("time", 1.0), "lag": ("time", 0.25)},
    "brake-in-turn": {"ay": ("acceleration", 0.4 * G), "ax": ("acceleration", -0.4 * G),
                      "start": ("time", 0.5), "ramp": ("time", 0.3), "brake": ("time", 2.0)},
    # the driver's inputs, through the steering mechanism (`ridelab.maneuvers.road_plane`)
    "steer-step": {"angle": ("wheel", None), "ay": ("acceleration", None),
                   "start": ("time", 1.0), "ramp": ("time", 0.15), **_SPEED_KEYS},
    "steer-sine": {"angle": ("wheel", math.radians(30.0)), "frequency": ("frequency", 0.5),
                   "cycles": ("number", 1.0), "start": ("time", 1.0), **_SPEED_KEYS},
    "steer-torque": {"torque": ("torque", 2.0), "start": ("time", 1.0), "ramp": ("time", 0.2),
                     **_SPEED_KEYS},
    "driver-lane-change": {"offset": ("length", 3.5), "preview": ("length", 15.0),
                           "start": ("time", 1.0), "delay": ("time", 0.0),
                           "lag": ("time", 0.0), **_SPEED_KEYS},
}
MANEUVER_KINDS: tuple[str, ...] = tuple(_KEYS)
DRIVER_KINDS: tuple[str, ...] = ("steer-step", "steer-sine", "steer-torque",
                                 "driver-lane-change")
"""Manoeuvres the driver makes through the steering mechanism (`driver_input`)."""


@dataclass(frozen=True)
class ManeuverInputs:
    """Inertial-load histories of a manoeuvre.

    Attributes
    ----------
    spec : str
    ax, ay : ndarray
        longitudinal and lateral acceleration [m/s^2].
    speed : ndarray
        forward speed [m/s].
    """

    spec: str
    ax: np.ndarray
    ay: np.ndarray
    speed: np.ndarray

    def signals(self) -> dict[str, np.ndarray]:
        """The model inputs ``load.ax`` and ``load.ay``."""
        return {"load.ax": self.ax, "load.ay": self.ay}


@dataclass(frozen=True)
class _Spec:
    """A parsed manoeuvre spec: its kind and each of its keys' values [SI units], defaults
    filled in (None for a key without a default that was not given)."""

    kind: str
    values: Mapping[str, float | None]

    def __getitem__(self, key: str) -> float:
        """A key's value, which the spec or the key's default gives [SI units]."""
        value = self.values[key]
        if value is None:
            raise InputError(f"{self.kind} needs {key}=..", where="maneuver")
        return value

    def given(self, key: str) -> float | None:
        """The value of a key without a default (``hold``, ``angle``, ``ay``), or None when
        the spec does not give it [SI units]."""
        return self.values.get(key)


def _parse(spec: str) -> _Spec:
    kind, _, rest = spec.strip().partition(":")
    if kind not in _KEYS:
        raise InputError(f"unknown manoeuvre {kind!r} in {spec!r} (manoeuvres: "
                         f"{', '.join(MANEUVER_KINDS)})", where="maneuver")
    keys = _KEYS[kind]
    values = {k: d for k, (_, d) in keys.items()}
    for item in filter(None, (p.strip() for p in rest.split(","))):
        key, eq, text = item.partition("=")
        if key not in keys or not eq:
            raise InputError(f"{item!r} in {spec!r}: keys of {kind!r} are "
                             f"{', '.join(keys)} (key=value)", where="maneuver")
        qty = keys[key][0]
        if qty == "number":
            value = _number(text, key)
        elif qty == "torque":
            value = _signed(text, key)
        else:
            value = parse_quantity(text, "angle" if qty == "wheel" else qty,
                                   name=f"maneuver {key}")
        _check_range(key, qty, value, spec)
        values[key] = value
    return _Spec(kind, values)


#: quantity -> (lowest, highest) accepted magnitude
_RANGES = {"time": (0.0, 1e6), "acceleration": (0.0, 1e3), "angle": (0.0, 1.5),
           "frequency": (1e-3, 1e2), "length": (0.0, 1e3), "number": (1e-3, 1e4),
           "wheel": (0.0, 4.0 * math.pi), "torque": (0.0, 200.0)}


def maneuver_kind(spec: str) -> str:
    """The kind of a manoeuvre spec (the text before the colon)."""
    return spec.strip().partition(":")[0]


def _signed(text: str, key: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{key}={text!r} is not a number", where="maneuver") from None
    if not math.isfinite(value):
        raise InputError(f"{key}={text!r} must be finite", where="maneuver")
    return value


def _check_range(key: str, qty: str, value: float, spec: str) -> None:
    lo, hi = _RANGES[qty]
    if not lo <= abs(value) <= hi or (qty == "time" and value < 0):
        raise InputError(f"{key}={value:g} in {spec!r} is outside {lo:g} .. {hi:g} "
                         f"({qty}, SI units)", where="maneuver")


def _number(text: str, key: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{key}={text!r} is not a number", where="maneuver") from None
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"{key}={text!r} must be a finite number > 0", where="maneuver")
    return value


def _onset(t: np.ndarray, start: float, ramp: float) -> np.ndarray:
    """0 before ``start``, a half-cosine rise over ``ramp``, then 1."""
    if ramp <= 0.0:
        return (t >= start).astype(float)
    u = np.clip((t - start) / ramp, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * u))


def _window(t: np.ndarray, start: float, ramp: float, value: float,
            hold: float | None = None) -> np.ndarray:
    """``value`` from ``start`` (a half-cosine onset over ``ramp``), back to 0 the same way
    after ``hold`` when one is given [s]."""
    out = value * _onset(t, start, ramp)
    if hold is not None:
        out = out * (1.0 - _onset(t, start + ramp + hold, ramp))
    return out


def _speed(t: np.ndarray, ax: np.ndarray, v0: float) -> tuple[np.ndarray, np.ndarray]:
    """Speed [m/s] from a commanded ``a_x`` of one sign, and the ``a_x`` the car has [m/s^2].

    The speed integrates ``a_x`` (trapezoids) from ``v0``; once braking has brought it to zero
    the car stays at rest and its acceleration is zero (its brakes hold it, it does not reverse).
    """
    if np.any(ax > 0.0) and np.any(ax < 0.0):
        raise ValueError("a manoeuvre's a_x must not change sign")  # none in the library does
    dt = np.diff(t)
    v = v0 + np.concatenate(([0.0], np.cumsum(0.5 * (ax[1:] + ax[:-1]) * dt)))
    at_rest = v <= 0.0  # non-increasing while braking: once at rest, at rest to the end
    return np.where(at_rest, 0.0, v), np.where(at_rest, 0.0, ax)


def _lane_change_path(offset: float) -> Callable[[np.ndarray], np.ndarray]:
    """ISO 3888-1 double lane change as a smooth lateral path y(x) [m] (x from the entry)."""
    sections = (15.0, 30.0, 25.0, 25.0)  # entry, transition, side lane, transition

    def y(x: np.ndarray) -> np.ndarray:
        a = sections[0]
        b = a + sections[1]
        c = b + sections[2]
        d = c + sections[3]
        up = 0.5 * (1 - np.cos(np.pi * np.clip((x - a) / (b - a), 0, 1)))
        down = 0.5 * (1 - np.cos(np.pi * np.clip((x - c) / (d - c), 0, 1)))
        return offset * (up - down)

    return y


def _lateral_from_path(t: np.ndarray, speed: float, v: _Spec) -> np.ndarray:
    x = speed * np.clip(t - v["start"], 0.0, None)
    y = _lane_change_path(v["offset"])(x)
    dt = t[1] - t[0]
    ay = np.gradient(np.gradient(y, dt), dt)  # path followed at constant speed
    lag = v["lag"]
    if lag > 0:
        alpha = 1.0 - math.exp(-dt / lag)
        out = np.empty_like(ay)
        acc = 0.0
        for k, target in enumerate(ay):
            acc += alpha * (target - acc)
            out[k] = acc
        ay = out
    return ay


def maneuver_inputs(spec: str, time: np.ndarray, *, speed: float,
                    geom: ChassisGeometry | None = None, mu: float = 1.2) -> ManeuverInputs:
    """Acceleration histories of a manoeuvre spec on a time grid.

    Parameters
    ----------
    spec : str
        a manoeuvre spec (module docstring).
    time : ndarray
        uniform time grid [s].
    speed : float
        initial forward speed [m/s].
    geom : ChassisGeometry, optional
        needed by the steering manoeuvres given as a wheel angle (single-track model).
    mu : float
        tyre-road friction coefficient [-]: accelerations beyond ``mu g`` are refused.

    Raises
    ------
    InputError
        unknown manoeuvre or key, accelerations beyond grip, a steering manoeuvre without the
        chassis data it needs.
    """
    v = _parse(spec)
    kind = v.kind
    if kind in DRIVER_KINDS:
        raise InputError(f"{kind!r} is the driver's input through the steering mechanism: "
                         "run it with ridelab.simulate (it needs the vehicle)",
                         where="maneuver")
    t = np.asarray(time, dtype=float)
    zeros = np.zeros_like(t)
    ax, ay = zeros.copy(), zeros.copy()
    if kind not in ("brake", "accelerate") and not speed > 0.0:
        raise InputError(f"manoeuvre {kind!r} needs a speed > 0 (got {speed:g} m/s): a car at "
                         "rest has no lateral acceleration", where="maneuver")
    if kind in ("brake", "accelerate"):
        if (kind == "brake") != (v["ax"] < 0):
            raise InputError(f"{kind} needs ax {'< 0' if kind == 'brake' else '> 0'}, got "
                             f"{v['ax']:g} m/s^2", where="maneuver")
        ax = _window(t, v["start"], v["ramp"], v["ax"], v.given("hold"))
    elif kind == "step-steer" and (steady := v.given("ay")) is not None:
        ay = _window(t, v["start"], v["ramp"], steady)
    elif kind in ("step-steer", "sine-steer"):
        ay = _steered(kind, t, v, speed, geom)
    elif kind == "lane-change":
        ay = _lateral_from_path(t, speed, v)
    else:  # brake-in-turn
        ay = _window(t, v["start"], v["ramp"], v["ay"])
        ax = _window(t, v["brake"], v["ramp"], v["ax"])
    v_t, ax = _speed(t, ax, speed)
    if kind == "brake-in-turn":  # the radius v0^2 / ay held while braking: a_y = v^2 / R
        ay = ay * (v_t / speed) ** 2
    worst = float(np.max(np.hypot(ax, ay)))
    if worst > mu * G:
        raise InputError(f"manoeuvre {spec!r} reaches {worst:.3g} m/s^2, beyond the grip "
                         f"limit mu g = {mu * G:.3g} m/s^2 (mu = {mu:g})", where="maneuver")
    return ManeuverInputs(spec, ax, ay, v_t)


def _steered(kind: str, t: np.ndarray, v: _Spec, speed: float,
             geom: ChassisGeometry | None) -> np.ndarray:
    if geom is None:
        raise InputError(f"{kind} with a wheel angle needs a full car (single-track model)",
                         where="maneuver")
    if v.given("angle") is None:
        raise InputError(f"{kind} needs angle=.. (wheel angle) or ay=..", where="maneuver")
    if kind == "step-steer":
        delta = v["angle"] * _onset(t, v["start"], v["ramp"])
    else:
        phase = 2 * np.pi * v["frequency"] * (t - v["start"])
        inside = (t >= v["start"]) & (phase <= 2 * np.pi * v["cycles"])
        delta = np.where(inside, v["angle"] * np.sin(phase), 0.0)
    if speed <= 0.0:
        raise InputError("steering manoeuvres need a speed > 0", where="maneuver")
    return np.asarray(lateral_response(geom, speed=speed, time=t, wheel_angle=delta)["lat.a"])


def driver_speed(spec: str, time: np.ndarray, speed: float | np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The speed profile of a driver manoeuvre and its longitudinal acceleration.

    A spec's ``ax`` [m/s^2, braking < 0] changes the speed from ``ax_start`` (its onset a
    half-cosine over ``ax_ramp``): braking or accelerating in the turn, from the constant
    ``speed``. Without ``ax`` the speed is the one given, constant or on the time grid, and
    ``a_x = v'`` (central differences).

    Parameters
    ----------
    spec : str
        a driver manoeuvre.
    time : ndarray
        uniform time grid [s].
    speed : float or ndarray
        [m/s]: constant, or one value per sample.

    Returns
    -------
    v, a_x : ndarray
        forward speed [m/s] and acceleration [m/s^2] on the grid.

    Raises
    ------
    InputError
        ``ax`` with a speed that is not one constant, a speed that reaches zero (the road
        plane's slip angles need ``v > 0``).
    """
    v = _parse(spec)
    kind = v.kind
    t = np.asarray(time, dtype=float)
    given = np.broadcast_to(np.asarray(speed, dtype=float), t.shape).astype(float)
    ax_value = float(v.given("ax") or 0.0)
    if ax_value:
        if np.ptp(given) > 0.0:
            raise InputError(f"{kind} with ax=.. sets the speed profile itself: give a constant "
                             "initial speed", where="speed")
        ax = _window(t, v["ax_start"], v["ax_ramp"], ax_value)
        vel = given[0] + np.concatenate(([0.0], np.cumsum(0.5 * (ax[1:] + ax[:-1])
                                                          * np.diff(t))))
    else:
        vel = given
        ax = np.gradient(vel, t) if t.size > 1 and np.ptp(vel) > 0.0 else np.zeros_like(t)
    if not np.all(vel > 0.0):
        k = int(np.argmax(~(vel > 0.0)))
        raise InputError(f"manoeuvre {kind!r}: the speed reaches {vel[k]:.3g} m/s at t = "
                         f"{t[k]:.3g} s; the road plane needs a speed > 0 throughout (brake "
                         "less, or end the run sooner)", where="maneuver")
    return vel, ax


def driver_input(spec: str, time: np.ndarray, *, speed: float | np.ndarray,
                 geom: ChassisGeometry, ratio: float) -> DriverInput:
    """The driver's input of a driver manoeuvre (:data:`DRIVER_KINDS`) on a time grid.

    * ``steer-step:angle=60deg[,start=1,ramp=0.15]`` — a steering-wheel angle step (ISO 7401's
      step input, its ramp ``ramp``), or ``steer-step:ay=4`` the step whose linear steady state
      is that lateral acceleration: ``delta_sw = i (l + K v^2) a_y / v^2``;
    * ``steer-sine:angle=30deg,frequency=0.5[,cycles=1,start=1]`` — a sinusoidal steering-wheel
      angle (ISO 7401's sinusoidal input);
    * ``steer-torque:torque=2[,start=1,ramp=0.2]`` — a torque step at the steering wheel [N m],
      the wheel free to turn;
    * ``driver-lane-change:offset=3.5[,preview=15,start=1,delay=0,lag=0]`` — the ISO 3888-1
      path of ``lane-change`` (its entry reached at ``start``), followed by a preview driver
      who sees the car ``delay`` [s] late and whose arms follow with the first-order lag
      ``lag`` [s] (`ridelab.maneuvers.road_plane`).

    Each also takes ``ax=..`` [m/s^2, braking < 0] with ``ax_start`` [s, 2] and ``ax_ramp``
    [s, 0.3]: braking or accelerating during the manoeuvre (`driver_speed`).

    Parameters
    ----------
    spec : str
    time : ndarray
        uniform time grid [s].
    speed : float or ndarray
        the forward speed [m/s], > 0: constant or on the time grid (`driver_speed`).
    geom : ChassisGeometry
        the car (for ``ay=``: its understeer gradient at the static cornering stiffness).
    ratio : float
        the steering ratio ``i`` [-].
    """
    from .road_plane import DriverInput
    from .steering import understeer_gradient

    v = _parse(spec)
    kind = v.kind
    if kind not in DRIVER_KINDS:
        raise InputError(f"{kind!r} is not a driver manoeuvre ({', '.join(DRIVER_KINDS)})",
                         where="maneuver")
    t = np.asarray(time, dtype=float)
    vel = np.broadcast_to(np.asarray(speed, dtype=float), t.shape)
    if not np.all(vel > 0.0):
        raise InputError(f"manoeuvre {kind!r} needs a speed > 0 (got {float(np.min(vel)):g} "
                         "m/s)", where="maneuver")
    if kind == "steer-step":
        angle, ay = v.given("angle"), v.given("ay")
        if (angle is None) == (ay is None):
            raise InputError("steer-step needs angle=.. (steering-wheel angle) or ay=.., "
                             "one of them", where="maneuver")
        if angle is None:  # ay given: the angle at the speed the step starts at
            v0 = float(np.interp(v["start"], t, vel))
            angle = ratio * (geom.wheelbase + understeer_gradient(geom) * v0**2) * \
                v["ay"] / v0**2
        return DriverInput("angle", angle * _onset(t, v["start"], v["ramp"]))
    if kind == "steer-sine":
        phase = 2 * np.pi * v["frequency"] * (t - v["start"])
        inside = (t >= v["start"]) & (phase <= 2 * np.pi * v["cycles"])
        return DriverInput("angle", np.where(inside, v["angle"] * np.sin(phase), 0.0))
    if kind == "steer-torque":
        return DriverInput("torque", v["torque"] * _onset(t, v["start"], v["ramp"]))
    path = _lane_change_path(v["offset"])
    dist = np.concatenate(([0.0], np.cumsum(0.5 * (vel[1:] + vel[:-1]) * np.diff(t))))
    start = v["start"]
    entry = float(np.interp(start, t, dist)) if start <= t[-1] \
        else float(dist[-1] + vel[-1] * (start - t[-1]))
    return DriverInput("path", path=lambda x: path(np.asarray(x) - entry), preview=v["preview"],
                       delay=v["delay"], lag=v["lag"])
