"""`sweep_rms`: every design of a grid on a random road, by covariance analysis."""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from ..analysis import covariance_rms, spectral_rms
from ..errors import InputError, RidelabError
from ..linear import LinearModel, unknown_name
from ..pareto import pareto_front
from ..vehicle import Vehicle
from .grid import design_grid

__all__ = ["SweepResult", "sweep_report", "sweep_rms"]

_METHODS = {"covariance": covariance_rms, "spectral": spectral_rms}


@dataclass(frozen=True)
class SweepResult:
    """Every design of a sweep with its objectives.

    Attributes
    ----------
    parameters : tuple of str
        the swept file keys.
    objectives : tuple of str
        RMS keys, minimised (``<output>`` or ``<output>@<weighting>``) [their units].
    designs : tuple of dict
        per design: the parameters' values, then each objective's RMS (NaN for a failed
        design), ``"pareto"`` (on the front) and ``"error"`` (why a design failed, or "").
    metadata : dict
        vehicle, road, speed, controller, designs, failed, units (of each objective).
    """

    parameters: tuple[str, ...]
    objectives: tuple[str, ...]
    designs: tuple[dict[str, Any], ...]
    metadata: Mapping[str, Any] = field(default_factory=dict)

    def __repr__(self) -> str:
        front = sum(1 for d in self.designs if d["pareto"])
        return (f"SweepResult({len(self.designs)} designs of {', '.join(self.parameters)}; "
                f"objectives {', '.join(self.objectives)}; {front} on the Pareto front, "
                f"{self.metadata.get('failed', 0)} failed)")

    def _repr_html_(self) -> str:
        from .._html import html_table

        keys = (*self.parameters, *self.objectives)
        return html_table([{k: d[k] for k in keys} for d in self.front()],
                          caption=repr(self)[len("SweepResult("):-1] + " — the front:")

    def to_pandas(self):
        """One row per design: parameters, objectives, ``pareto``, ``error``."""
        import pandas as pd

        return pd.DataFrame(list(self.designs))

    def front(self) -> tuple[dict[str, Any], ...]:
        """The Pareto-optimal designs, by the first objective."""
        on = [d for d in self.designs if d["pareto"]]
        return tuple(sorted(on, key=lambda d: d[self.objectives[0]]))

    def best(self, objective: str) -> dict[str, Any]:
        """The design with the lowest value of one objective.

        Parameters
        ----------
        objective : str
            one of `objectives`.

        Raises
        ------
        InputError
            an objective not in this sweep, or no design succeeded.
        """
        if objective not in self.objectives:
            raise unknown_name("objective", objective, list(self.objectives))
        ok = [d for d in self.designs if math.isfinite(d[objective])]
        if not ok:
            raise InputError("no design of the sweep succeeded", where=objective)
        return min(ok, key=lambda d: d[objective])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``parameters``, ``objectives``, ``designs`` (NaN as None), ``best``
        (per objective), ``pareto`` (indices of the front) and ``metadata``."""
        designs = [{k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                    for k, v in d.items()} for d in self.designs]
        ok = any(math.isfinite(d[self.objectives[0]]) for d in self.designs)
        return {"parameters": list(self.parameters), "objectives": list(self.objectives),
                "designs": designs,
                "best": {o: self.best(o) for o in self.objectives} if ok else {},
                "pareto": [i for i, d in enumerate(self.designs) if d["pareto"]],
                "metadata": dict(self.metadata)}

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write the designs to CSV, atomically.

        Parameters
        ----------
        path : str or path-like
            the CSV file.
        """
        from ..fileio import atomic_path

        with atomic_path(path) as tmp:
            self.to_pandas().to_csv(tmp, index=False, float_format="%.9g")
        return Path(path)

    def report(self, path: str | os.PathLike[str]) -> Path:
        """Write a self-contained HTML report (`sweep_report`).

        Parameters
        ----------
        path : str or path-like
            the HTML file.
        """
        return sweep_report(self, path)

    def plot(self, path: str | os.PathLike[str] | None = None, *,
             x: str | None = None, y: str | None = None):
        """Two objectives against each other, the Pareto front drawn through its designs;
        saved when ``path`` is given (PNG, SVG or PDF).

        Parameters
        ----------
        path : str or path-like, optional
            save the figure there and return the path.
        x, y : str, optional
            the objectives on the axes (default the first two).
        """
        from ..reports.figures import plot_trade_off

        return plot_trade_off(self, x or self.objectives[0],
                              y or self.objectives[min(1, len(self.objectives) - 1)], path)


