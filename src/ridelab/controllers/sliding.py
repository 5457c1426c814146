"""Proportional-integral sliding-mode control (PISMC) of each corner, run inside the kernel.

After Sam, Osman & Ghani, *A class of proportional-integral sliding mode control with
application to active suspension system* (Systems & Control Letters 51, 2004), reviewed by
Youb et al. (2010). Each actuated corner is treated as a quarter car with state
``x = [z_b, z_w, z_b', z_w']`` (`QuarterCar`, read off the vehicle's model), input the
actuator force u and the road as an unknown disturbance:

    x' = A x + B u + E z_r
    sigma = C x - ∫ (C A - C B K) x dt                                 (sliding surface)
    sigma' = C B (u + K x) + C E z_r
    u = -K x - (C B)^-1 rho sat(sigma / phi)                            (control)

K places the eigenvalues of ``A - B K`` at the desired closed-loop poles
(`scipy.signal.place_poles`); on the surface (sigma = 0) the equivalent control is
``u_eq = -K x`` and the corner moves with those poles. The integral term gives the surface one
more degree of freedom and starts it at sigma(0) = 0, so there is no reaching phase from
equilibrium. ``C`` is the design parameter, always scaled to ``C B = 1`` so that sigma is an
impulse [N s], rho [N] the switching gain and phi [N s] the boundary layer that replaces
``sign`` by a saturation against chattering. The default ``C ∝ [0, 0, 1, 0]`` (the body's
momentum) has ``C E = 0``: the road, which enters only the wheel's equation, does not drive
sigma, so the switching term acts on model error alone (the other corners of a full car, bump
stops, tyre lift-off, a seat, a wrong mass). ``C ∝ B'``, the textbook choice, projects most
of the road force onto the body and costs comfort.

Default poles keep each open-loop mode's natural frequency, with damping ratio
``body_damping`` (0.7) for the body mode and ``wheel_damping`` (0.1) for wheel hop. Lowering
the wheel-hop damping below the passive car's (0.15 for the MathWorks car) is what buys
comfort: the feedback then cancels part of the passive damper's transmission of the wheel's
velocity, at the price of a larger dynamic tyre load.

The law reads the four states (full-state feedback: ``body.z[.<c>]``, ``wheel[.<c>].z`` and
their rates from ``state:`` measurements). A real car measures accelerations and travel and
needs an estimator for them (the LQG filter of `ridelab.controllers.lqr`, or the observer of
`ridelab.controllers.fuzzy`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ComputationError, InputError
from ..hook import KernelController
from ..law_kinds import LAW_SMC
from ..linear import LinearModel
from ..network import Network
from ..vehicle import Vehicle
from .base import DEFAULT_SAMPLE_TIME
from .family import Family, typed_option
from .nonlinear import (
    body_velocity,
    check_positive,
    corner_output,
    design_family,
    force_limit,
    pack_law,
    resolve_plant,
    wheel_velocity,
)

__all__ = ["FAMILY", "QuarterCar", "SlidingDesign", "design_smc", "pismc_gains",
           "quarter_car"]


@dataclass(frozen=True)
class QuarterCar:
    """The quarter car seen by one corner's actuator (rates at the wheel).

    Attributes
    ----------
    body_mass : float
        sprung mass felt at the corner, 1 / (body acceleration per actuator force) [kg].
    wheel_mass : float
        unsprung mass [kg].
    stiffness, damping : float
        suspension spring [N/m] and damper [N s/m] in parallel with the actuator.
    tire_stiffness, tire_damping : float
        [N/m], [N s/m].
    """

    body_mass: float
    wheel_mass: float
    stiffness: float
    damping: float
    tire_stiffness: float
    tire_damping: float

    def network(self) -> Network:
        """The quarter car as a network: ``body.z`` on ``wheel.z`` (spring and damper ``susp``,
        force actuator ``act``), the tyre to the road (inputs ``road.z``, ``road.v``)."""
        net = Network()
        net.coordinate("body.z", self.body_mass)
        net.coordinate("wheel.z", self.wheel_mass)
        net.ground("road")
        net.spring("susp", "body.z", "wheel.z", self.stiffness)
        net.damper("susp", "body.z", "wheel.z", self.damping)
        net.tire("tire", "wheel.z", "road", self.tire_stiffness, self.tire_damping)
        net.force_actuator("act", "body.z", "wheel.z")
        return net

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A, B (force), E (road displacement) of ``x = [z_b, z_w, z_b', z_w']``."""
        asm = self.network().assemble()
        column = {u: i for i, u in enumerate(asm.inputs)}
        return asm.A, asm.B[:, column["act.force"]], asm.B[:, column["road.z"]]


def _feedthrough(model: LinearModel, output: str, inp: str) -> float:
    return float(model.D[model.output_index(output), model.input_index(inp)])


