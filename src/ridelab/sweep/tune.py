"""`tune`: the design that minimises one random-road RMS subject to limits on others.

Engineers state what they want — "the best seat comfort with travel RMS <= 12 mm and tyre-load
RMS <= 30 % of the static load" — rather than guess weights. `tune` answers by covariance (or
spectral) analysis of each trial design, in two stages:

1. a coarse grid over the bounds (log-spaced where both bounds are positive), evaluated like a
   sweep; the best design meeting every limit (or, if none does, the one violating them least)
   starts
2. a local search by COBYLA (`scipy.optimize.minimize`, derivative-free, constraints as
   ``1 - rms / limit >= 0``) in coordinates scaled to [0, 1] per parameter.

The answer is the best feasible design evaluated in either stage, so it is never worse than the
grid's best. Parameters are file keys (as `ridelab.sweep.sweep_rms` takes them, ``a+b`` sets
both) or ``controller.<name>`` filling ``{name}`` in the controller spec (an LQR weight).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ComputationError, InputError
from ..vehicle import Vehicle

__all__ = ["TuneResult", "parse_limit", "tune"]


@dataclass(frozen=True)
class TuneResult:
    """A tuned design.

    Attributes
    ----------
    values : dict of str to float
        the tuned parameters [their file units].
    objective : str
        the minimised RMS key; ``rms[objective]`` is its value [its unit].
    limits : dict of str to float
        each constrained RMS key's upper limit [its unit].
    rms : dict of str to float
        the objective's and every limited key's RMS at the tuned design [their units].
    controller : str
        the controller spec of the tuned design (``{name}`` filled).
    grid_best : dict of str to float
        the coarse grid's best design (parameters and RMS values) [their units], the local
        search's start.
    evaluations : int
        designs analysed in both stages.
    metadata : dict
        vehicle, road, speed, method, bounds, units.
    """

    values: dict[str, float]
    objective: str
    limits: dict[str, float]
    rms: dict[str, float]
    controller: str
    grid_best: dict[str, float]
    evaluations: int
    metadata: Mapping[str, Any] = field(default_factory=dict)

    @property
    def margins(self) -> dict[str, float]:
        """Each limit's margin ``1 - rms / limit`` [-] (>= 0 where the limit is met)."""
        return {k: 1.0 - self.rms[k] / lim for k, lim in self.limits.items()}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``values``, ``objective``, ``value``, ``limits``, ``rms``, ``margins``,
        ``controller``, ``grid_best``, ``evaluations``, ``metadata``."""
        return {"values": dict(self.values), "objective": self.objective,
                "value": self.rms[self.objective], "limits": dict(self.limits),
                "rms": dict(self.rms), "margins": self.margins, "controller": self.controller,
                "grid_best": dict(self.grid_best), "evaluations": self.evaluations,
                "metadata": dict(self.metadata)}


def parse_limit(text: str, key: str, car: Vehicle) -> float:
    """An RMS limit from text, in the unit of its output: a number (SI), a number with a unit
    suffix (``12mm``, ``0.3g``), or for a tyre load a share of its static load (``30%``).

    Parameters
    ----------
    text : str
        the limit: ``0.01``, ``12mm``, ``0.3g`` or ``30%``.
    key : str
        the limited output (its unit, and for ``%`` its static load).
    car : Vehicle
        the car whose static loads a ``%`` limit refers to.

    Raises
    ------
    InputError
        not a positive finite number; ``%`` on an output without a static load.
    """
    from ..catalogue import signal_name
    from ..units import parse_quantity

    output = key.partition("@")[0]  # the limit's key as written: OUTPUT[@weighting]
    model = car.linear_model()
    text = text.strip()
    if text.endswith("%"):  # the limit as written: a share of the static load
        sig = model.catalogue.signal(output, kind="output")
        static = None if sig is None or sig.quantity != "tire.load" else model.static.get(
            signal_name("tire.static_load", corner=sig.corner))
        if static is None:
            raise InputError(f"limit {text!r}: a share in % applies to a tyre load with a "
                             "static load (tire.<corner>.load)", where=key)
        value = parse_quantity(text[:-1], "length", name=key) / 100.0 * float(static)
    else:
        kind = {"m": "length", "m/s^2": "acceleration", "m/s2": "acceleration",
                "m/s": "speed", "rad": "angle"}.get(model.units.get(output, ""), "")
        value = parse_quantity(text, kind or "length", name=key) if kind else _plain(text, key)
    if not (math.isfinite(value) and value > 0.0):
        raise InputError(f"limit {text!r} must be a finite number > 0", where=key)
    return value


def _plain(text: str, key: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise InputError(f"limit {text!r} is not a number (this output takes no unit suffix)",
                         where=key) from None


def _check_bounds(bounds: Mapping[str, tuple[float, float]]) -> None:
    if not bounds:
        raise InputError("name at least one parameter to tune", where="bounds")
    for key, pair in bounds.items():
        lo, hi = (float(v) for v in pair)
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise InputError(f"bounds ({lo!r}, {hi!r}) must be finite with low < high",
                             where=key)


class _Designs:
    """Maps scaled coordinates u in [0, 1]^n to parameter values and caches the analyses."""

    def __init__(self, setting: tuple, bounds: Mapping[str, tuple[float, float]],
                 keys: Sequence[str]) -> None:
        self.setting, self.names, self.keys = setting, list(bounds), list(keys)
        self.lo = np.array([float(b[0]) for b in bounds.values()])
        self.hi = np.array([float(b[1]) for b in bounds.values()])
        self.log = (self.lo > 0) & (self.hi > 0)
        self.seen: list[dict[str, Any]] = []

    def values(self, u: np.ndarray) -> dict[str, float]:
        """Parameter values at scaled coordinates ``u`` (geometric where log-spaced)."""
        u = np.clip(u, 0.0, 1.0)
        out = {}
        for i, name in enumerate(self.names):
            lo, hi = self.lo[i], self.hi[i]
            out[name] = float(lo * (hi / lo) ** u[i] if self.log[i] else lo + u[i] * (hi - lo))
        return out

    def coordinates(self, values: Mapping[str, float]) -> np.ndarray:
        """The scaled coordinates of parameter values (the inverse of `values`)."""
        u = np.empty(len(self.names))
        for i, name in enumerate(self.names):
            lo, hi, v = self.lo[i], self.hi[i], float(values[name])
            u[i] = math.log(v / lo) / math.log(hi / lo) if self.log[i] else (v - lo) / (hi - lo)
        return u

    def evaluate(self, grid: Sequence[dict[str, float]]) -> list[dict[str, Any]]:
        from .run import _evaluate_designs

        rows = _evaluate_designs(self.setting, grid)
        self.seen.extend(rows)
        return rows


def _violation(row: Mapping[str, Any], limits: Mapping[str, float]) -> float:
    """Sum of relative excesses over the limits (0 when met; inf for a failed design)."""
    if any(not math.isfinite(row[k]) for k in limits) or row.get("error"):
        return math.inf
    return sum(max(0.0, row[k] / lim - 1.0) for k, lim in limits.items())


def _best(rows: Sequence[Mapping[str, Any]], objective: str, limits: Mapping[str, float],
          slack: float = 1e-9) -> Mapping[str, Any] | None:
    feasible = [r for r in rows if _violation(r, limits) <= slack and
                math.isfinite(r[objective])]
    return min(feasible, key=lambda r: r[objective]) if feasible else None


def tune(car: Vehicle, bounds: Mapping[str, tuple[float, float]], *, objective: str,
         limits: Mapping[str, float] | None = None, road: str = "iso8608:C",
         speed: float = 20.0, controller: str = "passive", method: str = "covariance",
         grid_points: int = 7, max_evaluations: int = 300) -> TuneResult:
    """The design within ``bounds`` minimising one RMS with others below their limits.

    Parameters
    ----------
    car : Vehicle
        the base design.
    bounds : mapping of str to (float, float)
        parameter (file key, ``a+b``, or ``controller.<name>``) to its (low, high) bounds
        [the key's file unit].
    objective : str
        RMS key to minimise: an output, or output and weighting (``seat.fl.a@Wk``).
    limits : mapping of str to float, optional
        RMS key to its upper limit [the output's unit] (`parse_limit` reads ``12mm``,
        ``30%`` of a static tyre load).
    road : str
        ISO 8608 road spec.
    speed : float
        [m/s].
    controller : str
        ``passive`` or a linear controller spec, designed anew for each trial design.
    method : {"covariance", "spectral"}
        how each design's RMS is found (as `sweep_rms`).
    grid_points : int
        points per parameter in the coarse grid (2 to 50).
    max_evaluations : int
        designs the local search may analyse.

    Returns
    -------
    TuneResult

    Raises
    ------
    InputError
        an unknown key, bounds that are not finite low < high, a bad road or controller.
    ComputationError
        no design of the grid or the search meets the limits (the message gives the least
        violating design).
    """
    from scipy.optimize import minimize

    from ..roads import Iso8608Road, parse_road
    from .run import _METHODS, _check_parameters, _check_template, _objectives, _spec

    limits = dict(limits or {})
    _check_bounds(bounds)
    if not 2 <= int(grid_points) <= 50:
        raise InputError(f"grid_points {grid_points!r} must be 2 to 50", where="grid_points")
    if not (isinstance(speed, int | float) and math.isfinite(speed) and speed > 0):
        raise InputError(f"speed {speed!r} must be a finite number > 0 [m/s]", where="speed")
    if method not in _METHODS:
        raise InputError(f"method {method!r} must be one of: {', '.join(_METHODS)}",
                         where="method")
    if objective in limits:
        raise InputError(f"{objective!r} is the objective: it cannot also have a limit",
                         where="limits")
    if not isinstance(parse_road(road), Iso8608Road):
        raise InputError(f"road {road!r} must be an ISO 8608 random road", where="road")
    if int(grid_points) ** len(bounds) > 100_000:
        raise InputError(f"{grid_points}^{len(bounds)} grid designs exceed 100,000: fewer "
                         "grid points or parameters", where="grid_points")
    keys = [objective, *limits]
    weights = _objectives(keys, car.linear_model().outputs)
    designs = _Designs((dict(car.params.raw), tuple(keys), weights, road, float(speed),
                        controller, None, method), bounds, keys)
    axes = np.linspace(0.0, 1.0, int(grid_points))
    grid = [designs.values(np.array(u)) for u in itertools.product(axes, repeat=len(bounds))]
    _check_parameters(car, {k: [grid[0][k], grid[-1][k]] for k in bounds}, grid[0])
    _check_template(controller, dict.fromkeys(bounds, ()))
    rows = designs.evaluate(grid)
    start_row = _best(rows, objective, limits) or min(
        rows, key=lambda r: (_violation(r, limits), r[objective]))
    if not math.isfinite(_violation(start_row, limits)):
        raise ComputationError(f"every design of the {len(grid)}-design grid failed: "
                               f"{start_row.get('error', '')}")
    start = designs.coordinates(start_row)
    scale = abs(start_row[objective]) or 1.0

    cache: dict[bytes, Mapping[str, Any]] = {}

    def row_at(u: np.ndarray) -> Mapping[str, Any]:
        key = np.asarray(u, float).tobytes()
        if key not in cache:
            cache[key] = designs.evaluate([designs.values(u)])[0]
        return cache[key]

    def fun(u: np.ndarray) -> float:
        value = row_at(u)[objective]
        return value / scale if math.isfinite(value) else 1e6

    cons: Any = [{"type": "ineq", "fun": (lambda u, k=k, lim=lim:
                                     1.0 - row_at(u)[k] / lim if math.isfinite(row_at(u)[k])
                                     else -1.0)} for k, lim in limits.items()]
    cons += [{"type": "ineq", "fun": lambda u: u}, {"type": "ineq", "fun": lambda u: 1.0 - u}]
    settings: Any = {"rhobeg": 0.5 / (int(grid_points) - 1),  # COBYLA's own keys
                     "maxiter": int(max_evaluations), "tol": 1e-6}
    minimize(fun, start, method="COBYLA", constraints=cons, options=settings)
    best = _best(designs.seen, objective, limits)
    if best is None:
        worst = min(designs.seen, key=lambda r: _violation(r, limits))
        raise ComputationError(
            "no design within the bounds meets every limit; the closest: " +
            ", ".join(f"{k} = {worst[k]:.4g} (limit {lim:.4g})" for k, lim in limits.items()))
    units = car.linear_model().units
    return TuneResult(
        values={n: float(best[n]) for n in designs.names}, objective=objective,
        limits=limits, rms={k: float(best[k]) for k in keys},
        controller=_spec(controller, best),
        grid_best={k: float(start_row[k]) for k in (*designs.names, *keys)},
        evaluations=len(designs.seen),
        metadata={"vehicle": car.name, "road": road, "speed": float(speed), "method": method,
                  "bounds": {k: [float(v) for v in b] for k, b in bounds.items()},
                  "units": {k: units.get(k.partition("@")[0], "") for k in keys}})
