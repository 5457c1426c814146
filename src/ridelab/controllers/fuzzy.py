"""Fuzzy control from single-input rule modules, with a road observer and delay compensation.

After the design reviewed by Youb et al. (2010) (Yoshimura & Teramura, *Active suspension
control of a one-wheel car model using single input rule modules fuzzy reasoning and a
disturbance observer*, J. Zhejiang Univ. Sci. 6A, 2005), run inside the kernel for every
corner with a force actuator. Three parts:

**Single-input rule modules (SIRMs).** Each premise p_i has its own rule base: ``x_i =
p_i / scale_i`` clipped to [-1, 1], triangular membership functions centred at
``centres`` (default NB NS ZO PS PB at -1, -0.5, 0, 0.5, 1; neighbours cross at 0.5), singleton
consequents ``outputs``; the module's output is the membership-weighted mean
``f_i = Σ_j μ_ij o_ij / Σ_j μ_ij``. The force is ``u = u_max clip(Σ_i w_i f_i, -1, 1)`` with
the importance degrees w_i. Default modules (`default_modules`):

* body velocity above the corner, skyhook-like: NB → push up ... PB → pull down, firmer at
  large velocities (consequents 1, 0.35, 0, -0.35, -1);
* suspension travel: nearly idle mid-stroke, firm near the stroke limit (a soft end stop;
  1, 0.1, 0, -0.1, -1);
* estimated road velocity: a rising road pushes the wheel up and the passive damper drags the
  body along; the module pulls against it (1, 0.5, 0, -0.5, -1), cancelling part of that
  transmission.

**Disturbance observer.** A Luenberger observer of the corner's quarter car (`QuarterCar`)
in relative coordinates ``x = [travel, tyre deflection, z_b', z_w', v_r]``, the road velocity
v_r augmented as a first-order Gauss-Markov state (``v_r' = -v_r / tau_r + w``), fed by the
study's sensors: body and wheel accelerometers and the travel transducer. Its gain is the
steady-state Kalman gain for road intensity ``q_r`` and sensor noise intensities 1e-4
(m/s^2)^2 s (accelerometers) and 1e-8 m^2 s (travel); the one pole the sensors cannot place (a
common velocity of body, wheel and road) is leaked at 1/tau_r (`road_observer`). It is
discretised with the actuator force held over a sample (zero-order hold). Body velocity and
road velocity premises are the observer's estimates; travel is measured.

**Delay compensation (Smith predictor).** A pneumatic actuator is slow: the kernel applies the
command after ``actuator_delay`` (dead time) and a first-order lag of ``actuator_bandwidth``.
The controller keeps the commands still in the dead time and a model of the quarter car; it
adds to the premises the difference between the model driven by the undelayed and by the
delayed command (both through the lag), i.e. the response the commands already issued will
cause, so the rules act as if there were no dead time. The observer is driven by the modelled
applied (delayed, lagged) force. The rate limit and saturation are not in the model. It helps
when the dead time is a sizeable part of the body mode's period: on the MathWorks car's bump
it cuts the body acceleration RMS by 19 % at 100 ms and 6 % at 50 ms, and nothing at 20 ms
(docs/theory.md has the figures).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.linalg

from ..errors import ComputationError, InputError
from ..hook import KernelController
from ..law_kinds import FZ_HEAD, LAW_FUZZY
from ..linear import LinearModel
from ..vehicle import Vehicle
from .base import DEFAULT_SAMPLE_TIME
from .family import Family, typed_option
from .nonlinear import (
    check_choice,
    check_nonnegative,
    check_positive,
    corner_output,
    design_family,
    pack_law,
    resolve_plant,
)
from .sliding import QuarterCar, quarter_car

__all__ = ["FAMILY", "PREMISES", "RoadObserver", "RuleModule", "default_modules",
           "design_fuzzy", "pack_fuzzy_block", "road_observer"]

#: the premises a rule module can use: observer body velocity [m/s], measured suspension
#: travel [m], observer road velocity [m/s]
PREMISES = ("body.v", "susp.travel", "road.v", "tire.force")
Compensation = Literal["smith", "none"]

_SENSOR_NOISE = (1e-4, 1e-4, 1e-8)  # body.a, wheel.a [(m/s^2)^2 s], travel [m^2 s]
_NB_TO_PB = (-1.0, -0.5, 0.0, 0.5, 1.0)


@dataclass(frozen=True)
class RuleModule:
    """One single-input rule module.

    Attributes
    ----------
    premise : str
        one of `PREMISES`.
    scale : float
        premise value mapped to 1 [m/s or m].
    importance : float
        importance degree w [-].
    centres : tuple of float
        centres of the triangular membership functions on [-1, 1], increasing.
    outputs : tuple of float
        singleton consequent of each membership function, as a fraction of u_max [-].
    """

    premise: str
    scale: float
    importance: float
    centres: tuple[float, ...] = _NB_TO_PB
    outputs: tuple[float, ...] = (1.0, 0.5, 0.0, -0.5, -1.0)

    def __post_init__(self) -> None:
        where = "controller fuzzy"
        check_choice(where, "premise", self.premise, PREMISES)
        check_positive(where, scale=self.scale)
        check_nonnegative(where, importance=self.importance)
        c = np.asarray(self.centres, float)
        if c.size < 2 or np.any(np.diff(c) <= 0.0) or len(self.outputs) != c.size:
            raise InputError(f"rule module {self.premise}: need >= 2 increasing centres and one "
                             "output per centre", where=where)


def default_modules(*, v_scale: float = 0.3, travel_scale: float = 0.1,
                    road_scale: float = 0.5, w_velocity: float = 1.0, w_travel: float = 0.5,
                    w_road: float = 0.2) -> tuple[RuleModule, ...]:
    """The three default rule modules (body velocity, travel, road velocity).

    Parameters
    ----------
    v_scale : float
        body velocity at full membership [m/s].
    travel_scale : float
        travel at full membership [m] (the stroke limit is a good choice).
    road_scale : float
        road velocity at full membership [m/s].
    w_velocity, w_travel, w_road : float
        importance degrees [-].
    """
    return (RuleModule("body.v", v_scale, w_velocity, outputs=(1.0, 0.35, 0.0, -0.35, -1.0)),
            RuleModule("susp.travel", travel_scale, w_travel,
                       outputs=(1.0, 0.1, 0.0, -0.1, -1.0)),
            RuleModule("road.v", road_scale, w_road))


# -- observer ----------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class RoadObserver:
    """Discrete road observer of one corner: ``x+ = Phi x + G_f f + G_y (y - D_y f_prev)``.

    Continuous form ``x' = A_o x + B f + L (y - D f)``, ``A_o`` = ``A - L C`` with its slowest
    pole leaked (`road_observer`).

    Attributes
    ----------
    A, B, C, D : ndarray
        continuous model over ``[travel, tyre deflection, z_b', z_w', v_r]``, input the
        actuator force, outputs ``[body.a, wheel.a, susp.travel]``.
    gain : ndarray, shape (5, 3)
        the continuous observer gain L (Kalman).
    phi, gamma_f, gamma_y : ndarray
        the observer discretised at the sample time.
    poles : ndarray
        the observer's poles [1/s]: eig(A - L C) with the slowest moved to -1/tau_r.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    gain: np.ndarray
    phi: np.ndarray
    gamma_f: np.ndarray
    gamma_y: np.ndarray
    poles: np.ndarray


