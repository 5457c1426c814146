"""Constrained model-predictive control (MPC): a condensed QP on OSQP, run inside `simulate`.

At every controller sample ``Ts`` the MPC solves the quadratic programme over ``Np`` samples of
the discrete road-relative model of `ridelab.controllers.preview` (``x̃[k+1] = Φ x̃ + Γ_u u +
Γ_r ż_r``)::

    min  Σ_{k<Np} (x̃_k'Q x̃_k + 2 x̃_k'N u_k + u_k'R u_k) + x̃_Np' P x̃_Np + Σ_i (ρ2 s_i² + ρ1 s_i)
    s.t. |u_k| <= F_max,   |u_k - u_{k-1}| <= Ḟ_max Ts,   |travel_i,k| <= T_max + s_i,  s_i >= 0

with the LQR's sampled output cost (`lqr.output_cost`), P the discrete Riccati solution (so
the MPC is the discrete LQR whenever no constraint is active) and one slack s_i per travel
output over the horizon, which keeps every QP feasible (an exact penalty: ρ1 exceeds the
multipliers met here). The road's velocities over the horizon are a known disturbance when
``preview`` is on (the road Np Ts V metres ahead of each wheel), zero otherwise.

**Condensed.** The states are eliminated: ``X = S_x x̃_0 + S_u U + S_w W`` over the horizon, so
the QP's variables are the Np commands per actuator and the slacks only, its Hessian and
constraint matrix are fixed, and OSQP (Stellato et al. 2020) factorises its KKT matrix at
set-up and again only when its adaptive step size ρ moves by more than 5× (1 or 2 times in a
20 s run here; a fixed ρ took hundreds of iterations on the bump). Each sample changes only
vectors: the linear cost ``F_x x̃_0 + F_w W`` and the travel and rate bounds, precomputed
products of the current state, road and last command. The solver warm-starts from the last
solution shifted one sample.

**In the simulation.** `simulate` runs the compiled kernel in segments between the MPC's
samples (`ridelab.simulation.stepped`): at each sample the kernel stops, the MPC reads the
state and the road at the wheels (its preview: the inputs ahead on the run's own time grid,
level beyond the run's end), solves, and the kernel runs the next segment with that command
held, the vehicle's actuator dynamics, bump stops and tyre lift-off included. A solve that
does not finish (OSQP status other than ``solved``) applies its last iterate clipped to the
force and rate limits; the run's ``solver`` metadata counts them (`MPC.report`).
"""

from __future__ import annotations

import time as _time
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..errors import InputError
from ..linear import LinearModel
from .family import BOOLEANS, Family, Option, positive, weight
from .preview import design_preview

__all__ = ["MPC", "design_mpc"]

#: OSQP's settings: one KKT factorisation (no adaptive rho); tolerances of 1e-5 on a QP
#: scaled to order one (commands in units of the force limit, travels in mm)
_SETTINGS: dict[str, Any] = {"warm_starting": True, "verbose": False, "polishing": False,
                             "adaptive_rho": True, "rho": 0.1, "eps_abs": 1e-4,
                             "eps_rel": 1e-4, "max_iter": 4000}

#: slack above which a solve counts as using it [mm]: 1 µm of travel beyond the limit
_SLACK_USED = 1e-3


