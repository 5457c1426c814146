"""Nonlinear characteristics as data: table and parametric dampers, progressive bump stops.

Each is checked against an independent reference: the quarter car's equations written here,
with the curves evaluated by ``np.interp``, integrated by scipy's ``solve_ivp`` (RK45 with a
``max_step``: without one it steps over a short bump and reports no error at all).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import ridelab
from ridelab.elements import curves
from ridelab.errors import InputError
from ridelab.units import G
from vehicles import preset_dict, write_toml

ASYMMETRIC = [[-1.0, -400.0], [-0.1, -80.0], [0.0, 0.0], [0.1, 250.0], [1.0, 1600.0]]
STOP = [[0.0, 0.0], [0.005, 800.0], [0.01, 3000.0], [0.02, 12000.0]]


def _car(**suspension):
    base = ridelab.preset("mathworks-quarter")
    return base.modified({f"suspension.{k}": v for k, v in suspension.items()})


def _extrapolate(x, f, s):
    """``np.interp`` extended along the end segments (as the kernel does)."""
    x, f = np.asarray(x), np.asarray(f)
    lo = f[0] + (f[1] - f[0]) / (x[1] - x[0]) * (s - x[0])
    hi = f[-1] + (f[-1] - f[-2]) / (x[-1] - x[-2]) * (s - x[-1])
    return np.where(s < x[0], lo, np.where(s > x[-1], hi, np.interp(s, x, f)))


def _reference(car, res, *, damper=None, stop=None):
    """The quarter car by solve_ivp: body, wheel, spring, ``damper(v)`` (or the linear rate),
    bump stops beyond the travel limit (``stop(d)`` of the deflection past it, or linear),
    a tyre that lifts off. The road is the run's own samples, linear between them."""
    p = car.params.corners[0]
    mb, mw = car.params.body.mass, p.wheel.mass
    ks, c = p.suspension.stiffness, p.suspension.damping
    kt, ct = p.tire.stiffness, p.tire.damping
    limit = p.suspension.travel_limit
    kbs = p.suspension.bump_stop_stiffness or 10.0 * ks
    static = (mb + mw) * G
    t, zr, vr = res.time, res["road.z"], res["road.v"]

    def stops(s):
        d = abs(s) - limit
        if d <= 0.0:
            return 0.0
        return np.sign(s) * (float(_extrapolate(*zip(*stop), d)) if stop else kbs * d)

    def rhs(time, y):
        zb, zw, vb, vw = y
        road, rate = np.interp(time, t, zr), np.interp(time, t, vr)
        travel, v = zb - zw, vb - vw
        fd = float(_extrapolate(*zip(*damper), v)) if damper else c * v
        fs = ks * travel + fd + stops(travel)
        tyre = max(-static, kt * (road - zw) + ct * (rate - vw))
        return [vb, vw, -fs / mb, (fs + tyre) / mw]

    # rtol 1e-6: the figures below move by < 1e-5 from rtol 1e-9 (4x slower)
    sol = solve_ivp(rhs, (t[0], t[-1]), [0.0] * 4, t_eval=t, max_step=1e-3, rtol=1e-6,
                    atol=1e-9)
    zb, zw, vb, _ = sol.y
    acc = np.gradient(vb, t)
    return {"body.z": zb, "susp.travel": zb - zw, "body.a": acc}


def _close(res, ref, *, rms=0.005, peak=0.01):
    # half the targets (1 % on RMS, 2 % on peaks); measured at most 0.17 % and 0.23 %
    # (the stop's body acceleration), 0.05 % for the dampers
    for name in ("body.z", "susp.travel", "body.a"):
        x, r = res[name], ref[name]
        assert np.sqrt(np.mean(x**2)) == pytest.approx(np.sqrt(np.mean(r**2)), rel=rms), name
        assert np.max(np.abs(x)) == pytest.approx(np.max(np.abs(r)), rel=peak), name


