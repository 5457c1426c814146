"""Time simulation of a model on given input histories: prepare arrays, run the kernel.

`simulate_inputs` is the low-level entry: a model, a uniform time grid and the exogenous input
histories by name (road displacements and velocities, inertial loads). The vehicle's
parameters switch on the nonlinear elements (unilateral tyres, bump stops) and the actuator
dynamics (saturation, rate limit, first-order lag; semi-active damping bounds).
"""

from __future__ import annotations

import dataclasses
import functools
import threading
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg

from .. import budget
from .._version import __version__
from ..budget import step_count
from ..elements import curves
from ..errors import ComputationError, InputError
from ..hook import as_kernel_controller
from ..law_kinds import LAW_LINEAR, LAW_PASSIVE
from ..linear import LinearModel, unknown_name
from ..params.vehicle import VehicleParams
from ._pool import empty_history, give_back, return_when_collected
from .discrete import Discretization, discretize, discretize_modal, warn_if_coarse
from .kernel import ACT_SEMI, run
from .linear_kernel import SCAN_STRIDE, linear_pass
from .packing import (
    CORRECTIONS,
    ROW_ARRAYS,
    Rows,
    Split,
    exogenous_inputs,
    kernel_groups,
    pack_actuators,
    pack_controller,
    pack_elements,
)
from .result import SimResult
from .sensors import Sensors, equip, parse_sensors
from .signals import INTEGRAL, OFFSET, PRODUCT, Rule, Signals
from .stability import check_sampled_loop
from .stepped import is_stepped, run_stepped

__all__ = ["Prepared", "derived_signals", "exogenous_inputs", "prepare", "simulate_inputs",
           "step_count", "time_grid"]



def time_grid(duration: float, dt: float, *, bytes_per_step: float = 8.0) -> np.ndarray:
    """Uniform time grid ``0, dt, ..., duration`` [s].

    Parameters
    ----------
    duration, dt : float
        [s].
    bytes_per_step : float
        what the work on this grid holds per step [bytes], checked against the memory budget
        (`ridelab.budget`) before the grid is made.

    Raises
    ------
    InputError
        duration or dt not finite and > 0, dt > duration, or a run over the memory budget.
    """
    n = step_count(duration, dt)
    budget.require(n * bytes_per_step + budget.FIXED,
                   f"{n:,.0f} steps ({duration:g} s at dt {dt:g} s)",
                   where="duration", hint="shorten it or enlarge dt")
    return np.arange(int(n)) * dt


def _check_time(time: np.ndarray) -> float:
    if time.ndim != 1 or time.size < 2:
        raise InputError("the time grid needs at least two samples", where="time")
    steps = np.diff(time)
    dt = float(steps.mean())
    if not np.all(np.isfinite(time)) or dt <= 0 or np.max(np.abs(steps - dt)) > 1e-9 * max(
            1.0, abs(time[-1])):
        raise InputError("the time grid must be uniform and increasing", where="time")
    return dt


def _exo_matrix(model: LinearModel, split: Split, nt: int,
                exogenous: Mapping[str, np.ndarray], *,
                steps: int | None = None) -> tuple[np.ndarray, np.ndarray, dict[int, np.ndarray]]:
    """The kernel's input matrix (``steps`` rows of the nt, default all), the columns given
    (the others are zero) and the checked input of each given column."""
    E = np.zeros((nt if steps is None else steps, len(split.exo)))
    given = {}
    for name, values in exogenous.items():
        if name not in split.exo:
            raise InputError(f"{name!r} is not an exogenous input of this model (its inputs: "
                             f"{', '.join(split.exo)})", where="inputs")
        arr = np.asarray(values, dtype=float)
        if arr.shape != (nt,):
            raise InputError(f"input {name!r} has {arr.shape} samples, the time grid {nt}",
                             where="inputs")
        # a finite sum is the quick test (a NaN or Inf makes it non-finite)
        if not np.isfinite(arr.sum()) and not np.all(np.isfinite(arr)):
            raise InputError(f"input {name!r} has NaN or Inf values", where="inputs")
        given[split.exo.index(name)] = arr
    for j, arr in given.items():
        E[:, j] = arr[: E.shape[0]]
    return E, np.array(sorted(given), dtype=np.int64), given


def _inputs_of(p: Prepared, k0: int, k1: int) -> np.ndarray:
    """Steps ``k0 .. k1 - 1`` of the input matrix of a run prepared without it (in chunks)."""
    E = np.zeros((k1 - k0, p.split.iexo.size))
    for j, arr in (p.inputs or {}).items():
        E[:, j] = arr[k0:k1]
    return E


