"""The fast paths of the simulation engine against the general ones they replace.

Each fast path (closed-form modal discretisation, the parallel linear kernel, the linear run
that hands over to the general kernel where a nonlinear element engages, signals computed on
demand) is checked against the slower, independent route on the same problem.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import scipy.signal
from numpy.testing import assert_allclose

import ridelab
from ridelab.roads import parse_road, wheel_inputs
from ridelab.simulation import engine, signals, simulate_inputs, time_grid, vehicle_wheels
from ridelab.simulation.discrete import _phi_functions, discretize, discretize_modal
from ridelab.simulation.kernel import run
from ridelab.simulation.linear_kernel import linear_history
from ridelab.simulation.packing import Split

ROUND_OFF = 1e-11  # relative: different summation orders of the same exact recursion


def _modal_inputs(model):
    split = Split.of(model)
    w, V = np.linalg.eig(model.A)
    _, T = scipy.linalg.cdf2rdf(w, V)
    return split, w, V, T


@pytest.mark.parametrize("name", ["sedan", "mathworks-quarter", "youb-quarter-seat"])
def test_modal_discretisation_equals_the_matrix_exponential(name):
    model = ridelab.preset(name).simulation_model()
    split, w, V, T = _modal_inputs(model)
    Be, Bh = model.B[:, split.iexo], model.B[:, split.iheld]
    for dt in (1e-4, 1e-3, 1.9e-3):  # up to the step-size warning's limit on the sedan
        ref = discretize(model.A, Be, Bh, dt)
        got = discretize_modal(w.astype(complex), V.astype(complex), T, Be, Bh, dt)
        Ti = np.linalg.inv(T)
        for a, b in ((got.phi, Ti @ ref.phi @ T), (got.g1, Ti @ ref.g1), (got.g2, Ti @ ref.g2),
                     (got.gh, Ti @ ref.gh)):
            # cond(T) ~ 400 on the sedan: the transform costs ~ cond * eps of accuracy
            assert_allclose(a, b, rtol=0, atol=1e-11 * max(np.max(np.abs(b)), 1e-30))


def test_zero_order_hold_part_equals_scipy_cont2discrete():
    model = ridelab.preset("sedan").simulation_model()
    split, w, V, T = _modal_inputs(model)
    Be, Bh = model.B[:, split.iexo], model.B[:, split.iheld]
    got = discretize_modal(w.astype(complex), V.astype(complex), T, Be, Bh, 1e-3)
    ad, bd, *_ = scipy.signal.cont2discrete((model.A, Bh, np.eye(len(w)), 0), 1e-3, "zoh")
    assert_allclose(T @ got.phi @ np.linalg.inv(T), ad, atol=1e-12)
    assert_allclose(T @ got.gh, bd, atol=1e-12 * np.max(np.abs(bd)))


def test_phi_functions_agree_across_the_series_boundary():
    # phi1(z) = (e^z - 1)/z, phi2(z) = (e^z - 1 - z)/z^2: series inside |z| < 0.5, closed
    # form outside; both sides of the boundary against mpmath-free extended precision
    z = np.array([0.0, 1e-12, -1e-6 + 1e-6j, 0.4999, 0.5001, -3.0 + 40.0j, -80.0])
    p1, p2 = _phi_functions(z.astype(complex))
    zl = z.astype(np.clongdouble)
    with np.errstate(invalid="ignore", divide="ignore"):
        e1 = np.where(z == 0, 1.0, (np.exp(zl) - 1) / zl)
        e2 = np.where(z == 0, 0.5, (np.exp(zl) - 1 - zl) / zl**2)
    big = np.abs(z) > 1e-3  # long double still cancels below this: the series is the reference
    assert_allclose(p1[big], e1[big].astype(complex), rtol=1e-13)
    assert_allclose(p2[big], e2[big].astype(complex), rtol=1e-12)
    assert_allclose(p1[~big], 1 + z[~big] / 2, rtol=1e-12)
    assert_allclose(p2[~big], 0.5 + z[~big] / 6, rtol=1e-12)


def _prepared(name, *, linear, road="iso8608:C,seed=4", duration=3.0, **changes):
    car = ridelab.preset(name)
    if changes:
        car = car.modified(changes)
    model = car.linear_model() if linear else car.simulation_model()
    time = time_grid(duration, 1e-3)
    inputs = wheel_inputs(parse_road(road), vehicle_wheels(car), time, speed=20.0).signals()
    return engine.prepare(model, time, inputs, params=car.params)


def _general(p):
    Z = np.empty((p.time.size, p.width))
    assert run(**p.kernel_args(), z_out=Z) == -1
    return Z


def test_linear_kernel_equals_the_general_kernel():
    p = _prepared("sedan", linear=True)
    assert p.partner.size  # the modal path
    Z = np.empty_like(_general(p))
    assert engine._run(p, Z) == -1
    ref = _general(p)
    assert_allclose(Z, ref, rtol=0, atol=ROUND_OFF * np.max(np.abs(ref)))


def test_linear_run_hands_over_where_a_tyre_lifts_and_equals_the_general_kernel():
    p = _prepared("mathworks-quarter", linear=False, road="bump:height=0.15,length=0.6,start=1",
                  duration=2.5)
    rows, lo, hi = engine._engagement(p)
    assert rows.shape[0] == 2
    assert lo[0] < 0
    assert hi[0] == np.inf
    ref = _general(p)
    h = ref[:, p.phi.shape[0] + p.split.iexo.size:]
    assert np.count_nonzero(h) > 50  # the tyre leaves the road: the general kernel is needed
    Z = np.empty_like(ref)
    assert engine._run(p, Z) == -1
    assert_allclose(Z, ref, rtol=0, atol=ROUND_OFF * np.max(np.abs(ref)))


def test_linear_run_that_never_engages_an_element_is_the_nonlinear_answer():
    p = _prepared("sedan", linear=False)
    ref = _general(p)
    assert not np.any(ref[:, p.phi.shape[0] + p.split.iexo.size:])  # nothing engaged
    Z = np.empty_like(ref)
    assert engine._run(p, Z) == -1
    assert_allclose(Z, ref, rtol=0, atol=ROUND_OFF * np.max(np.abs(ref)))


def test_an_element_that_acts_at_once_skips_the_linear_stretch(monkeypatch):
    # a table damper with a knee at rest acts from the first step: the general kernel runs
    # the whole record, and equals what the linear kernel then the general one would give
    curve = [[-1.0, -400.0], [-0.1, -80.0], [0.0, 0.0], [0.1, 250.0], [1.0, 1600.0]]
    p = _prepared("sedan", linear=False, **{"suspension.front.damping": None,
                                             "suspension.rear.damping": None,
                                             "suspension.damper_curve": curve})
    _, lo, hi = engine._engagement(p)
    assert np.any(lo >= hi)
    called = []
    monkeypatch.setattr(engine, "linear_pass", lambda *a: called.append(a))
    Z = np.empty((p.time.size, p.width))
    assert engine._run(p, Z) == -1
    assert not called
    monkeypatch.undo()
    # the path it replaces: the linear history, then the general kernel from the step before
    # the first engagement
    rows, lo, hi = engine._engagement(p)
    args = p.kernel_args()
    ref = np.empty_like(Z)
    bad, first = linear_history(args["phi"], args["partner"], args["ga"], args["gb"], p.E,
                                p.x0, rows, lo, hi, ref)
    assert bad == -1
    assert 0 <= first <= 2
    k0 = max(first - 1, 0)
    nx = p.phi.shape[0]
    assert run(**{**args, "E": p.E[k0:], "x0": ref[k0, :nx].copy()}, z_out=ref[k0:]) == -1
    assert_allclose(Z, ref, rtol=0, atol=ROUND_OFF * np.max(np.abs(ref)))


def test_signals_on_demand_equal_the_whole_product(monkeypatch):
    car = ridelab.preset("sedan")
    model = car.linear_model()
    time = time_grid(2.0, 1e-3)
    inputs = wheel_inputs(parse_road("iso8608:C,seed=5"), vehicle_wheels(car), time,
                          speed=20.0).signals()
    lazy = simulate_inputs(model, time, inputs)
    p = engine.prepare(model, time, inputs)
    Z = np.empty((time.size, p.width))
    engine._run(p, Z)
    Y = p.W @ Z.T
    one = lazy["seat.fl.a"]  # one signal on its own
    i = model.output_index("seat.fl.a")
    assert_allclose(one, Y[i], rtol=0, atol=ROUND_OFF * np.max(np.abs(Y[i])))
    monkeypatch.setattr(signals, "_CHUNK_BYTES", 3 * 8 * time.size)  # three rows per product
    lazy.signals.compute()
    for j, name in enumerate(model.outputs):
        assert_allclose(lazy[name], Y[j], rtol=0, atol=ROUND_OFF * max(np.max(np.abs(Y[j])), 1))
    assert_allclose(lazy["road.fl.z"], inputs["road.fl.z"], rtol=0, atol=0)  # stored exactly
    force, velocity = lazy["act.fl.force"], lazy["act.fl.velocity"]
    assert_allclose(lazy["act.fl.power"], force * velocity)
    static = model.static["tire.fl.static_load"]
    assert_allclose(lazy["tire.fl.total_load"], static + lazy["tire.fl.load"])
    with pytest.raises(ridelab.InputError, match=r"seat\.fl\.q"):
        lazy.metrics(["seat.fl.q"])
    with pytest.raises(ridelab.InputError, match=r"seat\.fl\.q"):
        lazy["seat.fl.q"]


def test_signals_keep_their_order_and_accept_added_ones():
    res = ridelab.simulate(ridelab.preset("mathworks-quarter"), road="bump", duration=0.5)
    names = list(res.names)
    model = ridelab.preset("mathworks-quarter").simulation_model()
    assert names[: len(model.outputs)] == list(model.outputs)
    res.signals["extra"] = np.zeros(res.time.size)
    assert res.names[-1] == "extra"
    assert res.peak("extra") == 0.0
    frame = res.to_pandas()
    assert list(frame.columns) == ["time", *res.names]


def test_divergence_is_found_by_the_linear_kernel():
    p = _prepared("mathworks-quarter", linear=True, road="bump", duration=1.0)
    unstable = engine.dataclasses.replace(p, phi=p.phi * 1e30)  # explodes within a few steps
    Z = np.empty((p.time.size, p.width))
    with np.errstate(over="ignore", invalid="ignore"):
        bad = engine._run(unstable, Z)
    finite = np.all(np.isfinite(Z[:, : p.phi.shape[0]]), axis=1)
    assert bad > 0
    assert bad == np.flatnonzero(~finite)[0]


@pytest.mark.parametrize(("name", "controller", "energy"),
                         [("sedan", "passive", "act.fl.energy"),
                          ("youb-quarter-seat", "lqr", "act.energy")])
def test_streamed_peaks_and_rms_equal_those_of_the_stored_signals(name, controller, energy):
    car = ridelab.preset(name)
    res = ridelab.simulate(car, road="iso8608:C,seed=6", duration=3.0, controller=controller)
    streamed = res.metrics()  # nothing computed yet: the outputs are streamed
    # streamed, never stored: outputs and derived signals (an energy from a power from a
    # force and a velocity, step by step)
    for signal in ("seat.fl.a" if name == "sedan" else "seat.a", energy):
        assert signal not in res.signals._values
    res.signals.compute()
    if controller != "passive":
        assert np.max(np.abs(res[energy])) > 1.0  # the actuator works [J]
    for name in res.names:
        x = res[name]
        assert streamed["peak"][name] == pytest.approx(np.max(np.abs(x)), rel=ROUND_OFF,
                                                       abs=1e-300)
        assert streamed["rms"][name] == pytest.approx(np.sqrt(np.mean(x * x)), rel=1e-10,
                                                      abs=1e-300)
    again = res.metrics()  # now from the arrays
    for stat in ("peak", "rms"):
        assert again[stat] == pytest.approx(streamed[stat], rel=1e-10, abs=1e-300)


def test_a_result_pickles_with_its_signals_on_demand():
    import pickle

    res = ridelab.simulate(ridelab.preset("youb-quarter-seat"), road="bump", duration=1.0,
                           controller="lqr")
    back = pickle.loads(pickle.dumps(res))
    for name in ("seat.a", "act.energy", "tire.total_load"):
        assert_allclose(back[name], res[name], rtol=0, atol=0)


def test_histories_of_collected_results_are_reused_and_live_ones_never(monkeypatch):
    import gc

    from ridelab.simulation import _pool

    gc.collect()  # earlier tests' garbage (results in reference cycles) goes first
    monkeypatch.setattr(_pool, "_free", [])
    car = ridelab.preset("mathworks-quarter")
    first = ridelab.simulate(car, road="bump", duration=1.0)
    kept = first["body.a"].copy()
    buf = first.signals._history
    del first
    gc.collect()
    assert any(b is buf for b in _pool._free)  # returned when its result was collected
    _pool._free[:] = [buf]  # only it: no other collected history of this size in the way
    second = ridelab.simulate(car, road="bump", duration=1.0)
    assert second.signals._history is buf  # the freed history came back
    third = ridelab.simulate(car, road="bump", duration=1.0)
    assert third.signals._history is not second.signals._history  # a live one never does
    np.testing.assert_array_equal(second["body.a"], kept)  # and the reused one is rewritten
    np.testing.assert_array_equal(third["body.a"], kept)


def test_runs_and_metrics_from_several_threads_equal_the_serial_ones():
    # the engine's caches (modal forms, passive arrays, check layouts, histories) are shared
    # by every thread of a process
    from concurrent.futures import ThreadPoolExecutor

    cars = [ridelab.preset("sedan"), ridelab.preset("mathworks-quarter"),
            ridelab.preset("sedan").modified({"suspension.front.damping": 2500.0})]
    jobs = [(car, seed) for car in cars for seed in (1, 2)] * 2

    def job(args):
        car, seed = args
        res = ridelab.simulate(car, road=f"iso8608:D,seed={seed}", duration=1.0)
        return res.metrics(), res.metadata["wheel_lift_off"]

    serial = [job(j) for j in jobs]
    with ThreadPoolExecutor(4) as pool:
        threaded = list(pool.map(job, jobs))
    for (m, lift), (m2, lift2) in zip(serial, threaded, strict=True):
        assert lift2 == lift
        for stat in ("peak", "rms"):
            assert m2[stat] == pytest.approx(m[stat], rel=1e-13, abs=1e-300)
