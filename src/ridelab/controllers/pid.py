"""PID control of each actuated corner, run inside the compiled kernel.

The law (`ridelab.simulation.laws.pid_step`, discrete at the sample time ``Ts``)::

    e = r - y
    u = sat(kp e + I + D),   sat(v) = clip(v, -u_max, u_max)
    D_k = (tau_d D_{k-1} - kd (y_k - y_{k-1})) / (tau_d + Ts)     (derivative of y, filtered)
    I_{k+1} = I_k + Ts (ki e_k + (u_sat - u_raw) / T_t)            (back-calculation)

The derivative acts on the measurement, not on the error, so a set-point step gives no kick;
its first-order filter ``kd s / (tau_d s + 1)`` is discretised by backward Euler. Anti-windup
is back-calculation (tracking time ``T_t``, default ``sqrt(T_i T_d)`` after Åström & Hägglund,
*Advanced PID Control*, 2006), clamping (conditional integration: the integral stops while the
output is saturated and the error would drive it further), or none.

`design_pid` builds the controller; `FAMILY` is its entry for the controller-spec parser
(``pid:key=value,...``). The parts it shares with the other nonlinear families (plant
resolution, signal rows, parameter packing, spec entries) are in
`ridelab.controllers.nonlinear`.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from ..errors import InputError
from ..hook import KernelController
from ..law_kinds import AW_BACK, AW_CLAMP, AW_NONE, LAW_PID, PID_STATES
from ..linear import LinearModel
from ..vehicle import Vehicle
from .base import DEFAULT_SAMPLE_TIME
from .family import Family, typed_option
from .nonlinear import (
    Signal,
    body_velocity,
    check_choice,
    check_nonnegative,
    check_positive,
    corner_output,
    design_family,
    force_limit,
    pack_law,
    resolve_plant,
)

__all__ = ["FAMILY", "design_pid"]

AntiWindup = Literal["back-calculation", "clamping", "none"]
_ANTI_WINDUP = {"none": AW_NONE, "back-calculation": AW_BACK, "clamping": AW_CLAMP}


_MEASURED = ("body.z", "body.v", "susp.travel")


def _measured(model: LinearModel, measurement: str, corner: str) -> Signal:
    if measurement == "body.v":
        return body_velocity(model, corner)
    if measurement in _MEASURED:
        part, _, qty = measurement.partition(".")  # a quantity of _MEASURED: part.what
        return {corner_output(model, part, qty, corner): 1.0}
    return {model.outputs[model.output_index(measurement)]: 1.0}


def _tracking_time(kp: float, ki: float, kd: float, given: float | None) -> float:
    if given is not None:
        return given
    if kp > 0.0 and ki > 0.0 and kd > 0.0:
        return math.sqrt((kp / ki) * (kd / kp))
    return kp / ki if kp > 0.0 and ki > 0.0 else 0.1


def design_pid(model: Vehicle | LinearModel, *, measurement: str = "body.v",
               set_point: float = 0.0, kp: float = 3000.0, ki: float = 1000.0,
               kd: float = 30.0, derivative_time: float = 5e-3,
               u_max: float | None = None, anti_windup: AntiWindup = "back-calculation",
               tracking_time: float | None = None,
               sample_time: float = DEFAULT_SAMPLE_TIME, name: str = "pid") -> KernelController:
    """A PID regulator of one signal per actuated corner, as a kernel law.

    Parameters
    ----------
    model : Vehicle or LinearModel
        the vehicle (a `Vehicle` checks the actuator kind and gives the ``force_limit``).
    measurement : str
        ``body.v`` (vertical body velocity above each corner [m/s], default), ``body.z`` (body
        displacement above each corner [m]), ``susp.travel`` [m], or any output name of a
        one-corner model.
    set_point : float
        r [unit of the measurement]; 0 makes a regulator around static equilibrium.
    kp : float
        proportional gain [N per unit of the measurement]; on ``body.v`` the default
        3000 N s/m is a skyhook damper.
    ki : float
        integral gain [N per unit s]; on ``body.v`` the default 1000 N/m is a soft "sky
        spring" (a sixteenth of the MathWorks car's suspension spring), weak enough to let
        the body follow the road's long waves within the stroke.
    kd : float
        derivative gain [N s per unit]; on ``body.v`` the default 30 kg feeds back the body
        acceleration (an apparent extra body mass).
    derivative_time : float
        time constant tau_d of the derivative's first-order filter [s].
    u_max : float, optional
        command limit [N]; default the file's ``force_limit``, else none.
    anti_windup : {"back-calculation", "clamping", "none"}
        how the integral is kept from winding up while the command saturates.
    tracking_time : float, optional
        back-calculation time constant T_t [s] (default sqrt(T_i T_d), T_i = kp/ki,
        T_d = kd/kp).
    sample_time : float
        [s], a multiple of the simulation step.
    name : str
        controller name.

    Returns
    -------
    KernelController
        law ``LAW_PID``, one command per force actuator.

    Raises
    ------
    InputError
        no force actuator (a velocity actuator is refused: the gains are in N), an unknown
        measurement or a bad value.
    """
    where = f"controller {name}"
    check_nonnegative(where, kp=kp, ki=ki, kd=kd)
    check_positive(where, derivative_time=derivative_time, sample_time=sample_time,
                   u_max=u_max, tracking_time=tracking_time)
    check_choice(where, "anti_windup", anti_windup, tuple(_ANTI_WINDUP))
    if not math.isfinite(set_point):
        raise InputError(f"set_point={set_point!r} must be finite", where=where)
    # the gains are forces per unit of the measurement: a velocity (low-bandwidth) actuator,
    # commanded in m/s, would take them as m/s per unit (kp = 3000 would be 3000 m/s per m/s)
    plant = resolve_plant(model, name, "force")
    tt = _tracking_time(kp, ki, kd, tracking_time)
    signals, blocks = [], []
    for corner, limit in zip(plant.corners, force_limit(plant, u_max), strict=True):
        try:
            signals.append([_measured(plant.model, measurement, corner)])
        except InputError as exc:
            raise InputError(f"measurement={measurement!r}: {exc}", where=where) from None
        blocks.append(np.array([set_point, kp, ki, kd, derivative_time, limit,
                                _ANTI_WINDUP[anti_windup], tt, sample_time]))
    measurements, params = pack_law(signals, blocks)
    return KernelController(name, measurements, plant.commands, sample_time, LAW_PID, params,
                            np.zeros(PID_STATES * len(plant.corners)))


_PID_KEYS = {
    "measurement": typed_option("body.v", "the regulated signal: body.v, body.z or susp.travel"),
    "set_point": typed_option(0.0, "set point r [unit of the measurement]"),
    "kp": typed_option(3000.0, "proportional gain [N per unit]"),
    "ki": typed_option(1000.0, "integral gain [N per unit s]"),
    "kd": typed_option(30.0, "derivative gain [N s per unit]"),
    "derivative_time": typed_option(5e-3, "derivative filter time constant [s]"),
    "u_max": typed_option(None, "command limit [N] (default: the file's force_limit)"),
    "anti_windup": typed_option("back-calculation", "integrator anti-windup",
                             tuple(_ANTI_WINDUP)),
    "tracking_time": typed_option(None, "back-calculation time constant [s]"),
    "sample_time": typed_option(DEFAULT_SAMPLE_TIME, "controller sample time [s]"),
}

#: the spec parser's entries of this module, by family name
FAMILY: dict[str, Family] = {
    "pid": design_family(
        "pid", design_pid, _PID_KEYS,
        "PID on body velocity per corner, filtered D, anti-windup"),
}
