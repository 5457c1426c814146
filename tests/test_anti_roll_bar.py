"""The anti-roll bar's characteristic (`ridelab.elements.anti_roll_bar`), a new element kind,
against references written here.

* Steady-state roll under a constant lateral acceleration: the quasi-static moment balance of
  the roll-stiffness method (Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 8, "roll
  gradient": ``m h1 a_y + m g h1 phi = K_springs phi + sum F(t phi) t``, ``h1`` the CG above
  the roll axis), solved by root finding for a progressive bar.
* A bar with drop-link lash against solve_ivp on the car *without* a bar, the bar's force
  written here as the pair of suspension forces it is (``-F(s)`` up on the left body point,
  ``+F(s)`` on the right, through the corners' ``nl.susp`` inputs), on a bump under the left
  wheels and on a random road.
* Passivity: the work the bar does on the car is minus the energy stored in it, never > 0.
* Modes: the roll mode's natural frequency rises as
  ``sqrt((K_springs + K_bar - m g h1) / (K_springs - m g h1))``.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import ridelab
from ridelab.simulation import simulate_inputs
from ridelab.units import G
from vehicles import preset_dict, vehicle_from, write_toml

#: free play of +-8 mm in the drop links, then 28 kN/m at each wheel [m, N]
LASH = [[-0.1, -2576.0], [-0.008, 0.0], [0.0, 0.0], [0.008, 0.0], [0.1, 2576.0]]
#: a progressive bar: 15 kN/m up to 2 cm of travel difference, 45 kN/m beyond [m, N]
PROGRESSIVE = [[-0.1, -3900.0], [-0.02, -300.0], [0.0, 0.0], [0.02, 300.0], [0.1, 3900.0]]


def _raw(*, tyre: float = 200000.0) -> dict:
    """The sedan without passengers, actuators or bump stops; tyres that stay on the road."""
    raw = preset_dict("sedan")
    raw.pop("passenger")
    for axle in ("front", "rear"):
        for key in ("actuator", "travel_limit"):
            raw["suspension"][axle].pop(key)
        raw["tire"][axle].update(stiffness=tyre, lift_off=False)
    return raw


def _with_bar(raw: dict, curve: list, axle: str = "front") -> ridelab.Vehicle:
    raw["suspension"][axle].pop("anti_roll_bar", None)
    raw["suspension"][axle]["anti_roll_bar_curve"] = curve
    return vehicle_from(raw)


def _extrapolate(table, s):
    x, f = np.asarray(table, float).T
    slopes = np.diff(f) / np.diff(x)
    j = np.clip(np.searchsorted(x, s) - 1, 0, slopes.size - 1)
    return f[j] + slopes[j] * (np.asarray(s) - x[j])


def _roll_axis(raw: dict) -> float:
    g = raw["geometry"]
    lf, lr = g["cg_to_front_axle"], g["cg_to_rear_axle"]
    return (g["roll_center_height_front"] * lr + g["roll_center_height_rear"] * lf) / (lf + lr)


def test_steady_roll_matches_the_quasi_static_moment_balance():
    """A progressive front bar, the rear bar linear, 4 m/s^2 held: past the knee. Tyres of
    200 MN/m make the roll the suspension's alone (their roll stiffness is 3000 times the
    suspension's: 3e-4 of the roll)."""
    raw = _raw(tyre=2e8)
    car = _with_bar(raw, PROGRESSIVE)
    t = raw["geometry"]["track_front"]
    assert car.params.corners[0].suspension.anti_roll_bar == pytest.approx(15000.0 * t**2)
    m, h = raw["body"]["mass"], raw["body"]["cg_height"]
    h1 = h - _roll_axis(raw)
    springs = sum(raw["suspension"][a]["stiffness"] * t**2 / 2 for a in ("front", "rear"))
    rear_bar = raw["suspension"]["rear"]["anti_roll_bar"]
    ay = 4.0

    def balance(phi):
        bar = float(_extrapolate(PROGRESSIVE, t * phi)) * t
        return (springs + rear_bar - m * G * h1) * phi + bar - m * h1 * ay

    phi = brentq(balance, 0.0, 0.2)
    assert t * phi > 0.02  # beyond the knee of the bar
    time = np.arange(12001) * 5e-4  # 6 s: the roll mode (zeta 0.3) has settled to 1e-6
    model = car.simulation_model()
    res = simulate_inputs(model, time, {"load.ay": np.full(time.size, ay)}, params=car.params,
                          outputs=["body.phi", "arb.front.travel", "arb.front.force"])
    # the tyres' compliance (3e-4) and what is left of the transient
    assert res["body.phi"][-1] == pytest.approx(phi, rel=1e-3)
    s = res["arb.front.travel"][-1]
    assert s == pytest.approx(t * phi, rel=1e-3)
    assert res["arb.front.force"][-1] == pytest.approx(float(_extrapolate(PROGRESSIVE, s)),
                                                       rel=1e-9)
    # the linear analyses use the tangent: the DC roll gradient of the linear model
    lin = car.linear_model()
    u = np.zeros(len(lin.inputs))
    u[lin.input_index("load.ay")] = 1.0
    x = -np.linalg.solve(lin.A, lin.B @ u)
    tangent = m * h1 / (springs + rear_bar + 15000.0 * t**2 - m * G * h1)
    assert lin.C[lin.output_index("body.phi")] @ x == pytest.approx(tangent, rel=1e-3)


