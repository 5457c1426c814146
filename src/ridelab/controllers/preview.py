"""Preview LQR: the road ahead (look-ahead sensor) or the front wheels' road (wheelbase
preview) in a discrete LQ-optimal (H2) state feedback.

Design model, at the controller's sample time ``Ts``:

- the plant relative to the road equilibrium (`ridelab.controllers.lqr.road_equilibrium`),
  ``x̃' = A x̃ + B_u u + (B_v - Π) ż_r``, discretised exactly with the commands and the road
  velocity held over each sample (a road height linear between samples, as the simulation's
  first-order hold gives it): ``x̃[k+1] = Φ x̃[k] + Γ_u u[k] + Γ_c ż_c[k]`` per corner c;
- per wheel track, a shift register of the road velocities at the **sensor point** a
  distance ``L`` ahead of the front axle: ``v_j[k] = w[k - j]`` (j = 1 ... M), where ``w[k]``
  is the road velocity at the sensor point over the interval ``[k, k+1]``, white with
  two-sided intensity q (ISO 8608 with waviness 2 is white road velocity,
  ``q = (2π n0)² G_d(n0) V / 2``). A wheel ``n`` samples behind the sensor meets
  ``ż_c[k] = v_n[k]`` (``w[k]`` itself when ``n = 0``): the front axle is ``N = round(L / (V
  Ts))`` samples behind, the rear axle ``N + round(l / (V Ts))`` (wheelbase l). ``M`` is the
  rear axle's delay (the front's on a quarter car). This is the exact discrete delay chain;
  the register's states are part of the closed loop, which stays linear.

The cost is the continuous one of `ridelab.controllers.lqr.output_cost` sampled:
``Σ x̃'Q x̃ + 2 x̃'N u + u'R u`` (times Ts). On the augmented state ``s = [x̃; v]`` the
DARE's solution has the plant's own DARE solution ``P`` as its plant block, so the state gain
``K_x`` is that of the same-weight discrete LQR without preview, and the preview gains follow
from a backward recursion (Tomizuka's result, with the cross term): with
``A_c = Φ - Γ_u K_x``, ``Y_j = P E_j + A_c' Y_{j+1}`` (``Y_{M+1} = 0``; ``E_j`` the plant
column register entry j drives) and ``K_v,j = (R + Γ_u'P Γ_u)^-1 Γ_u' Y_j``. The test solves
`scipy.linalg.solve_discrete_are` on the explicitly built augmented system instead.

The controller: ``u = -K_x x̃ - Σ K_v,j v_j``, reading the model's states, the road height at
each corner from an output with it as feedthrough (``tire.<c>.defl``, as the full-state LQR
does) and the road height at the sensor point. It keeps the last M sensor heights as its
state and differences them, ``v_j = (h[k-j+1] - h[k-j]) / Ts``. For wheelbase preview the
sensor point is the front wheel (``L = 0``) and its height comes from the front corner's
reading, so the simulation needs nothing more. For look-ahead (``L > 0``) it reads
``road.<track>.ahead`` (``road.ahead`` on a one-track vehicle), which `ridelab.simulate`
samples from the run's road L ahead of the front axle (`ridelab.simulation.sensors`), with
the noise and bias of its ``sensors`` option when given. The tracks and the wheels' delays come
from the vehicle's wheels (their x offsets and left/right track): quarter, pitch and roll half
cars and full cars alike.

Random-road RMS (`PreviewDesign.weighted_rms`): the closed loop at the sample instants is
linear and driven by the white sensor-point velocity of each track (tracks taken as
uncorrelated); its response is exact in the frequency domain, ``H(e^{jωTs})`` with the
delays as powers of ``z^-1``, and the one-sided output spectrum is ``2 q |H|²``, weighted by
the ISO 2631-1 weighting's magnitude and integrated up to the Nyquist frequency.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg

from ..errors import ComputationError, InputError
from ..linear import LinearModel
from .base import DEFAULT_SAMPLE_TIME, state_measurement
from .family import Family, Option, positive, quarter_outputs, weight
from .lqr import (
    DEFAULT_ROAD_INTENSITY,
    QuadraticCost,
    RoadEquilibrium,
    _actuators,
    _road_readings,
    default_weights,
    output_cost,
    road_equilibrium,
)

__all__ = [
    "PreviewDesign",
    "design_preview",
    "discrete_lqr",
    "preview_gains",
    "vehicle_layout",
]


def _zoh(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretisation with the inputs held: ``Φ = e^{A dt}``, ``Γ = ∫ e^{A τ} dτ B``."""
    n, m = A.shape[0], B.shape[1]
    block = np.zeros((n + m, n + m))
    block[:n, :n], block[:n, n:] = A * dt, B * dt
    E = scipy.linalg.expm(block)
    return E[:n, :n], E[:n, n:]


