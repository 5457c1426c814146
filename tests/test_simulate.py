"""Time simulation against scipy, an independent ODE reference and physics."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate
import scipy.signal
from numpy.testing import assert_allclose

import ridelab
from ridelab.hook import pack_linear
from ridelab.roads import parse_road
from ridelab.simulation import (
    KernelController,
    StepSizeWarning,
    engine,
    simulate,
    simulate_inputs,
    time_grid,
)
from ridelab.simulation.laws import LAW_LINEAR
from ridelab.units import G
from vehicles import preset_dict, vehicle_from

MB, MW, BS, KS, KT = 300.0, 60.0, 1000.0, 16000.0, 190000.0


def test_linear_passive_simulation_equals_lsim_on_the_same_inputs():
    car = ridelab.preset("sedan")
    res = simulate(car, road="iso8608:C,seed=3", speed=20.0, duration=4.0, linear=True)
    model = car.linear_model()
    U = np.zeros((res.time.size, len(model.inputs)))
    for j, name in enumerate(model.inputs):
        if name in res:
            U[:, j] = res[name]
    _, y, _ = scipy.signal.lsim((model.A, model.B, model.C, model.D), U, res.time)
    for name in ("body.a", "seat.fl.a", "head.rr.a", "susp.fl.travel", "tire.rl.load"):
        i = model.output_index(name)
        scale = np.max(np.abs(y[:, i]))
        assert_allclose(res[name], y[:, i], rtol=0, atol=1e-9 * scale)  # same FOH inputs


def _quarter_ode(road):
    """The MathWorks quarter car written from Newton's law, with the exact road z(x(t))."""

    def rhs(t, s, v):
        zb, vb, zw, vw = s
        x = v * t
        zr = road.elevation(np.array([x]))[0]
        fs = -KS * (zb - zw) - BS * (vb - vw)
        return [vb, fs / MB, vw, (-fs - KT * (zw - zr)) / MW]

    return rhs


def test_mathworks_5cm_bump_matches_an_independent_ode_solution():
    car = ridelab.preset("mathworks-quarter")
    res = simulate(car, road="bump:height=0.05,length=2.0,start=1.0", speed=10.0,
                   duration=1.5, dt=1e-3)
    road = parse_road("bump:height=0.05,length=2.0,start=1.0")
    sol = scipy.integrate.solve_ivp(_quarter_ode(road), (0, 1.5), [0, 0, 0, 0], args=(10.0,),
                                    t_eval=res.time, rtol=1e-10, atol=1e-12, max_step=1e-3)
    zb, zw = sol.y[0], sol.y[2]
    assert_allclose(res["body.z"], zb, atol=2e-3 * np.max(np.abs(zb)))  # FOH of the road
    assert_allclose(res["susp.travel"], zb - zw, atol=3e-3 * np.max(np.abs(zb - zw)))
    assert res.peak("body.z") == pytest.approx(np.max(np.abs(zb)), rel=1e-3)


def test_high_bump_throws_the_wheel_off_and_it_lands_again():
    car = ridelab.preset("mathworks-quarter")
    res = simulate(car, road="bump:height=0.15,length=0.6,start=2.0", speed=15.0,
                   duration=5.0, dt=2e-4)
    total = res["tire.total_load"]
    static_compression = (MB + MW) * G / KT  # deflections are measured from equilibrium
    airborne = res["tire.defl"] > static_compression + 1e-4
    lifted = total <= 1e-9
    assert lifted.sum() > 50  # the wheel flies for a while
    assert np.all(total >= -1e-6)  # the tyre never pulls
    assert np.all(total[airborne] < 1e-6)  # zero force while the wheel is off the road
    assert airborne.sum() > 50
    assert np.flatnonzero(airborne)[-1] < total.size - 500  # it lands again
    assert total[-1] == pytest.approx((MB + MW) * G, rel=0.05)  # and settles
    linear = simulate(car, road="bump:height=0.15,length=0.6,start=2.0", speed=15.0,
                      duration=1.2, dt=2e-4, linear=True)
    assert linear["tire.load"].min() + (MB + MW) * G < -100.0  # a linear tyre would pull