def quarter_car(model: LinearModel, corner: str, command: str) -> QuarterCar:
    """The equivalent quarter car of a corner, read off the model's output rows.

    Masses from the accelerations' feedthrough of the actuator force, the suspension's spring
    and damper from ``susp[.<c>].force`` = -k travel - c rate (least squares over the
    states), the tyre from ``tire[.<c>].load``'s feedthrough of ``road[.<c>].z`` and ``.v``.
    For a quarter car this is the model itself; for a full car the body mass is the corner's
    effective mass (heave, pitch and roll inertia) and the coupling to the other corners is
    left out.
    """
    def out(part: str, qty: str) -> str:
        return corner_output(model, part, qty, corner)

    road = f"road.{corner}" if corner else "road"
    mb = 1.0 / _feedthrough(model, out("body", "a"), command)
    mw = -1.0 / _feedthrough(model, out("wheel", "a"), command)
    rows = np.vstack([model.C[model.output_index(out("susp", "travel"))],
                      model.C[model.output_index(out("susp", "rate"))]]).T
    force = model.C[model.output_index(out("susp", "force"))]
    (k, c), *_ = np.linalg.lstsq(rows, -force, rcond=None)
    load = out("tire", "load")
    kt = _feedthrough(model, load, f"{road}.z")
    ct = _feedthrough(model, load, f"{road}.v") if f"{road}.v" in model.inputs else 0.0
    if not (mb > 0.0 and mw > 0.0 and k > 0.0 and kt > 0.0):
        raise ComputationError(f"corner {corner or '(quarter car)'}: cannot read a quarter car "
                               f"off the model (m_b={mb:g}, m_w={mw:g}, k={k:g}, k_t={kt:g})")
    return QuarterCar(mb, mw, float(k), float(max(c, 0.0)), kt, ct)


#: a critically damped mode's double pole is split to damping ratio 1 + _SPLIT
_SPLIT = 1e-2


def _default_poles(A: np.ndarray, body_damping: float,
                   wheel_damping: float | None) -> np.ndarray:
    """Open-loop poles with the body (slower) mode's damping ratio raised to `body_damping`."""
    poles = np.linalg.eigvals(A)
    upper = sorted((p for p in poles if p.imag >= 0.0), key=abs)
    wanted = []
    for p, zeta in zip(upper, (body_damping, wheel_damping), strict=False):
        wn = abs(p)
        z = zeta if zeta is not None else -p.real / wn
        if z >= 1.0:  # two real poles around wn, kept apart: one input places no double pole
            z = max(z, 1.0 + _SPLIT)
            wanted += [-wn * (z - math.sqrt(z * z - 1.0)), -wn * (z + math.sqrt(z * z - 1.0))]
        else:
            wanted += [complex(-z * wn, wn * math.sqrt(1.0 - z * z)),
                       complex(-z * wn, -wn * math.sqrt(1.0 - z * z))]
    if len(wanted) != A.shape[0] or len(set(np.round(wanted, 9))) != len(wanted):
        raise ComputationError("the quarter car's poles are not two oscillating modes; give "
                               "the desired poles explicitly")
    return np.array(wanted)


@dataclass(frozen=True, eq=False)
class SlidingDesign:
    """The PISMC design of one corner.

    Attributes
    ----------
    gain : ndarray, shape (4,)
        K of the equivalent control ``u_eq = -K x`` [N/m, N s/m].
    surface : ndarray, shape (4,)
        C of ``sigma = C x - ∫ (C A - C B K) x dt``.
    integral : ndarray, shape (4,)
        ``C A - C B K``.
    poles : ndarray
        eigenvalues of ``A - B K`` [1/s].
    quarter_car : QuarterCar
    """

    gain: np.ndarray
    surface: np.ndarray
    integral: np.ndarray
    poles: np.ndarray
    quarter_car: QuarterCar

    @property
    def cb(self) -> float:
        """``C B``."""
        _, B, _ = self.quarter_car.matrices()
        return float(self.surface @ B)


