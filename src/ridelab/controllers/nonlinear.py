"""What a compiled-kernel (nonlinear) controller family is built from.

A nonlinear family is a design function ``design(model, *, ...) -> KernelController`` plus a
`Family` entry in its module's ``FAMILY`` that the controller-spec registry collects
(`ridelab.controllers.spec`). This module holds the parts those families share; the families
themselves live in `ridelab.controllers.semiactive`, ``pid``, ``sliding`` and ``fuzzy``.

The plant
    `resolve_plant` picks the corners a family can drive (`Plant`): the actuators of the
    needed kind (`ActuatorNeed`) and, from a `Vehicle`, their suspension parameters.
Signals
    a law sees derived signals, each a weighted sum of measurements (`Signal`):
    `corner_output` names a corner's output, `derivative_signal` turns a displacement output
    into its rate as a combination of state measurements, `body_velocity` and
    `wheel_velocity` are the two rates the families use.
Packing
    `pack_law` lays out the measurements and the parameter vector of a law in the shared
    format of `ridelab.simulation.laws` (header, mixing matrix ``W``, per-corner blocks).
Spec entries
    `design_family` makes the spec parser's `ridelab.controllers.family.Family` of a design
    function (its keys declared with `ridelab.controllers.family.typed_option`).
Checks
    `check_positive`, `check_nonnegative` and `check_choice` raise `InputError` on bad
    design arguments; `force_limit` gives each corner's command limit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ..catalogue import signal_name
from ..errors import InputError
from ..hook import KernelController, state_measurement
from ..law_kinds import HEADER
from ..linear import LinearModel
from ..params.schema import SuspensionParams
from ..vehicle import Vehicle
from .family import Family, Option

__all__ = [
    "ActuatorNeed",
    "Plant",
    "Signal",
    "body_velocity",
    "check_choice",
    "check_nonnegative",
    "check_positive",
    "corner_output",
    "derivative_signal",
    "design_family",
    "force_limit",
    "pack_law",
    "resolve_plant",
    "wheel_velocity",
]

#: a derived signal: measurement name -> weight; the law sees ``sum(weight * measurement)``
Signal = Mapping[str, float]

ActuatorNeed = Literal["semi-active", "force", "active"]


# -- the plant a nonlinear controller drives -------------------------------------------------
@dataclass(frozen=True)
class Plant:
    """The model a nonlinear controller is designed for, and the corners it drives.

    Attributes
    ----------
    model : LinearModel
        the vehicle's linear model (measurement rows, quarter-car data).
    corners : tuple of str
        location tags of the driven actuators (``""`` for a quarter car, ``fl`` ...).
    commands : tuple of str
        the driven actuator inputs, one per corner (``act.force``, ``act.fl.force`` ...).
    suspensions : tuple of SuspensionParams or None
        each corner's suspension from the vehicle file (damping bounds, actuator delay and
        bandwidth, force limit); None when only a `LinearModel` was given.
    """

    model: LinearModel
    corners: tuple[str, ...]
    commands: tuple[str, ...]
    suspensions: tuple[SuspensionParams | None, ...]

    @property
    def known(self) -> bool:
        """True when the vehicle file's parameters are known."""
        return all(s is not None for s in self.suspensions)


def _tag(model: LinearModel, command: str) -> str:
    """The corner of an actuator input (``""`` for a one-corner model)."""
    signal = model.catalogue.signal(command, "input")
    return signal.corner if signal is not None else ""


_NEEDS = {"semi-active": ("semi-active",), "force": ("force",), "active": ("force", "velocity")}
_WHAT = {"semi-active": "semi-active damper", "force": "force actuator",
         "active": "force or velocity actuator"}


