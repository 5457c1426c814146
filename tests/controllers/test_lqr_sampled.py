"""LQR and LQG designed at the sample time (`ridelab.controllers.lqr_sampled`), against
independent computations: quadrature of the cost integral, the continuous cost of the held loop
integrated by `solve_ivp`, the current estimator solved as a linear system, the continuous
design in the limit Ts -> 0, and simulations of the sedan."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

import ridelab
from ridelab.controllers import SampledController, parse_controller
from ridelab.controllers.lqr import design_lqr
from ridelab.controllers.lqr_sampled import _van_loan, sampled_estimator, zoh
from ridelab.errors import ComputationError, InputError
from ridelab.metrics.comfort import evaluate_comfort


@pytest.fixture(scope="module")
def quarter():
    return ridelab.preset("mathworks-quarter").linear_model()


@pytest.mark.parametrize(("preset", "Ts"), [("mathworks-quarter", 5e-3), ("sedan", 2e-2)])
def test_cost_integral_matches_quadrature(preset, Ts):
    """Van Loan's exponential with doubling against adaptive quadrature of
    ∫ F(t)' Qc F(t) dt; the sedan at 20 ms is the stiff case one exponential got wrong."""
    model = ridelab.preset(preset).linear_model()
    commands = model.inputs_of_kind("actuator")
    B = model.B[:, [model.input_index(u) for u in commands]]
    n, m = B.shape
    F = np.zeros((n + m, n + m))
    F[:n, :n], F[:n, n:] = model.A, B
    rng = np.random.default_rng(1)
    G = rng.normal(size=(n + m, n + m))
    Qc = G @ G.T
    quad, _ = scipy.integrate.quad_vec(
        lambda t: scipy.linalg.expm(F.T * t) @ Qc @ scipy.linalg.expm(F * t), 0.0, Ts,
        epsrel=1e-11)
    # quadrature to 1e-11; the doubling adds a few round-offs per level
    np.testing.assert_allclose(_van_loan(F, Qc, Ts), quad, rtol=1e-8,
                               atol=1e-10 * np.abs(quad).max())


def test_sampled_gain_tends_to_the_continuous_one(quarter):
    continuous = design_lqr(quarter, sensors=None)
    sampled = design_lqr(quarter, sensors=None, design="sampled", sample_time=1e-5)
    # the sampled-data gain differs from the continuous one by O(Ts): 0.08 at 1 ms
    err = np.abs(sampled.gain - continuous.gain).max() / np.abs(continuous.gain).max()
    assert err < 2e-3


def _held_cost(model, K, cost, Ts, x0, horizon):
    """The continuous cost ∫ x'Qx + 2x'Nu + u'Ru dt of u = -K x[k] held over each sample,
    integrated with solve_ivp sample by sample (independent of any discretisation)."""
    commands = model.inputs_of_kind("actuator")
    B = model.B[:, [model.input_index(u) for u in commands]]
    x, total = np.array(x0, float), 0.0
    for _ in range(round(horizon / Ts)):
        u = -K @ x

        def rhs(t, z, u=u):
            s = z[:-1]
            return np.concatenate([model.A @ s + B @ u,
                                   [s @ cost.Q @ s + 2 * s @ cost.N @ u + u @ cost.R @ u]])

        sol = scipy.integrate.solve_ivp(rhs, (0.0, Ts), np.concatenate([x, [0.0]]),
                                        method="DOP853", rtol=1e-11, atol=1e-14)
        x, total = sol.y[:-1, -1], total + sol.y[-1, -1]
    return total


def test_sampled_regulator_is_the_optimum_of_the_held_loop(quarter):
    """x0' P x0 of the discrete Riccati equation is the continuous cost of the held loop
    (Franklin, Powell & Workman 1998, sec. 9.4.3), and the continuous design held at the same
    20 ms costs more."""
    Ts = 2e-2
    sampled = design_lqr(quarter, sensors=None, design="sampled", sample_time=Ts)
    continuous = design_lqr(quarter, sensors=None)
    x0 = np.array([0.05, 0.01, 0.0, 0.0])  # [m, m, m/s, m/s]
    predicted = x0 @ sampled.riccati @ x0
    held = _held_cost(quarter, sampled.gain, sampled.cost, Ts, x0, horizon=6.0)
    # 6 s: the held loop has decayed to < 1e-9 of its cost; solve_ivp to 1e-11
    assert held == pytest.approx(predicted, rel=1e-6)
    emulated = _held_cost(quarter, continuous.gain, continuous.cost, Ts, x0, horizon=6.0)
    assert emulated > held * 1.001  # the continuous gain is not optimal for the held loop


