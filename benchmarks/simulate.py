"""Simulation speed and accuracy against scipy and python-control, in one run.

The `sedan` preset with four passengers (46 states), 20 s at 1 kHz on an ISO 8608 class C road
at 20 m/s. Every method gets the same discrete inputs. Timed: ridelab's `simulate_inputs`
(discretisation and kernel, to a result whose every signal is computed when first asked for;
the same on one thread and with the discretisation not cached; then with the peak and RMS of
every signal (streamed from the states); with all 103 outputs materialised as arrays; and with
5 outputs selected), `scipy.signal.lsim`, `control.forced_response`,
`scipy.integrate.solve_ivp` (RK45, rtol 1e-6). Then the nonlinear run (tyre lift-off and bump
stops active) against a `solve_ivp` reference (rtol 1e-9) of the same nonlinear model, on the
preset's road and on a rough road that engages the nonlinear elements; then a batch of 1,000
quarter-car variants.

``whole``: the whole `ridelab.simulate` call (road, wheel inputs, model, discretisation,
kernel, result) against what a skilled user writes instead, timed together in the same run:
an ISO 8608 class C road synthesised with numpy (random-phase harmonics by one inverse FFT,
1000 m at 5 cm, the coherence of the tracks ignored), `np.interp` of elevation and slope to
the four wheels with the wheelbase delay, and `scipy.signal.lsim` on the model's matrices
(all outputs). ``simulate_s`` repeats one run (the road, its wheel inputs and the
discretisation cached, as in a study); ``simulate_fresh_inputs_s`` recomputes the wheel
inputs each time. Both return every output on demand; ``simulate_metrics_s`` adds the peak
and RMS of all 103 outputs. ``wheel_inputs_ms``: `ridelab.roads.wheel_inputs` for the four
wheels over 20,001 samples (target <= 1 ms) against the same `np.interp` (``interp_ms``).

``batch_threads``: a batch of `--batch-variants` sedans, 20 s each, on one and on two
threads (numba's), and the ratio (target >= 1.7).

``duration``: the sedan on class C at 20 m/s for 20, 200, 2000 and 3600 s, the peak and RMS of
five outputs only (``outputs=``, then `SimResult.metrics`), seconds per simulated second (wall
and CPU); beyond two chunks of 16,384 steps the run goes in chunks and keeps only those
outputs (``chunked``), with the budget's estimate and the peak resident memory.

``simulate_after_metrics_s``: each run followed by the metrics of all its signals (a study's
loop), the run's median (and ``_max_s``); ``metrics_after_simulate_s`` the metrics'. The
``*_cpu_s`` figures and ``ratio_cpu``, ``ratio_metrics_cpu`` are CPU times (every thread of
the process), for a busy machine where the wall clock measures the neighbours.

Run: ``python benchmarks/simulate.py [--json] [--repeat N] [--batch-variants N]
[--no-long]``
"""

from __future__ import annotations

import os

# one BLAS thread for every method alike: on this 2-core machine threaded BLAS on small
# matrices is slower and far noisier (lsim 127 ms with 2 threads, 88 ms with 1)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import statistics
import sys
import time

import control
import numba
import numpy as np
import scipy.integrate
import scipy.signal

import ridelab
from ridelab.roads import parse_road, wheel_inputs
from ridelab.simulation import (
    Variant,
    engine,
    simulate_batch,
    simulate_inputs,
    time_grid,
    vehicle_wheels,
)
from ridelab.simulation.engine import prepare
from ridelab.simulation.kernel import run
from ridelab.simulation.packing import Split