def pismc_gains(qc: QuarterCar, *, poles: Sequence[complex] | None = None,
                body_damping: float = 0.7, wheel_damping: float | None = 0.1,
                surface: Sequence[float] | None = None) -> SlidingDesign:
    """K by pole placement and the sliding surface of one quarter car.

    Parameters
    ----------
    qc : QuarterCar
    poles : sequence of complex, optional
        the four desired closed-loop poles [1/s] (default: `body_damping`, `wheel_damping`).
    body_damping : float
        damping ratio of the body mode at its open-loop natural frequency [-].
    wheel_damping : float, optional
        damping ratio of the wheel-hop mode [-] (None keeps the open-loop one).
    surface : sequence of float, optional
        C (4 values, scaled to C B = 1); default the body momentum ``[0, 0, m_b, 0]``.

    Raises
    ------
    InputError
        a surface with ``C B = 0``.
    ComputationError
        the poles cannot be placed.
    """
    A, B, _ = qc.matrices()
    wanted = np.asarray(poles, complex) if poles is not None else _default_poles(
        A, body_damping, wheel_damping)
    try:
        import scipy.signal

        K = scipy.signal.place_poles(A, B[:, None], wanted).gain_matrix[0]
    except ValueError as exc:
        raise ComputationError(f"pole placement failed: {exc}") from exc
    C = np.array([0.0, 0.0, 1.0, 0.0]) if surface is None else np.asarray(surface, float)
    if C.shape != (4,) or not abs(C @ B) > 1e-12 * np.linalg.norm(C) * np.linalg.norm(B):
        raise InputError(f"surface {C.tolist()} must have 4 finite entries and C B != 0",
                         where="controller smc")
    C = C / (C @ B)
    M = C @ A - K
    return SlidingDesign(K, C, M, np.linalg.eigvals(A - np.outer(B, K)), qc)


def design_smc(model: Vehicle | LinearModel, *, body_damping: float = 0.7,
               wheel_damping: float | None = 0.1, rho: float = 200.0, phi: float = 1.0,
               u_max: float | None = None, poles: Sequence[complex] | None = None,
               surface: Sequence[float] | None = None,
               sample_time: float = DEFAULT_SAMPLE_TIME, name: str = "smc") -> KernelController:
    """A PISMC force command for every corner with a force actuator.

    Parameters
    ----------
    model : Vehicle or LinearModel
        the vehicle (a `Vehicle` checks that the actuators are force actuators).
    body_damping : float
        desired damping ratio of the body mode [-].
    wheel_damping : float, optional
        desired damping ratio of the wheel-hop mode [-] (None keeps the open loop's).
    rho : float
        switching gain [N].
    phi : float
        boundary-layer width [N s] (sigma is an impulse when ``C B = 1``); the switching
        term acts as a gain rho/phi [1/s] inside the layer, which must stay well below
        2 / sample_time.
    u_max : float, optional
        force limit of the command [N] (default the file's ``force_limit``, else none).
    poles : sequence of complex, optional
        explicit desired closed-loop poles [1/s], the same for every corner.
    surface : sequence of float, optional
        the sliding surface C, scaled to ``C B = 1`` (default the body momentum).
    sample_time : float
        [s].
    name : str
        controller name.

    Returns
    -------
    KernelController
        law ``LAW_SMC``, reading the corners' states.

    Raises
    ------
    InputError
        no force actuator, a bad value.
    ComputationError
        pole placement failed.
    """
    where = f"controller {name}"
    check_positive(where, body_damping=body_damping, wheel_damping=wheel_damping, phi=phi,
                   sample_time=sample_time, u_max=u_max)
    if not (rho >= 0.0 and math.isfinite(rho)):
        raise InputError(f"rho={rho!r} must be a finite number >= 0", where=where)
    if rho / phi * sample_time >= 1.0:
        raise InputError(f"rho/phi = {rho / phi:g} 1/s is too fast for the sample time "
                         f"{sample_time:g} s (need rho/phi < 1/sample_time)", where=where)
    plant = resolve_plant(model, name, "force")
    signals, blocks = [], []
    for corner, command, limit in zip(plant.corners, plant.commands,
                                      force_limit(plant, u_max), strict=True):
        d = pismc_gains(quarter_car(plant.model, corner, command), poles=poles,
                        body_damping=body_damping, wheel_damping=wheel_damping,
                        surface=surface)
        m = plant.model
        signals.append([{corner_output(m, "body", "z", corner): 1.0},
                        {corner_output(m, "wheel", "z", corner): 1.0},
                        body_velocity(m, corner), wheel_velocity(m, corner)])
        blocks.append(np.concatenate([d.surface, d.integral, d.gain,
                                      [1.0 / d.cb, rho, phi, limit, sample_time]]))
    measurements, params = pack_law(signals, blocks)
    return KernelController(name, measurements, plant.commands, sample_time, LAW_SMC, params,
                            np.zeros(len(plant.corners)))


_SMC_KEYS = {
    "body_damping": typed_option(0.7, "desired damping ratio of the body mode [-]"),
    "wheel_damping": typed_option(0.1, "desired damping ratio of wheel hop [-] (none: open "
                                    "loop's)", optional=True),
    "rho": typed_option(200.0, "switching gain [N]"),
    "phi": typed_option(1.0, "boundary-layer width [N s]"),
    "u_max": typed_option(None, "force limit [N] (default: the file's force_limit)"),
    "sample_time": typed_option(DEFAULT_SAMPLE_TIME, "controller sample time [s]"),
}

#: the spec parser's entries of this module, by family name
FAMILY: dict[str, Family] = {
    "smc": design_family(
        "smc", design_smc, _SMC_KEYS,
        "proportional-integral sliding mode, poles by placement"),
}