def test_a_table_damper_equal_to_the_linear_rate_reproduces_the_linear_run():
    linear = _car()
    table = _car(damping=None, damper_curve=[[-1.0, -1000.0], [0.0, 0.0], [2.0, 2000.0]])
    assert table.params.corners[0].suspension.damping == 1000.0  # the tangent
    for road in ("bump:height=0.12,length=2", "iso8608:D,seed=3"):  # stops engaged, random
        a = ridelab.simulate(linear, road=road, speed=10.0, duration=3.0)
        b = ridelab.simulate(table, road=road, speed=10.0, duration=3.0)
        for name in ("body.a", "susp.travel", "tire.load"):
            np.testing.assert_allclose(b[name], a[name], rtol=0, atol=1e-9 * a.peak(name))


@pytest.mark.parametrize("road", ["bump:height=0.05,length=2", "iso8608:C,seed=2"])
def test_an_asymmetric_damper_matches_an_independent_reference(road):
    car = _car(damping=None, damper_curve=ASYMMETRIC)
    res = ridelab.simulate(car, road=road, speed=10.0, duration=3.0)
    _close(res, _reference(car, res, damper=ASYMMETRIC))
    linear = ridelab.simulate(_car(), road=road, speed=10.0, duration=3.0)
    assert res.rms("body.a") != pytest.approx(linear.rms("body.a"), rel=0.02)  # it matters


def test_a_progressive_bump_stop_matches_an_independent_reference():
    car = _car(travel_limit=0.03, bump_stop_curve=STOP)
    res = ridelab.simulate(car, road="bump:height=0.08,length=1", speed=10.0, duration=2.0)
    assert res.peak("susp.travel") > 0.04  # well into the stop
    _close(res, _reference(car, res, stop=STOP))


def test_a_parametric_damper_with_blow_off_is_its_table():
    car = _car(damping=None, damping_rebound=3000.0, damping_compression=1000.0,
               blowoff_rebound=0.2, damping_rebound_blowoff=600.0)
    x, f = car.params.corners[0].suspension.damper_table()
    np.testing.assert_allclose(np.interp([-0.5, 0.1, 0.2, 0.5], x, f),
                               [-500.0, 300.0, 600.0, 600.0 + 600.0 * 0.3])
    assert car.params.corners[0].suspension.damping == 2000.0  # mean of the two sides
    res = ridelab.simulate(car, road="bump:height=0.05,length=2", speed=10.0, duration=3.0)
    table = [[float(a), float(b)] for a, b in zip(x, f, strict=True)]
    _close(res, _reference(car, res, damper=table))


@pytest.mark.parametrize("curve", [[[-1.0, 100.0], [0.0, 0.0], [1.0, 500.0]],
                                   [[-1.0, -100.0], [0.0, 0.0], [0.5, 400.0], [1.0, 300.0]],
                                   [[-1.0, -100.0], [0.0, 10.0], [1.0, 500.0]]])
def test_a_curve_that_would_supply_energy_is_refused(curve):
    with pytest.raises(InputError, match=r"key 'suspension.damper_curve'"):
        _car(damping=None, damper_curve=curve)


def test_passive_curves_never_supply_energy():
    """Over a random run, the nonlinear damper's force times its rate is never negative."""
    car = _car(damping=None, damper_curve=ASYMMETRIC)
    res = ridelab.simulate(car, road="iso8608:D,seed=4", speed=20.0, duration=3.0)
    v = res["susp.rate"]
    force = np.interp(v, *zip(*ASYMMETRIC))
    assert np.all(force * v >= 0.0)
    x, f = curves.damper_table(ASYMMETRIC)
    c = curves.correction(x, f, car.params.corners[0].suspension.damping)[1]
    assert curves.idle_interval(x, c) == (0.0, 0.0)  # engaged as soon as it moves


def test_curves_from_csv_files(tmp_path):
    csv = tmp_path / "damper.csv"
    csv.write_text("velocity,force\n" + "\n".join(f"{v},{f}" for v, f in ASYMMETRIC) + "\n")
    text = tmp_path / "car.toml"
    raw = preset_dict("mathworks-quarter")
    del raw["suspension"]["damping"]
    raw["suspension"]["damper_curve"] = "damper.csv"
    write_toml(text, raw)
    car = ridelab.load_vehicle(text)
    assert car.params.corners[0].suspension.damper_curve == ASYMMETRIC
    (tmp_path / "bad.csv").write_text("velocity,force\n0,x\n")
    raw["suspension"]["damper_curve"] = "bad.csv"
    write_toml(text, raw)
    with pytest.raises(InputError, match=r"key 'suspension.damper_curve': .*row 2"):
        ridelab.load_vehicle(text)