def sweep_report(result: SweepResult, path: str | os.PathLike[str]) -> Path:
    """A self-contained HTML report of a sweep: the Pareto front, every pair of objectives
    drawn against each other, and every design.

    Parameters
    ----------
    result : SweepResult
    path : str or path-like
        the HTML file.
    """
    from ..reports.figures import plot_trade_off
    from ..reports.html import Report

    meta = result.metadata
    units = meta.get("units", {})
    objectives = ", ".join(f"{o} [{units.get(o, '-')}]" for o in result.objectives)
    r = Report(f"{meta.get('vehicle', '')}: sweep of {', '.join(result.parameters)}")
    r.text(f"{meta.get('designs', 0)} designs on {meta.get('road', '')} at "
           f"{meta.get('speed', 0):g} m/s, controller {meta.get('controller', '')}; "
           f"{meta.get('failed', 0)} failed. Objectives (RMS, minimised): {objectives}.")
    keys = (*result.parameters, *result.objectives)
    r.heading("Pareto front")
    r.table([{k: d[k] for k in keys} for d in result.front()])
    for i, x in enumerate(result.objectives):
        for y in result.objectives[i + 1:]:
            r.figure(plot_trade_off(result, x, y), caption=f"{y} against {x}")
    r.heading("Every design")
    r.table(list(result.designs))
    return r.write(path)


def _objectives(names: Sequence[str], outputs: Sequence[str]) -> dict[str, str]:
    """Objective keys -> ISO 2631-1 weighting by output ("" for none), checked."""
    from ..metrics.weighting import weighting_parameters

    if not names:
        raise InputError("a sweep needs at least one objective", where="objectives")
    weights: dict[str, str] = {}
    for key in names:
        output, _, weighting = key.partition("@")
        if output not in outputs:
            raise unknown_name("output", output, list(outputs))
        if weighting:
            weighting_parameters(weighting)  # an unknown weighting is refused here
            if weights.get(output, weighting) != weighting:
                raise InputError(f"objective {key!r}: output {output!r} already has weighting "
                                 f"{weights[output]!r}", where="objectives")
            weights[output] = weighting
    return weights


_CONTROLLER = "controller."  # a parameter of the controller spec, not of the vehicle file


def _changes(values: Mapping[str, Any]) -> dict[str, Any]:
    """File changes of one design: a parameter ``a+b`` sets both keys to its value."""
    return {key: value for name, value in values.items() if not name.startswith(_CONTROLLER)
            for key in name.split("+")}


def _spec(template: str, values: Mapping[str, Any]) -> str:
    """The controller spec of one design: ``{name}`` filled from ``controller.<name>``."""
    fill = {k[len(_CONTROLLER):]: v for k, v in values.items() if k.startswith(_CONTROLLER)}
    return template.format_map(fill) if fill else template


def _check_template(template: str, parameters: Mapping[str, Sequence[Any]]) -> None:
    """Every ``{name}`` of the controller spec has a ``controller.<name>`` parameter, and
    every such parameter a place in the spec."""
    import string

    try:
        slots = {f for _, f, _, _ in string.Formatter().parse(template) if f is not None}
    except ValueError as exc:
        raise InputError(f"controller spec {template!r}: {exc}", where="controller") from None
    given = {k[len(_CONTROLLER):] for k in parameters if k.startswith(_CONTROLLER)}
    for name in sorted(slots ^ given):
        where = "controller" if name in slots else f"{_CONTROLLER}{name}"
        raise InputError(f"controller spec {template!r} and the parameters disagree: "
                         f"{{{name}}} needs a parameter {_CONTROLLER}{name}, and a "
                         f"{_CONTROLLER}<name> parameter a {{name}} in the spec", where=where)