def _check_stop_stability(phi: np.ndarray, gh: np.ndarray, arrays: Mapping[str, Any],
                          dt: float) -> None:
    """Refuse a step at which engaged characteristics (bump stops, spring, damper and
    anti-roll-bar curves), held over a step, make the recursion unstable (spectral radius of
    the loop with every curve on its steepest segment > 1)."""
    rows, cols = arrays["bs_rows"], arrays["bs_h"]
    if cols.size == 0:
        return
    x, f = arrays["bs_x"], arrays["bs_f"]
    k = np.max(np.abs(np.diff(f, axis=1) / np.diff(x, axis=1)), axis=1)
    loop = phi - gh[:, cols] @ (k[:, None] * rows)
    radius = float(np.max(np.abs(np.linalg.eigvals(loop))))
    if radius > 1.0 + 1e-9:
        raise InputError(f"dt = {dt:g} s is too coarse for the nonlinear elements' "
                         "characteristics (bump stops, spring, damper or anti-roll-bar curves; "
                         f"the steepest slope {k.max():.4g} N/m or N s/m): the discrete loop is "
                         f"unstable (spectral radius {radius:.4g}); use a smaller dt or a softer "
                         "characteristic (e.g. bump_stop_stiffness)", where="dt")


@dataclass(frozen=True)
class Prepared:
    """Everything the kernel needs for one run, and what turns its history into signals.

    In modal coordinates ``x = T xi`` (``T`` not None) every matrix and row array is already
    transformed; ``partner`` pairs the states of each complex mode.
    """

    model: LinearModel
    time: np.ndarray
    split: Split
    E: np.ndarray
    phi: np.ndarray
    g1: np.ndarray
    g2: np.ndarray
    gh: np.ndarray
    x0: np.ndarray
    arrays: dict[str, Any]
    controller: str
    partner: np.ndarray
    T: np.ndarray | None = None
    stops: tuple[tuple[int, float], ...] = ()
    given: np.ndarray | None = None  # the columns of E given (the others are zero); None: all
    #: the given inputs by column of E, for a run whose E is made chunk by chunk (E then has
    #: the first chunk's rows only)
    inputs: dict[int, np.ndarray] | None = None

    def kernel_args(self) -> dict[str, Any]:
        """The kernel's arguments (`ridelab.simulation.kernel.run`) but ``z_out``."""
        def writable(a: np.ndarray) -> np.ndarray:  # one compiled signature, cached or not
            return np.require(a, requirements=["C", "W"])

        return {"phi": writable(self.phi), "partner": writable(self.partner),
                "gh": writable(self.gh), "ga": np.ascontiguousarray((self.g1 - self.g2).T),
                "gb": np.ascontiguousarray(self.g2.T), "E": self.E, "x0": self.x0,
                **kernel_groups(self.arrays)}

    @property
    def width(self) -> int:
        """Columns of the kernel's history ``[x, e, h]``."""
        return self.phi.shape[0] + self.split.iexo.size + self.split.iheld.size

    @property
    def W(self) -> np.ndarray:
        """Output rows on the kernel's history: ``[C, D_exo, D_held]``, shape (ny, width)."""
        C = self.model.C if self.T is None else self.model.C @ self.T
        D = self.model.D
        return np.hstack([C, D[:, self.split.iexo], D[:, self.split.iheld]])