def _relative_model(qc: QuarterCar, tau_r: float) -> tuple[np.ndarray, ...]:
    """The observer's model: the corner's quarter car (its network) in the coordinates
    ``[travel, tyre deflection, z_b', z_w', v_r]``, the road velocity ``v_r`` a first-order
    Markov process of time constant ``tau_r`` [s] (the road model is the observer's)."""
    asm = qc.network().assemble()
    col = {u: i for i, u in enumerate(asm.inputs)}
    # x = [z_b, z_w, z_b', z_w'] = S r + z_r [1, 1, 0, 0] with r the relative coordinates
    S = np.zeros((4, 5))
    S[0, :2] = S[1, 1] = S[2, 2] = S[3, 3] = 1.0

    def relative(rows: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, float]:
        cx, cw = rows
        if abs(cx[0] + cx[1] + cw[col["road.z"]]) > 1e-9 * max(np.max(np.abs(cx)), 1.0):
            raise ComputationError("the quarter car depends on the road height itself")
        r = cx @ S
        r[4] += cw[col["road.v"]]
        return r, float(cw[col["act.force"]])

    ab, db = relative(asm.acceleration("body.z"))
    aw, dw = relative(asm.acceleration("wheel.z"))
    travel_rate, _ = relative(asm.relative("body.z", "wheel.z", "velocity"))
    tyre_rate, _ = relative(asm.relative("wheel.z", "road", "velocity"))
    travel, _ = relative(asm.relative("body.z", "wheel.z"))
    road = np.zeros(5)
    road[4] = -1.0 / tau_r
    A = np.vstack([travel_rate, tyre_rate, ab, aw, road])
    B = np.array([0.0, 0.0, db, dw, 0.0])
    C = np.vstack([ab, aw, travel])
    D = np.array([db, dw, 0.0])
    return A, B, C, D