def _same_model(a: Vehicle, b: Vehicle) -> bool:
    """Whether two designs give the same random-road RMS: same linear model, same wheels."""
    from ..simulation import vehicle_wheels

    ma, mb = a.linear_model(), b.linear_model()
    return all(np.array_equal(getattr(ma, m), getattr(mb, m)) for m in "ABCD") and \
        vehicle_wheels(a) == vehicle_wheels(b)


def _check_parameters(car: Vehicle, parameters: Mapping[str, Sequence[Any]],
                      first: Mapping[str, Any]) -> None:
    """The first design is valid (`Vehicle.modified` refuses a key that more specific tables
    override), and each parameter changes the model: one it does not use would sweep nothing."""
    try:
        base = car.modified(_changes(first))
    except InputError:
        for key in parameters:  # name the parameter at fault
            if not key.startswith(_CONTROLLER):
                try:
                    car.modified(_changes({key: first[key]}))
                except InputError as exc:
                    raise InputError(str(exc), where=key) from None
        raise
    for key, values in parameters.items():
        if len(values) < 2 or key.startswith(_CONTROLLER):
            continue
        try:
            other = car.modified(_changes({**first, key: values[1]}))
        except RidelabError:
            continue  # that design will fail on its own, with its reason
        if _same_model(base, other):
            raise InputError(f"changing {key} from {values[0]!r} to {values[1]!r} does not "
                             "change the model: the random-road RMS does not depend on it",
                             where=key)


_CHUNK = 200  # designs per task on a back end
_AFFINE_RTOL = 1e-12  # the combination must equal a rebuilt model to round-off, row by row