def prepare(model: LinearModel, time: np.ndarray, exogenous: Mapping[str, np.ndarray], *,
            params: VehicleParams | None = None, controller: Any = None,
            x0: np.ndarray | None = None, modal: bool = True,
            chunk: int | None = None) -> Prepared:
    """Check the inputs and build the kernel's arrays for one run (see `simulate_inputs`).

    With ``modal`` (default) the run uses real modal coordinates when A's eigenvectors are
    well conditioned: the same exact discretisation, two multiplications per state and step.
    With ``chunk`` the input matrix holds only that many steps, the run in chunks makes the
    others (`_inputs_of`): an hour's matrix is 350 MB, whose first touch took seconds.
    """
    time = np.asarray(time, dtype=float)
    dt = _check_time(time)
    split = Split.of(model)
    E, given_cols, inputs = _exo_matrix(model, split, time.size, exogenous,
                                        steps=None if chunk is None else min(chunk, time.size))
    given = given_cols
    kept = inputs if chunk is not None else None
    ctrl = as_kernel_controller(controller, model, dt)
    passive = ctrl.law == LAW_PASSIVE and not ctrl.commands and not ctrl.measurements
    key = (id(model), id(params), dt)
    known = _PASSIVE.get(key) if passive and modal else None
    if known is not None and known[0] is model and known[1] is params:
        arrays, stops, (disc, T, partner, fastest) = known[2]
        warn_if_coarse(fastest, dt)
        state = np.zeros(len(model.states)) if x0 is None else np.asarray(x0, float).copy()
        return Prepared(model, time, split, E, disc.phi, disc.g1, disc.g2, disc.gh,
                        np.linalg.solve(T, state), dict(arrays), ctrl.name, partner, T, stops,
                        given, kept)
    rows = Rows(model, split)
    corners = {c.name: c for c in params.corners} if params else None
    if corners is None and model.catalogue.elements_of(CORRECTIONS):
        raise InputError("a model with nonlinear-element inputs needs the vehicle's params")
    elements, stops = pack_elements(rows, corners or {})
    arrays = {**elements, **pack_actuators(rows, corners, dt)}
    arrays.update(pack_controller(ctrl, rows, dt))
    if ctrl.law == LAW_LINEAR and np.any(arrays["act_kind"][arrays["cmd_act"]] == ACT_SEMI):
        raise InputError(f"controller {ctrl.name!r} is linear: its commands are forces [N] or "
                         "velocities [m/s], but it drives a semi-active damper, whose command "
                         "is a damping coefficient [N s/m] (use skyhook, groundhook or hybrid)",
                         where=ctrl.name)
    state = np.zeros(len(model.states)) if x0 is None else np.asarray(x0, float).copy()
    Be, Bh = model.B[:, split.iexo], model.B[:, split.iheld]
    modal_form = _modal_form(model.A, Be, Bh, dt) if modal else None
    if modal_form is not None:
        disc, T, partner, fastest = modal_form
        warn_if_coarse(fastest, dt)
        for name in ROW_ARRAYS:
            arrays[name] = np.ascontiguousarray(arrays[name] @ T)
        p = Prepared(model, time, split, E, disc.phi, disc.g1, disc.g2, disc.gh,
                     np.linalg.solve(T, state), arrays, ctrl.name, partner, T, stops, given,
                     kept)
        _check_stop_stability(p.phi, p.gh, arrays, dt)
        check_sampled_loop(p.phi, p.gh, arrays, ctrl, dt)
        if passive:  # a study reruns one passive car: its arrays and checks are the same
            _remember(_PASSIVE, key, (model, params, (dict(arrays), stops, modal_form)))
        return p
    disc = discretize(model.A, Be, Bh, dt)
    _check_stop_stability(disc.phi, disc.gh, arrays, dt)
    check_sampled_loop(disc.phi, disc.gh, arrays, ctrl, dt)
    return Prepared(model, time, split, E, disc.phi, disc.g1, disc.g2, disc.gh, state, arrays,
                    ctrl.name, np.zeros(0, np.int64), None, stops, given, kept)


_MAX_MODAL_COND = 1e6  # above this the modal transform loses more than 1e-10 of accuracy

#: the kernel's arrays of the last passive cars prepared (model, params, dt): a repeated run
#: skips packing, transforming and checking them again (the model and params are kept, so
#: their ids stay theirs)
_PASSIVE: dict[tuple[int, int, float], tuple[Any, Any, Any]] = {}
_CACHE_LOCK = threading.Lock()


def _remember(cache: dict[Any, Any], key: Any, value: Any, size: int = 8) -> None:
    """Store in a small cache, dropping the oldest entries beyond ``size`` (thread-safe: runs
    from several threads share the caches)."""
    with _CACHE_LOCK:
        cache[key] = value
        while len(cache) > size:
            cache.pop(next(iter(cache)))


_Modal = tuple[Discretization, np.ndarray, np.ndarray, float]


def _modal_form(A: np.ndarray, Be: np.ndarray, Bh: np.ndarray, dt: float) -> _Modal | None:
    """The discretisation in real modal coordinates ``x = T xi`` (`discretize_modal`), T,
    each state's partner in its 2 x 2 block, and the fastest mode [rad/s]; None when A's
    eigenvectors are ill-conditioned or ``phi`` comes out not block diagonal. Cached by the
    matrices' values and dt (a study runs one model many times); the arrays are read-only."""
    mats = [np.ascontiguousarray(m, dtype=float) for m in (A, Be, Bh)]
    return _modal_form_of(A.shape[0], Be.shape[1], Bh.shape[1], float(dt),
                          b"".join(m.tobytes() for m in mats))


