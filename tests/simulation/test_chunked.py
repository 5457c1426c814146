"""Long runs in chunks (`ridelab.simulation.engine.chunked`) against the same run held whole.

A run that asks for some outputs and is longer than two chunks keeps only those outputs: the
state carries from one chunk to the next, the checks (lift-off shares, plausibility,
non-finite states) fold chunk by chunk. Here the chunks are shortened so that a few seconds
of simulated time span many of them; the reference is the same call with chunking off.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

import ridelab
from ridelab import budget
from ridelab.linear import LinearModel
from ridelab.simulation import engine, simulate_inputs, time_grid

#: relative to each signal's largest value: the chunked run is the same recursion, restarted
#: from its own state (the linear kernel may resume where the whole run stayed on the general
#: one: the same sums in another order)
ROUND_OFF = 1e-12

OUTPUTS = ["body.a", "seat.fl.a", "susp.fl.travel", "susp.rr.travel", "tire.fl.total_load",
           "tire.rl.load", "road.fl.z"]


def _rough_sedan():
    return ridelab.preset("sedan").modified({"suspension.front.travel_limit": 0.03,
                                             "suspension.rear.travel_limit": 0.03})


def _both(monkeypatch, car, **run):
    """The run in chunks of 500 steps, then held whole."""
    monkeypatch.setattr(engine, "CHUNK_STEPS", 500)
    parts = ridelab.simulate(car, **run)
    monkeypatch.setattr(engine, "CHUNK_STEPS", 10**9)
    whole = ridelab.simulate(car, **run)
    return parts, whole


def test_chunked_run_equals_the_whole_one_with_lift_off_and_stops_engaged(monkeypatch):
    car = _rough_sedan()
    parts, whole = _both(monkeypatch, car, road="iso8608:E,seed=3", speed=20.0, duration=4.0,
                         outputs=OUTPUTS)
    # what the comparison needs: many chunks, stops and lift-off engaged
    assert whole.time.size > 6 * 500
    limit = car.params.corners[0].suspension.travel_limit
    assert np.max(np.abs(whole["susp.fl.travel"])) > limit  # into the bump stop
    lifted = whole.metadata["wheel_lift_off"]
    assert max(lifted.values(), default=0.0) > 0.01  # wheels left the road
    assert parts.metadata["wheel_lift_off"] == pytest.approx(lifted, rel=0, abs=1e-12)
    assert parts.names == whole.names == tuple(OUTPUTS)
    for name in OUTPUTS:
        ref = whole[name]
        assert_allclose(parts[name], ref, rtol=0, atol=ROUND_OFF * np.max(np.abs(ref)))
    p, w = parts.metrics(), whole.metrics()
    for stat in ("peak", "rms"):
        for name in OUTPUTS:
            assert p[stat][name] == pytest.approx(w[stat][name], rel=ROUND_OFF)


def test_chunked_run_keeps_only_what_was_asked_for(monkeypatch):
    monkeypatch.setattr(engine, "CHUNK_STEPS", 500)
    res = ridelab.simulate(ridelab.preset("sedan"), road="iso8608:C,seed=1", duration=2.0,
                           outputs=["tire.fl.total_load"])
    assert res.names == ("tire.fl.total_load",)
    with pytest.raises(ridelab.InputError, match=r"'seat.fl.a' was not kept: a run of more "
                                                 r"than 1,000 steps .*\(outputs=\)"):
        res["seat.fl.a"]
    with pytest.raises(ridelab.InputError, match=r"unknown signal 'seat\.fl\.q'"):
        res["seat.fl.q"]


def test_a_long_run_with_few_outputs_fits_where_its_whole_history_would_not(monkeypatch):
    # a limit between the two estimates of 200 s of the sedan: the run that keeps every
    # signal (its whole history) is refused before any work, the one with two outputs runs
    car = ridelab.preset("sedan")
    steps = budget.step_count(200.0, 1e-3)
    whole = steps * budget.step_bytes(car) + budget.FIXED
    kept = steps * budget.step_bytes(car, keep=2, history=False) + budget.FIXED
    assert kept < 0.8 * whole
    monkeypatch.setenv(budget.ENV, f"{(kept + whole) / 2:.0f}")
    run = {"road": "iso8608:C,seed=2", "speed": 20.0, "duration": 200.0}
    with pytest.raises(ridelab.InputError, match="memory"):
        ridelab.simulate(car, **run)
    res = ridelab.simulate(car, **run, outputs=["body.a", "tire.fl.total_load"])
    assert res["body.a"].size == steps
    assert res.metrics()["rms"]["body.a"] > 0.1


def _unstable(rate: float) -> LinearModel:
    """z'' = rate^2 z + road: a real eigenvalue +rate, the state grows like cosh(rate t)."""
    return LinearModel(np.array([[0.0, 1.0], [rate**2, 0.0]]), np.array([[0.0], [1.0]]),
                       np.array([[1.0, 0.0]]), np.zeros((1, 1)), ("body.z", "body.v"),
                       ("road.z",), ("body.z",), {"body.z": "m", "road.z": "m"})


def _failure(time, x0, outputs):
    with pytest.raises(ridelab.ComputationError, match="non-finite") as info:
        simulate_inputs(_unstable(400.0), time, {"road.z": np.zeros(time.size)}, x0=x0,
                        outputs=outputs)
    return str(info.value)


def test_a_run_that_diverges_in_a_later_chunk_is_reported_at_its_time(monkeypatch):
    time = time_grid(3.0, 1e-3)
    x0 = np.array([1.0, 0.0])
    monkeypatch.setattr(engine, "CHUNK_STEPS", 500)
    parts = _failure(time, x0, ["body.z"])
    monkeypatch.setattr(engine, "CHUNK_STEPS", 10**9)
    whole = _failure(time, x0, ["body.z"])
    assert parts == whole
    # x = cosh(400 t) leaves the doubles (1.8e308) at t = ln(2 * 1.8e308) / 400 = 1.7762 s,
    # in the fourth chunk of 500 steps; the kernel's modal coordinates (eigenvectors of unit
    # length, (1, 400) / 400.0012) are up to 400 times x: at most ln(400) / 400 = 15 ms earlier
    t = float(parts.split("t = ")[1].split(" s")[0])
    assert 1.7762 - 0.0150 <= t <= 1.7762 + 0.001


def test_the_command_line_summarises_a_chunked_run_from_what_it_kept(monkeypatch, run_json,
                                                                      tmp_path):
    # the summary reads only the listed outputs: an actuator force without its velocity gets
    # its RMS and peak, no power; the seat gets its comfort
    monkeypatch.setattr(engine, "CHUNK_STEPS", 500)
    data = run_json("simulate", "sedan", "--road", "iso8608:C,seed=1", "--duration", "2",
                    "--outputs", "act.fl.force,seat.fl.a", "--out", str(tmp_path))
    names = {m["metric"] for m in data["summary"]}
    assert {"aw.seat.fl.a@Wk", "rms.act.fl.force", "peak.act.fl.force"} <= names
    assert "energy.act.fl" not in names
    assert data["metadata"]["kept"].startswith("a run of more than 1,000 steps")
    assert set(data["peak"]) == {"act.fl.force", "seat.fl.a"}
    assert pd.read_csv(tmp_path / "simulation.csv").shape == (2001, 3)


def test_a_chunked_run_makes_its_input_matrix_chunk_by_chunk(monkeypatch):
    # an hour's input matrix would be 350 MB of the sedan: the chunked run holds one chunk's
    seen = []
    prepare = engine.prepare

    def spy(*args, **kwargs):
        p = prepare(*args, **kwargs)
        seen.append(p.E.shape[0])
        return p

    monkeypatch.setattr(engine, "prepare", spy)
    monkeypatch.setattr(engine, "CHUNK_STEPS", 500)
    res = ridelab.simulate(ridelab.preset("sedan"), road="iso8608:C,seed=1", duration=2.0,
                           outputs=["body.a"])
    assert seen == [501]
    monkeypatch.setattr(engine, "CHUNK_STEPS", 10**9)
    whole = ridelab.simulate(ridelab.preset("sedan"), road="iso8608:C,seed=1", duration=2.0,
                             outputs=["body.a"])
    assert seen[-1] == 2001
    assert_allclose(res["body.a"], whole["body.a"], rtol=0,
                    atol=ROUND_OFF * np.max(np.abs(whole["body.a"])))


def test_runs_allocate_without_huge_page_advice_and_restore_it():
    from ridelab.simulation import _pool

    switch = _pool._switch
    if switch is None:
        pytest.skip("this numpy has no switch for its huge-page advice")

    def advice() -> bool:
        now = bool(switch(True))
        switch(now)
        return now

    before = switch(True)
    try:
        with _pool.small_pages():
            assert advice() is False
            with _pool.small_pages():
                assert advice() is False
            assert advice() is False  # the outer one still holds
        assert advice() is True
        with pytest.raises(ridelab.InputError):
            ridelab.simulate(ridelab.preset("mathworks-quarter"), duration=-1.0)
        assert advice() is True  # restored after a refused run
    finally:
        switch(before)