def test_bump_stops_limit_travel():
    raw = preset_dict("mathworks-quarter")
    raw["suspension"].update(travel_limit=0.02, bump_stop_stiffness=5e6)
    car = vehicle_from(raw)
    road = "pothole:depth=0.1,length=1.0,start=2.0"
    free = simulate(car, road=road, speed=8.0, duration=1.5, dt=2e-4, linear=True)
    stopped = simulate(car, road=road, speed=8.0, duration=1.5, dt=2e-4)
    assert free.peak("susp.travel") > 0.1  # 118 mm without stops
    # a 5 MN/m stop lets the travel pass its 20 mm limit by the stop's deflection only
    assert 0.02 < stopped.peak("susp.travel") < 0.03
    assert stopped.peak("susp.force") > 2 * free.peak("susp.force")  # the stop pushes back


def test_static_equilibrium_is_preserved_on_a_flat_road():
    res = simulate(ridelab.preset("sedan"), road="sine:amplitude=0.0,wavelength=5",
                   speed=10.0, duration=0.5)
    assert np.max(np.abs(res["body.a"])) == 0.0
    p = ridelab.preset("sedan").params
    weight = (p.body.mass + sum(c.wheel.mass for c in p.corners)
              + sum(q.params.body_mass for q in p.passengers)) * G
    total = sum(res[f"tire.{c}.total_load"][-1] for c in ("fl", "fr", "rl", "rr"))
    assert total == pytest.approx(weight, rel=1e-12)


def test_passive_dampers_dissipate_the_energy_of_an_initial_displacement():
    car = ridelab.preset("youb-quarter-seat")
    model = car.linear_model()
    x0 = np.zeros(len(model.states))
    x0[model.states.index("body.z")] = 0.05
    res = simulate(car, road="sine:amplitude=0.0,wavelength=5", duration=4.0, x0=x0,
                   linear=True)
    asm = model.assembly
    n = len(asm.coordinates)
    states = _states(model, res, x0)
    energy = 0.5 * np.einsum("ki,ij,kj->k", states[:, n:2 * n], asm.M, states[:, n:2 * n]) \
        + 0.5 * np.einsum("ki,ij,kj->k", states[:, :n], asm.K, states[:, :n])
    assert np.all(np.diff(energy) <= 1e-9 * energy[0])  # never gains energy
    assert energy[-1] < 0.01 * energy[0]


def _states(model, res, x0):
    """States of a free response by the exact matrix exponential (independent of the kernel)."""
    import scipy.linalg

    phi = scipy.linalg.expm(model.A * (res.time[1] - res.time[0]))
    out = np.empty((res.time.size, x0.size))
    x = x0.copy()
    for k in range(res.time.size):
        out[k] = x
        x = phi @ x
    i = model.output_index("body.z")
    assert_allclose(out @ model.C[i], res["body.z"], atol=1e-12)
    return out


def test_semi_active_damper_with_no_command_is_the_passive_car():
    raw = preset_dict("mathworks-quarter")
    raw["suspension"].update(actuator="semi-active", damping_min=200.0, damping_max=4000.0)
    semi = simulate(vehicle_from(raw), road="iso8608:D,seed=2", speed=15.0, duration=3.0)
    raw["suspension"].update(actuator="none", damping_min=None, damping_max=None)
    raw["suspension"].pop("damping_min")
    raw["suspension"].pop("damping_max")
    passive = simulate(vehicle_from(raw), road="iso8608:D,seed=2", speed=15.0, duration=3.0)
    assert_allclose(semi["body.a"], passive["body.a"], atol=1e-9)
    assert np.all(semi["act.power"] <= 1e-12)  # a damper never supplies energy


def test_linear_controller_hook_and_saturation():
    raw = preset_dict("mathworks-quarter")
    raw["suspension"].update(force_limit=300.0)
    car = vehicle_from(raw)
    # skyhook-like linear law u = -c_sky * body velocity, run every 2 ms
    gain = np.array([[-3000.0]])
    ctrl = KernelController("sky", ("body.v",), ("act.force",), 2e-3, LAW_LINEAR,
                            pack_linear(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)),
                                        gain))
    res = simulate(car, road="bump:height=0.05,length=2.0", speed=10.0, duration=2.0,
                   controller=ctrl)
    passive = simulate(car, road="bump:height=0.05,length=2.0", speed=10.0, duration=2.0)
    assert res.peak("act.force") == pytest.approx(300.0, rel=1e-12)  # saturated
    assert res.rms("body.v") < passive.rms("body.v")
    held = res["act.force"][:-1].reshape(-1, 2)  # updated every second step, then held
    assert_allclose(held[:, 0], held[:, 1], rtol=1e-12, atol=1e-12)