def _zoh(A: np.ndarray, B: np.ndarray, ts: float) -> tuple[np.ndarray, np.ndarray]:
    n, m = A.shape[0], B.shape[1]
    M = scipy.linalg.expm(np.block([[A, B], [np.zeros((m, n + m))]]) * ts)
    return M[:n, :n], M[:n, n:]


def _leak_slowest(Ao: np.ndarray, rate: float) -> np.ndarray:
    """``Ao`` with its slowest (real) eigenvalue moved to ``-rate``, the others kept.

    Rank-one deflation ``Ao - (mu + rate) v w'`` with the right and left eigenvectors v, w of
    that eigenvalue mu (``w' v = 1``): the other right eigenvectors are orthogonal to w.
    """
    mu, left, right = scipy.linalg.eig(Ao, left=True, right=True)
    i = int(np.argmin(np.abs(mu)))
    if abs(mu[i]) >= rate or abs(mu[i].imag) > 0.0:
        return Ao
    v, w = right[:, i].real, left[:, i].real
    return Ao - (mu[i].real + rate) * np.outer(v, w) / (w @ v)


def road_observer(qc: QuarterCar, *, sample_time: float = DEFAULT_SAMPLE_TIME,
                  road_time_constant: float = 0.5,
                  road_intensity: float = 1e4) -> RoadObserver:
    """The Kalman-tuned Luenberger observer of a corner's states and road velocity.

    Accelerometers and a travel sensor cannot see a common velocity of body, wheel and road
    (a constant slope): the Kalman filter's pole on that direction sits near the transmission
    zero at s = 0 and would let the estimates drift for minutes. That one pole is moved to
    ``-1 / tau_r`` (a leaky integration of the common velocity, as in production skyhook
    controllers); the other poles stay where the Kalman gain put them.

    Parameters
    ----------
    qc : QuarterCar
    sample_time : float
        [s].
    road_time_constant : float
        tau_r of the road-velocity model and of the leak [s]: velocity content slower than
        this is not estimated.
    road_intensity : float
        two-sided intensity of the road-velocity model's white input [m^2/s^3]; larger makes
        the observer faster and noisier.

    Raises
    ------
    ComputationError
        no stabilising observer gain.
    """
    A, B, C, D = _relative_model(qc, road_time_constant)
    G = np.zeros((5, 1))
    G[4, 0] = 1.0
    R = np.array(_SENSOR_NOISE)
    try:
        P = scipy.linalg.solve_continuous_are(A.T, C.T, road_intensity * G @ G.T, np.diag(R))
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ComputationError(f"road observer design failed: {exc}") from exc
    L = P @ C.T / R
    Ao = _leak_slowest(A - L @ C, 1.0 / road_time_constant)
    phi, gam = _zoh(Ao, np.column_stack([B, L]), sample_time)
    return RoadObserver(A, B, C, D, L, phi, gam[:, 0], gam[:, 1:], np.linalg.eigvals(Ao))