def _timed(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def _cpu(fn, repeat: int) -> float:
    """The median CPU time of a call [s] (this process, every thread): what a busy machine's
    wall clock hides."""
    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return statistics.median(times)


def _inputs(car, road: str, duration: float, dt: float):
    t = time_grid(duration, dt)
    return t, wheel_inputs(parse_road(road), vehicle_wheels(car), t, speed=20.0).signals()


def _nonlinear_reference(car, t, signals, rtol: float):
    """solve_ivp on x' = A x + Be e(t) + Bh h(x, e(t)), e linear between samples."""
    model = car.simulation_model()
    split = Split.of(model)
    E = np.column_stack([signals.get(n, np.zeros(t.size)) for n in split.exo])
    Be, Bh = model.B[:, split.iexo], model.B[:, split.iheld]
    corners = {c.name: c for c in car.params.corners}
    held = list(split.held)
    tyres, stops = [], []
    for j, name in enumerate(held):
        c = name.split(".")[2] if name.count(".") == 3 else ""
        sfx = f".{c}" if c else ""
        if name.startswith("nl.tire"):
            i = model.output_index(f"tire{sfx}.load")
            tyres.append((j, model.C[i], model.D[i, split.iexo],
                          model.static[f"tire{sfx}.static_load"]))
        elif name.startswith("nl.susp"):
            sp = corners[c].suspension
            i = model.output_index(f"susp{sfx}.travel")
            stops.append((j, model.C[i], model.D[i, split.iexo], sp.travel_limit,
                          sp.bump_stop_stiffness or 10 * sp.stiffness))
    dt = t[1] - t[0]

    def held_forces(x, e):
        h = np.zeros(len(held))
        for j, cx, de, static in tyres:
            f = cx @ x + de @ e
            h[j] = -(static + f) if static + f < 0 else 0.0
        for j, cx, de, lim, k in stops:
            s = cx @ x + de @ e
            h[j] = -k * (s - lim) if s > lim else (-k * (s + lim) if s < -lim else 0.0)
        return h

    def rhs(tt, x):
        k = min(int(tt / dt), t.size - 2)
        a = (tt - t[k]) / dt
        e = (1 - a) * E[k] + a * E[k + 1]
        return model.A @ x + Be @ e + Bh @ held_forces(x, e)

    sol = scipy.integrate.solve_ivp(rhs, (t[0], t[-1]), np.zeros(len(model.states)),
                                    t_eval=t, rtol=rtol, atol=1e-10, method="RK45")
    X = sol.y.T
    Hh = np.array([held_forces(x, e) for x, e in zip(X, E, strict=True)])
    Y = X @ model.C.T + E @ model.D[:, split.iexo].T + Hh @ model.D[:, split.iheld].T
    return {n: float(np.sqrt(np.mean(Y[:, i] ** 2))) for i, n in enumerate(model.outputs)}, \
        int(np.count_nonzero(Hh))


def _rms_error(res, ref) -> float:
    errs = [abs(res.rms(n) - v) / v for n, v in ref.items() if v > 1e-9 and n in res]
    return float(max(errs))


def speed_figures(repeat: int) -> dict:
    car = ridelab.preset("sedan")
    t, signals = _inputs(car, "iso8608:C,seed=1", 20.0, 1e-3)
    lin = car.linear_model()
    U = np.column_stack([signals.get(n, np.zeros(t.size)) for n in lin.inputs])
    simulate_inputs(lin, t, signals)  # compile / load the kernel
    t_lin, res = _timed(lambda: simulate_inputs(lin, t, signals), repeat)
    few = ["body.a", "seat.fl.a", "head.fl.a", "susp.fl.travel", "tire.fl.load"]
    t_all, _ = _timed(lambda: simulate_inputs(lin, t, signals).signals.compute(), repeat)
    t_stats, _ = _timed(lambda: simulate_inputs(lin, t, signals).metrics(), repeat)
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    t_one, _ = _timed(lambda: simulate_inputs(lin, t, signals), repeat)
    numba.set_num_threads(threads)

    def cold():
        engine._modal_form_of.cache_clear()
        return simulate_inputs(lin, t, signals)

    t_cold, _ = _timed(cold, repeat)
    t_prep, prep = _timed(lambda: prepare(lin, t, signals), repeat)
    args = prep.kernel_args()
    Z = np.empty((t.size, prep.width))
    t_kernel, _ = _timed(lambda: run(**args, z_out=Z), repeat)
    t_few, _ = _timed(lambda: simulate_inputs(lin, t, signals, outputs=few), repeat)
    t_lsim, lsim_out = _timed(lambda: scipy.signal.lsim((lin.A, lin.B, lin.C, lin.D), U, t),
                              repeat)
    sys_ = lin.to_control()
    t_ctrl, _ = _timed(lambda: control.forced_response(sys_, t, U.T), repeat)

    def rk45():
        def rhs(tt, x):
            k = min(int(tt / 1e-3), t.size - 2)
            a = (tt - t[k]) / 1e-3
            return lin.A @ x + lin.B @ ((1 - a) * U[k] + a * U[k + 1])

        return scipy.integrate.solve_ivp(rhs, (0, t[-1]), np.zeros(len(lin.states)),
                                         t_eval=t, rtol=1e-6)

    t_rk, _ = _timed(rk45, 1)
    y = lsim_out[1]
    lsim_err = max(float(np.max(np.abs(res[n] - y[:, i])) / max(np.max(np.abs(y[:, i])), 1e-30))
                   for i, n in enumerate(lin.outputs))
    nl_model = car.simulation_model()
    simulate_inputs(nl_model, t, signals, params=car.params)
    t_nl, res_nl = _timed(lambda: simulate_inputs(nl_model, t, signals, params=car.params),
                          repeat)
    rough = car.modified({"suspension.front.travel_limit": 0.03,
                          "suspension.rear.travel_limit": 0.03})
    _, rough_signals = _inputs(rough, "iso8608:E,seed=1", 20.0, 1e-3)
    rough_model = rough.simulation_model()
    t_engaged, _ = _timed(lambda: simulate_inputs(rough_model, t, rough_signals,
                                                  params=rough.params), repeat)
    return {
        "states": len(lin.states), "steps": int(t.size),
        "ridelab_nonlinear_engaged_s": t_engaged,
        "nonlinear_engaged_over_linear": t_engaged / t_lin,
        "ridelab_linear_s": t_lin, "lsim_s": t_lsim, "forced_response_s": t_ctrl,
        "solve_ivp_rk45_s": t_rk, "ridelab_nonlinear_s": t_nl,
        "ridelab_linear_one_thread_s": t_one, "ratio_vs_lsim_one_thread": t_lsim / t_one,
        "ridelab_linear_uncached_s": t_cold, "ratio_vs_lsim_uncached": t_lsim / t_cold,
        "ridelab_linear_peak_rms_of_all_s": t_stats,
        "ratio_vs_lsim_peak_rms_of_all": t_lsim / t_stats,
        "ridelab_linear_all_outputs_s": t_all, "ratio_vs_lsim_all_outputs": t_lsim / t_all,
        "ridelab_prepare_s": t_prep,
        "ridelab_linear_5_outputs_s": t_few, "ratio_vs_lsim_5_outputs": t_lsim / t_few,
        "ridelab_general_kernel_s": t_kernel, "ratio_vs_lsim_general_kernel": t_lsim / t_kernel,
        "ratio_vs_lsim": t_lsim / t_lin, "ratio_vs_forced_response": t_ctrl / t_lin,
        "ratio_vs_solve_ivp": t_rk / t_lin, "nonlinear_over_linear": t_nl / t_lin,
        "max_rel_diff_vs_lsim": lsim_err,
    }, res_nl


def accuracy_figures() -> dict:
    out = {}
    for label, road, changes in (
        ("class C (preset)", "iso8608:C,seed=1", {}),
        ("class E, 30 mm travel limit", "iso8608:E,seed=1",
         {"suspension.front.travel_limit": 0.03, "suspension.rear.travel_limit": 0.03}),
    ):
        car = ridelab.preset("sedan").modified(changes) if changes else ridelab.preset("sedan")
        t, signals = _inputs(car, road, 5.0, 1e-3)
        res = simulate_inputs(car.simulation_model(), t, signals, params=car.params)
        ref, active = _nonlinear_reference(car, t, signals, 1e-9)
        out[label] = {"max_rms_rel_error": _rms_error(res, ref),
                      "held_force_samples_active": active}
    return out


def batch_figures() -> dict:
    base = ridelab.preset("mathworks-quarter")
    cars = [base.modified({"suspension.damping": float(c)}) for c in np.linspace(500, 3000, 1000)]
    variants = [Variant(c, "iso8608:C,seed=1", 20.0) for c in cars]
    simulate_batch(variants[:2], duration=20.0)
    t0 = time.perf_counter()
    simulate_batch(variants, duration=20.0)
    return {"variants": 1000, "duration_s": 20.0, "batch_s": time.perf_counter() - t0}


def _numpy_road(length: float, dx: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """The skilled user's ISO 8608 class C track: random-phase harmonics, one inverse FFT."""
    n = round(length / dx)
    k = np.arange(1, n // 2)
    freq = k / length  # cycles/m
    psd = 256e-6 * (freq / 0.1) ** -2.0  # G_d(n) of class C, waviness 2 [m^3]
    amplitude = np.sqrt(2.0 * psd / length)
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, k.size)
    spectrum = np.zeros(n // 2 + 1, complex)
    spectrum[1:k.size + 1] = 0.5 * n * amplitude * np.exp(1j * phase)
    return np.arange(n) * dx, np.fft.irfft(spectrum, n=n)


def whole_figures(repeat: int) -> dict:
    """`ridelab.simulate` end to end against the numpy + np.interp + lsim pipeline."""
    import ridelab.roads.wheels as wheels

    car = ridelab.preset("sedan")
    lin = car.linear_model()
    run_ = {"road": "iso8608:C,seed=1", "speed": 20.0, "duration": 20.0}
    ridelab.simulate(car, **run_)

    def pipeline():
        x, z = _numpy_road(1000.0, 0.05, 1)
        slope = np.gradient(z, x)
        t = np.arange(20001) * 1e-3
        s = 20.0 * t
        U = np.zeros((t.size, len(lin.inputs)))
        for w in vehicle_wheels(car):
            front = max(c.x for c in car.params.corners)
            pos = s - (front - w.x)
            U[:, lin.inputs.index(f"road.{w.name}.z")] = np.interp(pos, x, z, left=0.0)
            U[:, lin.inputs.index(f"road.{w.name}.v")] = 20.0 * np.interp(pos, x, slope,
                                                                            left=0.0)
        return scipy.signal.lsim((lin.A, lin.B, lin.C, lin.D), U, t)

    def fresh():
        wheels._cache.clear()
        return ridelab.simulate(car, **run_)

    t_pipe, _ = _timed(pipeline, max(3, repeat // 3))
    t_sim, _ = _timed(lambda: ridelab.simulate(car, **run_), repeat)
    t_fresh, _ = _timed(fresh, repeat)
    t_metrics, _ = _timed(lambda: ridelab.simulate(car, **run_).metrics(), repeat)
    # each run followed by the metrics of all its signals, the result kept until the next
    # run (a study's loop): the run after the metrics stalled by 30-250 ms while a reference
    # cycle kept the last history out of the pool, and a parallel region's threads spun
    sims, mets = [], []
    res = ridelab.simulate(car, **run_)
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = ridelab.simulate(car, **run_)
        t1 = time.perf_counter()
        res.metrics()
        mets.append(time.perf_counter() - t1)
        sims.append(t1 - t0)
    cpu_pipe = _cpu(pipeline, max(3, repeat // 3))
    cpu_sim = _cpu(lambda: ridelab.simulate(car, **run_), repeat)
    cpu_metrics = _cpu(lambda: ridelab.simulate(car, **run_).metrics(), repeat)
    # wheel inputs alone: ridelab's, against np.interp of the numpy road to four wheels
    t = time_grid(20.0, 1e-3)
    road = parse_road("iso8608:C,seed=1")
    wheel_set = vehicle_wheels(car)
    t_wheels, _ = _timed(lambda: wheel_inputs(road, wheel_set, t, speed=20.0), 5 * repeat)
    x, z = _numpy_road(1000.0, 0.05, 1)
    slope = np.gradient(z, x)
    front = max(w.x for w in wheel_set)

    def interp():
        return [(np.interp(20.0 * t - (front - w.x), x, z, left=0.0),
                 np.interp(20.0 * t - (front - w.x), x, slope, left=0.0)) for w in wheel_set]

    t_interp, _ = _timed(interp, 5 * repeat)
    return {"pipeline_s": t_pipe, "simulate_s": t_sim, "ratio": t_pipe / t_sim,
            "simulate_fresh_inputs_s": t_fresh, "ratio_fresh_inputs": t_pipe / t_fresh,
            "simulate_metrics_s": t_metrics, "ratio_metrics": t_pipe / t_metrics,
            "simulate_after_metrics_s": statistics.median(sims),
            "simulate_after_metrics_max_s": max(sims),
            "metrics_after_simulate_s": statistics.median(mets),
            "pipeline_cpu_s": cpu_pipe, "simulate_cpu_s": cpu_sim,
            "simulate_metrics_cpu_s": cpu_metrics, "ratio_cpu": cpu_pipe / cpu_sim,
            "ratio_metrics_cpu": cpu_pipe / cpu_metrics,
            "wheel_inputs_ms": 1e3 * t_wheels, "interp_ms": 1e3 * t_interp,
            "target_ratio": 20.0, "target_wheel_inputs_ms": 1.0}


def batch_thread_figures(count: int) -> dict:
    """A batch of sedans on one and on two threads."""
    base = ridelab.preset("sedan")
    cars = [base.modified({"suspension.front.damping": float(c)})
            for c in np.linspace(800, 3000, count)]
    variants = [Variant(c, "iso8608:C,seed=1", 20.0) for c in cars]
    simulate_batch(variants[:2], duration=20.0)
    threads = numba.get_num_threads()
    out: dict = {"variants": count, "duration_s": 20.0}
    for n in sorted({1, min(2, threads)}):
        numba.set_num_threads(n)
        t0 = time.perf_counter()
        simulate_batch(variants, duration=20.0)
        out[f"batch_s_{n}_threads"] = time.perf_counter() - t0
    numba.set_num_threads(threads)
    if "batch_s_2_threads" in out:
        out["speedup"] = out["batch_s_1_threads"] / out["batch_s_2_threads"]
    out["target_speedup"] = 1.7
    return out


def duration_figures() -> dict:
    """The sedan for 20 s to 1 h, five outputs' peak and RMS: seconds per simulated second
    (wall and CPU), whether the run went in chunks (`ridelab.simulation.engine.chunked`: only
    the five outputs kept, not the 70-column history), the budget's estimate and the
    process's peak resident memory after it."""
    import resource

    from ridelab import budget

    car = ridelab.preset("sedan")
    few = ["body.a", "seat.fl.a", "head.fl.a", "susp.fl.travel", "tire.fl.load"]
    out: dict = {}
    # the kernels loaded from their cache and every path taken once (whole and in chunks)
    for warm in (1.0, 40.0):
        ridelab.simulate(car, road="iso8608:C,seed=2", speed=20.0, duration=warm,
                         outputs=few).metrics()
    for duration in (20.0, 200.0, 2000.0, 3600.0):
        steps = budget.step_count(duration, 1e-3)
        long = engine.chunked(steps)
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            ridelab.simulate(car, road="iso8608:C,seed=1", speed=20.0, duration=duration,
                             outputs=few).metrics()
        except ridelab.RidelabError as exc:  # the memory budget refuses it
            out[f"{duration:g}s"] = {"refused": str(exc)}
            continue
        elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
        out[f"{duration:g}s"] = {
            "wall_s": elapsed, "per_simulated_s": elapsed / duration,
            "cpu_per_simulated_s": cpu / duration, "chunked": long,
            "budget_estimate_mb": steps * budget.step_bytes(car, keep=len(few) if long else 0,
                                                            history=not long) / 2**20,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    return out


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--batch-variants", type=int, default=1000)
    parser.add_argument("--no-long", action="store_true", help="skip the 2000 s and 1 h runs")
    parser.add_argument("--only", choices=("whole", "batch", "duration"),
                        help="only these figures")
    args = parser.parse_args(argv)
    if args.only:
        part = {"whole": lambda: whole_figures(args.repeat),
                "batch": lambda: batch_thread_figures(args.batch_variants),
                "duration": duration_figures}[args.only]()
        print(json.dumps({args.only: part, "load_average": os.getloadavg()[0]}, indent=1))
        return 0
    figures, _ = speed_figures(args.repeat)
    figures["whole"] = whole_figures(args.repeat)
    figures["nonlinear_accuracy"] = accuracy_figures()
    figures["batch"] = batch_figures()
    figures["batch_threads"] = batch_thread_figures(args.batch_variants)
    if not args.no_long:
        figures["duration"] = duration_figures()
    figures["load_average"] = os.getloadavg()[0]
    if args.json:
        print(json.dumps(figures, indent=1))
        return 0
    for key, value in figures.items():
        print(f"{key}: {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
