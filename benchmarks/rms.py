"""Random-road RMS without simulation: covariance speed per design, and method agreement.

The sedan preset (46 states, four 75 kg passengers) on ISO 8608 class C at 20 m/s, every output
plus the four seats Wk-weighted: the covariance analysis stacks the road filters, the Padé
wheelbase delays and the weighting filters on the vehicle (`details.states`). Timed after
start-up (the first call builds and caches the road and weighting subsystems):

- ``per_design_ms``: median of `--repeat` calls on one model;
- ``designs_s``: `--designs` damping variants (front = rear damping from 800 to 3000 N s/m),
  their models built before the timed loop (``model_build_s`` reports that separately);
- ``sweep_s``: `ridelab.sweep.sweep_rms` end to end over a front x rear damping grid of about
  `--designs` designs, three objectives (each design's file check, its model combined from
  the affine parts, one batched covariance analysis of all designs, the Pareto front);
  ``sweep_ms_per_design`` (target <= 1 ms) and its CPU time ``sweep_cpu_ms_per_design`` (the
  figure to read on a loaded machine), and in the same run the same sweep with every design's
  model rebuilt from its network and analysed on its own (``sweep_rebuilt_ms_per_design``,
  ``sweep_rebuilt_cpu_ms_per_design``: the path before the affine combination and the batch);
  ``load_average`` says how loaded the machine was;
- ``agreement``: largest relative difference between `spectral_rms` and `covariance_rms` over
  every output with a non-negligible RMS, for each track mode.

Targets: per design <= 2 ms, 1,000 designs < 3 s. The default Padé order is "auto" (17 at
20 m/s); the ``_pade8`` figures use the fixed order 8.

Run: ``python benchmarks/rms.py [--json] [--designs N] [--repeat N]``
"""

from __future__ import annotations

import os

# small matrices: one BLAS thread is fastest and immune to other jobs on a loaded machine;
# set before numpy is imported (the imports below must stay after these lines)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
import sys
import time
from typing import Any

import numpy as np

import ridelab
from ridelab.analysis.random import covariance_rms, spectral_rms
from ridelab.roads import parse_road
from ridelab.simulation import vehicle_wheels
from ridelab.sweep import sweep_rms

SPEED = 20.0  # m/s
ROAD = "iso8608:C"
SEATS = ("seat.fl.a", "seat.fr.a", "seat.rl.a", "seat.rr.a")
WEIGHTING = dict.fromkeys(SEATS, "Wk")
NEGLIGIBLE = 1e-6  # an RMS below this fraction of the largest of its unit is not compared


def _timed(fn: Any, *args: Any, **kwargs: Any) -> tuple[float, Any]:
    start = time.perf_counter()
    out = fn(*args, **kwargs)
    return time.perf_counter() - start, out


def _timed_cpu(fn: Any, *args: Any, **kwargs: Any) -> tuple[float, float, Any]:
    """Wall and CPU time of one call [s] (CPU: this process, one BLAS thread)."""
    start, cpu = time.perf_counter(), time.process_time()
    out = fn(*args, **kwargs)
    return time.perf_counter() - start, time.process_time() - cpu, out


def per_design(model: ridelab.LinearModel, road: Any, wheels: Any, repeat: int, *,
               pade_order: int | str = "auto", tag: str = "") -> dict[str, Any]:
    """Start-up and steady time of one covariance analysis [ms]."""
    kwargs = {"speed": SPEED, "weighting": WEIGHTING, "wheels": wheels,
              "pade_order": pade_order}
    startup, result = _timed(covariance_rms, model, road, **kwargs)
    times = [_timed(covariance_rms, model, road, **kwargs)[0] for _ in range(repeat)]
    out = {"startup_ms": 1e3 * startup, "per_design_ms": 1e3 * float(np.median(times)),
           "per_design_min_ms": 1e3 * float(np.min(times)), "states": result.details["states"],
           "pade_order": result.details["pade_order"]}
    return {f"{key}{tag}": value for key, value in out.items()}


def many_designs(car: ridelab.Vehicle, road: Any, wheels: Any, count: int) -> dict[str, Any]:
    """`count` damping variants: model build time and covariance time [s]."""
    dampings = np.linspace(800.0, 3000.0, count)
    build, models = _timed(lambda: [car.modified({
        "suspension.front.damping": float(c), "suspension.rear.damping": float(c)}
    ).linear_model() for c in dampings])
    kwargs = {"speed": SPEED, "weighting": WEIGHTING, "wheels": wheels}
    elapsed, results = _timed(lambda: [covariance_rms(m, road, **kwargs) for m in models])
    comfort = [r["seat.fl.a@Wk"] for r in results]
    best = int(np.argmin(comfort))
    return {"designs": count, "designs_s": elapsed, "model_build_s": build,
            "best_damping": float(dampings[best]), "best_seat_fl_a_wk": comfort[best]}