def test_current_estimator_law_solves_its_equations(quarter):
    """The `SampledController`'s matrices against the current estimator written as the linear
    system it is: x̂ = x̄ + M (y - C x̄ - D u), u = -Ka x̂; then x̄' = Phi x̂ + Gamma u (the
    body accelerometer sees the command: D != 0)."""
    Ts = 5e-3
    design = design_lqr(quarter, sensors=("body.a", "susp.travel"), design="sampled",
                        sample_time=Ts)
    ctrl, kf = design.controller, design.estimator
    assert isinstance(ctrl, SampledController)
    assert np.abs(kf.D).max() > 0.0
    M, _, _ = sampled_estimator(kf.A, kf.C, kf.process, kf.measurement, Ts)
    Phi, Gamma = zoh(kf.A, kf.B, Ts)
    nf, nu = kf.A.shape[0], kf.B.shape[1]
    Ka = np.hstack([design.gain, np.zeros((nu, nf - design.gain.shape[1]))])
    rng = np.random.default_rng(2)
    xbar, xc = np.zeros(nf), np.zeros(nf)
    for _ in range(20):
        y = rng.normal(size=2) * np.array([1.0, 0.01])
        lhs = np.block([[np.eye(nf), M @ kf.D], [Ka, np.eye(nu)]])
        sol = np.linalg.solve(lhs, np.concatenate([xbar + M @ (y - kf.C @ xbar), np.zeros(nu)]))
        xhat, u = sol[:nf], sol[nf:]
        u_law = ctrl.Cd @ xc + ctrl.Dd @ y
        xc = ctrl.Ad @ xc + ctrl.Bd @ y
        xbar = Phi @ xhat + Gamma @ u
        np.testing.assert_allclose(u_law, u, rtol=1e-9, atol=1e-9 * np.abs(u).max())
        np.testing.assert_allclose(xc, xbar, rtol=1e-9, atol=1e-12)


def _seat_aw(car, spec):
    res = ridelab.simulate(car, road="iso8608:C,seed=1", speed=20.0, duration=20.0,
                           controller=spec, outputs=["seat.rl.a"])
    return evaluate_comfort(np.asarray(res["seat.rl.a"]), 1e3, start="rest").weighted_rms


def test_sedan_at_10_and_20_ms_sampled_designs_beat_the_emulated_ones():
    """The sedan's default LQG at a 100 Hz controller rate: the continuous design emulated at
    10 ms gives seat a_w 0.291 m/s^2, the design at 10 ms 0.223 (60 s runs; passive 0.608).
    At 20 ms the emulated full-state LQR is unstable (the sampled-loop check refuses it: radius
    3.78) and the sampled one runs (0.242); the emulated LQG 0.437, the sampled 0.267."""
    car = ridelab.preset("sedan")
    emulated = _seat_aw(car, "lqr:sample_time=1e-2")
    sampled = _seat_aw(car, "lqr:sample_time=1e-2,design=sampled")
    assert sampled < 0.85 * emulated  # 23 % lower over 60 s; 15 % leaves room for 20 s
    with pytest.raises(ComputationError, match="sampled closed loop is unstable"):
        _seat_aw(car, "lqr:feedback=state,sample_time=2e-2")
    passive = _seat_aw(car, "passive")
    assert _seat_aw(car, "lqr:feedback=state,sample_time=2e-2,design=sampled") < 0.5 * passive


def test_sampled_designs_are_refused_where_they_do_not_apply(quarter, run_cli):
    with pytest.raises(InputError, match="'continuous' or 'sampled'"):
        design_lqr(quarter, design="discrete")
    with pytest.raises(InputError, match="needs a sample_time"):
        design_lqr(quarter, design="sampled", sample_time=None)
    car = ridelab.preset("sedan")
    with pytest.raises(InputError, match="central layout only"):
        parse_controller("lqr:layout=corners,design=sampled", car)
    with pytest.raises(InputError, match="is not linear"):
        ridelab.controllers.closed_loop(
            car.linear_model(), parse_controller("lqr:design=sampled", car))
    code, out, err = run_cli("rms", "sedan", "--controller", "lqr:design=sampled")
    assert out == ""
    assert code == 2
    assert "--controller" in err
    assert len(err.strip().splitlines()) == 1
    with pytest.raises(InputError, match="sample_time must be positive"):
        SampledController("x", np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)),
                          np.zeros((1, 1)), ("body.a",), ("act.force",), 0.0)


def test_rms_says_when_it_ignores_a_coarse_sample_time(run_cli):
    """`rms` analyses a linear controller in continuous time: at 10 ms that is far from the
    sampled loop (the sedan's LQG: seat a_w 0.17 here, 0.29 simulated), so it says so; at the
    default 1 ms it does not."""
    code, out, err = run_cli("rms", "mathworks-quarter", "--controller", "lqr:sample_time=0.01",
                             "--json")
    assert code == 0, err
    assert out.startswith("{")
    assert "is analysed in continuous time: its sample time 0.01 s is not applied" in err
    code, out, err = run_cli("rms", "mathworks-quarter", "--controller", "lqr", "--json")
    assert code == 0, err
    assert "continuous time" not in err
    assert out.startswith("{")
