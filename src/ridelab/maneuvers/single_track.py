"""Linear single-track (bicycle) model of the car's lateral and yaw motion.

The whole car (body and wheels, :attr:`ChassisGeometry.total_mass`) is a rigid body at its
combined CG, ``a`` behind the front axle and ``b`` ahead of the rear axle, moving forward at a
constant speed ``v`` > 0. Each axle is one tyre whose cornering stiffness is the sum of its two
tyres' (``C_f = 2 c_f``, ``C_r = 2 c_r``). With small angles::

    alpha_f = delta - (v_y + a r) / v,      alpha_r = -(v_y - b r) / v
    F_yf = C_f alpha_f,                     F_yr = C_r alpha_r
    m (v_y' + v r) = F_yf + F_yr,           I_z r' = a F_yf - b F_yr

States ``lat.v`` (lateral velocity of the CG, + left) [m/s] and ``yaw_rate`` (+ counter-clockwise
seen from above, i.e. turning left) [rad/s]; input ``steer.delta`` (front wheel angle, + left)
[rad]. Outputs ``yaw_rate``, ``lat.a`` (``v_y' + v r``, + left) [m/s²], ``lat.v``, ``sideslip``
(``v_y / v``) [rad], ``tire.front.side_force`` and ``tire.rear.side_force`` (axle forces) [N].

The steady yaw-rate gain is ``r / delta = v / (l + K v^2)`` with the understeer gradient ``K``
of :func:`ridelab.maneuvers.steering.understeer_gradient`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import expm

from ..errors import InputError
from ..linear import LinearModel
from ..network import Assembly, Network, combine_rows
from .loads import FIELD_KEYS, ChassisGeometry

if TYPE_CHECKING:
    import control
    import pandas as pd

__all__ = [
    "TimeResponse",
    "axle_cornering_stiffness",
    "lateral_response",
    "single_track_matrices",
    "single_track_model",
    "single_track_statespace",
]

STATES: tuple[str, ...] = ("lat.v", "yaw_rate")
INPUTS: tuple[str, ...] = ("steer.delta",)
OUTPUTS: tuple[str, ...] = ("yaw_rate", "lat.a", "lat.v", "sideslip",
                            "tire.front.side_force", "tire.rear.side_force")
UNITS: Mapping[str, str] = MappingProxyType({
    "steer.delta": "rad", "steer.rate": "rad/s", "steer.moment": "N m", "driver.force": "N",
    "yaw_rate": "rad/s", "lat.a": "m/s^2", "lat.v": "m/s", "sideslip": "rad",
    "tire.front.side_force": "N", "tire.rear.side_force": "N",
})


# -- time responses ----------------------------------------------------------------------------
@dataclass(frozen=True)
class TimeResponse:
    """Time histories of named signals.

    Attributes
    ----------
    time : ndarray
        sample times [s].
    signals : Mapping[str, ndarray]
        one array per signal name, same length as ``time`` (units in ``units``).
    units : Mapping[str, str]
        the unit of each signal.
    """

    time: np.ndarray
    signals: Mapping[str, np.ndarray]
    units: Mapping[str, str]

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.signals[name]
        except KeyError:
            known = ", ".join(self.signals)
            raise InputError(f"unknown signal {name!r}; known signals: {known}") from None

    @property
    def names(self) -> tuple[str, ...]:
        """Signal names."""
        return tuple(self.signals)

    def to_pandas(self) -> pd.DataFrame:
        """A DataFrame with a ``time`` column [s] and one column per signal."""
        import pandas as pd

        return pd.DataFrame({"time": self.time, **self.signals})


def check_time(time: ArrayLike) -> np.ndarray:
    """Validated sample times: 1-D, finite, at least two, strictly increasing [s]."""
    t = np.asarray(time, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise InputError(f"time must be a 1-D array of at least 2 samples, got shape {t.shape}",
                         where="time")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0.0):
        raise InputError("time must be finite and strictly increasing", where="time")
    return t


def input_history(value: ArrayLike, time: np.ndarray, name: str) -> np.ndarray:
    """A scalar (held constant) or an array with one value per time sample, as floats."""
    u = np.asarray(value, dtype=float)
    if u.ndim == 0:
        u = np.full(time.shape, float(u))
    if u.shape != time.shape:
        raise InputError(f"{name} must be a number or have one value per time sample "
                         f"({time.size}), got shape {u.shape}", where=name)
    if not np.all(np.isfinite(u)):
        raise InputError(f"{name} must be finite", where=name)
    return u


def _foh_step(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, ...]:
    """Exact discretisation for an input linear between samples (first-order hold)."""
    n, m = B.shape
    block = np.zeros((n + 2 * m, n + 2 * m))
    block[:n, :n], block[:n, n:n + m] = A * dt, B * dt
    block[n:n + m, n + m:] = np.eye(m)
    e = expm(block)
    return e[:n, :n], e[:n, n:n + m], e[:n, n + m:]


def simulate_linear(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray,
                    time: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Response of ``x' = A x + B u, y = C x + D u`` from rest, ``u`` linear between samples.

    Exact (matrix exponential) for piecewise-linear inputs, so also for constant ones.

    Parameters
    ----------
    A, B, C, D : ndarray
        continuous state-space matrices.
    time : ndarray
        strictly increasing sample times [s], shape ``(N,)``.
    u : ndarray
        input samples, shape ``(N, m)``.

    Returns
    -------
    (x, y) : tuple of ndarray
        states ``(N, n)`` and outputs ``(N, p)``.
    """
    x = np.zeros((time.size, A.shape[0]))
    steps = np.diff(time)
    uniform = np.allclose(steps, steps[0], rtol=1e-9, atol=0.0)
    parts = _foh_step(A, B, float(steps[0])) if uniform else None
    for k, dt in enumerate(steps):
        phi, gamma0, gamma1 = parts if parts is not None else _foh_step(A, B, float(dt))
        x[k + 1] = phi @ x[k] + gamma0 @ u[k] + gamma1 @ (u[k + 1] - u[k])
    return x, x @ C.T + u @ D.T


