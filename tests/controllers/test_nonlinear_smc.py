"""Proportional-integral sliding-mode control run in the compiled kernel."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ridelab
from ridelab.controllers.sliding import FAMILY, design_smc, pismc_gains, quarter_car
from ridelab.errors import ComputationError, InputError
from ridelab.hook import pack_linear
from ridelab.simulation import KernelController
from ridelab.simulation.laws import LAW_LINEAR

from .helpers import BUMP, RANDOM, assert_bounded


@pytest.fixture(scope="module")
def car() -> ridelab.Vehicle:
    return ridelab.preset("mathworks-quarter")


def _bounded(res, **limits) -> None:
    assert_bounded(res, force=5000.0, saturated=False, **limits)


def test_quarter_car_read_off_the_model_is_the_model(car):
    model = car.linear_model()
    qc = quarter_car(model, "", "act.force")
    assert (qc.body_mass, qc.wheel_mass) == pytest.approx((300.0, 60.0), rel=1e-12)
    assert (qc.stiffness, qc.damping, qc.tire_stiffness) == pytest.approx(
        (16000.0, 1000.0, 190000.0), rel=1e-12)
    A, B, _ = qc.matrices()
    assert_allclose(A, model.A, rtol=1e-12, atol=1e-9)  # same state order, same physics
    assert_allclose(B, model.B[:, model.input_index("act.force")], rtol=1e-12)


def test_gain_places_the_desired_poles(car):
    design = pismc_gains(quarter_car(car.linear_model(), "", "act.force"))
    open_loop = np.linalg.eigvals(design.quarter_car.matrices()[0])
    for pole in design.poles[design.poles.imag > 0]:
        zeta = -pole.real / abs(pole)
        target = 0.7 if abs(pole) < 20.0 else 0.1  # body below, wheel hop above 20 rad/s
        assert zeta == pytest.approx(target, rel=1e-6)
        assert min(abs(abs(pole) - abs(open_loop))) < 1e-6 * abs(pole)  # same frequency
    assert design.cb == pytest.approx(1.0, rel=1e-12)  # C scaled so sigma is an impulse


def test_without_switching_the_law_is_the_state_feedback_minus_k_x(car):
    smc = design_smc(car, rho=0.0)
    design = pismc_gains(quarter_car(car.linear_model(), "", "act.force"))
    lin = KernelController("u=-Kx", smc.measurements, smc.commands, 1e-3, LAW_LINEAR,
                           pack_linear(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((1, 0)),
                                       -design.gain[None, :]))
    a = ridelab.simulate(car, controller=smc, **BUMP)
    b = ridelab.simulate(car, controller=lin, **BUMP)
    assert_allclose(a["act.force"], b["act.force"], rtol=1e-9, atol=1e-6)  # round-off [N]


def test_smc_is_bounded_and_beats_passive_on_a_bump(car):
    passive = ridelab.simulate(car, **BUMP)
    res = ridelab.simulate(car, controller=design_smc(car), **BUMP)
    _bounded(res)
    assert res.rms("body.a") < 0.9 * passive.rms("body.a")  # measured 1.03 vs 1.23 m/s^2
    assert res.peak("body.a") < 0.9 * passive.peak("body.a")  # measured 6.5 vs 7.6 m/s^2
    assert abs(res["body.z"][-1]) < 1e-3  # back to rest after the bump [m]


def test_smc_is_bounded_and_beats_passive_on_a_random_road(car):
    passive = ridelab.simulate(car, **RANDOM)
    res = ridelab.simulate(car, controller=design_smc(car), **RANDOM)
    _bounded(res)
    assert res.rms("body.a") < 0.85 * passive.rms("body.a")  # measured 1.01 vs 1.29 m/s^2


def _sigma(res, design) -> np.ndarray:
    """The sliding variable recomputed from the outputs (wheel velocity by differences)."""
    x = np.column_stack([res["body.z"], res["wheel.z"], res["body.v"],
                         np.gradient(res["wheel.z"], res.time)])
    integral = np.concatenate([[0.0], np.cumsum(x @ design.integral)[:-1] * 1e-3])
    return x @ design.surface - integral


def test_switching_term_holds_the_sliding_surface_against_model_error(car):
    # the body is 30 % heavier than the design model: the equivalent control alone leaves
    # the surface, the switching term pulls sigma back into its boundary layer
    heavy = car.modified({"body.mass": 390.0})
    model = car.linear_model()
    design = pismc_gains(quarter_car(model, "", "act.force"))
    runs = {rho: ridelab.simulate(heavy, controller=design_smc(model, rho=rho), **BUMP)
            for rho in (0.0, 400.0)}
    for res in runs.values():
        _bounded(res)
    sigma = {rho: np.sqrt(np.mean(_sigma(res, design) ** 2)) for rho, res in runs.items()}
    assert sigma[400.0] < 0.3 * sigma[0.0]  # measured 0.45 vs 2.7 N s
    nominal = _sigma(ridelab.simulate(car, controller=design_smc(model, rho=0.0), **BUMP),
                     design)
    assert np.sqrt(np.mean(nominal ** 2)) < 0.1 * sigma[0.0]  # exact model: on the surface


def test_smc_runs_on_the_seat_car():
    car = ridelab.preset("youb-quarter-seat")
    ctrl = FAMILY["smc"].from_spec(car)
    passive = ridelab.simulate(car, **BUMP)
    res = ridelab.simulate(car, controller=ctrl, **BUMP)
    assert np.all(np.isfinite(res["seat.a"]))
    assert res.rms("seat.a") < passive.rms("seat.a")  # measured 13 % lower
    assert res.peak("seat.a") < 30.0


def test_smc_per_corner_design_is_refused_on_the_sedan():
    """Each corner's surface is designed on its quarter car; on the sedan the coupled loop
    has a 14.6 Hz mode growing at 2.4 1/s around equilibrium (it settled into a 315 N RMS
    self-oscillation on a flat road, which a symmetric bump hardly excites): refused."""
    car = ridelab.preset("sedan")
    ctrl = FAMILY["smc"].from_spec(car)
    with pytest.raises(ComputationError, match=r"'smc' at sample time 0.001 s.*spectral "
                                               r"radius 1\.00"):
        ridelab.simulate(car, controller=ctrl, **BUMP)


def test_spec_keys_and_errors(car):
    spec = FAMILY["smc"]
    assert spec.defaults == {"body_damping": 0.7, "wheel_damping": 0.1, "rho": 200.0,
                             "phi": 1.0, "u_max": None, "sample_time": 1e-3}
    assert spec.from_spec(car, wheel_damping="none", rho="100").law == design_smc(car).law
    with pytest.raises(InputError, match=r"unknown key 'poles'.*valid keys: body_damping"):
        spec.from_spec(car, poles="1")
    with pytest.raises(InputError, match="rho/phi"):
        spec.from_spec(car, rho="5000", phi="1")
    with pytest.raises(InputError, match="phi"):
        spec.from_spec(car, phi="0")
    with pytest.raises(InputError, match="surface"):
        design_smc(car, surface=[1.0, 0.0, 0.0, 0.0])  # C B = 0
    semi = car.modified({"suspension.actuator": "semi-active", "suspension.damping_min": 300.0,
                         "suspension.damping_max": 4000.0})
    with pytest.raises(InputError, match="force actuator"):
        design_smc(semi)
    assert math.isinf(design_smc(car).params[-2])  # no force limit in the file


def test_quarter_car_network_matrices_are_the_textbook_quarter_car():
    from ridelab.controllers.sliding import QuarterCar

    mb, mw, k, c, kt, ct = 300.0, 60.0, 16000.0, 1000.0, 190000.0, 50.0
    A, B, E = QuarterCar(mb, mw, k, c, kt, ct).matrices()
    # x = [z_b, z_w, z_b', z_w']: the two-mass textbook equations, written out
    expected = [[0, 0, 1, 0], [0, 0, 0, 1], [-k / mb, k / mb, -c / mb, c / mb],
                [k / mw, -(k + kt) / mw, c / mw, -(c + ct) / mw]]
    np.testing.assert_allclose(A, expected, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(B, [0, 0, 1 / mb, -1 / mw], rtol=1e-13)
    np.testing.assert_allclose(E, [0, 0, 0, kt / mw], rtol=1e-13)