def discrete_lqr(Phi: np.ndarray, Gu: np.ndarray,
                 cost: QuadraticCost) -> tuple[np.ndarray, np.ndarray]:
    """Discrete LQ gain ``u = -K x`` and DARE solution P for ``Σ x'Qx + 2x'Nu + u'Ru``.

    Raises
    ------
    ComputationError
        the DARE has no stabilising solution.
    """
    try:
        P = scipy.linalg.solve_discrete_are(Phi, Gu, cost.Q, cost.R, s=cost.N)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ComputationError(f"preview LQR design failed: the discrete Riccati equation "
                               f"has no stabilising solution ({exc})") from exc
    P = 0.5 * (P + P.T)
    K = np.linalg.solve(cost.R + Gu.T @ P @ Gu, Gu.T @ P @ Phi + cost.N.T)
    return K, P


def preview_gains(Phi: np.ndarray, Gu: np.ndarray, P: np.ndarray, K: np.ndarray,
                  cost: QuadraticCost, E: np.ndarray) -> np.ndarray:
    """Preview gains ``K_v`` (n_commands, M) of a register whose entry j drives column E[:, j].

    The backward recursion ``Y_j = P E_j + A_c' Y_{j+1}``, ``K_v,j = (R + Γ'PΓ)^-1 Γ' Y_j``
    with ``A_c = Φ - Γ K`` (module docstring); E's columns are ordered j = 1 ... M, entry
    j + 1 being entry j one sample later.
    """
    Ac_t = (Phi - Gu @ K).T
    Y = np.zeros_like(E)
    nxt = np.zeros(Phi.shape[0])
    for j in range(E.shape[1] - 1, -1, -1):
        nxt = P @ E[:, j] + Ac_t @ nxt
        Y[:, j] = nxt
    return np.linalg.solve(cost.R + Gu.T @ P @ Gu, Gu.T @ Y)