def _bump_left(time: np.ndarray, speed: float, wheelbase: float) -> dict[str, np.ndarray]:
    """A 5 cm cosine bump 0.6 m long under the left wheels only [m, m/s]."""
    out = {}
    for c, delay in (("fl", 0.2), ("rl", 0.2 + wheelbase / speed)):
        x = speed * (time - delay)
        inside = (x > 0) & (x < 0.6)
        out[f"road.{c}.z"] = np.where(inside, 0.025 * (1 - np.cos(2 * np.pi * x / 0.6)), 0.0)
        out[f"road.{c}.v"] = np.where(inside, 0.025 * 2 * np.pi / 0.6 * speed
                                      * np.sin(2 * np.pi * x / 0.6), 0.0)
    return out


def _random(time: np.ndarray, speed: float, wheelbase: float) -> dict[str, np.ndarray]:
    """A random road: 60 sines of random phase, amplitude ~ n^-1 (displacement PSD ~ n^-2,
    ISO 8608's waviness), 0.05-2 cycles/m, independent left and right [m, m/s]."""
    rng = np.random.default_rng(7)
    n = np.geomspace(0.05, 2.0, 60)
    amp = 0.004 / (n / 0.1)
    out = {}
    for side in ("l", "r"):
        phase = rng.uniform(0, 2 * np.pi, n.size)
        for axle, delay in (("f", 0.0), ("r", wheelbase / speed)):
            w = 2 * np.pi * n * speed
            arg = np.outer(time - delay, w) + phase
            out[f"road.{axle}{side}.z"] = np.sin(arg) @ amp
            out[f"road.{axle}{side}.v"] = np.cos(arg) @ (amp * w)
    return out