@dataclass(frozen=True, eq=False)
class _AffineModels:
    """The linear model of every design as ``M(p) = M0 + Σ_k (p_k - p0_k) dM_k``.

    The network's matrices are affine in stiffnesses and damping rates (for fixed masses):
    the parts are assembled once, at the first design and one step along each swept
    parameter, and each design combines them instead of assembling its network. `probe`
    verifies the combination against a rebuilt model at another design (every parameter
    moved at once) and refuses parameters that enter otherwise: masses and inertias enter
    through M^-1 (a mass sweep builds every model), geometry and non-numeric keys change the
    structure.
    """

    base: LinearModel
    keys: tuple[str, ...]
    origin: np.ndarray
    parts: tuple[tuple[np.ndarray, ...], ...]  # per key: dA, dB, dC, dD

    @classmethod
    def probe(cls, car: Vehicle, grid: Sequence[Mapping[str, Any]]) -> _AffineModels | None:
        """The affine form over these designs, or None when it does not hold (or is not
        worth it: fewer designs than the probe's builds)."""
        keys = tuple(grid[0]) if grid else ()
        if any(k.startswith(_CONTROLLER) for k in keys) or len(grid) < len(keys) + 3:
            return None
        values = {k: [d[k] for d in grid] for k in keys}
        if not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
                   for vs in values.values() for v in vs):
            return None
        first = grid[0]
        try:
            base = car.modified(_changes(first)).linear_model()
            parts = []
            for k in keys:
                distance = [abs(float(v) - float(first[k])) for v in values[k]]
                far = values[k][int(np.argmax(distance))]
                if far == first[k]:
                    return None
                moved = car.modified(_changes({**first, k: far})).linear_model()
                if not _same_structure(base, moved):
                    return None
                step = float(far) - float(first[k])
                parts.append(tuple((getattr(moved, m) - getattr(base, m)) / step
                                   for m in "ABCD"))
            affine = cls(base, keys, np.array([float(first[k]) for k in keys]), tuple(parts))
            check = grid[len(grid) // 2 + 1] if len(grid) > 2 else grid[-1]
            rebuilt = car.modified(_changes(check)).linear_model()
        except RidelabError:
            return None  # the probe's designs fail on their own: build each design
        predicted = affine.model(check)
        if not _same_structure(rebuilt, predicted) or not all(
                _rows_close(getattr(predicted, m), getattr(rebuilt, m)) for m in "ABCD"):
            return None
        return affine

    def model(self, values: Mapping[str, Any]) -> LinearModel:
        """The linear model of one design (its parameters' values)."""
        shift = np.array([float(values[k]) for k in self.keys]) - self.origin
        mats = [getattr(self.base, m).copy() for m in "ABCD"]
        for d, part in zip(shift, self.parts, strict=True):
            if d != 0.0:
                for mat, dm in zip(mats, part, strict=True):
                    mat += d * dm
        A, B, C, D = mats
        return dataclasses.replace(self.base, A=A, B=B, C=C, D=D)

    def stacked(self, grid: Sequence[Mapping[str, Any]], rows: list[int], inputs: list[int]
                ) -> tuple[np.ndarray, ...]:
        """A, B, C, D of every design of `grid` stacked along a first axis, only the output
        `rows` and the `inputs` columns, each entry combined as `model` combines it."""
        shifts = np.array([[float(v[k]) for k in self.keys] for v in grid]) - self.origin
        pick = (np.s_[:, :], np.s_[:, inputs], np.s_[rows, :], np.ix_(rows, inputs))
        stacks = []
        for i, m in enumerate("ABCD"):
            mat = np.repeat(getattr(self.base, m)[pick[i]][None], len(grid), axis=0)
            for k, part in enumerate(self.parts):
                step = part[i][pick[i]]
                for n in np.flatnonzero(shifts[:, k]):  # a zero shift adds nothing (model)
                    mat[n] += shifts[n, k] * step
            stacks.append(mat)
        return tuple(stacks)


def _same_structure(a: LinearModel, b: LinearModel) -> bool:
    return (a.states, a.inputs, a.outputs) == (b.states, b.inputs, b.outputs)


def _rows_close(x: np.ndarray, y: np.ndarray) -> bool:
    """Each row of x equals y's to `_AFFINE_RTOL` of that row's largest entry."""
    if x.shape != y.shape:
        return False
    if x.size == 0:
        return True
    scale = np.maximum(np.max(np.abs(y), axis=1, keepdims=True), 1e-300)
    return bool(np.all(np.abs(x - y) <= _AFFINE_RTOL * scale))


def _batched_designs(car: Vehicle, affine: _AffineModels, setting: tuple,
                     grid: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]] | None:
    """The rows of designs of one structure by one batched covariance analysis
    (`ridelab.analysis._batch_covariance`); a design it leaves (unstable, ill-conditioned,
    other wheels) is evaluated on its own. None when the first design's problem fails (each
    design then gives its own error)."""
    from ..analysis._batch_covariance import CovariancePlan
    from ..analysis._random_case import _case
    from ..simulation import vehicle_wheels

    _, objectives, weights, road, speed, _, band, _ = setting
    plain = [o for o in objectives if "@" not in o]
    try:
        wheels = vehicle_wheels(car.modified(_changes(grid[0])))
        case = _case(affine.base, road, speed=speed, wheels=wheels, outputs=plain,
                     weighting=weights or None, band=band)
        plan = CovariancePlan.of(case)
    except RidelabError:
        return None
    designs: list[dict[str, Any]] = []
    checked: list[int] = []
    for i, values in enumerate(grid):
        row: dict[str, Any] = dict(values)
        try:
            design = car.modified(_changes(values))  # checks the design's file
        except RidelabError as exc:
            row.update(dict.fromkeys(objectives, math.nan), error=str(exc))
        else:
            if vehicle_wheels(design) == wheels:
                checked.append(i)
        designs.append(row)
    variances = np.full((len(grid), len(case.rows)), np.nan)
    done = np.zeros(len(grid), dtype=bool)
    if checked:
        variances[checked], done[checked] = plan.variances(
            *affine.stacked([grid[i] for i in checked], plan.rows, plan.inputs))
    keys = case.keys
    for i, row in enumerate(designs):
        if "error" in row:
            continue
        rms = dict(zip(keys, np.sqrt(np.maximum(variances[i], 0.0)).tolist(), strict=True))
        if done[i] and all(o in rms for o in objectives):
            row.update({o: rms[o] for o in objectives}, error="")
        else:  # as the design-by-design path gives it (its result, or its error)
            designs[i] = _evaluate_designs(setting, [grid[i]], affine)[0]
    return designs


