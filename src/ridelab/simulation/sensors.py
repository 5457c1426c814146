"""Sensors in simulation: the road ahead of the car, and noise and bias on what a controller reads.

**Look-ahead.** A preview controller (``preview:distance=L``) reads the road height a distance
L ahead of the front axle on each wheel track: ``road.<t>.ahead`` [m] (``t`` = ``l`` or ``r``),
``road.ahead`` on a vehicle with one track (quarter car, pitch half car). It is sampled where
the wheel inputs are made, from the road the run saw (`ridelab.roads.WheelInputs.road`), at the
front wheel's road position plus L on that track; the road velocity there is not read (the
controller differences its samples).

**Noise and bias.** A sensors spec (`parse_sensors`) gives a standard deviation and a bias for
the measurements whose names match a pattern (``fnmatch``: ``body.*.a``, ``road.*.ahead``,
``state:*``). Each such measurement ``m`` is read through ``sensor.<m>`` = m + noise, where
the noise ``sensor.<m>.noise`` is Gaussian and white at the controller's samples (independent
from sample to sample and between sensors, held between samples) plus the constant bias, drawn
from ``numpy.random.default_rng(seed)``: the same seed gives the same noise. (A ``state:``
measurement's ``:`` becomes ``.`` in these names.)

Both enter the model as exogenous inputs ``road.<t>.ahead`` and ``sensor.<m>.noise`` with no
effect on the dynamics (zero columns of B) and as outputs (feedthrough): the closed loop's
physics is unchanged, the histories are stored with the run, and every other path of the
simulation (the kernel, signals, metrics) needs nothing new.
"""

from __future__ import annotations

import dataclasses
import fnmatch
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..catalogue import describe
from ..errors import InputError
from ..hook import measured_state
from ..linear import LinearModel

__all__ = ["Sensors", "ahead_name", "equip", "is_look_ahead", "look_ahead", "parse_sensors",
           "sensor_name"]


@dataclass(frozen=True)
class Sensors:
    """Noise and bias of the measurements a controller reads (module docstring).

    Attributes
    ----------
    noise : tuple of (str, float)
        (pattern, standard deviation [the measurement's unit]); the first matching pattern
        applies.
    bias : tuple of (str, float)
        (pattern, constant offset [the measurement's unit]).
    seed : int
        seed of the noise.
    """

    noise: tuple[tuple[str, float], ...] = ()
    bias: tuple[tuple[str, float], ...] = ()
    seed: int = 0

    def of(self, measurement: str) -> tuple[float, float]:
        """(standard deviation, bias) of a measurement [its unit]; (0, 0) when none matches.

        Parameters
        ----------
        measurement : str
            a model output or ``state:<name>``.
        """
        def first(pairs: tuple[tuple[str, float], ...]) -> float:
            return next((v for p, v in pairs if fnmatch.fnmatchcase(measurement, p)), 0.0)

        return first(self.noise), first(self.bias)

    @property
    def spec(self) -> str:
        """The spec text (`parse_sensors` reads it back)."""
        items = [f"noise.{p}={v:g}" for p, v in self.noise] + \
            [f"bias.{p}={v:g}" for p, v in self.bias]
        return ",".join([*items, f"seed={self.seed}"])


def parse_sensors(text: str | Sensors | None) -> Sensors | None:
    """A sensors spec: ``noise.<pattern>=STD``, ``bias.<pattern>=B``, ``seed=N``, comma-separated.

    Example: ``noise.body.*.a=0.05,noise.road.*.ahead=2e-3,bias.road.*.ahead=1e-3,seed=7``
    (standard deviations and biases in the unit of the measurement: m/s^2, m, ...).

    Parameters
    ----------
    text : str, Sensors or None
        the spec (None or ``""``: ideal sensors).

    Raises
    ------
    InputError
        an item that is not ``key=value``, a key other than these three, a value that is not a
        number, a negative standard deviation, a pattern given twice.
    """
    if text is None or isinstance(text, Sensors):
        return text
    where = f"sensors {text!r}"
    noise: dict[str, float] = {}
    bias: dict[str, float] = {}
    seed = 0
    for item in filter(None, (part.strip() for part in text.split(","))):
        key, sep, value = (s.strip() for s in item.partition("="))
        kind, _, pattern = key.partition(".")
        if not sep or not value or (kind in ("noise", "bias") and not pattern) or (
                kind not in ("noise", "bias") and key != "seed"):
            raise InputError(f"{item!r} is not noise.<pattern>=STD, bias.<pattern>=VALUE or "
                             "seed=N", where=where)
        if key == "seed":
            try:
                seed = int(value)
            except ValueError:
                raise InputError(f"seed={value!r} is not an integer", where=where) from None
            if seed < 0:
                raise InputError(f"seed={seed} must be >= 0", where=where)
            continue
        try:
            number = float(value)
        except ValueError:
            raise InputError(f"{key}={value!r} is not a number", where=where) from None
        table = noise if kind == "noise" else bias
        if not np.isfinite(number) or (kind == "noise" and number < 0.0):
            raise InputError(f"{key}={value}: a standard deviation must be finite and >= 0, "
                             "a bias finite", where=where)
        if pattern in table:
            raise InputError(f"{key} given twice", where=where)
        table[pattern] = number
    return Sensors(tuple(noise.items()), tuple(bias.items()), seed)