def _reference(raw: dict, time: np.ndarray, inputs: dict[str, np.ndarray]):
    """solve_ivp on the car without the front bar, its force applied here through the
    corners' suspension-force inputs; returns the outputs and the travel difference."""
    ref_raw = {**raw, "suspension": {k: dict(v) for k, v in raw["suspension"].items()}}
    ref_raw["suspension"]["front"].pop("anti_roll_bar_curve")
    ref_raw["suspension"]["front"].update(anti_roll_bar=0.0, travel_limit=50.0)  # never met
    model = vehicle_from(ref_raw).simulation_model()
    names = list(model.inputs)
    ifl, ifr = names.index("nl.susp.fl.force"), names.index("nl.susp.fr.force")
    U = np.zeros((time.size, len(names)))
    for name, values in inputs.items():
        U[:, names.index(name)] = values
    travel = model.C[model.output_index("susp.fl.travel")] - \
        model.C[model.output_index("susp.fr.travel")]
    dt = time[1] - time[0]

    def u_at(tt, x):
        k = min(int(tt / dt), time.size - 2)
        a = (tt - time[k]) / dt
        u = (1 - a) * U[k] + a * U[k + 1]
        f = float(_extrapolate(LASH, travel @ x))
        u[ifl], u[ifr] = -f, f  # the bar pulls the extended side's body down
        return u

    sol = solve_ivp(lambda tt, x: model.A @ x + model.B @ u_at(tt, x), (time[0], time[-1]),
                    np.zeros(len(model.states)), t_eval=time, rtol=1e-7, atol=1e-10,
                    max_step=1e-3)  # RK45 must not step over the bump
    X = sol.y.T
    Uall = np.array([u_at(tt, x) for tt, x in zip(time, X, strict=True)])
    Y = X @ model.C.T + Uall @ model.D.T
    return {n: Y[:, i] for i, n in enumerate(model.outputs)}, X @ travel


@pytest.mark.parametrize("road", [_bump_left, _random])
def test_lash_bar_matches_an_ode_reference(road):
    """1 ms steps: within 0.1 % of solve_ivp on RMS and 0.3 % on peaks (the issue asks 1 % and
    2 %; measured: 1e-4 and 1.0e-3, the right tyre's peak load as the play closes)."""
    raw = _raw()
    car = _with_bar(raw, LASH)
    assert car.params.corners[0].suspension.anti_roll_bar == 0.0  # the tangent in the lash
    speed = 15.0
    wheelbase = raw["geometry"]["cg_to_front_axle"] + raw["geometry"]["cg_to_rear_axle"]
    time = np.arange(2501) * 1e-3
    inputs = road(time, speed, wheelbase)
    names = ["body.phi", "body.z", "susp.fl.travel", "susp.fr.travel", "tire.fl.load",
             "tire.fr.load", "body.a.fl", "arb.front.travel"]
    res = simulate_inputs(car.simulation_model(), time, inputs, params=car.params,
                          outputs=[*names, "arb.front.force"])
    ref, s = _reference(raw, time, inputs)
    assert np.max(np.abs(s)) > 2 * 0.008  # the bar took up its play and pulled
    assert np.mean(np.abs(s) < 0.008) > 0.1  # and spent time in it
    for name in names[:-1]:
        assert np.sqrt(np.mean(res[name] ** 2)) == pytest.approx(
            np.sqrt(np.mean(ref[name] ** 2)), rel=1e-3), name
        assert np.max(np.abs(res[name])) == pytest.approx(np.max(np.abs(ref[name])),
                                                          rel=3e-3), name
    assert_allclose(res["arb.front.travel"], s, atol=1e-3 * np.max(np.abs(s)))
    # the bar's force output is the curve at the travel difference, to round-off
    assert_allclose(res["arb.front.force"], _extrapolate(LASH, res["arb.front.travel"]),
                    atol=1e-9 * 2576.0)


def _energy(table, s):
    """The energy stored in a bar of force F(s): the integral of F from 0 to s [J]."""
    grid = np.linspace(0.0, 1.0, 2001)
    return np.array([np.trapezoid(_extrapolate(table, grid * v), grid * v) for v in s])