# -- the single-track model --------------------------------------------------------------------
def check_speed(speed: float, *, allow_zero: bool = False) -> float:
    """A validated forward speed [m/s]: finite and positive (or zero when allowed)."""
    if not isinstance(speed, int | float | np.floating) or not math.isfinite(speed):
        raise InputError(f"speed = {speed!r} must be a finite number [m/s]", where="speed")
    if speed < 0.0 or (speed == 0.0 and not allow_zero):
        rule = "must not be negative" if allow_zero else "must be positive"
        raise InputError(f"speed = {speed} m/s {rule} (forward driving)", where="speed")
    return float(speed)


def axle_cornering_stiffness(geom: ChassisGeometry) -> tuple[float, float]:
    """Axle cornering stiffnesses ``(C_f, C_r) = (2 c_f, 2 c_r)`` [N/rad].

    Parameters
    ----------
    geom : ChassisGeometry
        the car (`chassis_geometry`).

    Raises
    ------
    InputError
        naming ``tire.front.cornering_stiffness`` or ``tire.rear.cornering_stiffness`` when the
        tyre's cornering stiffness is missing.
    """
    def missing(axle: str) -> InputError:
        return InputError(f"the {axle} tyres' cornering stiffness [N/rad per tyre] is missing; "
                          "steering and lateral dynamics need it",
                          where=FIELD_KEYS[f"cornering_stiffness_{axle}"])

    front, rear = geom.cornering_stiffness_front, geom.cornering_stiffness_rear
    if front is None:
        raise missing("front")
    if rear is None:
        raise missing("rear")
    return 2.0 * front, 2.0 * rear


def cg_to_axles(geom: ChassisGeometry) -> tuple[float, float]:
    """Distances ``(a, b)`` from the whole car's CG to the front / rear axle [m]."""
    shift = geom.combined_cg_forward
    return geom.l_f - shift, geom.l_r + shift