@functools.lru_cache(maxsize=16)
def _modal_form_of(nx: int, ne: int, nh: int, dt: float, data: bytes) -> _Modal | None:
    if nx == 0:
        return None
    flat = np.frombuffer(data)
    A = flat[: nx * nx].reshape(nx, nx)
    Be = flat[nx * nx: nx * (nx + ne)].reshape(nx, ne)
    Bh = flat[nx * (nx + ne):].reshape(nx, nh)
    w, V = np.linalg.eig(A)
    if not (np.all(np.isfinite(w)) and np.all(np.isfinite(V))):
        return None
    wr, T = scipy.linalg.cdf2rdf(w, V)
    if np.linalg.cond(V) > _MAX_MODAL_COND or np.linalg.cond(T) > _MAX_MODAL_COND:
        return None
    partner = np.arange(nx)
    for i in range(nx - 1):
        if wr[i, i + 1] != 0.0:
            partner[i], partner[i + 1] = i + 1, i
    disc = discretize_modal(w.astype(complex), V.astype(complex), T, Be, Bh, dt)
    phi = _block_diagonal(disc.phi, partner)
    if phi is None:
        return None
    disc = dataclasses.replace(disc, phi=phi)
    partner = partner.astype(np.int64)
    for arr in (T, partner, disc.phi, disc.g1, disc.g2, disc.gh):
        arr.flags.writeable = False
    return disc, T, partner, float(np.max(np.abs(w)))


def _block_diagonal(phi: np.ndarray, partner: np.ndarray) -> np.ndarray | None:
    """``phi`` with its round-off outside the 2 x 2 blocks removed, or None when it is not
    block diagonal to round-off."""
    n = phi.shape[0]
    mask = np.zeros_like(phi, dtype=bool)
    mask[np.arange(n), partner] = True
    mask[np.diag_indices(n)] = True
    if np.max(np.abs(phi[~mask]), initial=0.0) > 1e-12 * max(np.max(np.abs(phi)), 1.0):
        return None
    return np.ascontiguousarray(np.where(mask, phi, 0.0))


def simulate_inputs(model: LinearModel, time: np.ndarray,
                    exogenous: Mapping[str, np.ndarray], *,
                    params: VehicleParams | None = None, controller: Any = None,
                    x0: np.ndarray | None = None,
                    metadata: Mapping[str, Any] | None = None,
                    outputs: Sequence[str] | None = None,
                    sensors: str | Sensors | None = None) -> SimResult:
    """Simulate a model on given exogenous input histories.

    Parameters
    ----------
    model : LinearModel
        a vehicle's `simulation_model()` (with ``nl.*`` inputs, for lift-off and bump stops)
        or any `LinearModel` (then purely linear).
    time : ndarray
        uniform time grid [s].
    exogenous : mapping of str to ndarray
        histories of ``road.*.z`` [m], ``road.*.v`` [m/s], ``load.*`` [m/s^2]; missing = 0.
    params : VehicleParams, optional
        the vehicle's parameters (lift-off flags, travel limits, actuator dynamics).
    controller : optional
        None or "passive", a `LinearController`, or a `KernelController`.
    x0 : ndarray, optional
        initial state [the model's state units: m, rad, m/s, rad/s] (default: static
        equilibrium, zero).
    outputs : sequence of str, optional
        the outputs to compute (default all); actuator power and energy, and total tyre
        loads, come with their source signals.
    metadata : mapping, optional
        stored on the result (road, vehicle, ...).
    sensors : str or Sensors, optional
        noise and bias on what the controller reads (`ridelab.simulation.sensors`); a
        controller that reads ``road.*.ahead`` needs it among ``exogenous``.
    """
    dt = _check_time(np.asarray(time, dtype=float))
    stepped = controller if is_stepped(controller) else None
    kernel_form = stepped.kernel_form(model, dt) if stepped is not None else \
        as_kernel_controller(controller, model, dt)
    noise = parse_sensors(sensors)
    model, kernel_form, exogenous = equip(model, kernel_form, exogenous, noise,
                                          np.asarray(time, float))
    names = None if outputs is None else tuple(outputs)
    if names is not None:  # an unknown name fails before the run
        _check_outputs(model, names)
    long = (names is not None and stepped is None and not kernel_form.commands
            and chunked(np.asarray(time).size))
    p = prepare(model, time, exogenous, params=params, controller=kernel_form, x0=x0,
                chunk=CHUNK_STEPS + 1 if long else None)
    W = p.W
    tally = _Tally.of(p, W)
    if long and names is not None and p.arrays["cmd_act"].size == 0:
        kept = _run_chunked(p, W, tally, _signal_rows(model, W, p.split, p.time), names)
        meta = _metadata(p, model, metadata, _scan(p, tally), None, noise)
        meta["kept"] = (f"a run of more than {2 * CHUNK_STEPS:,} steps that names its outputs "
                        "runs in chunks and keeps only those (outputs=)")
        return SimResult(p.time, kept, _units(model, kept), meta,
                         catalogue=model.derived_catalogue)
    Z = empty_history((p.time.size, p.width))
    if stepped is not None:
        bad = run_stepped(p, Z, stepped)
        if bad < 0:
            tally.fold(Z, 0, p.time.size)
    else:
        bad = _run(p, Z, tally)
    if bad >= 0:
        with np.errstate(invalid="ignore", over="ignore"):
            _report_non_finite(model, W @ Z[bad], p.time, bad)
    meta = _metadata(p, model, metadata, _scan(p, tally), stepped, noise)
    nx = p.phi.shape[0]
    given = np.arange(p.split.iexo.size) if p.given is None else p.given
    live = np.concatenate([np.arange(nx), nx + given]) if tally.linear else None
    signals = _signals(model, names, W, Z, p.split, p.time, live)
    if names is not None:
        signals.compute(names)
    return SimResult(p.time, signals, _units(model, signals), meta,
                     catalogue=model.derived_catalogue)


