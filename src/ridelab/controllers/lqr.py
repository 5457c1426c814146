"""Linear-quadratic regulators on named outputs, full-state or with a Kalman filter (LQG).

The cost is written on model outputs: ``J = ∫ Σ_i w_i y_i² + u' R u dt`` with
``y = C_y x + D_y u``. Accelerations have feedthrough from the actuator force (``body.a`` sees
``F/m_body`` at once), which makes the cost in states and commands
``J = ∫ x'Q x + 2 x'N u + u'R̃ u dt`` with ``Q = C_y' W C_y``, ``N = C_y' W D_y`` and
``R̃ = R + D_y' W D_y`` (python-control's `lqr` convention). The regulator is ``u = -K x`` with
``K = R̃^-1 (B'P + N')`` and P the stabilising solution of the continuous Riccati equation,
solved with scipy (`scipy.linalg.solve_continuous_are` with the cross term ``s=N``).

Roads and loads are disturbances: they are not in the regulator's B. The regulator acts on
the state **relative to the road**, ``x̃ = x - Π z_r``, where ``Π z_r`` is the static
equilibrium on a road raised by ``z_r`` (``A Π + B_z = 0``; for a quarter car body and wheel
rise with the road). The weighted outputs (accelerations, travel, tyre deflection) do not see a
constant road height, so the cost and the Riccati equation are the same in x̃ as in x, and
``u = -K x̃`` is the H2-optimal state feedback for white road velocity, whatever direction it
enters by. Fed back on the absolute state instead, the regulator would hold the body at a fixed
height and push the suspension to its stops on every hill. A full-state controller reads the
road height at each corner from an output that has it as feedthrough (``tire.defl``: the road
is the wheel position minus the tyre deflection).

The estimator (LQG) models each road displacement as integrated white road velocity
``z_r' = w``. In road-relative coordinates ``x̃' = A x̃ + B_u u + (B_v - Π) w``, where ``B_v``
is the model's ``road.v`` column (tyre damping): the process noise enters through the
road-velocity direction. A road height is kept as an integrator state of the filter only if a
sensor sees it at zero frequency (a tyre-deflection sensor); with accelerometers and a travel
transducer it decouples exactly and is dropped, which is what makes the filter well posed (in
absolute coordinates the common rise of body, wheel and road is an unobservable integrator).
Load inputs are not modelled by the filter.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import scipy.linalg

from ..errors import ComputationError, InputError
from ..linear import LinearModel, unknown_name
from .base import (
    DEFAULT_SAMPLE_TIME,
    LinearController,
    SampledController,
    state_measurement,
    static_controller,
)
from .lqr_sampled import sampled_estimator, sampled_lqg, sampled_regulator

__all__ = [
    "DEFAULT_ACTUATOR_NOISE",
    "DEFAULT_NOISE_INTENSITY",
    "DEFAULT_ROAD_INTENSITY",
    "KalmanFilter",
    "LQRDesign",
    "QuadraticCost",
    "RoadEquilibrium",
    "corners",
    "default_sensors",
    "default_weights",
    "design_lqr",
    "kalman_filter",
    "lqr_gain",
    "output_cost",
    "road_equilibrium",
]

#: two-sided intensity of white road velocity [m^2/s]: ISO 8608 class C at 20 m/s
#: (G_d(n0) = 256e-6 m^3, n0 = 0.1 cycle/m: (2 pi n0)^2 G_d V / 2 = 1.0e-3)
DEFAULT_ROAD_INTENSITY = 1e-3

#: two-sided intensity of the actuators' own noise in the filter model, by the command's unit
#: [unit^2 s]. It excites what the road hardly does: a velocity actuator's neutral stroke mode
#: and the accelerometers' zero at s = 0, which left filter poles at -1.5e-5 and -0.17 rad/s.
DEFAULT_ACTUATOR_NOISE: Mapping[str, float] = {"N": 1e2, "m/s": 1e-6}

#: two-sided sensor noise intensity by the signal's unit [unit^2 s]. The accelerometers'
#: 1e-2 (m/s^2)^2 s (0.14 m/s^2/sqrt(Hz) one-sided) is pessimistic for the sensor alone but
#: keeps the estimator's fastest pole near 1000 rad/s, which a 1 kHz controller can run
#: (1e-4 put it at 1e4 rad/s for 0.3 % less RMS body acceleration on the MathWorks car).
DEFAULT_NOISE_INTENSITY: Mapping[str, float] = {
    "m/s^2": 1e-2, "m": 1e-8, "m/s": 1e-6, "N": 1.0, "rad": 1e-8, "rad/s": 1e-6,
    "rad/s^2": 1e-2,
}


# -- corners and defaults --------------------------------------------------------------------
def corners(model: LinearModel) -> tuple[str, ...]:
    """Corner tags of the actuators: ``("",)`` for a quarter car, ``("fl", "fr", ...)``."""
    return tuple(s.corner for s in model.signals(part="act", kind="input"))


def _at(part: str, quantity: str, corner: str) -> str:
    return f"{part}.{corner}.{quantity}" if corner else f"{part}.{quantity}"


def default_sensors(model: LinearModel) -> tuple[str, ...]:
    """The comparative study's sensors at each actuated corner.

    Body accelerometer (``body.a`` or ``body.a.<c>``), wheel accelerometer (``wheel[.<c>].a``)
    and suspension travel transducer (``susp[.<c>].travel``).

    Parameters
    ----------
    model : LinearModel
    """
    names = []
    for c in corners(model):
        names += [f"body.a.{c}" if c else "body.a", _at("wheel", "a", c), _at("susp", "travel", c)]
    return tuple(n for n in names if n in model.outputs)


def default_weights(model: LinearModel) -> dict[str, float]:
    """Comfort-oriented output weights that keep the suspension near its passive travel.

    Comfort: the body acceleration at each actuated corner (``body.a`` or ``body.a.<c>``) and,
    when the model has passengers, every seat and head acceleration (``seat[.<p>].a``,
    ``head[.<p>].a``): 1 each [(m/s^2)^-2]. Travel ``susp[.<c>].travel``: 1e3 [m^-2]; tyre
    deflection ``tire[.<c>].defl``: 1e4 [m^-2] (road holding). With the default force weight
    1e-8 [N^-2], on the MathWorks quarter car with white road velocity this cuts the RMS body
    acceleration by a third at the passive travel (tyre deflection +33 %).

    Parameters
    ----------
    model : LinearModel
    """
    weights = {f"body.a.{c}" if c else "body.a": 1.0 for c in corners(model)}
    weights |= {s.name: 1.0 for s in model.signals(("seat.a", "head.a"), kind="output")}
    for c in corners(model):
        weights[_at("susp", "travel", c)] = 1e3
        weights[_at("tire", "defl", c)] = 1e4
    return {y: w for y, w in weights.items() if y in model.outputs}


# -- cost and regulator ----------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class QuadraticCost:
    """``J = ∫ x'Q x + u'R u + 2 x'N u dt`` (python-control's `lqr` convention).

    Attributes
    ----------
    Q : ndarray, shape (nx, nx)
        state weight (symmetric) [1 / (unit of each state)^2, relative].
    R : ndarray, shape (nu, nu)
        command weight (symmetric positive definite) [1 / (unit of each command)^2, relative].
    N : ndarray, shape (nx, nu)
        cross weight [1 / (state unit x command unit)].
    """

    Q: np.ndarray
    R: np.ndarray
    N: np.ndarray


def _actuators(model: LinearModel, where: str) -> tuple[str, ...]:
    actuators = model.inputs_of_kind("actuator")
    if not actuators:
        raise InputError("an active controller on a vehicle without an actuator "
                         f"({model.name or 'model'} has inputs {', '.join(model.inputs)})",
                         where=where)
    return actuators


def output_cost(model: LinearModel, weights: Mapping[str, float], commands: Sequence[str], *,
                force_weight: float) -> QuadraticCost:
    """The quadratic cost of output weights, in states and commands.

    Parameters
    ----------
    model : LinearModel
        the model whose outputs are weighted.
    weights : mapping
        output name -> weight w_i >= 0 [1/unit^2].
    commands : sequence of str
        the commanded inputs (columns of D_y that form u).
    force_weight : float
        weight of each command [1/N^2 for forces, s^2/m^2 for velocities].
    """
    where = "controller lqr"
    names = list(weights)
    for name in names:
        if name not in model.outputs:
            raise InputError(str(unknown_name("output", name, model.outputs)), where=where)
        if not weights[name] >= 0.0:
            raise InputError(f"weight of {name!r} must be >= 0, got {weights[name]}",
                             where=where)
    if not force_weight > 0.0:
        raise InputError(f"force weight must be > 0, got {force_weight}", where=where)
    rows = [model.output_index(y) for y in names]
    cols = [model.input_index(u) for u in commands]
    W = np.diag([float(weights[y]) for y in names])
    Cy, Dy = model.C[rows], model.D[np.ix_(rows, cols)]
    Q = Cy.T @ W @ Cy
    R = force_weight * np.eye(len(cols)) + Dy.T @ W @ Dy
    return QuadraticCost(0.5 * (Q + Q.T), 0.5 * (R + R.T), Cy.T @ W @ Dy)


def lqr_gain(A: np.ndarray, B: np.ndarray, cost: QuadraticCost) -> tuple[np.ndarray, np.ndarray]:
    """Gain K of ``u = -K x`` and the Riccati solution P for a quadratic cost.

    Parameters
    ----------
    A, B : ndarray
        the state equation [SI: state derivative per unit of state or command].
    cost : QuadraticCost
        the weights.

    Raises
    ------
    ComputationError
        the Riccati equation has no stabilising solution (an unobservable or uncontrollable
        mode on the imaginary axis, e.g. a neutral mode the cost does not see).
    """
    try:
        P = scipy.linalg.solve_continuous_are(A, B, cost.Q, cost.R, s=cost.N)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ComputationError(f"LQR design failed: the Riccati equation has no stabilising "
                               f"solution ({exc})") from exc
    K = np.linalg.solve(cost.R, B.T @ P + cost.N.T)
    return K, 0.5 * (P + P.T)


# -- road-relative coordinates ----------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class RoadEquilibrium:
    """The static equilibrium on raised roads: ``x_eq = Π z_r`` with ``A Π + B_z = 0``.

    Attributes
    ----------
    roads : tuple of str
        the road displacement inputs ``road[.<c>].z``.
    Pi : ndarray, shape (n_states, n_roads)
        state per unit road height [m/m and similar].
    velocity : ndarray, shape (n_states, n_roads)
        the ``road[.<c>].v`` columns of B (zero without tyre damping) [1/s per m/s].
    """

    roads: tuple[str, ...]
    Pi: np.ndarray
    velocity: np.ndarray


def road_equilibrium(model: LinearModel, outputs: Sequence[str] = ()) -> RoadEquilibrium:
    """Π of the road-relative state ``x̃ = x - Π z_r``.

    Parameters
    ----------
    model : LinearModel
        the vehicle model.
    outputs : sequence of str
        outputs that should not see a constant road height (``C Π + D_z = 0``); used to fix
        Π along neutral modes of A (a velocity actuator's stroke).

    Raises
    ------
    ComputationError
        a raised road has no static equilibrium (B_z is not in the range of A).
    """
    roads = model.inputs_of_kind("road.z")
    Bz = model.B[:, [model.input_index(r) for r in roads]]
    Pi = -np.linalg.lstsq(model.A, Bz, rcond=None)[0]
    null = scipy.linalg.null_space(model.A, rcond=1e-12)
    rows = [model.output_index(y) for y in outputs]
    if null.size and rows and roads:
        Dz = model.D[np.ix_(rows, [model.input_index(r) for r in roads])]
        CN = model.C[rows] @ null
        Pi = Pi - null @ np.linalg.lstsq(CN, model.C[rows] @ Pi + Dz, rcond=None)[0]
    residual = model.A @ Pi + Bz
    if residual.size and np.abs(residual).max() > 1e-8 * max(np.abs(Bz).max(), 1.0):
        raise ComputationError(f"{model.name or 'the model'}: a raised road has no static "
                               "equilibrium, so the road-relative state is undefined")
    velocity = np.zeros_like(Bz)
    for k, road in enumerate(roads):
        name = road[:-2] + ".v"
        if name in model.inputs:
            velocity[:, k] = model.B[:, model.input_index(name)]
    return RoadEquilibrium(roads, Pi, velocity)


def _road_readings(model: LinearModel, roads: Sequence[str]) -> list[tuple[str, float]]:
    """For each road, an output that reads it through feedthrough alone, and that gain."""
    readings = []
    for road in roads:
        k = model.input_index(road)
        for i, name in enumerate(model.outputs):
            others = np.delete(model.D[i], k)
            if model.D[i, k] != 0.0 and not np.any(others):
                readings.append((name, float(model.D[i, k])))
                break
        else:
            raise InputError(f"full-state LQR needs an output that reads {road!r} through its "
                             "feedthrough alone (such as a tyre deflection)",
                             where="controller lqr")
    return readings


# -- estimator -------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class KalmanFilter:
    """Steady-state Kalman filter of the road-relative model.

    ``x̂' = A x̂ + B u + L (y - C x̂ - D u)`` over ``[x̃; z_r (seen roads)]``.

    Attributes
    ----------
    A, B, C, D : ndarray
        filter model: dynamics, command input, sensor rows, sensor command feedthrough [SI: each
        entry in its row's unit per unit of its column].
    gain : ndarray, shape (n_filter_states, n_sensors)
        filter gain L [state unit / sensor unit / s].
    covariance : ndarray
        steady-state estimation error covariance [SI units squared].
    poles : ndarray
        estimator eigenvalues, eig(A - L C) [1/s].
    states : tuple of str
        filter states: the model's (relative to the road equilibrium), then
        ``road.height<i>``, the combinations of road heights the sensors see at zero
        frequency (none for accelerometers and a quarter car's travel sensor).
    sensors : tuple of str
        the measured outputs.
    process : ndarray, shape (n_filter_states, n_filter_states)
        process-noise intensity ``G W G'`` [state unit^2 / s].
    measurement : ndarray, shape (n_sensors, n_sensors)
        measurement-noise intensity ``V`` (the sensors' own and the road velocity's
        feedthrough) [sensor unit^2 s].
    cross : ndarray, shape (n_filter_states, n_sensors)
        cross intensity ``S = G W H'`` of process and measurement noise [state unit x sensor
        unit].
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    gain: np.ndarray
    covariance: np.ndarray
    poles: np.ndarray
    states: tuple[str, ...]
    sensors: tuple[str, ...]
    process: np.ndarray
    measurement: np.ndarray
    cross: np.ndarray


def _sensor_intensity(model: LinearModel, sensors: Sequence[str],
                      sensor_noise: Mapping[str, float] | None) -> np.ndarray:
    given = dict(sensor_noise or {})
    for name in given:
        if name not in sensors:
            raise InputError(f"sensor noise given for {name!r}, which is not a sensor "
                             f"(sensors: {', '.join(sensors)})", where="controller lqr")
    values = []
    for name in sensors:
        unit = model.units.get(name, "")
        value = given.get(name, DEFAULT_NOISE_INTENSITY.get(unit))
        if value is None or not value > 0.0:
            raise InputError(f"sensor {name!r} needs a positive noise intensity "
                             f"[{unit or 'unit'}^2 s]", where="controller lqr")
        values.append(float(value))
    return np.diag(values)


def _actuator_intensity(model: LinearModel, command: str, given: float | None) -> float:
    value = DEFAULT_ACTUATOR_NOISE.get(model.units.get(command, ""), 1.0) if given is None \
        else given
    if not value >= 0.0:
        raise InputError(f"actuator noise must be >= 0, got {value}", where="controller lqr")
    return float(value)


def _check_sensors(model: LinearModel, sensors: tuple[str, ...], road_intensity: float) -> None:
    where = "controller lqr"
    if not sensors:
        raise InputError("an estimator needs at least one sensor", where=where)
    for name in sensors:
        if name not in model.outputs:
            raise InputError(str(unknown_name("sensor", name, model.outputs)), where=where)
    if len(set(sensors)) != len(sensors):
        raise InputError(f"sensors must be unique: {sensors}", where=where)
    if not road_intensity > 0.0:
        raise InputError(f"road intensity must be > 0, got {road_intensity}", where=where)


def _seen_roads(dc: np.ndarray) -> np.ndarray:
    """Orthonormal road-height combinations the sensors see at zero frequency (columns).

    A quarter car's tyre-deflection sensor sees its road; a full car's travel sensors see
    only the warp of four independent road heights, so one combination is kept, not four
    (the others would be unobservable integrators).
    """
    if dc.size == 0:
        return np.zeros((dc.shape[1], 0))
    _, sigma, vt = np.linalg.svd(dc)
    rank = int(np.sum(sigma > 1e-9 * max(sigma.max(initial=0.0), 1.0)))
    return vt[:rank].T


def kalman_filter(model: LinearModel, sensors: Sequence[str], *,
                  sensor_noise: Mapping[str, float] | None = None,
                  road_intensity: float = DEFAULT_ROAD_INTENSITY,
                  actuator_noise: float | None = None,
                  equilibrium: RoadEquilibrium | None = None) -> KalmanFilter:
    """Kalman filter from declared sensors, roads modelled as integrated white velocity.

    Parameters
    ----------
    model : LinearModel
        the vehicle model (with actuators).
    sensors : sequence of str
        measured model outputs, e.g. ``("body.a", "wheel.a", "susp.travel")``.
    sensor_noise : mapping, optional
        sensor -> two-sided white-noise intensity [unit^2 s]; defaults by unit in
        `DEFAULT_NOISE_INTENSITY` (accelerometers 1e-2 (m/s^2)^2 s, travel 1e-8 m^2 s).
    road_intensity : float
        two-sided intensity of each road velocity [m^2/s] (default: ISO 8608 class C at
        20 m/s).
    actuator_noise : float, optional
        intensity of white noise added to each actuator command [N^2 s or (m/s)^2 s];
        default `DEFAULT_ACTUATOR_NOISE` by unit. It excites modes the road does not (a
        velocity actuator's stroke), so that the filter corrects them.
    equilibrium : RoadEquilibrium, optional
        the road-relative coordinates (default `road_equilibrium(model)`).
    """
    sensors = tuple(sensors)
    _check_sensors(model, sensors, road_intensity)
    commands = _actuators(model, "controller lqr")
    eq = equilibrium or road_equilibrium(model)
    rows = [model.output_index(y) for y in sensors]
    iz = [model.input_index(r) for r in eq.roads]
    iu = [model.input_index(u) for u in commands]
    iv = [model.inputs.index(r[:-2] + ".v") if r[:-2] + ".v" in model.inputs else None
          for r in eq.roads]
    Cs = model.C[rows]
    seen = _seen_roads(Cs @ eq.Pi + model.D[np.ix_(rows, iz)])
    Dv = np.zeros((len(rows), len(eq.roads)))
    for k, i in enumerate(iv):
        if i is not None:
            Dv[:, k] = model.D[rows, i]
    r = seen.shape[1]
    A = scipy.linalg.block_diag(model.A, np.zeros((r, r)))
    B = np.vstack([model.B[:, iu], np.zeros((r, len(iu)))])
    C = np.hstack([Cs, (Cs @ eq.Pi + model.D[np.ix_(rows, iz)]) @ seen])
    D = model.D[np.ix_(rows, iu)]
    # process noise: road velocities, then the actuators' own noise
    G = np.block([[eq.velocity - eq.Pi, B[: len(model.states)]],
                  [seen.T, np.zeros((r, len(iu)))]])
    H = np.hstack([Dv, D])
    W = np.diag([road_intensity] * len(eq.roads)
                + [_actuator_intensity(model, u, actuator_noise) for u in commands])
    V = _sensor_intensity(model, sensors, sensor_noise) + H @ W @ H.T
    S = G @ W @ H.T
    try:
        P = scipy.linalg.solve_continuous_are(A.T, C.T, G @ W @ G.T, V, s=S)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ComputationError(f"Kalman filter design failed for sensors {', '.join(sensors)}: "
                               f"{exc} (are the modes observable?)") from exc
    L = np.linalg.solve(V, C @ P + S.T).T
    states = model.states + tuple(f"road.height{i}" for i in range(r))
    return KalmanFilter(A, B, C, D, L, 0.5 * (P + P.T), np.linalg.eigvals(A - L @ C),
                        states, sensors, G @ W @ G.T, V, S)


# -- design ----------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class LQRDesign:
    """An LQR (or LQG) design.

    Attributes
    ----------
    gain : ndarray, shape (n_commands, n_states)
        K of ``u = -K x̃`` [command unit / state unit] over the model's states relative to the road
        equilibrium.
    riccati : ndarray
        the stabilising Riccati solution P [cost per state unit squared]; ``x̃0' P x̃0`` is the
        optimal cost from x̃0.
    poles : ndarray
        regulator eigenvalues eig(A - B K) [1/s].
    cost : QuadraticCost
        Q, R, N of the cost in states and commands.
    controller : LinearController or SampledController
        full-state (measurements ``state:<name>`` and the road readings) or the LQG
        controller from the sensors (a `SampledController` when designed at its sample
        time).
    weights : mapping
        the output weights used [1/unit^2].
    equilibrium : RoadEquilibrium
        Π of the road-relative state.
    estimator : KalmanFilter or None
        the filter of an LQG design.
    """

    gain: np.ndarray
    riccati: np.ndarray
    poles: np.ndarray
    cost: QuadraticCost
    controller: LinearController | SampledController
    weights: Mapping[str, float]
    equilibrium: RoadEquilibrium
    estimator: KalmanFilter | None = None


def _state_controller(name: str, K: np.ndarray, model: LinearModel, eq: RoadEquilibrium,
                      commands: tuple[str, ...], info: dict[str, Any],
                      sample_time: float | None) -> LinearController:
    """``u = -K (x - Π z_r)`` with ``z_r = (y_read - C_read x)/d`` from the road readings."""
    KPi = K @ eq.Pi
    used = [k for k in range(len(eq.roads)) if np.abs(KPi[:, k]).max() > 0.0]
    readings = _road_readings(model, [eq.roads[k] for k in used])
    gain_x, gain_y = -K.copy(), np.zeros((K.shape[0], len(used)))
    for j, (k, (output, d)) in enumerate(zip(used, readings, strict=True)):
        gain_y[:, j] = KPi[:, k] / d
        gain_x -= np.outer(KPi[:, k] / d, model.C[model.output_index(output)])
    measurements = tuple(state_measurement(x) for x in model.states) + tuple(
        output for output, _ in readings)
    return static_controller(name, np.hstack([gain_x, gain_y]), measurements, commands,
                             info=info | {"feedback": "state"}, sample_time=sample_time)


def _lqg_controller(name: str, K: np.ndarray, kf: KalmanFilter, commands: tuple[str, ...],
                    info: dict[str, Any], sample_time: float | None) -> LinearController:
    """``x̂' = (A - B K_a - L (C - D K_a)) x̂ + L y``, ``u = -K_a x̂`` with ``K_a = [K, 0]``."""
    Ka = np.hstack([K, np.zeros((K.shape[0], kf.A.shape[0] - K.shape[1]))])
    L = kf.gain
    A = kf.A - kf.B @ Ka - L @ (kf.C - kf.D @ Ka)
    info = info | {"feedback": "lqg", "sensors": kf.sensors, "estimator_poles": kf.poles}
    return LinearController(name, A, L, -Ka, np.zeros((K.shape[0], len(kf.sensors))),
                            kf.sensors, commands, sample_time, info)


def design_lqr(model: LinearModel, *, weights: Mapping[str, float] | None = None,
               force_weight: float = 1e-8, sensors: Sequence[str] | None = None,
               sensor_noise: Mapping[str, float] | None = None,
               road_intensity: float = DEFAULT_ROAD_INTENSITY, name: str = "lqr",
               sample_time: float | None = DEFAULT_SAMPLE_TIME,
               design: Literal["continuous", "sampled"] = "continuous") -> LQRDesign:
    """LQR on weighted outputs, full-state or (with `sensors`) LQG.

    Parameters
    ----------
    model : LinearModel
        vehicle model with actuators (force or velocity); every actuator is commanded.
    weights : mapping, optional
        output name -> weight [1/unit^2], e.g. ``{"body.a": 1.0, "susp.travel": 1e4,
        "tire.defl": 1e5}``; default `default_weights`. An output that follows the road
        height (``body.z``) is weighted by its part relative to the road equilibrium.
    force_weight : float
        weight of each command, R = force_weight I [1/N^2, or s^2/m^2 for velocity
        actuators].
    sensors : sequence of str, optional
        None: full-state feedback (the controller reads ``state:<name>`` and, per road, an
        output that gives the road height, ``tire.defl``). Otherwise the measured outputs of
        an LQG design, e.g. `default_sensors` (body and wheel accelerometers and the travel
        transducer at each corner).
    sensor_noise : mapping, optional
        sensor -> noise intensity [unit^2 s] (LQG only; see `kalman_filter`).
    road_intensity : float
        road-velocity intensity [m^2/s] of the filter's process noise (LQG only).
    name : str
        controller name.
    sample_time : float or None
        the rate the simulator runs the controller at [s].
    design : {"continuous", "sampled"}
        ``continuous``: the continuous optimum, emulated at `sample_time`; ``sampled``: the
        optimum for the sampled loop the kernel runs, designed at `sample_time`
        (`ridelab.controllers.lqr_sampled`: discrete Riccati equations on the zero-order-hold
        plant). A sampled LQG is a `SampledController`, which linear analysis refuses; a
        sampled full-state design is a static gain. ``gain``, ``riccati`` and ``poles`` are
        then the discrete design's (poles as ``ln(z) / Ts`` [1/s]).

    Returns
    -------
    LQRDesign
        gain, Riccati solution, poles, cost and the controller.

    Raises
    ------
    InputError
        unknown output or sensor, negative weight, or a model without actuators.
    ComputationError
        a Riccati equation has no stabilising solution.
    """
    where = f"controller {name}"
    if design not in ("continuous", "sampled"):
        raise InputError(f"design {design!r} must be 'continuous' or 'sampled'", where=where)
    if design == "sampled" and sample_time is None:
        raise InputError("a sampled design needs a sample_time [s]", where=where)
    commands = _actuators(model, where)
    weights = dict(default_weights(model) if weights is None else weights)
    cost = output_cost(model, weights, commands, force_weight=force_weight)
    B = model.B[:, [model.input_index(u) for u in commands]]
    if design == "sampled":
        assert sample_time is not None  # checked above
        K, P, z = sampled_regulator(model.A, B, cost.Q, cost.R, cost.N, sample_time)
        poles = np.log(z.astype(complex)) / sample_time
    else:
        K, P = lqr_gain(model.A, B, cost)
        poles = np.linalg.eigvals(model.A - B @ K)
    eq = road_equilibrium(model, tuple(weights))
    info: dict[str, Any] = {"family": "lqr", "weights": weights, "force_weight": force_weight,
                            "regulator_poles": poles, "design": design}
    if sensors is None:
        controller = _state_controller(name, K, model, eq, commands, info, sample_time)
        if design == "sampled":  # a gain for the sampled loop, not a continuous one
            assert sample_time is not None
            held: LinearController | SampledController = SampledController(
                name, np.zeros((0, 0)), np.zeros((0, len(controller.measurements))),
                np.zeros((len(commands), 0)), controller.D, controller.measurements,
                commands, sample_time, controller.info)
            return LQRDesign(K, P, poles, cost, held, weights, eq)
        return LQRDesign(K, P, poles, cost, controller, weights, eq)
    kf = kalman_filter(model, sensors, sensor_noise=sensor_noise,
                       road_intensity=road_intensity, equilibrium=eq)
    info = info | {"road_intensity": road_intensity}
    if design == "sampled":
        assert sample_time is not None
        M, L, _ = sampled_estimator(kf.A, kf.C, kf.process, kf.measurement, sample_time)
        lqg: LinearController | SampledController = sampled_lqg(
            name, K, kf.A, kf.B, kf.C, kf.D, M, L, kf.sensors, commands, sample_time,
            info | {"feedback": "lqg", "sensors": kf.sensors})
    else:
        lqg = _lqg_controller(name, K, kf, commands, info, sample_time)
    return LQRDesign(K, P, poles, cost, lqg, weights, eq, kf)