@dataclass(frozen=True, eq=False)
class PreviewDesign:
    """A preview LQR design (module docstring).

    Attributes
    ----------
    Phi, Gu : ndarray
        the discrete road-relative plant and its command input.
    Gr : ndarray, shape (nx, n_roads)
        road-velocity input per corner road (``equilibrium.roads`` order) [m per m/s].
    Kx : ndarray, shape (nu, nx)
        state gain (that of the same-weight discrete LQR without preview).
    Kv : ndarray, shape (nu, n_tracks * M)
        preview gains, track by track, entries j = 1 ... M.
    riccati : ndarray
        the plant DARE solution P.
    cost : QuadraticCost
        the sampled cost (Q, R, N times Ts).
    tracks : tuple of str
        the wheel tracks (``""`` for one track, else ``l`` and ``r``).
    delays : mapping
        road input -> samples behind the sensor point.
    M : int
        register length per track [samples].
    sample_time : float
        [s].
    speed, distance : float
        design speed [m/s], look-ahead distance [m].
    model : LinearModel
    equilibrium : RoadEquilibrium
    commands : tuple of str
    weights : mapping
    force_weight : float
    name : str
    track_map : mapping
        road input -> track label (``l``, ``r``, or ``""`` for one track).
    """

    Phi: np.ndarray
    Gu: np.ndarray
    Gr: np.ndarray
    Kx: np.ndarray
    Kv: np.ndarray
    riccati: np.ndarray
    cost: QuadraticCost
    tracks: tuple[str, ...]
    delays: Mapping[str, int]
    M: int
    sample_time: float
    speed: float
    distance: float
    model: LinearModel
    equilibrium: RoadEquilibrium
    commands: tuple[str, ...]
    weights: Mapping[str, float]
    force_weight: float
    name: str
    track_map: Mapping[str, str] = dataclasses.field(default_factory=dict)

    def track_of(self, road: str) -> str:
        """The track label of a road input: ``road.rl.z`` -> ``l``; ``road.z`` -> ``""``.

        Parameters
        ----------
        road : str
            a road-height input of the model.
        """
        if road in self.track_map:
            return self.track_map[road]
        sig = self.model.catalogue.signal(road, "input")
        return sig.corner[-1:] if sig is not None else ""  # a full car's corner: fl -> l

    def sensor_height(self, track: str) -> str:
        """The measurement the controller reads as the sensor point's road height."""
        return f"road.{track}.ahead" if track else "road.ahead"

    # -- frequency response -------------------------------------------------------------------
    def response(self, outputs: Sequence[str], f_hz: np.ndarray) -> np.ndarray:
        """Closed-loop response of outputs to each track's sensor-point road velocity.

        Returns
        -------
        ndarray, shape (len(f_hz), len(outputs), n_tracks)
            ``H(e^{j 2π f Ts})`` [output unit per m/s of road velocity], at the samples.
        """
        model, eq = self.model, self.equilibrium
        rows = [model.output_index(y) for y in outputs]
        cols = [model.input_index(u) for u in self.commands]
        Cy, Du = model.C[rows], model.D[np.ix_(rows, cols)]
        for y, i in zip(outputs, rows, strict=True):
            dv = [model.D[i, model.input_index(r[:-2] + ".v")] for r in eq.roads
                  if r[:-2] + ".v" in model.inputs]
            z = model.C[i] @ eq.Pi + model.D[i, [model.input_index(r) for r in eq.roads]]
            if np.any(np.asarray(dv) != 0.0) or np.abs(z).max(initial=0.0) > 1e-9:
                raise InputError(f"output {y!r} sees the road itself (velocity feedthrough or a "
                                 "road-height part): not evaluated at the samples",
                                 where=f"controller {self.name}")
        Acl = self.Phi - self.Gu @ self.Kx
        Ccl = Cy - Du @ self.Kx
        nx, M = self.Phi.shape[0], self.M
        out = np.zeros((f_hz.size, len(rows), len(self.tracks)), dtype=complex)
        for i, f in enumerate(np.asarray(f_hz, float)):
            zinv = np.exp(-2j * np.pi * f * self.sample_time)
            powers = zinv ** np.arange(1, M + 1)
            lhs = np.exp(2j * np.pi * f * self.sample_time) * np.eye(nx) - Acl
            for t, track in enumerate(self.tracks):
                drive = np.zeros(nx, dtype=complex)
                for k, road in enumerate(eq.roads):
                    if self.track_of(road) == track:
                        drive += self.Gr[:, k] * zinv ** self.delays[road]
                kv = self.Kv[:, t * M:(t + 1) * M] @ powers if M else np.zeros(len(cols))
                x = np.linalg.solve(lhs, drive - self.Gu @ kv)
                out[i, :, t] = Ccl @ x - Du @ kv
        return out

    def weighted_rms(self, outputs: Sequence[str], *, weighting: str | None = "Wk",
                     road_intensity: float = DEFAULT_ROAD_INTENSITY,
                     n_freq: int = 4000) -> dict[str, float]:
        """RMS of outputs on a white-velocity road, ISO 2631-1 weighted (module docstring).

        Parameters
        ----------
        outputs : sequence of str
            outputs without road feedthrough (accelerations, travels).
        weighting : str or None
            ISO 2631-1 weighting (``Wk``), or None for the unweighted RMS.
        road_intensity : float
            two-sided intensity q of each track's road velocity [m^2/s].
        n_freq : int
            frequency points, log-spaced from 0.01 Hz to the Nyquist frequency.

        Returns
        -------
        dict
            output -> RMS [its unit].
        """
        from ..metrics.weighting import weighting_magnitude

        nyquist = 0.5 / self.sample_time
        f = np.concatenate([[0.0], np.geomspace(1e-2, nyquist, n_freq)])
        H = self.response(outputs, f)
        power = 2.0 * road_intensity * np.sum(np.abs(H) ** 2, axis=2)
        if weighting is not None:
            power = power * weighting_magnitude(weighting, f)[:, None] ** 2
        return {y: float(np.sqrt(np.trapezoid(power[:, i], f)))
                for i, y in enumerate(outputs)}

    # -- the controller -----------------------------------------------------------------------
    def kernel_controller(self) -> Any:
        """The controller in the simulation kernel's form (a discrete linear law)."""
        from ..hook import KernelController, pack_linear
        from ..law_kinds import LAW_LINEAR

        Ad, Bd, Cd, Dd, measurements = self.discrete_matrices()
        return KernelController(self.name, measurements, self.commands, self.sample_time,
                                LAW_LINEAR, pack_linear(Ad, Bd, Cd, Dd), np.zeros(Ad.shape[0]),
                                look_ahead=self.distance)

    def discrete_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                         tuple[str, ...]]:
        """``c+ = Ad c + Bd y``, ``u = Cd c + Dd y`` over the controller's measurements.

        The state ``c`` holds, per track, the sensor point's last M road heights
        ``h[k-1] ... h[k-M]`` [m].
        """
        model, eq, Ts, M = self.model, self.equilibrium, self.sample_time, self.M
        nu, nt = len(self.commands), len(self.tracks)
        KPi = self.Kx @ eq.Pi
        readings = _road_readings(model, list(eq.roads))
        names = [state_measurement(x) for x in model.states] + [o for o, _ in readings]
        Dx = np.zeros((nu, len(names)))
        Dx[:, :len(model.states)] = -self.Kx
        for k, (output, d) in enumerate(readings):
            Dx[:, len(model.states) + k] = KPi[:, k] / d
            Dx[:, :len(model.states)] -= np.outer(KPi[:, k] / d,
                                                  model.C[model.output_index(output)])
        # sensor heights: a reading of the front road (wheelbase) or road.<t>.ahead
        sensor_rows = []
        for track in self.tracks:
            fronts = [r for r in eq.roads if self.track_of(r) == track and self.delays[r] == 0]
            row = np.zeros(len(names) + nt)
            if fronts and self.distance == 0.0:
                k = eq.roads.index(fronts[0])
                output, d = readings[k]
                row[len(model.states) + k] = 1.0 / d
                row[:len(model.states)] = -model.C[model.output_index(output)] / d
            else:
                names.append(self.sensor_height(track))
                row = np.zeros(len(names) + nt)
                row[len(names) - 1] = 1.0
            sensor_rows.append(row)
        ny = len(names)
        Hs = np.array([r[:ny] for r in sensor_rows]).reshape(nt, ny)  # h = Hs y
        D = np.hstack([Dx, np.zeros((nu, ny - Dx.shape[1]))])
        nc = nt * M
        Ad, Bd = np.zeros((nc, nc)), np.zeros((nc, ny))
        Cd = np.zeros((nu, nc))
        for t in range(nt):
            o = t * M
            if M == 0:
                continue
            Bd[o] = Hs[t]
            for j in range(1, M):
                Ad[o + j, o + j - 1] = 1.0
            Kv = self.Kv[:, o:o + M]
            # v_1 = (h - c_1)/Ts, v_j = (c_{j-1} - c_j)/Ts
            D -= np.outer(Kv[:, 0] / Ts, Hs[t])
            Cd[:, o] += Kv[:, 0] / Ts
            for j in range(1, M):
                Cd[:, o + j - 1] -= Kv[:, j] / Ts
                Cd[:, o + j] += Kv[:, j] / Ts
        return Ad, Bd, Cd, D, tuple(names)


