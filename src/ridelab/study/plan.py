"""The cases of a study: designs x controllers x conditions, numbered, chunked and checked.

Factorial: every design (the grid of ``[parameters]``, last key fastest), every controller,
every load case, road, speed and seed, the seed varying fastest. Monte-Carlo: every design and
controller meets the same ``samples`` conditions, each a load case, road, speed and seed drawn
uniformly from their lists (a seed from 0 to 2^31 - 1 when ``seeds`` is not given) by NumPy's
PCG64 generator seeded with ``sample_seed``, so every process draws the same ones.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..errors import ComputationError, InputError
from ..params import parse_vehicle
from ..sweep.grid import design_grid
from ..vehicle import Vehicle
from .loads import LoadCase, LoadPlan, load_plan
from .objectives import Objective, parse_objective
from .spec import ControllerCase, StudySpec

__all__ = ["MAX_CASES", "Case", "StudyPlan", "checked_plan"]

MAX_CASES = 50_000_000


@dataclass(frozen=True)
class Case:
    """One case: indices into the plan's designs, controllers and load cases, and the
    conditions.

    Attributes
    ----------
    index : int
        the case number, 0 to ``n_cases - 1`` (the case table's ``case``).
    design : int
        index into `StudyPlan.designs`.
    controller : int
        index into the spec's controllers.
    load : int
        index into the load plan's cases.
    road : str
        the road spec.
    speed : float
        constant vehicle speed [m/s].
    seed : int
        the random road's seed (simulate; 0 otherwise).
    """

    index: int
    design: int
    controller: int
    load: int
    road: str
    speed: float
    seed: int


_CONTROLLER = "controller."


class StudyPlan:
    """A study's cases, worked out from its spec (the same in every process).

    Parameters
    ----------
    spec : StudySpec
    """

    def __init__(self, spec: StudySpec) -> None:
        self.spec = spec
        self.base = Vehicle(parse_vehicle(spec.vehicle, where=spec.vehicle_source))
        self.designs: list[dict[str, Any]] = (design_grid(spec.parameters) if spec.parameters
                                              else [{}])
        self.loads: LoadPlan = load_plan(spec.load, spec.vehicle.get("passenger", []))
        self.objectives: tuple[Objective, ...] = tuple(
            parse_objective(o, spec.method) for o in spec.objectives)
        keys = [o.key for o in self.objectives]
        for key in keys:
            if keys.count(key) > 1:
                raise InputError(f"objective {key!r} given twice", where="objectives")
        self.controllers: tuple[ControllerCase, ...] = spec.controllers
        seeds = spec.seeds if spec.seeds else (0,)
        self._conditions = (len(self.loads.cases), len(spec.roads), len(spec.speeds),
                            len(seeds))
        per = (spec.samples if spec.sampling == "monte-carlo"
               else math.prod(self._conditions))
        self.per_design = per
        self.n_cases = len(self.designs) * len(self.controllers) * per
        if self.n_cases > MAX_CASES:
            raise InputError(f"the study has {self.n_cases:,} cases, more than {MAX_CASES:,}",
                             where="study")

    # -- numbering ---------------------------------------------------------------------------
    @cached_property
    def _samples(self) -> np.ndarray:
        """Monte-Carlo conditions, shape (samples, 4): load, road, speed indices and seed."""
        spec = self.spec
        rng = np.random.Generator(np.random.PCG64(spec.sample_seed))
        n = spec.samples
        cols = [rng.integers(0, k, size=n) for k in self._conditions[:3]]
        seeds = (np.asarray(spec.seeds)[rng.integers(0, len(spec.seeds), size=n)]
                 if spec.seeds else rng.integers(0, 2**31, size=n))
        return np.column_stack([*cols, seeds]).astype(np.int64)

    def case(self, index: int) -> Case:
        """The case of a number from 0 to ``n_cases - 1``.

        Parameters
        ----------
        index : int
            the case number.
        """
        spec = self.spec
        rest, within = divmod(index, self.per_design)
        design, controller = divmod(rest, len(self.controllers))
        if spec.sampling == "monte-carlo":
            load, road, speed, seed = (int(v) for v in self._samples[within])
        else:
            _n_load, n_road, n_speed, n_seed = self._conditions
            rest, s = divmod(within, n_seed)
            rest, v = divmod(rest, n_speed)
            load, r = divmod(rest, n_road)
            road, speed = r, v
            seed = spec.seeds[s] if spec.seeds else 0
        return Case(index, design, controller, load, spec.roads[road], spec.speeds[speed],
                    int(seed))

    @property
    def n_chunks(self) -> int:
        """Tasks of ``spec.chunk`` cases (the last may be shorter)."""
        return -(-self.n_cases // self.spec.chunk)

    def chunk_range(self, chunk: int) -> range:
        """Case numbers of one chunk.

        Parameters
        ----------
        chunk : int
            the chunk number, 0 to ``n_chunks - 1``.
        """
        start = chunk * self.spec.chunk
        return range(start, min(start + self.spec.chunk, self.n_cases))

    # -- vehicles ----------------------------------------------------------------------------
    def changes(self, design: int, controller: int, load: LoadCase) -> dict[str, Any]:
        """The vehicle file changes of a design, a controller's keys and a load case.

        Parameters
        ----------
        design : int
            index into `designs`.
        controller : int
            index into the spec's controllers (their ``set`` keys).
        load : LoadCase
            the passengers' masses.
        """
        values = self.designs[design]
        out = {k: v for name, v in values.items() if not name.startswith(_CONTROLLER)
               for k in name.split("+")}
        out.update(self.controllers[controller].set)
        passengers = self.loads.passengers(load)
        if passengers is not None:
            out["passenger"] = passengers if passengers else None
        return out

    def vehicle(self, design: int, controller: int, load: LoadCase) -> Vehicle:
        """The car of a design, controller and load case.

        Parameters
        ----------
        design : int
            index into `designs`.
        controller : int
            index into the spec's controllers.
        load : LoadCase
            the passengers' masses.
        """
        changes = self.changes(design, controller, load)
        return self.base.modified(changes) if changes else self.base

    def controller_spec(self, design: int, controller: int) -> str:
        """A controller's spec with ``{name}`` filled from the design's
        ``controller.<name>`` values.

        Parameters
        ----------
        design : int
            index into `designs`.
        controller : int
            index into the spec's controllers.
        """
        template = self.controllers[controller].spec
        fill = {k[len(_CONTROLLER):]: v for k, v in self.designs[design].items()
                if k.startswith(_CONTROLLER)}
        return template.format_map(fill) if fill else template

    @cached_property
    def file_masses(self) -> dict[str, float]:
        """Body mass of each of the vehicle file's passengers [kg]."""
        return {str(p["seat"]): float(p.get("body_mass", 75.0))
                for p in self.spec.vehicle.get("passenger", [])}

    # -- checks before any work --------------------------------------------------------------
    def check(self) -> None:
        """Refuse, before any work, what would fail every case: parameters that change
        nothing, controller templates without parameters, controllers a method cannot take,
        objectives no case has, roads a method cannot take.

        Raises
        ------
        InputError
        """
        from ..controllers import parse_controller
        from ..roads import Iso8608Road, parse_road
        from ..sweep.run import _check_parameters, _check_template

        spec = self.spec
        first_load = self.loads.cases[0]
        for c in range(len(self.controllers)):
            _check_template(self.controllers[c].spec, spec.parameters)
        _check_parameters(self.base, spec.parameters, self.designs[0])
        for ci, ctrl in enumerate(self.controllers):
            try:
                car = self.vehicle(0, ci, self.loads.nominal)
            except InputError as exc:
                raise InputError(str(exc), where=f"controller {ctrl.name!r} set") from None
            try:
                designed = parse_controller(self.controller_spec(0, ci), car)
            except ComputationError:
                continue  # this design fails on its own, with its reason
            if spec.method != "simulate" and ctrl.spec != "passive" and not hasattr(
                    designed, "A"):
                raise InputError(f"controller {ctrl.spec!r} is nonlinear: {spec.method} "
                                 "analysis needs a linear controller; use method simulate",
                                 where=f"controller {ctrl.name!r}")
        for road in spec.roads:
            profile = parse_road(road)
            if spec.method != "simulate":
                if not isinstance(profile, Iso8608Road):
                    raise InputError(f"road {road!r} must be an ISO 8608 random road for "
                                     f"{spec.method} analysis", where="roads")
                if spec.method == "covariance" and profile.waviness != 2.0:
                    raise InputError(f"road {road!r} has waviness {profile.waviness:g}: "
                                     "covariance analysis takes waviness 2 only; use method "
                                     "spectral", where="roads")
        if spec.method == "simulate" and spec.seeds and len(spec.seeds) > 1:
            random = [r for r in spec.roads if isinstance(parse_road(r), Iso8608Road)]
            if not random:
                raise InputError("seeds change nothing: no road is an ISO 8608 random road",
                                 where="seeds")
            for r in random:
                if "seed=" in r:
                    raise InputError(f"road {r!r} fixes its seed while seeds are given",
                                     where="roads")
        self._check_objectives(self.vehicle(0, 0, first_load))

    def _check_objectives(self, car: Vehicle) -> None:
        for obj in self.objectives:  # a passenger's output needs its seat taken in every case
            parts = obj.pattern.split(".")
            if "*" in obj.pattern or len(parts) < 3 or parts[1] not in self.loads.tables:
                continue
            seat = parts[1]
            for load in self.loads.cases:
                occupied = (dict(self.file_masses) if load.masses is None
                            else dict(load.masses))
                if seat not in occupied:
                    raise InputError(f"seat {seat} is empty in load case {load.label}: use "
                                     f"{'.'.join([parts[0], '*', *parts[2:]])} (the worst "
                                     "occupied seat)", where=f"objective {obj.key!r}")
        model = car.simulation_model() if self.spec.method == "simulate" else car.linear_model()
        names = model.outputs
        for obj in self.objectives:
            if not obj.outputs(names, model.catalogue):
                what = "no wheel has tyre load" if obj.statistic == "lift_off" else (
                    f"no output matches {obj.pattern!r}")
                raise InputError(f"{what} in {car.name} (outputs: "
                                 f"{', '.join(names[:12])}, ...)", where=f"objective {obj.key!r}")

    def units(self) -> dict[str, str]:
        """Each objective's unit."""
        model = self.base.linear_model()
        names = self.base.simulation_model().outputs if self.spec.method == "simulate" \
            else model.outputs
        return {o.key: o.unit(dict(model.units), names) for o in self.objectives}

    def describe(self) -> Mapping[str, Any]:
        """Counts for messages and metadata."""
        return {"cases": self.n_cases, "designs": len(self.designs),
                "controllers": [c.name for c in self.controllers],
                "load_cases": len(self.loads.cases), "chunks": self.n_chunks}


def checked_plan(spec: StudySpec) -> StudyPlan:
    """`StudyPlan` of a spec, checked (`StudyPlan.check`).

    Parameters
    ----------
    spec : StudySpec
        from `study_spec`.

    Raises
    ------
    InputError
        a case the study cannot evaluate (an objective no case has, a parameter that changes
        nothing, a nonlinear controller with an analysis method...).
    """
    plan = StudyPlan(spec)
    plan.check()
    return plan
