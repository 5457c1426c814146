"""Decentralised LQR/LQG: one quarter-car design per corner of a multi-corner car.

Each corner gets a quarter car built by the network from its own parameters — the sprung mass
it carries at rest (its static suspension force over g, passengers included), its wheel,
suspension and tyre — and an LQR design on it, fed back from that corner's signals only (its
body and wheel motion, or with ``feedback="lqg"`` its accelerometers and travel transducer).
The four controllers run side by side: each reads its corner and drives its actuator. Cheaper
to design and to run than the centralised design, and robust to a failed corner; blind to the
pitch and roll coupling that the centralised design exploits.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import scipy.linalg

from ..catalogue import describe, signal_name
from ..errors import InputError
from ..hook import measured_state
from ..params.vehicle import parse_vehicle
from ..units import G
from .base import DEFAULT_SAMPLE_TIME, LinearController
from .lqr import DEFAULT_ROAD_INTENSITY, default_weights, design_lqr

__all__ = ["design_decentralised_lqr", "quarter_car_of_corner"]

_FIELDS = {"suspension": ("stiffness", "damping", "actuator", "travel_limit",
                          "bump_stop_stiffness", "damping_min", "damping_max", "force_limit"),
           "wheel": ("mass",), "tire": ("stiffness", "damping", "lift_off")}


def quarter_car_of_corner(car: Any, corner: str) -> Any:
    """The quarter car of one corner, carrying the corner's static sprung load."""
    from ..vehicle import Vehicle

    c = {k.name: k for k in car.params.corners}.get(corner)
    if c is None or not corner:
        raise InputError(f"no corner {corner!r} in {car.name!r}")
    sprung = car.linear_model().static[f"susp.{corner}.static_force"] / G
    raw: dict[str, Any] = {"name": f"{car.name}, corner {corner}", "model": "quarter",
                           "body": {"mass": sprung}}
    for section, keys in _FIELDS.items():
        part = getattr(c, section)
        raw[section] = {k: getattr(part, k) for k in keys if getattr(part, k) is not None}
    return Vehicle(parse_vehicle(raw, where=f"corner {corner} of {car.name}"))


_STATES = {"state:body.z": "body.z.{c}", "state:body.z_dot": "body.v.{c}",
           "state:wheel.z": "wheel.{c}.z", "state:wheel.z_dot": "wheel.{c}.v"}


def _rename(name: str, corner: str) -> str:
    """A quarter-car signal as the same signal at a corner of the whole car."""
    if name in _STATES:
        return _STATES[name].format(c=corner)
    state = measured_state(name)
    if state is not None:
        raise InputError(f"the quarter car's state {state!r} has no counterpart at a corner")
    return signal_name(describe(name).quantity, corner=corner)  # a quarter car's: no corner


def design_decentralised_lqr(car: Any, *, weights: Mapping[str, float] | None = None,
                             force_weight: float = 1e-8, feedback: str = "state",
                             sensors: tuple[str, ...] | None = None,
                             road_intensity: float = DEFAULT_ROAD_INTENSITY,
                             sample_time: float | None = DEFAULT_SAMPLE_TIME,
                             name: str = "lqr-corners") -> LinearController:
    """LQG per corner, from each corner's own sensors, assembled into one controller.

    Parameters
    ----------
    car : Vehicle
        a half or full car with an actuator at every corner.
    weights : mapping, optional
        quarter-car output weights (``body.a``, ``susp.travel``, ``tire.defl``, ...), over
        the quarter car's `default_weights` (a weight of 0 drops that output).
    force_weight : float
        weight of each command [1/N^2].
    feedback : {"state", "lqg"}
        ``state``: each corner feeds back its own body and wheel displacement and velocity
        (``body.z.<c>``, ``body.v.<c>``, ``wheel.<c>.z``, ``wheel.<c>.v``, relative to the road
        through ``tire.<c>.defl``); ``lqg``: a Kalman filter per corner from its sensors.
        Each corner's filter and regulator assume a quarter car; on the sedan the four corner
        controllers together have a slow real mode (0.6 to 1.4 1/s for every sensor set and
        road intensity tried) that lives in the controllers' own states, the four corners in
        phase, and the whole car does not stabilise it: the closed-loop check refuses it, and
        ``state`` is the default.
    sensors : tuple of str, optional
        with ``lqg``, the quarter-car outputs each corner measures (default ``body.a``,
        ``wheel.a``, ``susp.travel``).
    road_intensity : float
        with ``lqg``, the estimator's road-velocity intensity [m^2/s].
    """
    corners = [c.name for c in car.params.corners]
    if len(corners) < 2:
        raise InputError("a decentralised design needs a car with several corners")
    parts = []
    for corner in corners:
        q = quarter_car_of_corner(car, corner).linear_model()
        for key in weights or {}:
            q.output_index(key)  # a weight names a quarter-car output
        w = {k: v for k, v in {**default_weights(q), **(weights or {})}.items() if v > 0.0}
        measured = (sensors or ("body.a", "wheel.a", "susp.travel")) if feedback == "lqg" \
            else None
        d = design_lqr(q, weights=w, force_weight=force_weight, sensors=measured,
                       road_intensity=road_intensity, sample_time=sample_time)
        assert isinstance(d.controller, LinearController)  # a continuous design
        parts.append((corner, d.controller))
    meas = tuple(_rename(m, c) for c, k in parts for m in k.measurements)
    cmds = tuple(_rename(u, c) for c, k in parts for u in k.commands)
    A = scipy.linalg.block_diag(*[k.A for _, k in parts])
    B = scipy.linalg.block_diag(*[k.B for _, k in parts])
    C = scipy.linalg.block_diag(*[k.C for _, k in parts])
    D = scipy.linalg.block_diag(*[k.D for _, k in parts])
    model = car.linear_model()
    for m in meas:
        model.output_index(m)
    for u in cmds:
        model.input_index(u)
    return LinearController(name, A, B, C, np.asarray(D), meas, cmds, sample_time,
                            {"family": "lqr", "layout": "corners", "feedback": feedback,
                             "corners": corners})