_PROBE: Literal["probe"] = "probe"


def _evaluate_designs(setting: tuple, grid: Sequence[Mapping[str, Any]],
                      affine: _AffineModels | Literal["probe"] | None = _PROBE
                      ) -> list[dict[str, Any]]:
    """The rows of some designs of a sweep (a task of the back end): by `affine` models
    (the sweep's, or ``"probe"``: probed on these designs; None: each model built)."""
    from ..controllers import closed_loop, parse_controller
    from ..params import parse_vehicle
    from ..simulation import vehicle_wheels

    raw, objectives, weights, road, speed, controller, band, method = setting
    car = Vehicle(parse_vehicle(raw, where=str(raw.get("name", "vehicle"))))
    plain = [o for o in objectives if "@" not in o]  # only these: 5-10x faster than all
    if affine == _PROBE:
        affine = _AffineModels.probe(car, grid) if controller == "passive" else None
    assert not isinstance(affine, str)
    if affine is not None and method == "covariance" and len(grid) > 1:
        batched = _batched_designs(car, affine, setting, grid)
        if batched is not None:
            return batched
    designs = []
    for values in grid:
        row: dict[str, Any] = dict(values)
        try:
            design = car.modified(_changes(values))  # checks the design's file
            target: Any = design if affine is None else affine.model(values)
            if controller != "passive":
                spec = _spec(controller, values)
                target = closed_loop(design.linear_model(), parse_controller(spec, design))
            res = _METHODS[method](target, road, speed=speed, outputs=plain,
                                   weighting=weights or None, wheels=vehicle_wheels(design),
                                   band=band)
            row.update({o: float(res[o]) for o in objectives}, error="")
        except RidelabError as exc:  # this design only: invalid, unstable, not designable
            row.update(dict.fromkeys(objectives, math.nan), error=str(exc))
        designs.append(row)
    return designs