def test_a_passive_bar_never_supplies_energy():
    """On a rough random road: the bar's work on the car, -int F(s) ds/dt dt, is minus the
    energy it stores (>= 0), so never positive (trapezoidal sums over 1 ms steps: 1 %)."""
    raw = _raw()
    curve = [[-0.1, -5000.0], [-0.03, -500.0], [-0.005, 0.0], [0.005, 0.0], [0.03, 500.0],
             [0.1, 5000.0]]  # lash and a progressive end
    car = _with_bar(raw, curve, axle="rear")
    wheelbase = raw["geometry"]["cg_to_front_axle"] + raw["geometry"]["cg_to_rear_axle"]
    time = np.arange(3001) * 1e-3
    inputs = {k: 2.0 * v for k, v in _random(time, 20.0, wheelbase).items()}
    res = simulate_inputs(car.simulation_model(), time, inputs, params=car.params,
                          outputs=["arb.rear.force", "arb.rear.travel", "susp.rl.rate",
                                   "susp.rr.rate"])
    rate = res["susp.rl.rate"] - res["susp.rr.rate"]
    power = -res["arb.rear.force"] * rate
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * 1e-3)])
    stored = _energy(curve, res["arb.rear.travel"])
    assert stored.max() > 1.0  # J: the bar worked hard, past its progressive knee
    assert np.max(np.abs(res["arb.rear.travel"])) > 0.03
    scale = stored.max()
    assert_allclose(work, -stored, atol=0.01 * scale)
    assert np.max(work) <= 0.01 * scale


def test_roll_mode_rises_with_the_bars_tangent():
    """A left-right symmetric car with stiff tyres: roll is one degree of freedom,
    ``omega^2 = (K_springs + K_bar - m g h1) / I_x``; the bar of a curve adds its tangent
    times t^2 (damping does not move ``|lambda|``)."""
    raw = _raw(tyre=2e8)
    t = raw["geometry"]["track_front"]
    for axle in ("front", "rear"):
        raw["suspension"][axle]["anti_roll_bar"] = 0.0
    plain = vehicle_from(raw)
    barred = _with_bar(raw, [[-0.1, -2000.0], [0.0, 0.0], [0.1, 2000.0]])  # 20 kN/m
    m, h1 = raw["body"]["mass"], raw["body"]["cg_height"] - _roll_axis(raw)
    springs = sum(raw["suspension"][a]["stiffness"] * t**2 / 2 for a in ("front", "rear"))

    def roll_hz(car):
        (mode,) = [md for md in ridelab.modes(car.linear_model()) if md.dominant == "body.phi"]
        return mode.undamped_hz

    ratio = roll_hz(barred) / roll_hz(plain)
    expected = np.sqrt((springs + 20000.0 * t**2 - m * G * h1) / (springs - m * G * h1))
    assert ratio == pytest.approx(expected, rel=1e-3)  # the tyres' compliance: 3e-4
    assert ratio > 1.2


@pytest.mark.parametrize(("change", "needle"), [
    ({"front": {"anti_roll_bar": 1000.0, "anti_roll_bar_curve": LASH}},
     "anti_roll_bar_curve replaces anti_roll_bar"),
    ({"front": {"anti_roll_bar_curve": [[-0.1, 100.0], [0.0, 0.0], [0.1, 100.0]]}},
     "must not decrease"),
    ({"front": {"anti_roll_bar_curve": [[0.01, 0.0], [0.1, 100.0]]}}, "both signs"),
    ({"front": {"anti_roll_bar_curve": [[-0.1, -90.0], [0.1, 110.0]]}}, "through [0, 0]"),
    ({"fl": {"anti_roll_bar_curve": LASH}}, "differ: an anti-roll bar belongs to the axle"),
])
def test_bad_bar_curves_are_refused_in_one_line(run_cli, tmp_path, change, needle):
    raw = _raw()
    for table, keys in change.items():
        raw["suspension"].setdefault(table, {})
        if "anti_roll_bar_curve" in keys and "anti_roll_bar" not in keys:
            raw["suspension"]["front"].pop("anti_roll_bar", None)
        raw["suspension"][table].update(keys)
    path = write_toml(tmp_path / "car.toml", raw)
    code, _, err = run_cli("modes", str(path))
    assert code == 2
    assert needle in err
    assert len(err.strip().splitlines()) == 1