#: an asymmetric damper as catalogues give it: rebound twice compression, blow-off at 0.25 m/s
CATALOGUE = {"damping_rebound": 1400.0, "damping_compression": 700.0,
             "blowoff_rebound": 0.25, "damping_rebound_blowoff": 600.0,
             "blowoff_compression": 0.25, "damping_compression_blowoff": 300.0}


@pytest.mark.parametrize("road", ["iso8608:B", "iso8608:C", "iso8608:D"])
def test_statistical_linearisation_agrees_with_long_simulations(road):
    """RMS of body acceleration, travel (its mean included: the damper jacks the body down)
    and tyre load within 3 % of a 400 s run (8 km) at 20 m/s, the catalogue damper, no bump
    stops, bilateral tyre. The run is taken relative to the linear car's run on the same road
    against its covariance RMS (a control variate: the road's own sampling error). Measured
    over four seeds (dt 2 ms): errors within 0.9 % (means), seed-to-seed scatter of the
    corrected ratio 0.2 % (tyre load) to 0.7 % (travel), so 3 % tests the method, not the
    seed.
    Classical statistical linearisation (``residual=False``) misses the body acceleration
    by 3-4 % and the travel by 5-7 % on the 3:1 damper of `benchmarks/curves.py`; the
    tangent misses the travel by 9 to 28 %."""
    from ridelab.analysis import covariance_rms
    from ridelab.analysis.equivalent import equivalent_rms

    flat = {"tire.lift_off": False, "suspension.travel_limit": None}
    linear = ridelab.preset("mathworks-quarter").modified(flat)
    car = _car(damping=None, **CATALOGUE).modified(flat)
    names = ("body.a", "susp.travel", "tire.load")
    eq = equivalent_rms(car, road, speed=20.0, outputs=names)
    cov = covariance_rms(linear, road, speed=20.0, outputs=names)
    runs = {c: ridelab.simulate(c, road=f"{road},seed=1", speed=20.0, duration=400.0,
                                dt=2e-3, outputs=list(names)) for c in (car, linear)}
    for name in names:
        road_error = cov[name] / runs[linear].rms(name)
        assert eq[name] / runs[car].rms(name) == pytest.approx(road_error, rel=0.03), name
    tangent = covariance_rms(car, road, speed=20.0, outputs=names)
    assert tangent["susp.travel"] / eq["susp.travel"] < 0.95
    assert eq.details["linearisation"] == "statistical"
    assert eq.details["residual"] is True


def test_residual_of_an_asymmetric_damper_is_its_rectified_part():
    """The residual's variance at lag 0 is Var C - b_1^2 (the Hermite series' sum), and its
    share of the outputs grows with the asymmetry: none for a symmetric linear damper."""
    from ridelab.analysis.equivalent import equivalent_rms, hermite_coefficients

    x, f = curves.damper_table(ASYMMETRIC)
    b = hermite_coefficients(x, f, 0.0, 0.3)
    u = np.linspace(-10.0, 10.0, 200001)
    w = np.exp(-0.5 * u**2) / np.sqrt(2 * np.pi) * (u[1] - u[0])
    c = _extrapolate(x, f, 0.3 * u)
    var = np.sum(w * c**2) - np.sum(w * c) ** 2
    assert np.sum(b[1:] ** 2) == pytest.approx(var, rel=2e-3)  # 40 terms: the tail is small
    assert b[1] == pytest.approx(np.sum(w * u * c), rel=1e-6)  # = σ g
    flat = {"tire.lift_off": False, "suspension.travel_limit": None}
    names = ("body.a", "susp.travel")
    symmetric = _car(damping=None, damper_curve=[[-1.0, -1000.0], [0.0, 0.0], [1.0, 1000.0]]
                     ).modified(flat)
    with_r = equivalent_rms(symmetric, "iso8608:C", speed=20.0, outputs=names)
    without = equivalent_rms(symmetric, "iso8608:C", speed=20.0, outputs=names,
                             residual=False)
    for n in names:
        assert with_r[n] == pytest.approx(without[n], rel=1e-9)
    asym = _car(damping=None, damper_curve=ASYMMETRIC).modified(flat)
    with_r = equivalent_rms(asym, "iso8608:C", speed=20.0, outputs=names)
    without = equivalent_rms(asym, "iso8608:C", speed=20.0, outputs=names, residual=False)
    assert with_r["body.a"] > 1.02 * without["body.a"]


