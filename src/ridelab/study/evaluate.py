"""One chunk of a study's cases, evaluated: the function every back end runs.

`evaluate_chunk` takes the spec as plain data and a chunk number, so a worker anywhere needs
only ridelab; it keeps the last plans it met (and their nominal controllers) between tasks.
A case that fails (invalid file, controller not designable, unstable loop, non-finite run)
keeps NaN objectives and its reason in ``error``; nothing else in its row changes.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from typing import Any

import numpy as np

from ..errors import InputError, RidelabError
from ..vehicle import Vehicle
from .loads import LoadCase
from .objectives import LIFT_OFF
from .plan import Case, StudyPlan
from .spec import ControllerCase, StudySpec

__all__ = ["evaluate_chunk", "evaluate_chunk_parquet", "plan_of", "table_columns"]

_PLANS: OrderedDict[str, tuple[StudyPlan, dict[tuple[int, int], Any]]] = OrderedDict()
_FAILURES = (RidelabError, np.linalg.LinAlgError)

#: a wheel is off the ground while its tyre carries at most this share of its static load:
#: off the ground the total load is zero up to the rounding of its output row (~1e-12 N)
LIFT_OFF_SHARE = 1e-9


def plan_of(data: dict[str, Any]) -> tuple[StudyPlan, dict[tuple[int, int], Any]]:
    """The plan of a spec's data and its cache of nominal controllers (the last 4 plans)."""
    spec = _spec_from_dict(data)
    key = spec.digest
    if key in _PLANS:
        _PLANS.move_to_end(key)
        return _PLANS[key]
    entry: tuple[StudyPlan, dict[tuple[int, int], Any]] = (StudyPlan(spec), {})
    _PLANS[key] = entry
    while len(_PLANS) > 4:
        _PLANS.popitem(last=False)
    return entry


def _spec_from_dict(data: dict[str, Any]) -> StudySpec:
    fields = dict(data)
    fields["controllers"] = tuple(ControllerCase(**c) for c in data["controllers"])
    for key in ("objectives", "speeds", "roads", "seeds", "percentiles"):
        fields[key] = tuple(data[key])
    return StudySpec(**fields)


def table_columns(plan: StudyPlan) -> list[str]:
    """The columns of the case table, in order."""
    spec = plan.spec
    return ["case", "design", *spec.parameters, "controller", "load", "occupants",
            "load_mass", *(f"load.{s}" for s in plan.loads.seats), "road", "speed",
            *(["seed"] if spec.method == "simulate" else []),
            *(o.key for o in plan.objectives), "error"]


def _weighted(a: np.ndarray, fs: float, weighting: str) -> np.ndarray:
    from ..metrics.comfort import weighted_signal

    # a simulation starts at rest: every sample counts (no settling time left out)
    return weighted_signal(a, fs, weighting, start="rest") if weighting else a


def _simulated(plan: StudyPlan, car: Vehicle, controller: Any, case: Case) -> dict[str, float]:
    from ..metrics.comfort import vdv
    from ..roads import Iso8608Road, parse_road
    from ..simulation import simulate

    spec = plan.spec
    model = car.simulation_model()
    reads = {o.key: o.outputs(model.outputs, model.catalogue) for o in plan.objectives}
    total_of = {load: s.name for s in model.derived_catalogue.find("tire.total_load")
                for load in s.sources}  # a tyre's dynamic load -> its total load
    for o in plan.objectives:
        if not reads[o.key]:
            raise InputError(f"no output of this case matches {o.pattern or o.key!r}",
                             where=f"objective {o.key!r}")
    road = case.road
    if isinstance(parse_road(road), Iso8608Road) and "seed=" not in road:
        road = f"{road},seed={case.seed}"
    wanted = sorted({n for v in reads.values() for n in v})
    res = simulate(car, road=road, speed=case.speed, duration=spec.duration, dt=spec.dt,
                   controller=controller, outputs=wanted)
    fs = 1.0 / spec.dt
    out = {}
    for o in plan.objectives:
        values = []
        for name in reads[o.key]:
            if o.statistic == LIFT_OFF:
                total = res[total_of[name]]
                static = float(total[0] - res[name][0])
                values.append(float(np.mean(total <= LIFT_OFF_SHARE * abs(static))))
                continue
            x = res[name]
            a = _weighted(x, fs, o.weighting)
            if o.statistic == "rms":
                values.append(float(np.sqrt(np.mean(a * a))))
            elif o.statistic == "peak":
                values.append(float(np.max(np.abs(a))))
            else:
                values.append(float(vdv(a, fs)))
        out[o.key] = max(values)
    return out


