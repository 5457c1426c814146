"""Semi-active damper control: skyhook, groundhook and their hybrid, run inside the kernel.

A semi-active damper can only dissipate: its force on the body is ``-c v_rel`` with the
extension rate ``v_rel = v_b - v_w`` (`susp.rate`) and a damping coefficient c the controller
commands within [c_min, c_max] (the kernel also clips to the file's ``damping_min`` /
``damping_max`` and applies ``damper_time_constant`` as a first-order lag). With the file's
bound curves ``damping_min_curve`` / ``damping_max_curve`` (a valve's soft and firm
force-velocity characteristics) the bounds are ``F_soft(v_rel) / v_rel`` and
``F_firm(v_rel) / v_rel`` at each sample: the commanded force lies between the two curves, and
``c >= 0`` keeps it dissipative.

* **Skyhook** (Karnopp, Crosby & Harwood, *Vibration control using semi-active force
  generators*, J. Eng. Ind. 96, 1974) emulates a damper c_sky between the body and the sky,
  body force ``-c_sky v_b``. On-off: ``c = c_max`` if ``v_b v_rel > 0`` else ``c_min``;
  continuous: ``c = clip(c_sky v_b / v_rel, c_min, c_max)``.
* **Groundhook** (Valášek et al., *Extended ground-hook*, Vehicle System Dynamics 27, 1997)
  emulates a damper c_ground between the *wheel* and the ground, wheel force ``-c_ground v_w``.
  The damper pushes the wheel with ``+c v_rel``, so the sign is the opposite of skyhook's:
  on-off ``c = c_max`` if ``v_w v_rel < 0``; continuous ``c = clip(-c_ground v_w / v_rel)``.
* **Hybrid** (Ahmadian, Song & Goncalves): ``c = alpha c_skyhook + (1 - alpha) c_groundhook``,
  each part within the bounds, so alpha = 1 is skyhook and alpha = 0 groundhook.

Continuous modes guard small rates: ``|v_rel| < v_eps`` uses ``v_eps`` with the sign of
``v_rel``, so the ratio saturates at a bound instead of dividing by zero.

Measurements: the body velocity above the corner (``body.v`` of a quarter car; for a full car
the rate of ``body.z.<c>`` written with the body's heave, pitch and roll rates,
``state:body.z_dot + l_f state:body.theta_dot + d_l state:body.phi_dot``), the extension rate
``susp[.<c>].rate`` and the wheel velocity (``state:wheel[.<c>].z_dot``). A real car measures
these with accelerometers and a travel sensor; the velocities are then leaky integrals of the
accelerations, which this module does not model.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from ..elements.curves import padded
from ..errors import InputError
from ..hook import KernelController
from ..law_kinds import LAW_SEMIACTIVE, SA_CONTINUOUS, SA_ON_OFF
from ..linear import LinearModel
from ..vehicle import Vehicle
from .base import DEFAULT_SAMPLE_TIME
from .family import Family, Option, typed_option
from .nonlinear import (
    body_velocity,
    check_choice,
    check_nonnegative,
    check_positive,
    corner_output,
    design_family,
    pack_law,
    resolve_plant,
    wheel_velocity,
)

__all__ = ["FAMILY", "design_groundhook", "design_hybrid", "design_skyhook"]

Mode = Literal["on-off", "continuous"]
_MODES = {"on-off": SA_ON_OFF, "continuous": SA_CONTINUOUS}


def _bounds(where: str, given: float | None, file_value: float | None, key: str) -> float:
    value = given if given is not None else file_value
    if value is None:
        raise InputError(f"{key} is needed: give it, or design from the Vehicle (its "
                         f"suspension.damping_{key[2:]}) instead of a bare LinearModel",
                         where=where)
    return float(value)


def design_hybrid(model: Vehicle | LinearModel, *, alpha: float = 0.5,
                  mode: Mode = "continuous", c_sky: float = 2500.0, c_ground: float = 2500.0,
                  c_min: float | None = None, c_max: float | None = None,
                  v_eps: float = 1e-3, sample_time: float = DEFAULT_SAMPLE_TIME,
                  name: str = "hybrid") -> KernelController:
    """Hybrid skyhook-groundhook damping command for every semi-active corner.

    Parameters
    ----------
    model : Vehicle or LinearModel
        the vehicle; a `Vehicle` checks that the dampers are semi-active and gives their
        bounds. A bare `LinearModel` cannot tell a semi-active damper's ``act.force`` from a
        force actuator, so then ``c_min`` and ``c_max`` are required.
    alpha : float
        skyhook share, 0 (groundhook) to 1 (skyhook) [-].
    mode : {"on-off", "continuous"}
        two-state switching between the bounds, or the continuous ratio law.
    c_sky : float
        skyhook damping [N s/m] (continuous mode).
    c_ground : float
        groundhook damping [N s/m] (continuous mode).
    c_min, c_max : float, optional
        bounds of the command [N s/m]; default the file's ``damping_min``/``damping_max``,
        or its bound curves ``damping_min_curve``/``damping_max_curve`` (then the force
        stays between the soft and the firm characteristic at every rate; constants given
        here replace the curves).
    v_eps : float
        small-rate guard of the continuous law [m/s].
    sample_time : float
        [s].
    name : str
        controller name.

    Returns
    -------
    KernelController
        law ``LAW_SEMIACTIVE``; its commands are damping coefficients [N s/m].

    Raises
    ------
    InputError
        no semi-active damper, missing bounds or a bad value.
    """
    where = f"controller {name}"
    check_choice(where, "mode", mode, tuple(_MODES))
    check_nonnegative(where, c_sky=c_sky, c_ground=c_ground)
    check_positive(where, v_eps=v_eps, sample_time=sample_time)
    if not 0.0 <= alpha <= 1.0:
        raise InputError(f"alpha={alpha!r} must lie in [0, 1]", where=where)
    plant = resolve_plant(model, name, "semi-active")
    signals, blocks = [], []
    shapes: list[tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]] | None] = []
    for corner, sp in zip(plant.corners, plant.suspensions, strict=True):
        lo = _bounds(where, c_min, sp.damping_min if sp else None, "c_min")
        hi = _bounds(where, c_max, sp.damping_max if sp else None, "c_max")
        if not 0.0 <= lo <= hi:
            raise InputError(f"need 0 <= c_min <= c_max, got c_min={lo}, c_max={hi}",
                             where=where)
        rate = {corner_output(plant.model, "susp", "rate", corner): 1.0}
        signals.append([body_velocity(plant.model, corner), rate,
                        wheel_velocity(plant.model, corner)])
        blocks.append(np.array([lo, hi, c_sky, c_ground, alpha, v_eps, _MODES[mode]]))
        given = c_min is not None or c_max is not None  # constants given override the file
        shapes.append(None if given or sp is None else sp.semi_active_curves())
    width = max([0] + [x.size for pair in shapes if pair for x, _ in pair])
    for i, pair in enumerate(shapes):  # every block as long: the curves padded alike
        tail = np.zeros(1 + 4 * width)
        if pair and width:
            (xs, fs), (xf, ff) = (padded(*c, width) for c in pair)
            tail = np.concatenate([[width], xs, fs, xf, ff])
        blocks[i] = np.concatenate([blocks[i], tail])
    measurements, params = pack_law(signals, blocks)
    return KernelController(name, measurements, plant.commands, sample_time, LAW_SEMIACTIVE,
                            params, np.zeros(0))


def design_skyhook(model: Vehicle | LinearModel, *, mode: Mode = "continuous",
                   c_sky: float = 2500.0, c_min: float | None = None,
                   c_max: float | None = None, v_eps: float = 1e-3,
                   sample_time: float = DEFAULT_SAMPLE_TIME,
                   name: str = "skyhook") -> KernelController:
    """Skyhook damping command (`design_hybrid` with alpha = 1); parameters as there."""
    return design_hybrid(model, alpha=1.0, mode=mode, c_sky=c_sky, c_min=c_min, c_max=c_max,
                         v_eps=v_eps, sample_time=sample_time, name=name)


def design_groundhook(model: Vehicle | LinearModel, *, mode: Mode = "continuous",
                      c_ground: float = 2500.0, c_min: float | None = None,
                      c_max: float | None = None, v_eps: float = 1e-3,
                      sample_time: float = DEFAULT_SAMPLE_TIME,
                      name: str = "groundhook") -> KernelController:
    """Groundhook damping command (`design_hybrid` with alpha = 0); parameters as there."""
    return design_hybrid(model, alpha=0.0, mode=mode, c_ground=c_ground, c_min=c_min,
                         c_max=c_max, v_eps=v_eps, sample_time=sample_time, name=name)


def _keys(gain: str | None, alpha: bool = False) -> dict[str, Option]:
    keys = {"mode": typed_option("continuous", "continuous or on-off", tuple(_MODES))}
    if alpha:
        keys["alpha"] = typed_option(0.5, "skyhook share, 0 (groundhook) to 1 (skyhook) [-]")
    for g in (("c_sky", "c_ground") if gain is None else (gain,)):
        keys[g] = typed_option(2500.0, f"{g[2:]}hook damping of the continuous law [N s/m]")
    keys |= {
        "c_min": typed_option(None, "lower damping bound [N s/m] (default: damping_min)"),
        "c_max": typed_option(None, "upper damping bound [N s/m] (default: damping_max)"),
        "v_eps": typed_option(1e-3, "small extension-rate guard of the continuous law [m/s]"),
        "sample_time": typed_option(DEFAULT_SAMPLE_TIME, "controller sample time [s]"),
    }
    return keys


_SKY, _GROUND, _HYBRID = _keys("c_sky"), _keys("c_ground"), _keys(None, alpha=True)

#: the spec parser's entries of this module, by family name
FAMILY: dict[str, Family] = {
    "skyhook": design_family(
        "skyhook", design_skyhook, _SKY,
        "semi-active skyhook damping (comfort)"),
    "groundhook": design_family(
        "groundhook", design_groundhook, _GROUND,
        "semi-active groundhook damping (road holding)"),
    "hybrid": design_family(
        "hybrid", design_hybrid, _HYBRID,
        "semi-active skyhook/groundhook blend"),
}