# -- packing -----------------------------------------------------------------------------------
def _premise_rows(modules: Sequence[RuleModule], qc: QuarterCar,
                  smith: bool) -> tuple[np.ndarray, ...]:
    """Rows of each premise over the observer state, the sensors and the predictor state."""
    npr = len(modules)
    px, py, pq = np.zeros((npr, 5)), np.zeros((npr, 3)), np.zeros((npr, 4))
    kt, ct = qc.tire_stiffness, qc.tire_damping
    for i, m in enumerate(modules):
        if m.premise == "body.v":
            px[i, 2], pq[i, 2] = 1.0, 1.0
        elif m.premise == "susp.travel":
            py[i, 2], pq[i, 0] = 1.0, 1.0
        elif m.premise == "road.v":
            px[i, 4] = 1.0
        else:  # dynamic tyre force -k_t d - c_t (z_w' - v_r), positive pushing the wheel up
            px[i, 1], px[i, 3], px[i, 4] = -kt, -ct, ct
            pq[i, 1], pq[i, 3] = -kt, -ct
    if not smith:
        pq[:] = 0.0
    return px, py, pq


def pack_fuzzy_block(obs: RoadObserver, qc: QuarterCar, modules: Sequence[RuleModule], *,
                     u_max: float, delay_steps: int, ring: int, alpha: float, smith: bool,
                     sample_time: float) -> np.ndarray:
    """One corner's parameter block of `ridelab.simulation.laws.fuzzy_step`."""
    nm = len(modules[0].centres)
    if any(len(m.centres) != nm for m in modules):
        raise InputError("every rule module needs the same number of membership functions",
                         where="controller fuzzy")
    px, py, pq = _premise_rows(modules, qc, smith)
    A, B, _, _ = _relative_model(qc, 1.0)
    phi_q, g_q = _zoh(A[:4, :4], B[:4, None], sample_time)
    head = [5, 4, nm, len(modules), delay_steps, ring]
    assert len(head) == FZ_HEAD
    rules = [np.concatenate([[m.scale, m.importance], m.centres, m.outputs]) for m in modules]
    return np.concatenate([head, obs.phi.ravel(), obs.gamma_f, obs.gamma_y.ravel(), obs.D,
                           px.ravel(), py.ravel(), pq.ravel(), phi_q.ravel(), g_q[:, 0],
                           [alpha], *rules, [u_max]])


def _actuator_dynamics(sp: object, delay: float | None, bandwidth: float | None,
                       ts: float) -> tuple[int, float]:
    d = delay if delay is not None else getattr(sp, "actuator_delay", None)
    bw = bandwidth if bandwidth is not None else getattr(sp, "actuator_bandwidth", None)
    steps = round(d / ts) if d else 0
    alpha = 1.0 - math.exp(-2.0 * math.pi * bw * ts) if bw else 1.0
    return steps, alpha