@dataclass(eq=False)
class MPC:
    """A constrained MPC (module docstring); `step` returns the commands for one sample.

    Attributes
    ----------
    model : LinearModel
        the design model.
    Phi, Gu, Gr : ndarray
        the discrete road-relative model: state, command [per N], road velocity [m per m/s].
    Kx : ndarray
        the same-weight discrete LQR's gain (the MPC without active constraints) [N per state].
    horizon : int
        Np [samples].
    sample_time : float
        Ts [s].
    force_limit, rate_limit, travel_limit : float
        F_max [N], Ḟ_max [N/s] (inf: none), T_max [m].
    preview : bool
        the road over the horizon is known.
    commands, travels : tuple of str
        commanded actuators; travel outputs constrained.
    Pi : ndarray
        the road equilibrium: the state that rests on unit road heights [state per m].
    roads : tuple of str
        the road-height inputs Pi and Gr refer to.
    margin : float
        the QP's travel bound is T_max - margin [m].
    name : str
        controller name.
    solve_times, cpu_times : list of float
        OSQP's wall and CPU (this thread's) time per solve [s].
    status : list of str
        OSQP's status per solve.
    slack_used : int
        solves whose travel slack exceeded 1 µm.
    iterations : list of int
        OSQP's iterations per solve.
    refactorisations : int
        KKT refactorisations (OSQP's step-size updates) over the run.
    """

    model: LinearModel
    Phi: np.ndarray
    Gu: np.ndarray
    Gr: np.ndarray
    Kx: np.ndarray
    horizon: int
    sample_time: float
    force_limit: float
    rate_limit: float
    travel_limit: float
    preview: bool
    commands: tuple[str, ...]
    travels: tuple[str, ...]
    Pi: np.ndarray
    roads: tuple[str, ...]
    margin: float = 0.0
    name: str = "mpc"
    solve_times: list[float] = field(default_factory=list)
    status: list[str] = field(default_factory=list)
    slack_used: int = 0
    cpu_times: list[float] = field(default_factory=list)
    iterations: list[int] = field(default_factory=list)
    refactorisations: int = 0
    _dual: np.ndarray | None = None
    _solver: Any = None
    _qp: dict[str, Any] = field(default_factory=dict)
    _last: np.ndarray | None = None

    # -- the condensed QP -------------------------------------------------------------------
    def setup(self, Q: np.ndarray, R: np.ndarray, N: np.ndarray, P: np.ndarray,
              rho: tuple[float, float]) -> None:
        """Condense the QP and set OSQP up once (its KKT factorisation included).

        Parameters
        ----------
        Q, R, N, P : ndarray
            the sampled cost and the terminal weight [per state², per N², per state N].
        rho : (float, float)
            linear [per mm] and quadratic [per mm²] slack weights, relative to the cost of
            one sample at the force limit.
        """
        import osqp

        nx, nu = self.Gu.shape
        nr, Np = self.Gr.shape[1], self.horizon
        # scaling: commands in units of Fs (the force limit), travels and slacks in mm, the
        # cost divided by the commands' weight: OSQP sees entries of order one
        Fs = self.force_limit if np.isfinite(self.force_limit) else 1e3
        Gu = self.Gu * Fs
        R, N = R * Fs**2, N * Fs
        c = 1.0 / float(np.mean(np.diag(R)))
        Q, R, N, P = Q * c, R * c, N * c, P * c
        Ct = 1e3 * np.array([self.model.C[self.model.output_index(t)] for t in self.travels])
        ns, nU, nW = Ct.shape[0], Np * nu, Np * nr
        # the prediction of x_0 ... x_Np: X = Xx x0 + Xv V + Xw W with V the scaled commands
        # (not pre-stabilised by the LQR, u = -K x + v: that made the box and rate rows dense
        # and each solve slower, 0.61 against 0.47 ms median on the sedan); U = V, written as
        # U = Ux x0 + Uv V + Uw W for the rows below
        Ac = self.Phi
        Xx, Xv, Xw = (np.zeros(((Np + 1) * nx, n)) for n in (nx, nU, nW))
        Xx[:nx] = np.eye(nx)
        for k in range(1, Np + 1):
            r, p = slice(k * nx, (k + 1) * nx), slice((k - 1) * nx, k * nx)
            Xx[r], Xv[r], Xw[r] = Ac @ Xx[p], Ac @ Xv[p], Ac @ Xw[p]
            Xv[r, (k - 1) * nu:k * nu] += Gu
            Xw[r, (k - 1) * nr:k * nr] += self.Gr
        Ux, Uv, Uw = np.zeros((nU, nx)), np.eye(nU), np.zeros((nU, nW))
        # cost [X; U]' [[Qb, Nb], [Nb', Rb]] [X; U]
        Wc = np.zeros(((Np + 1) * nx + nU,) * 2)
        for k in range(Np):
            x, u = slice(k * nx, (k + 1) * nx), slice((Np + 1) * nx + k * nu,
                                                      (Np + 1) * nx + (k + 1) * nu)
            Wc[x, x], Wc[x, u], Wc[u, x], Wc[u, u] = Q, N, N.T, R
        Wc[Np * nx:(Np + 1) * nx, Np * nx:(Np + 1) * nx] = P
        Zx, Zv, Zw = np.vstack([Xx, Ux]), np.vstack([Xv, Uv]), np.vstack([Xw, Uw])
        H = Zv.T @ Wc @ Zv
        H = 0.5 * (H + H.T)
        F = Zv.T @ Wc        # linear cost 2 F (Zx x0 + Zw W)
        # constraint rows G V (+ slacks) + Ox x0 + Ow W within [lo0, hi0]
        D = np.eye(nU) - np.eye(nU, k=-nu)
        Cb = np.kron(np.eye(Np), Ct)
        Tv, Tx, Tw = Cb @ Xv[nx:], Cb @ Xx[nx:], Cb @ Xw[nx:]
        G = np.vstack([Uv, D @ Uv, Tv, Tv, np.zeros((ns, nU))])
        Ox = np.vstack([Ux, D @ Ux, Tx, Tx, np.zeros((ns, nx))])
        Ow = np.vstack([Uw, D @ Uw, Tw, Tw, np.zeros((ns, nW))])
        S = np.kron(np.ones((Np, 1)), np.eye(ns))  # slack i bounds output i at every step
        Sg = np.vstack([np.zeros((2 * nU, ns)), -S, S, np.eye(ns)])
        drop = 1e-12 * max(np.abs(G).max(initial=0.0), 1.0)
        A = sp.csc_matrix(np.where(np.abs(G) > drop, G, 0.0))
        A = sp.hstack([A, sp.csc_matrix(Sg)], format="csc")
        big = 1e30  # OSQP's infinity
        rate = self.rate_limit * self.sample_time / Fs if np.isfinite(self.rate_limit) else big
        Fl, T = self.force_limit / Fs, 1e3 * (self.travel_limit - self.margin)
        lo = np.concatenate([-Fl * np.ones(nU), -rate * np.ones(nU), -big * np.ones(Np * ns),
                             -T * np.ones(Np * ns), np.zeros(ns)])
        hi = np.concatenate([Fl * np.ones(nU), rate * np.ones(nU), T * np.ones(Np * ns),
                             big * np.ones(Np * ns), big * np.ones(ns)])
        q = np.concatenate([np.zeros(nU), rho[0] * np.ones(ns)])
        Pq = sp.block_diag([sp.csc_matrix(2.0 * H), sp.eye(ns) * 2.0 * rho[1]], format="csc")
        solver = osqp.OSQP()
        solver.setup(Pq, q, A, lo, hi, **_SETTINGS)
        self._solver = solver
        self._qp = {"nu": nu, "ns": ns, "nU": nU, "nW": nW, "Fs": Fs, "lo": lo, "hi": hi,
                    "q": q, "Fx": 2.0 * F @ Zx, "Fw": 2.0 * F @ Zw, "Ox": Ox, "Ow": Ow,
                    "rate_row": nU, "shift_rows": ((0, nU, nu), (nU, 2 * nU, nu),
                                                   (2 * nU, 2 * nU + Np * ns, ns),
                                                   (2 * nU + Np * ns, 2 * nU + 2 * Np * ns, ns))}

    def step(self, x_rel: np.ndarray, road_velocity: np.ndarray,
             u_prev: np.ndarray) -> np.ndarray:
        """Commands for one sample [N].

        Parameters
        ----------
        x_rel : ndarray
            road-relative state now [the model's state units].
        road_velocity : ndarray, shape (horizon, n_roads)
            the road velocity at each road input over the coming samples [m/s] (zeros
            without preview).
        u_prev : ndarray
            the commands applied over the last sample [N].
        """
        Q_ = self._qp
        nu, nU, Fs = Q_["nu"], Q_["nU"], Q_["Fs"]
        w = np.ravel(road_velocity) if self.preview else np.zeros(Q_["nW"])
        q = Q_["q"].copy()
        q[:nU] = Q_["Fx"] @ x_rel + Q_["Fw"] @ w
        offset = Q_["Ox"] @ x_rel + Q_["Ow"] @ w
        lo, hi = Q_["lo"] - offset, Q_["hi"] - offset
        r = Q_["rate_row"]
        lo[r:r + nu] += u_prev / Fs
        hi[r:r + nu] += u_prev / Fs
        self._solver.update(q=q, l=lo, u=hi)
        if self._last is not None and self._dual is not None:
            # warm start: the last solution and its multipliers one sample on
            shifted = self._last.copy()
            shifted[:nU - nu] = self._last[nu:nU]
            shifted[nU - nu:nU] = 0.0
            y = self._dual.copy()
            for a, b, width in Q_["shift_rows"]:
                y[a:b - width] = self._dual[a + width:b]
                y[b - width:b] = 0.0
            self._solver.warm_start(x=shifted, y=y)
        t0, c0 = _time.perf_counter(), _time.thread_time()
        res = self._solver.solve(raise_error=False)
        self.solve_times.append(_time.perf_counter() - t0)
        self.cpu_times.append(_time.thread_time() - c0)
        self.status.append(str(res.info.status))
        self.iterations.append(int(res.info.iter))
        self.refactorisations += int(res.info.rho_updates)
        u0 = -self.Kx @ x_rel  # when OSQP gives nothing: the LQR, clipped
        if res.x is None or not np.all(np.isfinite(res.x)):
            self._last = None
        else:
            self._last = np.array(res.x)
            self._dual = np.array(res.y)
            if Q_["ns"] and self._last[nU:].max() > _SLACK_USED:
                self.slack_used += 1
            u0 = Fs * self._last[:nu]
        # OSQP meets the bounds to its tolerance (1e-5 of Fs): the applied command meets them
        if np.isfinite(self.rate_limit):
            step = self.rate_limit * self.sample_time
            u0 = np.clip(u0, u_prev - step, u_prev + step)
        return np.clip(u0, -self.force_limit, self.force_limit)

    # -- inside the simulation --------------------------------------------------------------
    @property
    def measurements(self) -> tuple[str, ...]:
        """What it reads: every state (``state:<name>``); the road at the wheels besides."""
        from ..hook import state_measurement

        return tuple(state_measurement(x) for x in self.model.states)

    def reset(self) -> None:
        """Forget the warm start and the statistics (a new run)."""
        self.solve_times, self.status, self.slack_used, self._last = [], [], 0, None
        self._dual = None
        self.iterations, self.refactorisations, self.cpu_times = [], 0, []

    def kernel_form(self, model: LinearModel, dt: float) -> Any:
        """The kernel's view: a law that holds the command the MPC gives at each sample.

        Parameters
        ----------
        model : LinearModel
            the simulation model.
        dt : float
            the simulation step [s].
        """
        from ..hook import KernelController, pack_linear
        from ..law_kinds import LAW_LINEAR

        nu = len(self.commands)
        # u = xc: the state holds the command; the stepped runner sets it at every sample
        packed = pack_linear(np.zeros((nu, nu)), np.zeros((nu, 0)), np.eye(nu),
                             np.zeros((nu, 0)))
        return KernelController(self.name, (), self.commands, self.sample_time, LAW_LINEAR,
                                packed, np.zeros(nu))

    def sampler(self, model: LinearModel, exogenous: tuple[str, ...], dt: float) -> Any:
        """The function the stepped runner calls at each sample: ``u = f(k, x, E, u_prev)``.

        Parameters
        ----------
        model : LinearModel
            the simulation model (its states are the design model's).
        exogenous : tuple of str
            the names of the columns of the run's exogenous matrix E.
        dt : float
            the simulation step [s].
        """
        if tuple(model.states) != tuple(self.model.states):
            raise InputError("the MPC was designed for another vehicle (its states differ)",
                             where=self.name)
        iz = np.array([exogenous.index(r) for r in self.roads], dtype=np.int64)
        every = round(self.sample_time / dt)
        ahead = np.arange(self.horizon + 1) * every
        Pi, Ts = self.Pi, self.sample_time
        self.reset()

        def sample(k: int, x: np.ndarray, E: np.ndarray, u_prev: np.ndarray) -> np.ndarray:
            rows = np.minimum(k + ahead, E.shape[0] - 1)  # level road beyond the run's end
            z = E[rows][:, iz]
            w = np.diff(z, axis=0) / Ts if self.preview else np.zeros((self.horizon, iz.size))
            return self.step(x - Pi @ z[0], w, u_prev)

        return sample

    def report(self) -> dict[str, Any]:
        """The solver's figures of the last run: what `SimResult.meta` holds as ``solver``.

        Returns
        -------
        dict
            ``solves``, ``sample_time`` [s], ``per_step_ms`` and ``cpu_per_step_ms`` (median,
            p95, max; wall and CPU time), ``total_s`` (wall), ``not_solved`` (solves whose
            status is not ``solved``), ``status`` counts, ``slack_used``, ``iterations``
            (median, max), ``refactorisations``.
        """
        st = np.array(self.solve_times) * 1e3
        cpu = np.array(self.cpu_times) * 1e3
        if not st.size:
            return {"solves": 0}

        def spread(v: np.ndarray) -> dict[str, float]:
            return {"median": float(np.median(v)), "p95": float(np.percentile(v, 95)),
                    "max": float(v.max())}

        return {"solves": int(st.size), "sample_time": self.sample_time,
                "per_step_ms": spread(st), "cpu_per_step_ms": spread(cpu),
                "total_s": float(st.sum() / 1e3),
                "not_solved": int(sum(s != "solved" for s in self.status)),
                "status": dict(Counter(self.status)), "slack_used": int(self.slack_used),
                "iterations": {"median": float(np.median(self.iterations)),
                               "max": int(np.max(self.iterations))},
                "refactorisations": int(self.refactorisations)}