def resolve_plant(car: Vehicle | LinearModel, family: str, need: ActuatorNeed) -> Plant:
    """The corners a family can drive on a vehicle (or a bare model).

    Parameters
    ----------
    car : Vehicle or LinearModel
        a `Vehicle` tells each actuator's kind (force, velocity, semi-active) and its file
        parameters; a bare `LinearModel` only has input names, so a force input of a
        semi-active damper cannot be told from an active force actuator.
    family : str
        family name, for messages.
    need : {"semi-active", "force", "active"}
        semi-active damper, force actuator, or force or velocity actuator.

    Returns
    -------
    Plant
        only the corners with the needed kind (e.g. the semi-active front of a car whose
        rear is passive).

    Raises
    ------
    InputError
        no actuator of the needed kind.
    """
    where = f"controller {family}"
    model = car.linear_model() if isinstance(car, Vehicle) else car
    actuators = model.inputs_of_kind("actuator")
    if not actuators:
        raise InputError(f"{family} needs a {_WHAT[need]}, but {model.name or 'the model'} has "
                         "no actuator (set suspension.actuator in the vehicle file)", where=where)
    if not isinstance(car, Vehicle):
        if need != "active":
            actuators = model.catalogue.names("act.force", kind="input")
        if not actuators:
            raise InputError(f"{family} needs a {_WHAT[need]} (an act.*.force input); the "
                             f"model has {', '.join(model.inputs_of_kind('actuator'))}",
                             where=where)
        return Plant(model, tuple(_tag(model, a) for a in actuators), actuators,
                     (None,) * len(actuators))
    by_name = {c.name: c.suspension for c in car.params.corners}
    chosen = [a for a in actuators if by_name[_tag(model, a)].actuator in _NEEDS[need]]
    if not chosen:
        kinds = ", ".join(sorted({by_name[_tag(model, a)].actuator for a in actuators}))
        raise InputError(f"{family} needs a {_WHAT[need]}, but {car.name} has actuator "
                         f"{kinds} (suspension.actuator in the vehicle file)", where=where)
    return Plant(model, tuple(_tag(model, a) for a in chosen), tuple(chosen),
                 tuple(by_name[_tag(model, a)] for a in chosen))


# -- signals ---------------------------------------------------------------------------------
def corner_output(model: LinearModel, part: str, quantity: str, corner: str) -> str:
    """The output of a quantity at a corner (the model's catalogue): ``susp.fl.travel`` for
    ``susp``, ``travel``, ``fl``; ``body.a.fl`` for ``body``, ``a``, ``fl``.

    Raises
    ------
    InputError
        the model has no such output.
    """
    found = model.catalogue.names(f"{part}.{quantity}", kind="output", corner=corner)
    if not found:
        raise InputError("the model has no output "
                         f"{signal_name(f'{part}.{quantity}', corner=corner)}")
    return found[0]


def derivative_signal(model: LinearModel, output: str) -> Signal:
    """The time derivative of a displacement output as a combination of state measurements.

    ``d/dt (C_i x) = C_i A x`` when the output has no input feedthrough and ``C_i B = 0``
    (a position), e.g. the body velocity above a corner of a full car
    ``z_b,fl' = z' + l_f theta' + d_l phi'``.

    Raises
    ------
    InputError
        the output is not a pure function of the position states.
    """
    i = model.output_index(output)
    if np.any(model.D[i] != 0.0) or np.any(np.abs(model.C[i] @ model.B) > 1e-12):
        raise InputError(f"{output!r} is not a displacement output: its rate is not a state "
                         "combination")
    row = model.C[i] @ model.A
    return {state_measurement(model.states[j]): float(row[j])
            for j in np.flatnonzero(np.abs(row) > 1e-12 * np.max(np.abs(row)))}


def body_velocity(model: LinearModel, corner: str) -> Signal:
    """Vertical body velocity above a corner [m/s]: ``body.v`` (quarter cars) or
    ``body.v.<c>`` when the model has it, else the rate of ``body.z.<c>`` from the states."""
    try:
        return {corner_output(model, "body", "v", corner): 1.0}
    except InputError:
        return derivative_signal(model, corner_output(model, "body", "z", corner))