def _metadata(p: Prepared, model: LinearModel, metadata: Mapping[str, Any] | None,
              lift_off: dict[str, float], stepped: Any, noise: Sensors | None) -> dict[str, Any]:
    meta = {"vehicle": model.name, "dt": float(p.time[1] - p.time[0]),
            "duration": float(p.time[-1]), "controller": p.controller, "ridelab": __version__,
            **(metadata or {}), "wheel_lift_off": lift_off}
    if stepped is not None:
        meta["solver"] = stepped.report()
    if noise is not None:
        meta["sensors"] = noise.spec
    return meta


#: steps of history a long run holds at once (`chunked`): 16,384 steps of the sedan's 70
#: columns are 9 MiB, reused chunk after chunk
CHUNK_STEPS = 16384


def chunked(steps: float, commanded: int = 0) -> bool:
    """Whether a run of ``steps`` steps that asks for some outputs runs in chunks of
    `CHUNK_STEPS`, keeping only those outputs (and their sources) instead of the whole
    history: beyond two chunks, when no actuator is commanded (a passive run: the state alone
    carries from one chunk to the next).

    Parameters
    ----------
    steps : float
        the run's steps [-].
    commanded : int
        the commanded actuators [-].
    """
    return commanded == 0 and steps > 2 * CHUNK_STEPS


def _run_chunked(p: Prepared, W: np.ndarray, tally: _Tally, table: _Rows,
                 names: Sequence[str]) -> Signals:
    """Run a long passive run chunk by chunk (each chunk's first step is the last one of the
    one before), keeping the signals ``names`` and their sources as arrays; the checks fold
    chunk by chunk. The history buffer goes back to the pool at the end."""
    rows, derived = table
    wanted = Signals(rows=rows, derived=derived).needed(names)  # sources first
    needed = [n for n in wanted if n in rows]
    nt, nx = p.time.size, p.phi.shape[0]
    Wk = np.array([rows[n] for n in needed])
    kept = np.empty((len(needed), nt))
    Z = empty_history((CHUNK_STEPS + 1, p.width))
    x0, k0 = p.x0, 0
    while k0 < nt - 1:
        k1 = min(k0 + CHUNK_STEPS, nt - 1)  # the chunk's last step
        Zc = Z[: k1 - k0 + 1]
        bad = _run(p, Zc, tally, k0=k0, x0=x0, fold_from=0 if k0 == 0 else 1)
        if bad >= 0:
            with np.errstate(invalid="ignore", over="ignore"):
                _report_non_finite(p.model, W @ Zc[bad], p.time, k0 + bad)
        with np.errstate(invalid="ignore", over="ignore"):
            kept[:, k0: k1 + 1] = Wk @ Zc.T
        x0 = Zc[-1, :nx].copy()
        k0 = k1
    give_back(Z)
    signals = Signals({n: kept[i] for i, n in enumerate(needed)},
                      derived={n: d for n, d in derived.items() if n in wanted},
                      shown=list(names))
    signals.compute(names)
    return signals


def _check_outputs(model: LinearModel, names: Sequence[str]) -> None:
    """Refuse an empty choice of outputs, a repeated or an unknown name (the known: the model's
    outputs, its exogenous inputs and the derived signals)."""
    if not names:
        raise InputError("name at least one signal", where="outputs")
    known = list(model.outputs) + list(exogenous_inputs(model)) + list(derived_signals(model))
    seen: set[str] = set()
    for name in names:
        if name not in known:
            raise InputError(str(unknown_name("output", name, known)), where="outputs")
        if name in seen:
            raise InputError(f"{name!r} is named twice", where="outputs")
        seen.add(name)