def design_mpc(car: Any, *, horizon: int = 20, sample_time: float = 5e-3,
               speed: float = 20.0, force_limit: float | None = None,
               rate_limit: float | None = None, travel_limit: float | None = None,
               preview: bool = True, weights: Mapping[str, float] | None = None,
               force_weight: float = 1e-8, slack_weight: tuple[float, float] = (1e2, 1e2),
               margin: float = 2e-3, name: str = "mpc") -> MPC:
    """A constrained MPC for a vehicle (module docstring).

    Parameters
    ----------
    car : Vehicle
        the vehicle (its limits are the defaults of the limits below).
    horizon : int
        Np [samples], >= 1.
    sample_time : float
        Ts [s], > 0.
    speed : float
        [m/s] (only for the design model's wheelbase; the preview is the road at the wheels).
    force_limit, rate_limit, travel_limit : float, optional
        F_max [N], Ḟ_max [N/s], T_max [m]; default the file's ``force_limit``,
        ``force_rate_limit`` and ``travel_limit`` (none: no limit).
    preview : bool
        the road over the horizon is a known disturbance.
    weights : mapping, optional
        output weights as `ridelab.controllers.lqr.design_lqr` [1/unit^2].
    force_weight : float
        weight of each command [1/N^2].
    slack_weight : (float, float)
        linear [1/mm] and quadratic [1/mm^2] weight of the travel slack, relative to the
        cost of one sample at the force limit.
    margin : float
        the QP's travel bound is T_max - margin [m]: the constraint holds at the controller's
        samples, the travel between them overshoots it by up to ~0.1 mm here.
    name : str
        controller name.

    Raises
    ------
    InputError
        a horizon < 1, a non-positive limit or sample time, a vehicle without force actuators
        or with an actuator dead time.
    """
    where = f"controller {name}"
    if not (isinstance(horizon, int) and horizon >= 1):
        raise InputError(f"horizon must be an integer >= 1, got {horizon!r}", where=where)
    if not sample_time > 0.0:
        raise InputError(f"sample_time must be > 0 [s], got {sample_time}", where=where)
    model = car.linear_model()
    sps = [c.suspension for c in car.params.corners]
    if any(s.actuator != "force" for s in sps):
        raise InputError("MPC needs force actuators (suspension.actuator = \"force\")",
                         where=where)
    if any(s.actuator_delay for s in sps):
        raise InputError("MPC does not model an actuator dead time (suspension."
                         "actuator_delay): remove it or use another controller", where=where)

    def pick(given: float | None, attr: str) -> float:
        if given is not None:
            value = float(given)
        else:
            values = [getattr(s, attr) for s in sps if getattr(s, attr) is not None]
            value = min(values) if values else np.inf
        if not value > 0.0:
            raise InputError(f"{attr} must be > 0, got {value}", where=where)
        return value

    if not margin >= 0.0:
        raise InputError(f"margin must be >= 0 [m], got {margin}", where=where)
    F = pick(force_limit, "force_limit")
    dF = pick(rate_limit, "force_rate_limit")
    T = pick(travel_limit, "travel_limit")
    if np.isfinite(T) and not margin < T:
        raise InputError(f"margin {margin} m must be below the travel limit {T} m",
                         where=where)
    d = design_preview(model, speed=speed, wheelbase=_wheelbase(car), weights=weights,
                       force_weight=force_weight, sample_time=sample_time, preview=False,
                       name=name)
    travels = model.catalogue.names("susp.travel", kind="output")
    mpc = MPC(model, d.Phi, d.Gu, d.Gr, d.Kx, horizon, sample_time, F, dF,
              T if np.isfinite(T) else 1e3, preview, d.commands, travels, d.equilibrium.Pi,
              d.equilibrium.roads, margin, name)
    mpc.setup(d.cost.Q, d.cost.R, d.cost.N, d.riccati, slack_weight)
    return mpc