def test_a_bar_needs_an_axle_of_two_wheels_and_may_come_from_a_csv_file(tmp_path):
    raw = preset_dict("mathworks-quarter")
    raw["suspension"]["anti_roll_bar_curve"] = LASH
    with pytest.raises(ridelab.InputError, match="needs an axle with two wheels"):
        vehicle_from(raw)
    csv = tmp_path / "bar.csv"
    csv.write_text("travel_difference,force\n" + "\n".join(f"{s},{f}" for s, f in LASH) + "\n")
    raw = _raw()
    raw["suspension"]["front"].pop("anti_roll_bar")
    raw["suspension"]["front"]["anti_roll_bar_curve"] = "bar.csv"
    from_file = ridelab.load_vehicle(write_toml(tmp_path / "car.toml", raw))
    inline = _with_bar(_raw(), LASH)
    assert from_file.params.corners[0].suspension == inline.params.corners[0].suspension


def test_the_catalogue_states_the_bar_and_statistical_linearisation_takes_it():
    """The mount: its input, the output it reads, the axle; a bar whose curve is its own
    tangent (a straight line) adds nothing: equivalent_rms equals covariance_rms."""
    from ridelab.analysis import covariance_rms
    from ridelab.analysis.equivalent import equivalent_rms
    from ridelab.catalogue import describe

    car = _with_bar(_raw(), LASH)
    model = car.simulation_model()
    (bar,) = model.catalogue.elements_of("anti_roll_bar_curve")
    assert (bar.input, bar.axle, dict(bar.reads)) == (
        "nl.arb.front.force", "front", {"travel": "arb.front.travel"})
    for name, kind in (("nl.arb.front.force", "input"), ("arb.front.travel", "output"),
                       ("arb.front.force", "output")):
        signal = model.catalogue.signal(name, kind)
        assert signal is not None
        assert (signal.quantity, signal.corner) == (describe(name).quantity, "front")
    straight = _with_bar(_raw(), [[-0.1, -2000.0], [0.0, 0.0], [0.1, 2000.0]])
    names = ("body.phi", "arb.front.travel")
    eq = equivalent_rms(straight, "iso8608:C", speed=20.0, outputs=names)
    cov = covariance_rms(straight, "iso8608:C", speed=20.0, outputs=names)
    for n in names:
        assert eq[n] == pytest.approx(cov[n], rel=1e-9)
    assert [(e["corner"], e["kind"]) for e in eq.details["equivalent"]] == [
        ("front", "anti_roll_bar")]
    lash = equivalent_rms(car, "iso8608:C", speed=20.0, outputs=names)
    assert lash.details["equivalent"][0]["rate"] > 0.0  # the play is taken up on the road


def test_statistical_linearisation_of_a_lash_bar_against_long_runs():
    """Class D at 20 m/s, 200 s: the equivalent rate of the play taken up on the road gives
    the roll, the bar's travel and the tyre load within 3 % of the runs (measured: 0.3 %,
    1.1 %, 0.1 %; the sedan with passengers on classes B-D: 1.2 %, 1.0 %, 0.1 %), where the
    tangent (no bar at all in the play) misses the roll by 8 % and the travel by 11 %. The
    road's realisation error is taken out by the linear car's run of the same road against
    its covariance (a control variate: 0.5 % on the roll; none for the bar's travel)."""
    from ridelab.analysis import covariance_rms
    from ridelab.analysis.equivalent import equivalent_rms

    raw = _raw()
    linear = vehicle_from(raw)
    car = _with_bar(raw, LASH)
    names = ("body.phi", "arb.front.travel", "tire.fl.load")
    road = "iso8608:D"
    eq = equivalent_rms(car, road, speed=20.0, outputs=names)
    tangent = covariance_rms(car, road, speed=20.0, outputs=names)
    cov = covariance_rms(linear, road, speed=20.0, outputs=names[::2])
    runs = {c: ridelab.simulate(c, road=f"{road},seed=1", speed=20.0, duration=200.0,
                                dt=2e-3, outputs=list(names if c is car else names[::2]))
            for c in (car, linear)}
    for name in names:
        road_error = cov[name] / runs[linear].rms(name) if name in cov.rms else 1.0
        assert eq[name] / runs[car].rms(name) == pytest.approx(road_error, rel=0.03), name
    assert tangent["arb.front.travel"] / runs[car].rms("arb.front.travel") > 1.05