def test_unstable_controller_is_reported_with_the_signal_and_time(monkeypatch):
    ctrl = KernelController("bad", ("body.v",), ("act.force",), 1e-3, LAW_LINEAR,
                            pack_linear(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)),
                                        np.array([[5e5]])))
    car = ridelab.preset("mathworks-quarter")
    with pytest.raises(ridelab.ComputationError, match=r"'bad' at sample time 0.001 s.*"
                                                       r"spectral radius 2.63"):
        simulate(car, road="bump", speed=10.0, duration=3.0, controller=ctrl)
    # past the check (as a loop it cannot linearise would be), the run reports where it broke
    monkeypatch.setattr(engine, "check_sampled_loop", lambda *args: None)
    with pytest.raises(ridelab.ComputationError, match=r"non-finite at t = .* s"):
        simulate(car, road="bump", speed=10.0, duration=3.0, controller=ctrl)


def test_coarse_step_warns():
    with pytest.warns(StepSizeWarning, match="coarse"):
        simulate(ridelab.preset("sedan"), road="bump", speed=10.0, duration=1.0, dt=0.01)


@pytest.mark.parametrize(("kwargs", "needle"), [
    ({"duration": 0.0}, "duration"), ({"duration": -1.0}, "duration"),
    ({"dt": 0.0}, "dt"), ({"dt": float("nan")}, "dt"), ({"speed": -3.0}, "speed"),
    ({"road": "iso8608:Q"}, "Q"), ({"road": "bumpy"}, "bumpy"),
    ({"road": "bump:height=abc"}, "abc"),
])
def test_bad_simulation_inputs_raise_input_errors(kwargs, needle):
    args = {"road": "bump", "speed": 10.0, "duration": 1.0, "dt": 1e-3, **kwargs}
    with pytest.raises(ridelab.InputError, match=needle):
        simulate(ridelab.preset("mathworks-quarter"), **args)


def test_simulate_inputs_refuses_unknown_input_names():
    model = ridelab.preset("mathworks-quarter").linear_model()
    with pytest.raises(ridelab.InputError, match=r"road\.fl\.z"):
        simulate_inputs(model, time_grid(1.0, 1e-3), {"road.fl.z": np.zeros(1001)})


def test_result_tables_and_files(tmp_path):
    res = simulate(ridelab.preset("mathworks-quarter"), road="bump", speed=10.0, duration=1.0)
    frame = res.to_pandas()
    assert frame.columns[0] == "time"
    assert res.peak("body.a") == pytest.approx(np.abs(frame["body.a"]).max())
    files = res.write(tmp_path / "out")
    assert [f.name for f in files] == ["simulation.csv", "simulation.json"]
    back = __import__("pandas").read_csv(files[0])
    assert_allclose(back["susp.travel"], res["susp.travel"], rtol=1e-8, atol=1e-12)
    res.to_parquet(tmp_path / "r.parquet")
    assert (tmp_path / "r.parquet").stat().st_size > 1000
    assert res.metadata["road"].startswith("bump")
    assert "act.energy" in res
    assert res.units["act.power"] == "W"