def design_preview(model: LinearModel, *, speed: float, distance: float = 0.0,
                   wheelbase: float = 0.0, weights: Mapping[str, float] | None = None,
                   force_weight: float = 1e-8,
                   sample_time: float = DEFAULT_SAMPLE_TIME, preview: bool = True,
                   name: str = "preview",
                   wheels: Mapping[str, tuple[str, float]] | None = None) -> PreviewDesign:
    """Discrete LQ preview design (module docstring).

    Parameters
    ----------
    model : LinearModel
        vehicle model with force actuators; road inputs ``road[.<c>].z`` (and ``.v``).
    speed : float
        forward speed [m/s], > 0.
    distance : float
        look-ahead distance L of the road sensor ahead of the front axle [m], >= 0.
    wheelbase : float
        distance from the front to the rear axle [m] (two-axle models; 0 for a quarter car).
    weights : mapping, optional
        output weights [1/unit^2] (default `ridelab.controllers.lqr.default_weights`).
    force_weight : float
        weight of each command [1/N^2].
    sample_time : float
        controller sample time Ts [s].
    preview : bool
        False: the same-weight discrete LQR without preview (``K_v = 0``), for comparisons.
    name : str
        controller name.
    wheels : mapping, optional
        road-height input -> (track label, distance behind the front axle [m]); the track
        label is ``l``/``r``, or ``""`` when the vehicle has one track (`vehicle_layout`).
        Default: from the corner names of a quarter or full car and `wheelbase`.

    Raises
    ------
    InputError
        a non-positive speed, a negative distance, a two-axle model without a wheelbase.
    ComputationError
        the discrete Riccati equation has no stabilising solution.
    """
    where = f"controller {name}"
    if not speed > 0.0:
        raise InputError(f"speed must be > 0 [m/s], got {speed}", where=where)
    if not distance >= 0.0:
        raise InputError(f"distance must be >= 0 [m], got {distance}", where=where)
    if not sample_time > 0.0:
        raise InputError(f"sample_time must be > 0 [s], got {sample_time}", where=where)
    commands = _actuators(model, where)
    weights = dict(default_weights(model) if weights is None else weights)
    cost_c = output_cost(model, weights, commands, force_weight=force_weight)
    eq = road_equilibrium(model, tuple(weights))
    Bu = model.B[:, [model.input_index(u) for u in commands]]
    Br = eq.velocity - eq.Pi
    Phi, G = _zoh(model.A, np.hstack([Bu, Br]), sample_time)
    Gu, Gr = G[:, :len(commands)], G[:, len(commands):]
    Ts = sample_time
    cost = QuadraticCost(cost_c.Q * Ts, cost_c.R * Ts, cost_c.N * Ts)
    step = speed * Ts
    n_front = round(distance / step)
    layout = dict(wheels) if wheels is not None else _wheels_by_corner(model, eq.roads,
                                                                       wheelbase, where)
    missing = [r for r in eq.roads if r not in layout]
    if missing:
        raise InputError(f"no wheel position for road input {missing[0]!r}", where=where)
    track_map = {r: layout[r][0] for r in eq.roads}
    delays = {r: n_front + round(layout[r][1] / step) for r in eq.roads}
    tracks = tuple(dict.fromkeys(track_map[r] for r in eq.roads))
    M = max(delays.values(), default=0) if preview else 0
    Kx, P = discrete_lqr(Phi, Gu, cost)
    Kv = np.zeros((len(commands), len(tracks) * M))
    if M:
        E = np.zeros((Phi.shape[0], len(tracks) * M))
        for k, road in enumerate(eq.roads):
            n = delays[road]
            if n >= 1:
                t = tracks.index(track_map[road])
                E[:, t * M + n - 1] += Gr[:, k]
        Kv = preview_gains(Phi, Gu, P, Kx, cost, E)
    return PreviewDesign(Phi, Gu, Gr, Kx, Kv, P, cost, tracks, delays, M, Ts, float(speed),
                         float(distance), model, eq, commands, weights, float(force_weight),
                         name, track_map)