def ahead_name(track: str) -> str:
    """``road.<track>.ahead``, or ``road.ahead`` for the one track of a single-track vehicle.

    Parameters
    ----------
    track : str
        ``l``, ``r`` or ``""``.
    """
    return f"road.{track}.ahead" if track else "road.ahead"


def is_look_ahead(measurement: str) -> bool:
    """Whether a controller's measurement is a look-ahead road height (``road.<track>.ahead``,
    ``road.ahead``): a signal the run adds, so not in the model's catalogue, and read as
    `ridelab.catalogue.describe` reads a name.

    Parameters
    ----------
    measurement : str
        a measurement a controller declares.
    """
    return describe(measurement).quantity == "road.ahead"


def sensor_name(measurement: str) -> str:
    """The noisy reading of a measurement: ``body.fl.a`` -> ``sensor.body.fl.a``,
    ``state:body.z`` -> ``sensor.state.body.z``.

    Parameters
    ----------
    measurement : str
        a model output or ``state:<name>``.
    """
    return "sensor." + measurement.replace(":", ".")


def look_ahead(inputs: Any, wheels: Sequence[Any], distance: float,
               names: Sequence[str]) -> dict[str, np.ndarray]:
    """The road height ``road.<t>.ahead`` a distance ahead of the front axle on each track.

    Parameters
    ----------
    inputs : WheelInputs
        the run's wheel inputs (their road and the wheels' road positions).
    wheels : sequence of WheelPosition
        the vehicle's wheels, in the order of ``inputs``.
    distance : float
        look-ahead distance L ahead of the foremost wheel [m], >= 0.
    names : sequence of str
        the ``road.*.ahead`` signals wanted.

    Returns
    -------
    dict
        name -> height history on the run's time grid [m].

    Raises
    ------
    InputError
        a name for a track the vehicle has no wheel on.
    """
    road = inputs.road
    front = max(w.x for w in wheels)
    two = len({w.track for w in wheels}) > 1
    out = {}
    for name in names:
        track = describe(name).corner  # road.<track>.ahead, road.ahead: ""
        side = {"l": "left", "r": "right", "": None}.get(track)
        rows = [i for i, w in enumerate(wheels) if (side is None or w.track == side)]
        if not rows or (track and not two) or (not track and two):
            tracks = "l, r" if two else "one track: road.ahead"
            raise InputError(f"{name!r}: the vehicle has no such wheel track ({tracks})",
                             where="sensors")
        lead = max(rows, key=lambda i: wheels[i].x)
        x = inputs.position[lead] + (front - wheels[lead].x) + distance
        z, _ = road.profile(x, track=wheels[lead].track)
        out[name] = np.ascontiguousarray(z, dtype=float)
    return out


def _augment(model: LinearModel, inputs: Sequence[str], outputs: Sequence[tuple[str, np.ndarray,
             np.ndarray, str]]) -> LinearModel:
    """The model with exogenous inputs that do not act on the dynamics and outputs
    ``(name, C row, D row over the new inputs, unit)``."""
    nx, nu = model.A.shape[0], len(model.inputs)
    ni, no = len(inputs), len(outputs)
    B = np.hstack([model.B, np.zeros((nx, ni))])
    C = np.vstack([model.C, *(c[None, :] for _, c, _, _ in outputs)]) if no else model.C
    D = np.hstack([model.D, np.zeros((model.D.shape[0], ni))])
    if no:
        D = np.vstack([D, np.array([d for _, _, d, _ in outputs]).reshape(no, nu + ni)])
    units = dict(model.units)
    units.update({name: unit for name, _, _, unit in outputs})
    catalogue = model.catalogue.extended(  # the model's elements stay (lift-off, stops)
        [*(describe(name, unit, "output") for name, _, _, unit in outputs),
         *(describe(name, units.get(name, ""), "input") for name in inputs)])
    return LinearModel(model.A, B, C, D, model.states, (*model.inputs, *inputs),
                       (*model.outputs, *(o[0] for o in outputs)), units, model.name,
                       model.assembly, model.static, catalogue)