def test_actuator_dead_time_and_lag_delay_the_force(monkeypatch):
    # the positive feedback makes the loop unstable (radius 1.01): this test is about the
    # first 20 steps, so it runs past the stability check
    monkeypatch.setattr(engine, "check_sampled_loop", lambda *args: None)
    raw = preset_dict("mathworks-quarter")
    raw["suspension"].update(actuator_delay=0.02, actuator_bandwidth=5.0)
    car = vehicle_from(raw)
    # u = 1e5 * body.z: the initial 10 mm displacement commands a 1 kN step
    ctrl = KernelController("gain", ("state:body.z",), ("act.force",), 1e-3, LAW_LINEAR,
                            pack_linear(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)),
                                        np.array([[1e5]])))
    model = car.simulation_model()
    x0 = np.zeros(len(model.states))
    x0[model.states.index("body.z")] = 0.01
    res = simulate(car, road="sine:amplitude=0,wavelength=5", duration=0.2, x0=x0,
                   controller=ctrl)
    force = res["act.force"]
    assert np.all(force[:20] == 0.0)  # 20 ms dead time at 1 ms steps
    alpha = 1 - np.exp(-2 * np.pi * 5.0 * 1e-3)  # first-order lag of 5 Hz
    assert force[20] == pytest.approx(alpha * 1e5 * 0.01, rel=1e-9)


def test_batch_equals_single_runs_and_orders_variants():
    from ridelab.simulation import Variant, simulate_batch

    base = ridelab.preset("mathworks-quarter")
    cars = [base.modified({"suspension.damping": c}) for c in (600.0, 1500.0, 3000.0)]
    variants = [Variant(c, f"iso8608:C,seed={i}", 15.0, label=f"c{i}")
                for i, c in enumerate(cars)]
    batch = simulate_batch(variants, duration=3.0)
    for i, (var, car) in enumerate(zip(variants, cars, strict=True)):
        one = simulate(car, road=var.road, speed=15.0, duration=3.0)
        for name in ("body.a", "tire.load", "susp.travel"):
            assert batch.column(name)[i] == pytest.approx(one.rms(name), rel=1e-10)
            assert batch.column(name, "peak")[i] == pytest.approx(one.peak(name), rel=1e-10)
    frame = batch.to_pandas()
    assert set(frame["variant"]) == {"c0", "c1", "c2"}
    with pytest.raises(ridelab.InputError, match="same model structure"):
        simulate_batch([variants[0], Variant(ridelab.preset("sedan"), "bump")], duration=1.0)


def test_batch_variants_share_their_road_inputs_and_table_dampers_run_as_alone(monkeypatch):
    import ridelab.simulation.batch as batch_module
    from ridelab.simulation import Variant, simulate_batch

    curve = [[-1.0, -400.0], [-0.1, -80.0], [0.0, 0.0], [0.1, 250.0], [1.0, 1600.0]]
    base = ridelab.preset("mathworks-quarter").modified({"suspension.damping": None,
                                                         "suspension.damper_curve": curve})
    cars = [base.modified({"suspension.stiffness": k}) for k in (12e3, 16e3, 20e3)]
    variants = [Variant(c, "iso8608:C,seed=5", 15.0) for c in cars]
    seen = []
    stack = batch_module._stack
    monkeypatch.setattr(batch_module, "_stack", lambda group, road, E: seen.append(group)
                        or stack(group, road, E))
    batch = simulate_batch(variants, duration=2.0)
    group = seen[0]
    assert all(p.E is group[0].E for p in group)  # one input matrix for the one road
    for i, car in enumerate(cars):
        one = simulate(car, road="iso8608:C,seed=5", speed=15.0, duration=2.0)
        for name in ("body.a", "tire.load", "susp.travel"):
            # the same recursion (the general kernel from the first step); sums in other order
            assert batch.column(name)[i] == pytest.approx(one.rms(name), rel=1e-10)
            assert batch.column(name, "peak")[i] == pytest.approx(one.peak(name), rel=1e-10)


def test_step_too_coarse_for_stiff_bump_stops_is_refused():
    raw = preset_dict("mathworks-quarter")
    raw["suspension"].update(travel_limit=0.02, bump_stop_stiffness=5e8)
    with pytest.raises(ridelab.InputError, match=r"too coarse for the nonlinear elements' "
                                                 r"characteristics \(bump stops, spring, "):
        simulate(vehicle_from(raw), road="bump", speed=10.0, duration=1.0, dt=1e-3)