def _run(p: Prepared, Z: np.ndarray, tally: _Tally | None = None, *, k0: int = 0,
         x0: np.ndarray | None = None, fold_from: int = 0) -> int:
    """Run the kernel into the history ``Z`` (the run's steps ``k0 ..`` as many as ``Z`` has
    rows, from the state ``x0``; default: the whole run from ``p.x0``); return the first
    non-finite step (of ``Z``), or -1. The steps of a finite run from ``fold_from`` on are
    folded into ``tally`` (the run's checks, `_scan`).

    Without a commanded actuator the run is linear until a nonlinear element engages (a tyre
    leaves the ground, a bump stop is reached): the modal kernel runs it (`linear_pass`, one
    thread: no parallel region whose idle thread must be woken and joined, nor spinning
    threads left behind), and the general kernel takes over from the step before the first
    engagement, if there is one.
    """
    tally = tally if tally is not None else _Tally.of(p, p.W)
    args = p.kernel_args()
    n = Z.shape[0]
    E = p.E[k0: k0 + n] if p.inputs is None else _inputs_of(p, k0, k0 + n)
    x0 = args["x0"] if x0 is None else x0
    start, folded = 0, fold_from
    if p.partner.size and p.arrays["cmd_act"].size == 0:
        rows, lo, hi = _engagement(p)
        if not np.any(lo >= hi):  # else an element acts at once (a table damper)
            given = np.arange(p.E.shape[1]) if p.given is None else p.given
            live = tally.live
            count = np.zeros(int(np.count_nonzero(live)), np.int64)
            bad, first = linear_pass(args["phi"], args["partner"], args["ga"], args["gb"],
                                     E, given, x0, rows, lo, hi, tally.counted_t[:, live],
                                     tally.floor[live], tally.sampled_t, count, tally.peak,
                                     k0, fold_from, Z)
            # the rows on held inputs alone are zero all along a linear stretch
            tally.count[live] += count
            tally.count[~live & (tally.floor >= 0.0)] += (n if first < 0 else first) - fold_from
            if first < 0:
                tally.linear = bad < 0
                return bad
            # steps before ``first`` are folded; the general kernel rewrites the one before
            # it alike
            start, folded = max(first - 1, 0), max(first, fold_from)
            x0 = Z[start, : p.phi.shape[0]].copy()
    tally.linear = False
    bad = run(**{**args, "E": E[start:], "x0": x0}, z_out=Z[start:])
    if bad >= 0:
        return bad + start
    tally.fold(Z, folded, n, k0)
    return -1