def _wheels_by_corner(model: LinearModel, roads: Sequence[str], wheelbase: float,
                      where: str) -> dict[str, tuple[str, float]]:
    """Track and distance behind the front axle of each road input from its corner (the
    model's catalogue): none on a quarter car, a full car's ``<f|r><l|r>`` and the
    wheelbase."""
    out = {}
    for road in roads:
        sig = model.catalogue.signal(road, "input")
        corner = sig.corner if sig is not None else ""
        if not corner:
            out[road] = ("", 0.0)
            continue
        if len(corner) != 2 or corner[0] not in "fr" or corner[1] not in "lr":
            raise InputError(f"road input {road!r}: give the wheels' positions (wheels=) for a "
                             "model other than a quarter or a full car", where=where)
        if not wheelbase > 0.0:
            raise InputError("a two-axle model needs its wheelbase > 0 [m]", where=where)
        out[road] = (corner[1], wheelbase if corner[0] == "r" else 0.0)
    return out


# -- controller families ---------------------------------------------------------------------
def vehicle_layout(car: Any) -> dict[str, tuple[str, float]]:
    """Each road-height input's track and distance behind the front axle, from the wheels.

    Parameters
    ----------
    car : Vehicle
        the vehicle (its corners' x offsets and left/right sides).

    Returns
    -------
    dict
        ``road.<corner>.z`` (``road.z``) -> (``l``, ``r`` or ``""`` on a one-track vehicle,
        distance behind the foremost wheel [m]).
    """
    from ..vehicle import vehicle_wheels

    wheels = vehicle_wheels(car)
    front = max(w.x for w in wheels)
    two = len({w.track for w in wheels}) > 1
    return {(f"road.{w.name}.z" if w.name else "road.z"):
            ((w.track[0] if two else ""), float(front - w.x)) for w in wheels}