def _wheelbase(car: Any) -> float:
    xs = [c.x for c in car.params.corners]
    return float(max(xs) - min(xs)) if len(set(xs)) > 1 else 0.0


# -- the controller family -------------------------------------------------------------------
def _build(target: Any, options: Mapping[str, Any]) -> MPC:
    if not hasattr(target, "linear_model"):
        raise InputError("mpc designs on the Vehicle (its limits), not only its model",
                         where="controller mpc")
    model = target.linear_model()
    given = {k: v for k, v in options.items() if k not in _OPTIONS}
    for key in given:
        model.output_index(key)
    from .lqr import default_weights

    weights = {k: v for k, v in (default_weights(model) | given).items() if v > 0.0}
    return design_mpc(target, horizon=options["horizon"], sample_time=options["sample_time"],
                      speed=options["speed"], force_limit=options["force"],
                      rate_limit=options["rate"], travel_limit=options["travel"],
                      preview=options["preview"], weights=weights,
                      force_weight=options["force_weight"], margin=options["margin"])


def _families() -> dict[str, Family]:
    def count(text: str) -> int:
        value = int(text)
        if value < 1:
            raise ValueError("must be an integer >= 1")
        return value

    def limit(text: str) -> float | None:
        return None if text == "file" else positive(text)

    def nonnegative(text: str) -> float:
        value = float(text)
        if not value >= 0.0:
            raise ValueError("must be >= 0")
        return value

    _OPTIONS.update({
        "horizon": Option(20, count, "prediction horizon Np [samples]"),
        "sample_time": Option(5e-3, positive, "controller sample time Ts [s]"),
        "travel": Option(None, limit, "travel limit T_max [m] (default: the file's "
                         "travel_limit)"),
        "force": Option(None, limit, "force limit F_max [N] (default: the file's force_limit; "
                        "none: no limit)"),
        "rate": Option(None, limit, "force-rate limit [N/s] (default: the file's "
                       "force_rate_limit)"),
        "preview": Option(True, BOOLEANS.__getitem__, "the road over the horizon is known",
                          tuple(BOOLEANS)),
        "margin": Option(2e-3, nonnegative, "the QP's travel bound is T_max - margin [m]"),
        "force_weight": Option(1e-8, positive, "weight of each actuator command [1/N^2]"),
        "speed": Option(20.0, positive, "design speed [m/s] (the design model's wheelbase "
                        "delay)")})

    def extra_keys(model: LinearModel) -> tuple[str, ...]:
        return tuple(model.outputs)

    return {"mpc": Family(
        "mpc", _build, dict(_OPTIONS),
        "constrained MPC on OSQP: travel, force and force-rate limits, the road over the "
        "horizon as a known disturbance", extra_keys=extra_keys, extra_parse=weight,
        wants_vehicle=True, drives=("force",))}


_OPTIONS: dict[str, Any] = {}
#: the spec parser's entries of this module, by family name
FAMILY: dict[str, Family] = _families()