def _analysed(plan: StudyPlan, car: Vehicle, controller: Any, case: Case) -> dict[str, float]:
    from ..analysis import covariance_rms, spectral_rms
    from ..controllers import closed_loop
    from ..simulation import vehicle_wheels

    model = car.linear_model()
    reads = {o.key: o.outputs(model.outputs, model.catalogue) for o in plan.objectives}
    plain: set[str] = set()
    weights: dict[str, str] = {}
    for o in plan.objectives:
        if not reads[o.key]:
            raise InputError(f"no output of this case matches {o.pattern!r}",
                             where=f"objective {o.key!r}")
        for name in reads[o.key]:
            if o.weighting:
                if weights.get(name, o.weighting) != o.weighting:
                    raise InputError(f"output {name!r} has two weightings",
                                     where=f"objective {o.key!r}")
                weights[name] = o.weighting
            else:
                plain.add(name)
    target: Any = car
    if controller != "passive":
        target = closed_loop(model, controller)
    method = covariance_rms if plan.spec.method == "covariance" else spectral_rms
    res = method(target, case.road, speed=case.speed, outputs=sorted(plain) or None,
                 weighting=weights or None, wheels=vehicle_wheels(car))
    return {o.key: max(float(res[f"{n}@{o.weighting}" if o.weighting else n])
                       for n in reads[o.key]) for o in plan.objectives}


def _controller(plan: StudyPlan, cache: dict[tuple[int, int], Any], case: Case,
                car: Vehicle) -> Any:
    """The case's controller: the nominal car's (designed once) or the case's own."""
    from ..controllers import parse_controller

    ctrl = plan.controllers[case.controller]
    spec = plan.controller_spec(case.design, case.controller)
    if spec == "passive":
        return "passive"
    if ctrl.design == "per-case":
        return parse_controller(spec, car)
    key = (case.design, case.controller)
    if key not in cache:
        try:
            nominal = plan.vehicle(case.design, case.controller, plan.loads.nominal)
            cache[key] = parse_controller(spec, nominal)
        except _FAILURES as exc:
            cache[key] = InputError(f"designing it for the nominal car failed: {exc}")
        while len(cache) > 256:
            cache.pop(next(iter(cache)))
    designed = cache[key]
    if isinstance(designed, Exception):
        raise designed
    return designed


def _row(plan: StudyPlan, case: Case, load: LoadCase) -> dict[str, Any]:
    spec = plan.spec
    masses = plan.loads.columns(load, plan.file_masses)
    row: dict[str, Any] = {"case": case.index, "design": case.design,
                           **plan.designs[case.design],
                           "controller": plan.controllers[case.controller].name,
                           "load": load.label,
                           "occupants": sum(1 for m in masses.values() if m > 0),
                           "load_mass": float(sum(masses.values())), **masses,
                           "road": case.road, "speed": float(case.speed)}
    if spec.method == "simulate":
        row["seed"] = case.seed
    return row


def evaluate_chunk(data: dict[str, Any], chunk: int):
    """The rows of one chunk of a study, as a pandas DataFrame (columns `table_columns`).

    Parameters
    ----------
    data : dict
        `StudySpec.to_dict` of the study.
    chunk : int
        the chunk's number (cases ``chunk * spec.chunk`` onwards).
    """
    import pandas as pd

    plan, cache = plan_of(data)
    evaluate = _simulated if plan.spec.method == "simulate" else _analysed
    rows = []
    last: tuple[tuple[int, int, int], Vehicle | Exception] | None = None
    for i in plan.chunk_range(chunk):
        case = plan.case(i)
        load = plan.loads.cases[case.load]
        row = _row(plan, case, load)
        try:
            key = (case.design, case.controller, case.load)
            if last is None or last[0] != key:
                try:
                    last = (key, plan.vehicle(case.design, case.controller, load))
                except _FAILURES as exc:
                    last = (key, exc)
            car = last[1]
            if isinstance(car, Exception):
                raise car
            controller = _controller(plan, cache, case, car)
            values = evaluate(plan, car, controller, case)
            row.update(values, error="")
        except _FAILURES as exc:
            row.update({o.key: math.nan for o in plan.objectives}, error=str(exc))
        rows.append(row)
    frame = pd.DataFrame(rows, columns=table_columns(plan))
    objectives = [o.key for o in plan.objectives]
    frame[objectives] = frame[objectives].astype(np.float64)
    return frame


def evaluate_chunk_parquet(data: dict[str, Any], chunk: int) -> bytes:
    """`evaluate_chunk` encoded as a Parquet file's bytes (`ridelab.study.store.parquet_bytes`):
    what the back ends run, so that the workers, not the client, encode the rows.

    Parameters
    ----------
    data : dict
        `StudySpec.to_dict` of the study.
    chunk : int
        the chunk's number.
    """
    from .store import parquet_bytes

    return parquet_bytes(evaluate_chunk(data, chunk))