def _builder(distance_key: bool):
    def build(target: Any, options: Mapping[str, Any]) -> Any:
        model = target.linear_model() if hasattr(target, "linear_model") else target
        given = {k: v for k, v in options.items() if k not in _OPTIONS}
        for key in given:
            model.output_index(key)
        weights = {k: v for k, v in (default_weights(model) | given).items() if v > 0.0}
        if any(s.corner for s in model.signals("road.z", kind="input")) \
                and not hasattr(target, "params"):
            raise InputError("wheelbase preview needs the Vehicle (its axle positions), not "
                             "only its model", where="controller preview")
        design = design_preview(
            model, speed=options["speed"], distance=options["distance"] if distance_key
            else 0.0, weights=weights, force_weight=options["force"],
            sample_time=options["sample_time"],
            name="preview" if distance_key else "wheelbase-preview",
            wheels=vehicle_layout(target) if hasattr(target, "params") else None)
        return design.kernel_controller()
    return build


def _families() -> dict[str, Family]:
    def nonnegative(text: str) -> float:
        value = float(text)
        if not value >= 0.0:
            raise ValueError("must be >= 0")
        return value

    common = {
        "speed": Option(20.0, positive, "design speed [m/s] (the delays L/V and l/V)"),
        "force": Option(1e-8, positive, "weight of each actuator command [1/N^2]"),
        "sample_time": Option(2e-3, positive, "controller sample time [s] (the register "
                              "holds L/(V Ts) samples per track)")}
    _OPTIONS.update(common, distance=None)

    def extra_keys(model: LinearModel) -> tuple[str, ...]:
        return (*model.outputs, *quarter_outputs())

    return {"preview": Family(
        "preview", _builder(True),
        {"distance": Option(5.0, nonnegative, "look-ahead distance ahead of the front axle "
                            "[m]"), **common},
        "discrete LQ preview of the road a distance ahead (road.<track>.ahead) and the "
        "wheelbase delay",
        extra_keys=extra_keys, extra_parse=weight, wants_vehicle=True),
        "wheelbase-preview": Family(
            "wheelbase-preview", _builder(False), common,
            "discrete LQ wheelbase preview: the rear corners use the front road l/V earlier",
            extra_keys=extra_keys, extra_parse=weight, wants_vehicle=True)}


_OPTIONS: dict[str, Any] = {}
#: the spec parser's entries of this module, by family name
FAMILY: dict[str, Family] = _families()