def sweep_rms(car: Vehicle, parameters: Mapping[str, Sequence[Any]], *,
              objectives: Sequence[str], road: str = "iso8608:C", speed: float = 20.0,
              controller: str = "passive",
              band: tuple[float, float] | None = None,
              method: str = "covariance", scheduler: str | None = None,
              workers: int | None = None, timeout: float = 10.0) -> SweepResult:
    """Random-road RMS of every design of a grid of vehicle parameters, and its Pareto front.

    Parameters
    ----------
    car : Vehicle
        the base design.
    parameters : mapping of str to sequence
        dotted file keys (as `Vehicle.modified` takes them) to their values; every
        combination is a design. ``"suspension.front.damping+suspension.rear.damping"`` sets
        both keys to each value.
    objectives : sequence of str
        RMS keys to minimise: an output (``tire.fl.load``), or an output and an ISO 2631-1
        weighting (``seat.fl.a@Wk``).
    road : str
        an ISO 8608 road (e.g. ``iso8608:C``); of waviness 2 for ``covariance``.
    speed : float
        [m/s], > 0.
    controller : str
        ``"passive"`` or a linear controller spec (``"lqr"``, ``"hinf:beta=0.5"``), designed
        anew for every design; ``{name}`` in it takes each value of a parameter
        ``controller.<name>`` (``"lqr:tire.defl={w}"`` with ``{"controller.w": [1e4, 1e6]}``
        sweeps an LQR weight).
    band : tuple of float, optional
        the road's spatial-frequency band [cycles/m] (default as `covariance_rms`).
    method : {"covariance", "spectral"}
        `covariance_rms` (about 1 ms a design on the sedan, the designs of one structure
        analysed together; waviness 2) or `spectral_rms`
        (about 50 ms; any waviness).
    scheduler, workers, timeout
        where the designs run, 200 to a task (`ridelab.parallel.open_backend`): a Dask
        scheduler's address, a local cluster of this many worker processes, or in-process
        (neither), and how long to wait for the scheduler [s]; the result is the same.

    Returns
    -------
    SweepResult
        a design whose vehicle file is invalid, whose controller cannot be designed or whose
        closed loop is unstable keeps NaN objectives and the reason in ``error``.

    Raises
    ------
    InputError
        an unknown objective, parameter key (tried on the first design), road or controller
        family; a grid too large.
    """
    from ..controllers import parse_controller
    from ..roads import Iso8608Road, parse_road

    if not (isinstance(speed, int | float) and math.isfinite(speed) and speed > 0):
        raise InputError(f"speed {speed!r} must be a finite number > 0 [m/s]", where="speed")
    if method not in _METHODS:
        raise InputError(f"method {method!r} must be one of: {', '.join(_METHODS)}",
                         where="method")
    grid = design_grid(parameters)
    profile = parse_road(road)
    if not isinstance(profile, Iso8608Road):
        raise InputError(f"road {road!r} must be an ISO 8608 random road (iso8608:<class>)",
                         where="road")
    if method == "covariance" and profile.waviness != 2.0:
        raise InputError(f"road {road!r} has waviness {profile.waviness:g}: covariance "
                         "analysis takes waviness 2 only; use method spectral", where="road")
    weights = _objectives(objectives, car.linear_model().outputs)
    _check_parameters(car, parameters, grid[0])  # a wrong key fails the sweep, not each design
    _check_template(controller, parameters)
    if controller != "passive" and not hasattr(parse_controller(_spec(controller, grid[0]),
                                                                car), "A"):
        raise InputError(f"controller {controller!r} is nonlinear: a sweep needs a linear "
                         "controller (its RMS comes from analysis, not simulation)",
                         where="controller")
    from ..parallel import open_backend
    from ..progress import report

    chunks = [grid[i:i + _CHUNK] for i in range(0, len(grid), _CHUNK)]
    setting = (dict(car.params.raw), tuple(objectives), weights, road, float(speed), controller,
               band, method)
    # one affine form for the whole grid, probed once (not once per task)
    affine = _AffineModels.probe(car, grid) if controller == "passive" else None
    done: dict[int, list[dict[str, Any]]] = {}
    report("designs", 0, len(grid))
    with open_backend(scheduler=scheduler, workers=workers, timeout=timeout) as backend:
        for i, rows in backend.map_unordered(_evaluate_designs,
                                             [(setting, chunk, affine) for chunk in chunks],
                                             name="ridelab-sweep"):
            done[i] = rows
            report("designs", sum(len(r) for r in done.values()), len(grid))
    designs = [row for i in range(len(chunks)) for row in done[i]]
    on = pareto_front(np.array([[d[o] for o in objectives] for d in designs]))
    for d, flag in zip(designs, on, strict=True):
        d["pareto"] = bool(flag)
        d["error"] = d.pop("error")  # last column
    units = car.linear_model().units
    meta = {"vehicle": car.name, "road": road, "speed": float(speed), "controller": controller,
            "method": method,
            "designs": len(designs), "failed": sum(1 for d in designs if d["error"]),
            "units": {o: units.get(o.partition("@")[0], "") for o in objectives}}
    return SweepResult(tuple(parameters), tuple(objectives), tuple(designs), meta)