def wheel_velocity(model: LinearModel, corner: str) -> Signal:
    """Vertical wheel velocity of a corner [m/s], the rate of ``wheel[.<c>].z``."""
    return derivative_signal(model, corner_output(model, "wheel", "z", corner))


def pack_law(signals: Sequence[Sequence[Signal]],
             blocks: Sequence[np.ndarray]) -> tuple[tuple[str, ...], np.ndarray]:
    """Measurements and packed parameters of a nonlinear law (`ridelab.simulation.laws`).

    Parameters
    ----------
    signals : sequence (one per corner) of sequences of Signal
        each corner's derived signals, the same number for every corner.
    blocks : sequence of ndarray
        each corner's parameter block, the same length for every corner.

    Returns
    -------
    measurements : tuple of str
        the union of the measurement names, in first-use order.
    params : ndarray
        ``[n_corners, ny, n_signals, block_length, W (row-major), blocks...]``.
    """
    names: list[str] = []
    for corner in signals:
        for sig in corner:
            names += [m for m in sig if m not in names]
    rows = [[sig.get(m, 0.0) for m in names] for corner in signals for sig in corner]
    ns = len(signals[0]) if signals else 0
    blk = len(blocks[0]) if blocks else 0
    head = np.array([len(signals), len(names), ns, blk], float)
    assert head.size == HEADER
    W = np.array(rows, float).reshape(len(rows), len(names))
    flat = np.concatenate([np.ravel(b) for b in blocks]) if blocks else np.zeros(0)
    return tuple(names), np.concatenate([head, W.ravel(), flat])


# -- families for the controller-spec parser -------------------------------------------------
def design_family(name: str, design: Callable[..., KernelController],
                  keys: Mapping[str, Option], summary: str,
                  fixed: Mapping[str, Any] | None = None) -> Family:
    """The `Family` of a design function ``design(car, **keys) -> KernelController``.

    Parameters
    ----------
    name : str
        the word before the colon: ``skyhook``.
    design : callable
        called with the vehicle (or model) and every key's value, defaults filled in.
    keys : mapping of str to Option
        the accepted keys (`ridelab.controllers.family.typed_option`).
    summary : str
        one line for listings.
    fixed : mapping, optional
        keyword arguments always passed to `design` (``alpha=1`` for skyhook).
    """
    def build(car: Vehicle | LinearModel, values: Mapping[str, Any]) -> KernelController:
        return design(car, **values, **(fixed or {}))

    return Family(name, build, keys, summary, wants_vehicle=True)


def check_positive(where: str, **values: float | None) -> None:
    """`InputError` unless every given value is a finite number > 0 (None is skipped)."""
    for key, value in values.items():
        if value is not None and not (isinstance(value, int | float) and value > 0.0
                                      and math.isfinite(value)):
            raise InputError(f"{key}={value!r} must be a finite number > 0", where=where)


def check_nonnegative(where: str, **values: float) -> None:
    """`InputError` unless every value is a finite number >= 0."""
    for key, value in values.items():
        if not (isinstance(value, int | float) and value >= 0.0 and math.isfinite(value)):
            raise InputError(f"{key}={value!r} must be a finite number >= 0", where=where)


def check_choice(where: str, key: str, value: str, choices: Sequence[str]) -> None:
    """`InputError` unless ``value`` is one of ``choices``."""
    if value not in choices:
        raise InputError(f"{key}={value!r} is not one of {', '.join(choices)}", where=where)


def force_limit(plant: Plant, u_max: float | None) -> list[float]:
    """Each corner's command limit: ``u_max``, else the file's ``force_limit`` [N] (the
    ``velocity_limit`` [m/s] of a velocity actuator), else inf."""
    if u_max is not None:
        return [float(u_max)] * len(plant.corners)
    limits = []
    for s in plant.suspensions:
        limit = None if s is None else (s.velocity_limit if s.actuator == "velocity"
                                        else s.force_limit)
        limits.append(limit or math.inf)
    return limits