def design_fuzzy(model: Vehicle | LinearModel, *, u_max: float = 1500.0,
                 v_scale: float = 0.3, travel_scale: float | None = None,
                 road_scale: float = 0.5, w_velocity: float = 1.0, w_travel: float = 0.5,
                 w_road: float = 0.2, modules: Sequence[RuleModule] | None = None,
                 compensation: Compensation = "smith", delay: float | None = None,
                 bandwidth: float | None = None, road_time_constant: float = 0.5,
                 road_intensity: float = 1e4, sample_time: float = DEFAULT_SAMPLE_TIME,
                 name: str = "fuzzy") -> KernelController:
    """A SIRMs fuzzy force command with a road observer for every force-actuated corner.

    Parameters
    ----------
    model : Vehicle or LinearModel
        the vehicle; a `Vehicle` checks the actuator kind and gives its delay, bandwidth and
        travel limit.
    u_max : float
        force at full output [N]; the command stays within ±u_max.
    v_scale, travel_scale, road_scale, w_velocity, w_travel, w_road
        the default modules' scales [m/s, m, m/s] and importance degrees [-]
        (`default_modules`); ``travel_scale`` defaults to each corner's ``travel_limit``
        (0.1 m when unknown). The defaults were tuned on the MathWorks quarter car
        (importance 0.2 of the road module: more cuts body acceleration further but raises
        the dynamic tyre load).
    modules : sequence of RuleModule, optional
        rule modules replacing the default ones (and their keywords).
    compensation : {"smith", "none"}
        Smith-predictor compensation of the actuator dead time, or none.
    delay : float, optional
        actuator dead time to compensate [s] (default the file's ``actuator_delay``).
    bandwidth : float, optional
        actuator lag bandwidth of the predictor's model [Hz] (default the file's
        ``actuator_bandwidth``; none = no lag).
    road_time_constant : float
        tau_r of the observer's road-velocity model [s].
    road_intensity : float
        the observer's road-velocity intensity [m^2/s^3] (the default makes a fast observer,
        suited to the noise-free simulation; lower it for noisy sensors).
    sample_time : float
        [s].
    name : str
        controller name.

    Returns
    -------
    KernelController
        law ``LAW_FUZZY``; measurements ``body.a[.<c>]``, ``wheel[.<c>].a``,
        ``susp[.<c>].travel``.

    Raises
    ------
    InputError
        no force actuator, a bad value.
    """
    where = f"controller {name}"
    check_positive(where, u_max=u_max, sample_time=sample_time, bandwidth=bandwidth,
                   road_time_constant=road_time_constant, road_intensity=road_intensity,
                   travel_scale=travel_scale)
    if delay is not None:
        check_nonnegative(where, delay=delay)
    check_choice(where, "compensation", compensation, ("smith", "none"))
    plant = resolve_plant(model, name, "force")
    dyn = [_actuator_dynamics(sp, delay, bandwidth, sample_time) for sp in plant.suspensions]
    ring = max(max(s for s, _ in dyn), 1)
    signals, blocks = [], []
    for corner, command, sp, (steps, alpha) in zip(plant.corners, plant.commands,
                                                   plant.suspensions, dyn, strict=True):
        qc = quarter_car(plant.model, corner, command)
        obs = road_observer(qc, sample_time=sample_time, road_time_constant=road_time_constant,
                            road_intensity=road_intensity)
        limit = sp.travel_limit if sp is not None and sp.travel_limit else 0.1
        mods = modules if modules is not None else default_modules(
            v_scale=v_scale, travel_scale=travel_scale or limit, road_scale=road_scale,
            w_velocity=w_velocity, w_travel=w_travel, w_road=w_road)
        signals.append([{corner_output(plant.model, *pq, corner): 1.0}
                        for pq in (("body", "a"), ("wheel", "a"), ("susp", "travel"))])
        blocks.append(pack_fuzzy_block(obs, qc, mods, u_max=u_max, delay_steps=steps,
                                       ring=ring, alpha=alpha,
                                       smith=compensation == "smith", sample_time=sample_time))
    measurements, params = pack_law(signals, blocks)
    state = np.zeros(1 + len(plant.corners) * (5 + 4 + 2 + ring))
    return KernelController(name, measurements, plant.commands, sample_time, LAW_FUZZY,
                            params, state)


_FUZZY_KEYS = {
    "u_max": typed_option(1500.0, "force at full output [N]"),
    "v_scale": typed_option(0.3, "body velocity at full membership [m/s]"),
    "travel_scale": typed_option(None, "travel at full membership [m] (default travel_limit)"),
    "road_scale": typed_option(0.5, "road velocity at full membership [m/s]"),
    "w_velocity": typed_option(1.0, "importance of the body-velocity module [-]"),
    "w_travel": typed_option(0.5, "importance of the travel module [-]"),
    "w_road": typed_option(0.2, "importance of the road-velocity module [-]"),
    "compensation": typed_option("smith", "actuator dead-time compensation", ("smith", "none")),
    "delay": typed_option(None, "dead time to compensate [s] (default actuator_delay)"),
    "bandwidth": typed_option(None, "actuator lag of the predictor [Hz] (default "
                                 "actuator_bandwidth)"),
    "road_time_constant": typed_option(0.5, "observer road-velocity time constant [s]"),
    "road_intensity": typed_option(1e4, "observer road-velocity intensity [m^2/s^3]"),
    "sample_time": typed_option(DEFAULT_SAMPLE_TIME, "controller sample time [s]"),
}

#: the spec parser's entries of this module, by family name
FAMILY: dict[str, Family] = {
    "fuzzy": design_family(
        "fuzzy", design_fuzzy, _FUZZY_KEYS,
        "SIRMs fuzzy force, road observer, Smith-predicted actuator delay"),
}