def single_track_matrices(geom: ChassisGeometry, speed: float) -> tuple[np.ndarray, ...]:
    """``(A, B, C, D)`` of the single-track model; states :data:`STATES`, input ``steer.delta``,
    outputs :data:`OUTPUTS` in that order (SI units).

    Parameters
    ----------
    geom : ChassisGeometry
        the car (`chassis_geometry`).
    speed : float
        forward speed [m/s], > 0.

    Raises
    ------
    InputError
        for a speed that is not positive, or a missing cornering stiffness or yaw inertia.
    """
    v = check_speed(speed)
    net = Network()
    add_road_plane(net, geom, v)
    asm = net.assemble()
    return velocity_model(asm, ("lat.y", "yaw"), road_plane_rows(geom, v, asm))


def add_road_plane(net: Network, geom: ChassisGeometry, speed: float, *,
                   steer: str | None = None, trail: float = 0.0) -> None:
    """Add the single-track car to a network: coordinates ``lat.y`` (lateral displacement of
    the CG) and ``yaw``, axle points, one tyre per axle, the moving frame.

    Each tyre's side force is its cornering stiffness times its slip angle, the axle's lateral
    velocity over v: a damper ``C / v`` from the axle to the road. The front wheel is steered
    by the input ``steer.delta`` (a load ``C_f delta``), or with ``steer`` by that coordinate of
    the network, the tyre's moment ``-trail F_yf`` acting back on it. The frame moves at v:
    the lateral equation carries ``m v r``.
    """
    if geom.yaw_inertia is None:
        raise InputError("the yaw inertia [kg m^2] is missing; the single-track model needs it",
                         where=FIELD_KEYS["yaw_inertia"])
    c_f, c_r = axle_cornering_stiffness(geom)
    a, b = cg_to_axles(geom)
    net.coordinate("lat.y", geom.total_mass)
    net.coordinate("yaw", geom.yaw_inertia, kind="rotation")
    net.point("axle.front", {"lat.y": 1.0, "yaw": a})
    net.point("axle.rear", {"lat.y": 1.0, "yaw": -b})
    net.point("road", {})
    if steer is None:
        net.damper("tire.front", "axle.front", "road", c_f / speed)
        net.load("steer.delta", {"lat.y": c_f, "yaw": a * c_f})
    else:
        net.steered_tire("tire.front", "axle.front", "road", steer, c_f, speed, trail)
    net.damper("tire.rear", "axle.rear", "road", c_r / speed)
    net.rate_coupling("lat.y", "yaw", geom.total_mass * speed)


Rows = tuple[np.ndarray, np.ndarray]


def road_plane_rows(geom: ChassisGeometry, speed: float, asm: Assembly) -> dict[str, Rows]:
    """Output rows of :data:`OUTPUTS` on an assembled network with `add_road_plane`."""
    rate, lat_v = asm.coordinate_rows("yaw", 1), asm.coordinate_rows("lat.y", 1)
    front = asm.element_force("tire.front")
    if "steer.delta" in asm.inputs:  # the steered wheel's share of the front force
        front = combine_rows((front, 1.0),
                         (asm.input_row("steer.delta"), axle_cornering_stiffness(geom)[0]))
    return {
        "yaw_rate": rate,
        "lat.a": combine_rows((asm.coordinate_rows("lat.y", 2), 1.0), (rate, speed)),  # v_y' + v r
        "lat.v": lat_v,
        "sideslip": combine_rows((lat_v, 1.0 / speed)),
        "tire.front.side_force": front,
        "tire.rear.side_force": asm.element_force("tire.rear"),
    }