def sweep_figures(car: ridelab.Vehicle, count: int) -> dict[str, Any]:
    """`ridelab.sweep.sweep_rms` end to end on a grid of about `count` designs (front x rear
    damping), three objectives: models, covariance and the Pareto front [s]."""
    side = max(2, round(count**0.5))
    grid = {"suspension.front.damping": list(np.linspace(800.0, 3000.0, side)),
            "suspension.rear.damping": list(np.linspace(800.0, 3000.0, side))}
    import ridelab.sweep.run as sweep_run

    objectives = ["seat.fl.a@Wk", "tire.fl.load", "susp.fl.travel"]
    elapsed, cpu, res = _timed_cpu(sweep_rms, car, grid, road=ROAD, speed=SPEED,
                                   objectives=objectives)
    probe = sweep_run._AffineModels.probe
    sweep_run._AffineModels.probe = classmethod(lambda cls, car, grid: None)  # type: ignore
    try:
        rebuilt, rebuilt_cpu, slow = _timed_cpu(sweep_rms, car, grid, road=ROAD, speed=SPEED,
                                                objectives=objectives)
    finally:
        sweep_run._AffineModels.probe = probe  # type: ignore[method-assign]
    n = len(res.designs)
    worst = max(abs(a[o] / b[o] - 1.0) for a, b in zip(res.designs, slow.designs, strict=True)
                for o in objectives)
    return {"sweep_designs": n, "sweep_s": elapsed, "sweep_front": len(res.front()),
            "sweep_ms_per_design": 1e3 * elapsed / n,
            "sweep_cpu_ms_per_design": 1e3 * cpu / n,
            "sweep_rebuilt_ms_per_design": 1e3 * rebuilt / n,
            "sweep_rebuilt_cpu_ms_per_design": 1e3 * rebuilt_cpu / n,
            "sweep_max_rel_diff_vs_rebuilt": worst,
            "target_sweep_ms_per_design": 1.0}


def agreement(car: ridelab.Vehicle) -> dict[str, Any]:
    """Largest relative spectral-vs-covariance difference per track mode."""
    model = car.linear_model()
    out: dict[str, Any] = {}
    for mode in ("coherent", "identical", "independent"):
        road = parse_road(f"{ROAD},tracks={mode}")
        t_spec, spec = _timed(spectral_rms, car, road, speed=SPEED, weighting=WEIGHTING)
        cov = covariance_rms(car, road, speed=SPEED, weighting=WEIGHTING)
        unit = {k: model.units.get(k.split("@")[0], "") for k in spec.rms}
        top = {u: max(spec[k] for k in spec.rms if unit[k] == u) for u in set(unit.values())}
        compared = [k for k in spec.rms if spec[k] > NEGLIGIBLE * top[unit[k]]]
        rel = {k: abs(cov[k] / spec[k] - 1.0) for k in compared}
        worst = max(rel, key=rel.__getitem__)
        out[mode] = {"max_rel_diff": rel[worst], "worst_output": worst,
                     "compared_outputs": len(compared), "spectral_ms": 1e3 * t_spec,
                     "spectral_grid_error": max(spec.error_estimate[k] for k in compared)}
    return out


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--designs", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=300)
    args = parser.parse_args(argv)
    car = ridelab.preset("sedan")
    road = parse_road(ROAD)
    wheels = vehicle_wheels(car)
    model = car.linear_model()
    report = {"vehicle": car.name, "road": ROAD, "speed": SPEED, "repeat": args.repeat,
              "outputs": len(model.outputs) + len(WEIGHTING),
              "blas_threads": os.environ["OPENBLAS_NUM_THREADS"],
              **per_design(model, road, wheels, args.repeat),
              **per_design(model, road, wheels, args.repeat, pade_order=8, tag="_pade8"),
              **many_designs(car, road, wheels, args.designs),
              **sweep_figures(car, args.designs),
              "agreement": agreement(car),
              "load_average": os.getloadavg()[0],
              "targets": {"per_design_ms": 2.0, "designs_s_for_1000": 3.0}}
    if args.json:
        print(json.dumps(report))
    else:
        for key, value in report.items():
            print(f"{key}: {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