def test_gaussian_gain_is_the_expectation():
    """The closed forms against a direct quadrature of the Gaussian expectations."""
    from ridelab.analysis.equivalent import gaussian_gain

    x, f = curves.damper_table(ASYMMETRIC)
    s = np.linspace(-8.0, 8.0, 400001)
    for mean, sigma in ((0.0, 0.05), (0.02, 0.3), (-0.1, 1.2)):
        u = mean + sigma * s
        w = np.exp(-0.5 * s**2) / np.sqrt(2 * np.pi) * (s[1] - s[0])
        c = _extrapolate(x, f, u)
        mean_c, gain = gaussian_gain(x, f, mean, sigma)
        assert mean_c == pytest.approx(np.sum(w * c), rel=1e-6)
        assert gain == pytest.approx(np.sum(w * (u - mean) * c) / sigma**2, rel=1e-6)


def test_rms_command_linearises_statistically(run_cli, tmp_path):
    import json

    raw = preset_dict("mathworks-quarter")
    del raw["suspension"]["damping"]
    raw["suspension"].update(CATALOGUE)
    path = write_toml(tmp_path / "car.toml", raw)
    code, out, err = run_cli("rms", str(path), "--linearisation", "statistical", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["details"]["linearisation"] == "statistical"
    # one entry per curve: the corner's stops and its damper
    assert sorted(e["kind"] for e in data["details"]["equivalent"]) == ["damper", "stop"]
    code, _, err = run_cli("rms", str(path), "--linearisation", "exact")
    assert code == 2
    assert "--linearisation" in err


@pytest.mark.parametrize(("keys", "needle"), [
    ({"damping": 1000.0, "damper_curve": ASYMMETRIC}, "replaces damping"),
    ({"damping_rebound": 1000.0}, "come together"),
    ({"damping_rebound": 1000.0, "damping_compression": 500.0, "blowoff_rebound": 0.2},
     "blowoff_rebound and damping_rebound_blowoff"),
    ({"damping_rebound": "x", "damping_compression": 500.0}, "damping_rebound"),
    ({"damper_curve": [[0.0, 0.0]]}, "at least two"),
    ({"damper_curve": [[0.5, 0.0], [1.0, 10.0]]}, "both compression"),
    ({"damper_curve": ASYMMETRIC, "actuator": "semi-active", "damping_min": 1.0,
      "damping_max": 2.0}, "passive damper"),
    ({"bump_stop_curve": STOP}, "needs travel_limit"),
    ({"bump_stop_curve": [[0.01, 0.0], [0.02, 10.0]], "travel_limit": 0.1}, "start at"),
])
def test_bad_curve_keys_exit_2_with_one_line(run_cli, tmp_path, keys, needle):
    raw = preset_dict("mathworks-quarter")
    if "damping" not in keys:
        del raw["suspension"]["damping"]
    raw["suspension"].update(keys)
    if "bump_stop_curve" in keys:
        raw["suspension"]["damping"] = 1000.0
    if needle == "needs travel_limit":
        del raw["suspension"]["travel_limit"]
    code, out, err = run_cli("modes", str(write_toml(tmp_path / "car.toml", raw)))
    assert code == 2, err
    assert out == ""
    assert len(err.strip().splitlines()) == 1
    assert needle in err


def test_idle_intervals_let_the_linear_kernel_run_until_a_curve_acts():
    stop = curves.stop_table(STOP)
    x = np.concatenate([-(0.1 + stop[0][::-1]), 0.1 + stop[0]])
    c = np.concatenate([-stop[1][::-1], stop[1]])
    assert curves.idle_interval(x, c) == (-0.1, 0.1)  # within the travel limit
    knee = curves.parametric_damper(1000.0, 1000.0, rebound_knee=0.2, rebound_after=300.0)
    assert curves.idle_interval(*curves.correction(*knee, 1000.0)) == (-np.inf, 0.2)
    x, f = curves.damper_table(ASYMMETRIC)
    assert curves.idle_interval(*curves.correction(x, f, 1650.0)) == (0.0, 0.0)