def velocity_model(asm: Assembly, free: tuple[str, ...], rows: Mapping[str, Rows]
                   ) -> tuple[np.ndarray, ...]:
    """``(A, B, C, D)`` without the displacement states of the coordinates ``free``, which
    nothing depends on (no stiffness: heading and lateral position never feed back); the
    outputs are ``rows`` in order.

    Raises
    ------
    AssertionError
        a dropped state does feed back (a modelling error, not an input error).
    """
    drop = [asm.coordinates.index(c) for c in free]
    keep = [i for i in range(asm.n_states) if i not in drop]
    C = np.array([r[0] for r in rows.values()])
    if np.any(asm.A[:, drop]) or np.any(C[:, drop]):
        raise AssertionError(f"the network depends on the displacements of {free}")
    return (asm.A[np.ix_(keep, keep)], asm.B[keep], np.ascontiguousarray(C[:, keep]),
            np.array([r[1] for r in rows.values()]))


def single_track_model(geom: ChassisGeometry, speed: float) -> LinearModel:
    """The single-track model as a ridelab `LinearModel` (ridelab signal names).

    Parameters
    ----------
    geom : ChassisGeometry
        the car; needs the tyres' cornering stiffness and the yaw inertia.
    speed : float
        forward speed [m/s], positive.

    Returns
    -------
    LinearModel
        states ``lat.v``, ``yaw_rate``; input ``steer.delta``; outputs ``yaw_rate``,
        ``lat.a``, ``lat.v``, ``sideslip``, ``tire.front.side_force``, ``tire.rear.side_force``.

    Raises
    ------
    InputError
        for a speed that is not positive, or a missing cornering stiffness or yaw inertia.
    """
    A, B, C, D = single_track_matrices(geom, speed)
    units = {name: UNITS[name] for name in INPUTS + OUTPUTS}
    return LinearModel(A=A, B=B, C=C, D=D, states=STATES, inputs=INPUTS, outputs=OUTPUTS,
                       units=units, name="single_track")


def single_track_statespace(geom: ChassisGeometry, speed: float) -> control.StateSpace:
    """The single-track model as a python-control `StateSpace`.

    python-control reserves ``.`` in signal names (``system.signal`` in ``interconnect``), so
    the names are ridelab's with ``.`` replaced by ``_`` (`LinearModel.to_control`): input
    ``steer_delta`` [rad]; outputs ``yaw_rate`` [rad/s], ``lat_a`` [m/s²], ``lat_v`` [m/s],
    ``sideslip`` [rad], ``tire_front_side_force``, ``tire_rear_side_force`` [N].

    Parameters
    ----------
    geom : ChassisGeometry
        the car; needs the tyres' cornering stiffness and the yaw inertia.
    speed : float
        forward speed [m/s], positive.

    Returns
    -------
    control.StateSpace
        the model, named ``single_track``.
    """
    return single_track_model(geom, speed).to_control()


def lateral_response(geom: ChassisGeometry, *, speed: float, time: ArrayLike,
                     wheel_angle: ArrayLike) -> TimeResponse:
    """Lateral and yaw response of the single-track model to a front-wheel angle history.

    Starts from straight running; the wheel angle is taken linear between samples and the
    response is exact for such inputs (matrix exponential), e.g. a step steer
    (``wheel_angle`` a number: held from ``time[0]``).

    Parameters
    ----------
    geom : ChassisGeometry
        the car; needs the tyres' cornering stiffness and the yaw inertia.
    speed : float
        forward speed [m/s], positive.
    time : array_like
        strictly increasing sample times [s].
    wheel_angle : float or array_like
        front wheel angle [rad], + left: a number, or one value per sample.

    Returns
    -------
    TimeResponse
        ``steer.delta`` and the model's outputs (``yaw_rate``, ``lat.a``, ``lat.v``,
        ``sideslip``, ``tire.front.side_force``, ``tire.rear.side_force``).
    """
    A, B, C, D = single_track_matrices(geom, speed)
    t = check_time(time)
    delta = input_history(wheel_angle, t, "wheel_angle")
    _, y = simulate_linear(A, B, C, D, t - t[0], delta[:, None])
    signals = {"steer.delta": delta} | {name: y[:, i] for i, name in enumerate(OUTPUTS)}
    return TimeResponse(time=t, signals=MappingProxyType(signals),
                        units=MappingProxyType({k: UNITS[k] for k in signals}))