def test_result_plot_has_one_axis_per_unit(tmp_path):
    res = simulate(ridelab.preset("mathworks-quarter"), road="bump", speed=10.0, duration=1.0)
    path = res.plot(["body.a", "wheel.a", "susp.travel"], tmp_path / "t.png")
    assert path.stat().st_size > 10000
    fig = res.plot(["body.a", "susp.travel", "tire.load"])
    assert len(fig.axes) == 3
    __import__("matplotlib.pyplot").pyplot.close(fig)
    with pytest.raises(ridelab.InputError, match=r"body\.acc"):
        res.plot(["body.acc"])


def test_nonlinear_run_matches_an_ode_reference_with_stops_and_lift_off():
    """The trapezoidal element forces converge at second order: 1 ms is within 0.3 % of a
    solve_ivp (rtol 1e-9) reference of the same nonlinear model on RMS values."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    try:
        import simulate as bench
    finally:
        sys.path.pop(0)
    car = ridelab.preset("mathworks-quarter").modified({"suspension.travel_limit": 0.02})
    t, sig = bench._inputs(car, "iso8608:E,seed=1", 3.0, 1e-3)
    res = simulate_inputs(car.simulation_model(), t, sig, params=car.params)
    ref, active = bench._nonlinear_reference(car, t, sig, 1e-9)
    assert active > 100  # the stops and the lift-off were engaged
    for name, value in ref.items():
        if value > 1e-9:
            assert res.rms(name) == pytest.approx(value, rel=3e-3), name


def test_selected_outputs_equal_the_full_run():
    car = ridelab.preset("sedan")
    full = simulate(car, road="iso8608:C,seed=2", duration=2.0)
    few = simulate(car, road="iso8608:C,seed=2", duration=2.0,
                   outputs=["seat.fl.a", "tire.rr.load", "act.fl.force"])
    assert few.names == ("seat.fl.a", "tire.rr.load", "act.fl.force")  # those, in order
    # the same history, a product summed in another order: round-off of the signal's scale
    scale = np.max(np.abs(full["seat.fl.a"]))
    assert_allclose(few["seat.fl.a"], full["seat.fl.a"], rtol=0, atol=1e-12 * scale)
    with pytest.raises(ridelab.InputError, match=r"seat\.fl\.q"):
        simulate(car, road="bump", duration=0.5, outputs=["seat.fl.q"])


def test_batch_hands_over_where_a_wheel_lifts_and_runs_controllers_like_single_runs():
    from ridelab.controllers import parse_controller
    from ridelab.simulation import Variant, simulate_batch

    base = ridelab.preset("mathworks-quarter")
    lqr = parse_controller("lqr", base)
    high = "bump:height=0.15,length=0.6,start=1.0"  # throws the wheel off (engagement)
    for controller in ("passive", lqr):
        variants = [Variant(base, high, 15.0, controller=controller),
                    Variant(base, "iso8608:C,seed=3", 15.0, controller=controller)]
        batch = simulate_batch(variants, duration=2.0, dt=2e-4)
        for i, var in enumerate(variants):
            one = simulate(base, road=var.road, speed=15.0, duration=2.0, dt=2e-4,
                           controller=controller)
            for name in ("body.a", "tire.load", "susp.travel", "act.force"):
                # one and the same recursion; the sums differ in order only
                assert batch.column(name)[i] == pytest.approx(one.rms(name), rel=1e-9,
                                                              abs=1e-12)
                assert batch.column(name, "peak")[i] == pytest.approx(one.peak(name),
                                                                      rel=1e-9, abs=1e-12)
        assert batch.column("tire.load", "peak")[0] > 0.99 * (MB + MW) * G  # it did lift


@pytest.mark.parametrize(("kwargs", "message"), [
    # a string is a sequence of characters: it used to be read as outputs 'b', 'o', ...
    ({"outputs": "body.a"}, r"outputs='body.a' must be a sequence of signal names"),
    ({"road": 5}, r"5 is of type int, not a spec"),
    ({"maneuver": "brake:ax=3kg"}, r"is not an acceleration unit"),
])
def test_python_api_misuse_names_the_argument(kwargs, message):
    car = ridelab.preset("mathworks-quarter")
    args = {"road": "flat", "speed": 20.0, "duration": 1.0, **kwargs}
    if "maneuver" in kwargs:
        car = ridelab.preset("sedan")
    with pytest.raises(ridelab.InputError, match=message):
        ridelab.simulate(car, **args)
