"""The car in the road plane driven by its driver: steering mechanism, single track, tyres.

States: lateral velocity ``v_y`` and yaw rate ``r`` of the single-track car (``single_track``),
its heading ``psi`` and lateral position ``y`` (for a path-following driver), and, when the
steering mechanism moves by itself, the road-wheel angle ``delta`` and its rate. Small angles:

    alpha_f = delta - (v_y + a r) / v,        alpha_r = -(v_y - b r) / v
    F_yf = F_y(alpha_f, F_z,fl) + F_y(alpha_f, F_z,fr)       (rear alike)
    m (v_y' + v r) = F_yf + F_yr,             I_z r' = a F_yf - b F_yr
    psi' = r,                                 y' = v psi + v_y

with each tyre's vertical load ``F_z`` a history (static, or the ride model's dynamic load) and
``F_y`` linear or the Magic Formula (`ridelab.maneuvers.tire`). The steering mechanism of
Kruczek & Stribrsky (2004), eq. 11-12, referred to the road-wheel angle, with the overall
ratio ``i`` (steering-wheel angle per road-wheel angle) and the driver's torque ``T`` at the
steering wheel (``F_driver R_steer`` of the paper, ``R_steer`` the rim radius times ``i``)::

    M_tot = (1 + k_servo) i T - n_s F_yf,     J_steer delta'' = M_tot - c delta'

(``c`` the mechanism's damping, ``[steering] damping``, 0 in the paper).

The driver gives (``DriverInput.kind``):

``"angle"``
    the steering-wheel angle ``delta_sw``. With a rigid column ``delta = delta_sw / i`` and the
    torque follows from eq. 11: ``T = (J delta'' + n_s F_yf) / ((1 + k) i)``. With a column of
    torsional stiffness ``k_c`` the angle drives the column: ``T = k_c (delta_sw - i delta)``
    and ``delta`` moves by eq. 12.
``"torque"``
    the torque ``T``: ``delta`` moves by eq. 12 (free steering wheel).
``"path"``
    a path ``y_p(x)`` followed by a single-point preview driver: the wheel angle that turns
    the car onto the path at the preview distance ``L``, ``delta = (l + K v^2) 2 e / L^2``
    (the circle through the car tangent to its heading that reaches the lateral error ``e =
    y_p(x + L) - (y + L psi)``; ``K`` the understeer gradient), given as ``delta_sw = i delta``
    through the column as in ``"angle"``. Two human elements, both 0 by default: a reaction
    time (transport delay) ``tau_d`` — the error is the one the driver saw at ``t - tau_d``
    (the car's position and heading then, the path ``L`` ahead of where it was) — and a
    first-order neuromuscular lag ``tau_n`` between the command and the steering wheel,
    ``tau_n delta_sw' = delta_cmd - delta_sw`` (MacAdam 1981, "Application of an optimal
    preview control for simulation of closed-loop automobile driving", IEEE Trans. SMC 11(6),
    models the driver with a preview, a transport delay and such a lag; McRuer's crossover
    model of the human operator has the same elements, with an effective delay of the order of
    0.1-0.3 s).

The speed may vary along the run (braking or accelerating in the turn): the equations are
those of a body frame, ``m (v_y' + v r)`` holds for a varying ``v``, and the path driver's
preview point and gain follow ``v(t)``.

Integration: classical fourth-order Runge-Kutta on the sample grid, inputs linear and loads
held between samples.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from ..catalogue import Signal, signal_name
from ..errors import InputError
from .loads import ChassisGeometry
from .single_track import cg_to_axles
from .steering import understeer_gradient
from .tire import LinearTire, MagicFormulaTire, MF61Tire

__all__ = ["GRIP_QUANTITIES", "PLANE_CATALOGUE", "PLANE_SIGNALS", "DriverInput", "Steering",
           "drive"]

_PLAIN = {"steer.delta": "rad", "steer.rate": "rad/s", "steer.moment": "N m",
          "steer.sw_angle": "rad", "driver.torque": "N m", "driver.force": "N",
          "yaw_rate": "rad/s", "yaw": "rad", "lat.a": "m/s^2", "lat.v": "m/s", "lat.y": "m",
          "sideslip": "rad", "grip.capacity": "N", "grip.used": "-"}
_PER_AXLE = {"tire.slip": "rad", "tire.side_force": "N"}
_PER_CORNER = {"tire.side_force": "N", "tire.grip": "N"}

PLANE_CATALOGUE: Mapping[str, Signal] = {s.name: s for s in (
    *(Signal(name, name, unit) for name, unit in _PLAIN.items()),
    *(Signal(signal_name(q, corner=axle), q, unit, corner=axle)
      for axle in ("front", "rear") for q, unit in _PER_AXLE.items()),
    *(Signal(signal_name(q, corner=c), q, unit, corner=c)
      for c in ("fl", "fr", "rl", "rr") for q, unit in _PER_CORNER.items()))}
"""Every signal `drive` can give, by name: its quantity, axle or corner and unit."""

PLANE_SIGNALS: frozenset[str] = frozenset(PLANE_CATALOGUE)
"""Every signal `drive` can give (the grip signals with Magic-Formula tyres only)."""

GRIP_QUANTITIES = ("tire.grip", "grip.capacity", "grip.used")
"""The quantities only Magic-Formula tyres give (a tyre's lateral force capacity): at a corner
for that corner's tyre, without one for the car (at least one such tyre)."""

Tire = LinearTire | MagicFormulaTire | MF61Tire


@dataclass(frozen=True)
class Steering:
    """The steering mechanism of a vehicle file's ``[steering]`` (referred to the road wheels).

    Attributes
    ----------
    ratio : float
        overall steering ratio ``i``: steering-wheel angle per road-wheel angle [-].
    inertia : float
        ``J_steer``: mechanism and road wheels about the steering axes [kg m^2].
    trail : float
        ``n_s``: lever of the front side force about the steering axes [m].
    servo_gain : float
        ``k_servo`` [-].
    rim_radius : float
        steering-wheel radius [m] (the driver's force is the torque over it).
    column_stiffness : float or None
        torsional stiffness of the column at the steering wheel [N m/rad]; None: rigid.
    damping : float
        viscous damping of the mechanism at the road wheels [N m s/rad].
    """

    ratio: float
    inertia: float
    trail: float
    servo_gain: float = 0.0
    rim_radius: float = 0.19
    column_stiffness: float | None = None
    damping: float = 0.0


@dataclass(frozen=True)
class DriverInput:
    """What the driver does.

    Attributes
    ----------
    kind : str
        ``"angle"`` (steering-wheel angle [rad]), ``"torque"`` (torque at the steering wheel
        [N m]) or ``"path"``.
    values : ndarray or None
        the angle or torque on the time grid (``angle``, ``torque``).
    path : callable or None
        ``y_p(x)`` [m] of the distance travelled [m] (``path``).
    preview : float
        preview distance [m] (``path``).
    delay : float
        the path driver's reaction time [s]: he steers on what he saw that long ago.
    lag : float
        time constant [s] of the first-order lag between the path driver's command and the
        steering-wheel angle (his arms' neuromuscular lag).
    """

    kind: str
    values: np.ndarray | None = None
    path: Callable[[np.ndarray], np.ndarray] | None = None
    preview: float = 15.0
    delay: float = 0.0
    lag: float = 0.0


def _scalar_tire(tire: Tire, load: np.ndarray) -> Callable[[int, float], float]:
    """The tyre's side force at sample ``k`` (its load held over the step) and slip [rad]."""
    if isinstance(tire, LinearTire):
        stiff = np.where(load > 0.0, tire.cornering_stiffness, 0.0).tolist()
        return lambda k, alpha: stiff[k] * alpha
    if isinstance(tire, MF61Tire):
        return _scalar_mf61(tire, load)
    b, d, e = (x.tolist() for x in tire._factors(load))
    c = tire.shape
    atan, sin = math.atan, math.sin

    def force(k: int, alpha: float) -> float:
        bx = b[k] * alpha * _PER_RAD
        return d[k] * sin(c * atan(bx - e[k] * (bx - atan(bx))))

    return force


_PER_RAD = 180.0 / math.pi  # the Magic Formula's slip is in degrees


def _scalar_mf61(tire: MF61Tire, load: np.ndarray) -> Callable[[int, float], float]:
    """`MF61Tire.lateral_force` at sample ``k`` for one slip angle [rad], in scalar arithmetic."""
    b, c, d, e_pos, e_neg, shy, svy, _ = (x.tolist() for x in tire._factors(load))
    atan, sin = math.atan, math.sin

    def force(k: int, alpha: float) -> float:
        ay = shy[k] - alpha
        bx = b[k] * ay
        e = e_pos[k] if ay >= 0.0 else e_neg[k]
        return d[k] * sin(c[k] * atan(bx - e * (bx - atan(bx)))) + svy[k]

    return force


def drive(geom: ChassisGeometry, steering: Steering, tires: Mapping[str, Tire], *,
          time: np.ndarray, speed: np.ndarray, loads: Mapping[str, np.ndarray],
          driver: DriverInput) -> dict[str, np.ndarray]:
    """Simulate the car in the road plane under its driver (module docstring).

    Parameters
    ----------
    geom : ChassisGeometry
        the car (masses, CG, yaw inertia).
    steering : Steering
        the mechanism.
    tires : mapping
        the tyre of each corner ``fl fr rl rr`` (`LinearTire`, `MagicFormulaTire` or
        `MF61Tire`).
    time : ndarray
        uniform time grid [s].
    speed : ndarray
        forward speed on the grid [m/s], > 0.
    loads : mapping
        vertical load histories ``fl fr rl rr`` [N].
    driver : DriverInput

    Returns
    -------
    dict of ndarray
        ``steer.delta`` [rad], ``steer.rate`` [rad/s], ``steer.moment`` (M_tot) [N m],
        ``steer.sw_angle`` [rad], ``driver.torque`` [N m], ``driver.force`` [N], ``yaw_rate``
        [rad/s], ``yaw`` [rad], ``lat.a`` [m/s^2], ``lat.v`` [m/s], ``lat.y`` [m],
        ``sideslip`` [rad], ``tire.front.slip``, ``tire.rear.slip`` [rad],
        ``tire.front.side_force``, ``tire.rear.side_force``, ``tire.<c>.side_force`` [N], and
        for Magic-Formula tyres ``tire.<c>.grip`` (the peak side force at the tyre's load, its
        lateral force capacity) and ``grip.capacity`` (their sum) [N], ``grip.used`` (the
        share of it the side forces use) [-].
    """
    t = np.asarray(time, float)
    v = np.asarray(speed, float)
    n = t.size
    if np.any(v <= 0.0):
        raise InputError("a driver's steering manoeuvre needs a speed > 0 throughout",
                         where="maneuver")
    if geom.yaw_inertia is None:
        raise InputError("the yaw inertia [kg m^2] is missing", where="body.yaw_inertia")
    dt = float(t[1] - t[0])
    m, iz = geom.total_mass, geom.yaw_inertia
    a, b = cg_to_axles(geom)
    load = {c: np.asarray(loads[c], float) for c in ("fl", "fr", "rl", "rr")}
    f_fl, f_fr, f_rl, f_rr = (_scalar_tire(tires[c], load[c]) for c in load)
    i_s, j_s, n_s = steering.ratio, steering.inertia, steering.trail
    gain = (1.0 + steering.servo_gain) * i_s
    kc, c_s = steering.column_stiffness, steering.damping
    torque_input = driver.kind == "torque"
    dynamic = torque_input or kc is not None
    lag = driver.lag if driver.kind == "path" else 0.0
    states = [[0.0] * 7 for _ in range(n)]  # v_y, r, psi, y, delta, delta', lagged sw angle
    cmd_full, cmd_half = _commands(driver, t, v, geom, i_s, states)
    vel = v.tolist()
    vel_half = (0.5 * (v[1:] + v[:-1])).tolist()

    def rates(k: int, vk: float, x: list[float], cmd: float) -> list[float]:
        vy, r, psi, _y, delta, rate, lagged = x
        sw = lagged if lag > 0.0 else cmd
        if not dynamic:
            delta = sw / i_s
        af = delta - (vy + a * r) / vk
        ar = -(vy - b * r) / vk
        fyf = f_fl(k, af) + f_fr(k, af)
        fyr = f_rl(k, ar) + f_rr(k, ar)
        out = [(fyf + fyr) / m - vk * r, (a * fyf - b * fyr) / iz, r, vk * psi + vy, 0.0, 0.0,
               (cmd - lagged) / lag if lag > 0.0 else 0.0]
        if dynamic:
            torque = sw if torque_input or kc is None else kc * (sw - i_s * delta)
            out[4] = rate
            out[5] = (gain * torque - n_s * fyf - c_s * rate) / j_s
        return out

    def shifted(x: list[float], k: list[float], h: float) -> list[float]:
        return [xi + h * ki for xi, ki in zip(x, k, strict=True)]

    path = driver.kind == "path"
    sw_hist = [0.0 if lag > 0.0 else cmd_full(0, states[0])]
    for k in range(n - 1):
        x = states[k]
        k1 = rates(k, vel[k], x, cmd_full(k, x))
        x2 = shifted(x, k1, 0.5 * dt)
        s2 = cmd_half(k, x2)
        k2 = rates(k, vel_half[k], x2, s2)
        x3 = shifted(x, k2, 0.5 * dt)
        k3 = rates(k, vel_half[k], x3, cmd_half(k, x3) if path else s2)
        x4 = shifted(x, k3, dt)
        k4 = rates(k, vel[k + 1], x4, cmd_full(k + 1, x4))
        nxt = [xi + dt / 6.0 * (p + 2 * q + 2 * u + w)
               for xi, p, q, u, w in zip(x, k1, k2, k3, k4, strict=True)]
        states[k + 1] = nxt
        sw_hist.append(nxt[6] if lag > 0.0 else cmd_full(k + 1, nxt))
    return _signals(np.array(states), np.array(sw_hist), v, dt, dynamic, steering, tires,
                    load, geom, torque_input)


def _commands(driver: DriverInput, t: np.ndarray, v: np.ndarray, geom: ChassisGeometry,
              ratio: float, states: list[list[float]]) -> tuple[Callable, Callable]:
    """The driver's command at samples and half samples, as functions of the sample and the
    stage's state (a path driver with a delay reads the stored ``states`` at the time he saw
    the car, linear between samples)."""
    if driver.kind == "path":
        if driver.path is None:
            raise InputError("a path driver needs a path", where="maneuver")
        if not (math.isfinite(driver.delay) and driver.delay >= 0.0
                and math.isfinite(driver.lag) and driver.lag >= 0.0):
            raise InputError(f"the driver's delay {driver.delay!r} s and lag {driver.lag!r} s "
                             "must be >= 0", where="maneuver")
        dt = float(t[1] - t[0])
        dist = np.concatenate(([0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)))
        gain = ratio * 2.0 * (geom.wheelbase + understeer_gradient(geom) * v**2) \
            / driver.preview**2
        delay = driver.delay

        def seen_at(times: np.ndarray) -> np.ndarray:
            """Where the car was when the driver saw it [m] (before the run: at v[0])."""
            tau = times - delay
            return np.where(tau >= 0.0, np.interp(tau, t, dist), v[0] * tau)

        t_half = 0.5 * (t[1:] + t[:-1])
        full = np.asarray(driver.path(seen_at(t) + driver.preview), float).tolist()
        half = np.asarray(driver.path(seen_at(t_half) + driver.preview), float).tolist()
        g_full, g_half = gain.tolist(), (0.5 * (gain[1:] + gain[:-1])).tolist()
        lp = driver.preview

        def seen(k: int, now: float, x: list[float]) -> tuple[float, float]:
            """The car's lateral position and heading ``delay`` before ``now`` (``t[k] <= now
            <= t[k] + dt``, ``x`` the state at ``now``)."""
            if delay == 0.0:
                return x[3], x[2]
            tau = now - delay
            if tau <= 0.0:
                return states[0][3], states[0][2]
            if tau >= t[k]:  # inside the current step: between the sample and the stage
                w = (tau - t[k]) / (now - t[k]) if now > t[k] else 0.0
                s0 = states[k]
                return s0[3] + w * (x[3] - s0[3]), s0[2] + w * (x[2] - s0[2])
            j = min(int(tau / dt), k - 1)
            w = tau / dt - j
            s0, s1 = states[j], states[j + 1]
            return s0[3] + w * (s1[3] - s0[3]), s0[2] + w * (s1[2] - s0[2])

        t_list = t.tolist()

        def at(k: int, x: list[float]) -> float:
            y, psi = seen(k, t_list[k], x)
            return g_full[k] * (full[k] - (y + lp * psi))

        def mid(k: int, x: list[float]) -> float:
            y, psi = seen(k, t_list[k] + 0.5 * dt, x)
            return g_half[k] * (half[k] - (y + lp * psi))

        return at, mid
    if driver.kind not in ("angle", "torque"):
        raise InputError(f"driver input {driver.kind!r} is unknown (angle, torque, path)",
                         where="maneuver")
    values = np.asarray(driver.values, float) if driver.values is not None else None
    if values is None or values.shape != t.shape:
        raise InputError(f"driver input {driver.kind!r} needs one value per sample",
                         where="maneuver")
    vals, halves = values.tolist(), (0.5 * (values[1:] + values[:-1])).tolist()
    return (lambda k, _x: vals[k]), (lambda k, _x: halves[k])


def _signals(states: np.ndarray, sw: np.ndarray, v: np.ndarray, dt: float, dynamic: bool,
             steering: Steering, tires: Mapping[str, Tire], load: Mapping[str, np.ndarray],
             geom: ChassisGeometry, torque_input: bool) -> dict[str, np.ndarray]:
    """The outputs on the grid, from the states (tyre forces vectorised, loads as in the
    steps)."""
    i_s, j_s, n_s = steering.ratio, steering.inertia, steering.trail
    gain = (1.0 + steering.servo_gain) * i_s
    a, b = cg_to_axles(geom)
    vy, r = states[:, 0], states[:, 1]
    delta = states[:, 4] if dynamic else sw / i_s
    af = delta - (vy + a * r) / v
    ar = -(vy - b * r) / v
    side = {c: np.asarray(tires[c].lateral_force(af if c[0] == "f" else ar, load[c]), float)
            for c in load}
    fyf, fyr = side["fl"] + side["fr"], side["rl"] + side["rr"]
    if dynamic:
        rate = states[:, 5]
        kc = steering.column_stiffness  # None (rigid) only with a torque input here
        torque = sw if torque_input or kc is None else kc * (sw - i_s * delta)
        moment = gain * torque - n_s * fyf  # eq. 11
    else:
        rate = np.gradient(delta, dt)
        moment = j_s * np.gradient(rate, dt) + steering.damping * rate  # eq. 12
        torque = (moment + n_s * fyf) / gain  # eq. 11 solved for the driver's torque
    out = {
        "steer.delta": delta, "steer.rate": rate, "steer.moment": moment,
        "steer.sw_angle": i_s * delta if torque_input else sw, "driver.torque": torque,
        "driver.force": torque / steering.rim_radius,
        "yaw_rate": r, "yaw": states[:, 2], "lat.v": vy, "lat.y": states[:, 3],
        "lat.a": (fyf + fyr) / geom.total_mass, "sideslip": vy / v,
        "tire.front.slip": af, "tire.rear.slip": ar,
        "tire.front.side_force": fyf, "tire.rear.side_force": fyr,
    }
    grip = []
    for c, f in side.items():
        out[f"tire.{c}.side_force"] = f
        tyre = tires[c]
        if isinstance(tyre, MagicFormulaTire | MF61Tire):
            out[f"tire.{c}.grip"] = np.asarray(tyre.peak(load[c]), float)
            grip.append(out[f"tire.{c}.grip"])
    if grip:
        capacity = np.sum(grip, axis=0)
        out["grip.capacity"] = capacity
        out["grip.used"] = np.abs(fyf + fyr) / np.where(capacity > 0.0, capacity, np.inf)
    return out