def _engagement(p: Prepared) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows on the history ``[x, e, h]`` and the intervals inside which each nonlinear
    element stays idle: tyre load above minus the static load (lift-off on), a correction
    curve's argument where the curve is zero (bump-stop travel within the travel limit; a
    damper curve where it equals its tangent). A repeated passive run's arrays are the same
    objects (`prepare`): their rows are made once."""
    a = p.arrays
    refs = tuple(a[n] for n in _ENGAGEMENT_ARRAYS)
    key = (*(id(r) for r in refs), p.width)
    known = _ENGAGEMENTS.get(key)
    if known is not None and all(x is y for x, y in zip(known[0], refs, strict=True)):
        return known[1]
    made = _engagement_rows(p)
    _remember(_ENGAGEMENTS, key, (refs, made))
    return made


_ENGAGEMENT_ARRAYS = ("tyre_on", "tyre_rows", "tyre_de", "tyre_static", "bs_rows", "bs_de",
                      "bs_x", "bs_f", "bs_h")
_ENGAGEMENTS: dict[tuple[int, ...], tuple[tuple[Any, ...], Any]] = {}


def _engagement_rows(p: Prepared) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = p.arrays
    on = a["tyre_on"]
    n_tyres = int(np.count_nonzero(on))
    nx, ne = p.phi.shape[0], p.split.iexo.size
    rows = np.zeros((n_tyres + a["bs_h"].size, p.width))
    rows[:, :nx] = np.vstack([a["tyre_rows"][on], a["bs_rows"]])
    rows[:, nx: nx + ne] = np.vstack([a["tyre_de"][on], a["bs_de"]])
    idle = [curves.idle_interval(x, f) for x, f in zip(a["bs_x"], a["bs_f"], strict=True)]
    lo = np.concatenate([-a["tyre_static"][on], [i[0] for i in idle]])
    hi = np.concatenate([np.full(n_tyres, np.inf), [i[1] for i in idle]])
    return rows, lo, hi


def _report_non_finite(model: LinearModel, row: np.ndarray, time: np.ndarray, k: int) -> None:
    bad = [n for n, v in zip(model.outputs, row, strict=True) if not np.isfinite(v)]
    raise ComputationError(f"the simulation became non-finite at t = {time[k]:.6g} s "
                           f"(first signal: {bad[0] if bad else model.states[0]}); the "
                           "closed loop may be unstable or dt too coarse")


#: a displacement beyond ``_REACH + _ROAD_FACTOR * max |road|`` [m] cannot happen in a car
_REACH, _ROAD_FACTOR = 10.0, 10.0
#: suspension travel beyond this many travel limits (plus the road's reach) has gone through
#: the bump stops
_THROUGH_STOPS = 3.0


_Layout = tuple[np.ndarray, np.ndarray, np.ndarray, list[str], np.ndarray, list[str],
                np.ndarray, np.ndarray, list[int]]
_LAYOUTS: dict[tuple[int, ...], tuple[tuple[Any, ...], _Layout]] = {}


def _layout(p: Prepared, W: np.ndarray) -> _Layout:
    """What `_Tally` checks, for a prepared run whose outputs are the rows ``W``: the counted
    rows (transposed; which of them read states or exogenous inputs; their floors; corners),
    the sampled rows (transposed; names; bounds as ``base + per_reach * reach`` [m]) and the
    road heights' columns of ``E`` (the reach is their largest ``|value|``)."""
    model, nx, ne = p.model, p.phi.shape[0], p.split.iexo.size
    heights = set(model.catalogue.names("road.z", kind="input"))
    roads = [i for i, n in enumerate(p.split.exo) if n in heights]
    names = [s.name for s in model.catalogue.find(kind="output")
             if s.unit == "m" and s.part in ("body", "wheel", "susp")]
    sampled = [W[model.output_index(n)] for n in names]
    base, per_reach = [_REACH] * len(names), [_ROAD_FACTOR] * len(names)
    a = p.arrays
    for i, limit in p.stops:  # travel rows of the corners with bump stops
        row = np.zeros(p.width)
        row[:nx], row[nx: nx + ne] = a["bs_rows"][i], a["bs_de"][i]
        element = model.catalogue.element_of_input(p.split.held[int(a["bs_h"][i])])
        names.append(element.reads["travel"] if element is not None else "susp.travel")
        sampled.append(row)
        base.append(_THROUGH_STOPS * limit)
        per_reach.append(1.0)
    on = {}
    for j, o in zip(a["tyre_h"], a["tyre_on"], strict=True):
        tyre = model.catalogue.element_of_input(p.split.held[int(j)])
        if o and tyre is not None:
            on[tyre.corner] = nx + ne + int(j)
    counted, floor, corners = [], [], []
    for total in model.derived_catalogue.find("tire.total_load", kind="derived"):
        column = on.get(total.corner)
        if column is not None:
            # the unilateral tyre's correction is positive exactly while the wheel is off:
            # minus it is <= the largest negative number
            row = np.zeros(p.width)
            row[column] = -1.0
            counted.append(row)
            floor.append(-5e-324)
        else:  # total load = load + static <= 0
            counted.append(W[model.output_index(total.sources[0])])
            floor.append(-float(model.static[total.static]))
        corners.append(total.corner)
    counted_t = np.ascontiguousarray(np.array(counted).reshape(-1, p.width).T)
    live = np.any(counted_t[: nx + ne] != 0.0, axis=0)  # rows on more than held inputs
    sampled_t = np.ascontiguousarray(np.array(sampled).reshape(-1, p.width).T)
    return (counted_t, live, np.array(floor, dtype=float), corners, sampled_t, names,
            np.array(base, dtype=float), np.array(per_reach, dtype=float), roads)


class _Tally:
    """The checks a run folds over its history (`linear_kernel.scan_steps`), a stretch of
    steps at a time: the steps each tyre spends off the ground, and the peaks of the
    displacements that tell a physically impossible state (`_scan`)."""

    def __init__(self, layout: _Layout, reach: float) -> None:
        (self.counted_t, self.live, self.floor, self.corners, self.sampled_t, self.names,
         base, per_reach, _) = layout
        self.bounds = base + per_reach * reach
        self.count = np.zeros(len(self.corners), np.int64)
        self.peak = np.zeros(len(self.names))
        self.linear = False  # the last run was linear: the held inputs stayed zero

    @classmethod
    def of(cls, p: Prepared, W: np.ndarray) -> _Tally:
        """The checks of a prepared run whose outputs are the rows ``W`` on its history (the
        layout of a repeated run's checks is reused: same model, transform and arrays)."""
        a = p.arrays
        refs = (p.model, p.T, a["tyre_rows"], a["bs_rows"])
        key = tuple(id(r) for r in refs)
        known = _LAYOUTS.get(key)
        if known is not None and all(x is y for x, y in zip(known[0], refs, strict=True)):
            layout = known[1]
        else:
            layout = _layout(p, W)
            _remember(_LAYOUTS, key, (refs, layout))
        reach = 0.0
        for j in layout[-1]:  # the road heights' columns
            column = p.E[:, j] if p.inputs is None else p.inputs.get(j)
            if column is not None:
                reach = max(reach, float(column.max()), -float(column.min()))
        return cls(layout, reach)

    def fold(self, Z: np.ndarray, k0: int, k1: int, origin: int = 0) -> None:
        """Fold the rows ``k0 .. k1 - 1`` of the history ``Z``, whose row 0 is the run's step
        ``origin``: what `linear_kernel.scan_steps` does inside the linear pass, in numpy (a
        run of the general kernel; compiled, it would lengthen the general kernels' group by
        a quarter, `warmup`)."""
        if k1 <= k0:
            return
        with np.errstate(invalid="ignore", over="ignore"):
            if self.counted_t.shape[1]:
                self.count += np.count_nonzero(Z[k0:k1] @ self.counted_t <= self.floor, axis=0)
            first = (k0 + origin + SCAN_STRIDE - 1) // SCAN_STRIDE * SCAN_STRIDE - origin
            if self.sampled_t.shape[1] and first < k1:
                values = np.abs(Z[first:k1:SCAN_STRIDE] @ self.sampled_t)
                np.maximum(self.peak, np.max(values, axis=0), out=self.peak)