def _unit(model: LinearModel, measurement: str) -> str:
    state = measured_state(measurement)
    if state is not None:
        return model.units.get(state, "")
    return model.units.get(measurement, "m" if is_look_ahead(measurement) else "")


def equip(model: LinearModel, controller: Any, exogenous: Mapping[str, np.ndarray],
          sensors: Sensors | None, time: np.ndarray) -> tuple[LinearModel, Any,
                                                               dict[str, np.ndarray]]:
    """The model, controller and inputs of a run with look-ahead and noisy sensors.

    Parameters
    ----------
    model : LinearModel
        the simulation model.
    controller : KernelController or other
        a controller in the kernel's form; other controllers pass through unchanged.
    exogenous : mapping
        the run's exogenous inputs, with any ``road.*.ahead`` the controller reads [m].
    sensors : Sensors or None
        noise and bias (None: ideal).
    time : ndarray
        the run's time grid [s].

    Returns
    -------
    model, controller, exogenous
        with the ``road.*.ahead`` and ``sensor.*`` inputs and outputs added, and the
        controller reading ``sensor.<m>`` for each noisy measurement ``m``.
    """
    from ..hook import KernelController

    measurements = getattr(controller, "measurements", ())
    if not isinstance(controller, KernelController) or not measurements:
        return model, controller, dict(exogenous)
    exo = dict(exogenous)
    ahead = [m for m in measurements if is_look_ahead(m) and m not in model.outputs]
    new_inputs = list(ahead)
    rows: list[tuple[str, np.ndarray, np.ndarray, str]] = []
    width = len(model.inputs) + len(ahead)
    for name in ahead:
        if name not in exo:
            raise InputError(f"controller {controller.name!r} reads {name!r}, which this run "
                             "does not give", where=controller.name)
        d = np.zeros(width)
        d[len(model.inputs) + ahead.index(name)] = 1.0
        rows.append((name, np.zeros(model.A.shape[0]), d, "m"))
    noisy = [(m, *sensors.of(m)) for m in measurements] if sensors else []
    noisy = [(m, s, b) for m, s, b in noisy if s or b]
    if not noisy:
        if not ahead:
            return model, controller, exo
        return _augment(model, new_inputs, rows), controller, exo
    every = max(1, round(controller.sample_time / float(time[1] - time[0])))
    samples = -(-time.size // every)
    rng = np.random.default_rng(sensors.seed if sensors else 0)
    draws = rng.standard_normal((samples, len(noisy)))
    width += len(noisy)
    rows = [(n, c, np.concatenate([d, np.zeros(len(noisy))]), u) for n, c, d, u in rows]
    renamed = dict.fromkeys(measurements, "")
    for j, (m, std, bias) in enumerate(noisy):
        name = sensor_name(m)
        new_inputs.append(name + ".noise")
        exo[name + ".noise"] = np.repeat(std * draws[:, j] + bias, every)[: time.size].copy()
        state = measured_state(m)
        if state is not None:
            c = np.zeros(model.A.shape[0])
            c[model.states.index(state)] = 1.0
            d = np.zeros(width)
        elif m in model.outputs:
            i = model.output_index(m)
            c = model.C[i].copy()
            d = np.concatenate([model.D[i], np.zeros(width - len(model.inputs))])
        else:  # a road.*.ahead reading added above
            c = np.zeros(model.A.shape[0])
            d = np.zeros(width)
            d[len(model.inputs) + ahead.index(m)] = 1.0
        d[width - len(noisy) + j] = 1.0
        rows.append((name, c, d, _unit(model, m)))
        renamed[m] = name
    equipped = dataclasses.replace(
        controller, measurements=tuple(renamed[m] or m for m in measurements))
    return _augment(model, new_inputs, rows), equipped, exo