def _scan(p: Prepared, tally: _Tally) -> dict[str, float]:
    """Judge a finite run by its checks (`_Tally`): refuse a physically impossible state (a
    body, wheel or suspension displacement [m] beyond ``10 m + 10 max |road|``, a suspension
    travel beyond three travel limits plus the road's reach: only an unstable loop or a far
    too coarse step gets there; every 16th step, `linear_kernel.SCAN_STRIDE`), and return
    the share of the steps each tyre spends off the ground (total load <= 0), by corner
    (``""`` for a one-corner model), whatever outputs were asked for."""
    peak, bounds = tally.peak, tally.bounds
    over = np.flatnonzero(peak > bounds)
    if over.size:
        i = int(over[np.argmax(peak[over] / bounds[over])])
        raise ComputationError(
            f"the simulation reached a physically impossible state: {tally.names[i]} = "
            f"{peak[i]:.4g} m, beyond {bounds[i]:.4g} m (controller {p.controller}); the "
            "closed loop may be unstable or dt too coarse")
    steps = p.time.size
    return {c: float(n / steps) for c, n in zip(tally.corners, tally.count, strict=True) if n}


def derived_signals(model: LinearModel) -> dict[str, tuple[str, ...]]:
    """The signals a run derives from the model's outputs, with their sources
    (`ridelab.catalogue.DERIVED`): actuator power ``act.<c>.power`` [W] and energy
    ``act.<c>.energy`` [J] of each actuator with a force and a velocity output, total tyre
    loads ``tire.<c>.total_load`` [N] of each dynamic tyre load.

    Parameters
    ----------
    model : LinearModel
    """
    return {s.name: s.sources for s in model.derived_catalogue.find(kind="derived")}


def _signals(model: LinearModel, names: Sequence[str] | None, W: np.ndarray, Z: np.ndarray,
             split: Split, time: np.ndarray, live: np.ndarray | None = None) -> Signals:
    """The run's signals, computed from the history on demand: outputs, the exogenous inputs,
    and the derived actuator power and energy and total tyre loads. With ``names`` only those
    are listed; every other one can still be asked for by name (``res["road.z"]``). ``live``:
    the history's columns that may be non-zero (None: all)."""
    rows, derived = _signal_rows(model, W, split, time)
    signals = Signals(history=Z, rows=rows, derived=derived,
                      shown=None if names is None else list(names), live=live)
    return_when_collected(signals, Z)  # nothing else holds the history
    return signals


_Rows = tuple[dict[str, np.ndarray], dict[str, Any]]


def _signal_rows(model: LinearModel, W: np.ndarray, split: Split, time: np.ndarray) -> _Rows:
    """Each output's and exogenous input's row on the history, and the derived signals'
    sources and rules."""
    rows = {n: W[i] for i, n in enumerate(model.outputs)}
    nx = len(model.states)
    for i, n in enumerate(split.exo):  # the inputs: columns of the history
        rows[n] = np.zeros(W.shape[1])
        rows[n][nx + i] = 1.0
    steps = np.diff(time)
    derived: dict[str, Any] = {}
    for sig in model.derived_catalogue.find(kind="derived"):
        if sig.rule == "product":
            derived[sig.name] = (sig.sources, Rule(PRODUCT))
        elif sig.rule == "integral":
            derived[sig.name] = (sig.sources, Rule(INTEGRAL, steps=steps))
        elif sig.rule == "plus_static":
            derived[sig.name] = (sig.sources, Rule(OFFSET, float(model.static[sig.static])))
        else:
            raise ValueError(f"derived signal {sig.name}: unknown rule {sig.rule!r}")
    return rows, derived


def _units(model: LinearModel, signals: Signals) -> dict[str, str]:
    units = dict(model.units)
    units.update({s.name: s.unit for s in model.derived_catalogue.find(kind="derived")})
    return units
