"""The batched covariance of a sweep against scipy's dense Lyapunov solution of the whole stack
(road filters, Padé delays, vehicle, ISO 2631-1 weightings) and against `covariance_rms`;
designs it must not take (defective, unstable, not finite) are left to the Schur method."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.linalg import solve_continuous_lyapunov

import ridelab
from ridelab.analysis._batch_covariance import CovariancePlan
from ridelab.analysis._random_case import _case
from ridelab.analysis.covariance import _road_block, _road_key, _weighting_block
from ridelab.analysis.random import covariance_rms
from ridelab.simulation import vehicle_wheels

SPEED = 20.0  # m/s
# the stack's own conditioning: a relative 1e-14 change of A moves a seat's RMS by up to
# 7e-9 (Padé cascades and passenger modes), so two exact methods agree to about 1e-8
RTOL = 1e-7


def _stacked(plan: CovariancePlan, model: ridelab.LinearModel
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The whole system road -> vehicle -> weightings as one dense (A, B, C), written out
    from its definition (covariance module docstring), for scipy's Lyapunov solver."""
    case = plan.case
    road = _road_block(_road_key(case, plan.pade_order))
    rows = list(case.rows)
    z = [w.z_input for w in case.wheels]
    v = [w.v_input for w in case.wheels]
    n_r, n = road.block.A.shape[0], model.A.shape[0]
    Bz, Bv = model.B[:, z], model.B[:, v]
    Dz, Dv = model.D[rows][:, z], model.D[rows][:, v]
    y_road = np.hstack([Dz @ road.z + Dv @ road.v, model.C[rows]])  # rows over (road, car)
    blocks = [[road.block.A, np.zeros((n_r, n))], [Bz @ road.z + Bv @ road.v, model.A]]
    A = np.block(blocks)
    B = np.vstack([road.block.B, np.zeros((n, road.block.B.shape[1]))])
    if not case.weighted:
        return A, B, y_road
    block, filters = _weighting_block(tuple(w for _, w in case.weighted))
    n_w, first = block.A.shape[0], len(case.outputs)
    into = np.zeros((n_w, A.shape[0]))
    C = np.hstack([y_road, np.zeros((len(rows), n_w))])
    start = 0
    for i, f in enumerate(filters):
        size = f.A.shape[0]
        into[start:start + size] = np.outer(f.B, y_road[first + i])
        C[first + i, :A.shape[0]] *= f.D[0]
        C[first + i, A.shape[0] + start:A.shape[0] + start + size] = f.C[0]
        start += size
    A = np.block([[A, np.zeros((A.shape[0], n_w))], [into, block.A]])
    return A, np.vstack([B, np.zeros((n_w, B.shape[1]))]), C


def _designs(car: ridelab.Vehicle, changes: list[dict[str, float]]) -> list:
    return [car.modified(c).linear_model() for c in changes]


def _stack(plan: CovariancePlan, models: list) -> tuple[np.ndarray, ...]:
    r, i = plan.rows, plan.inputs
    return (np.stack([m.A for m in models]), np.stack([m.B[:, i] for m in models]),
            np.stack([m.C[r] for m in models]), np.stack([m.D[r][:, i] for m in models]))


@pytest.mark.parametrize("tracks", ["coherent", "independent"])
def test_batched_variances_equal_the_dense_lyapunov_solution_and_covariance_rms(tracks):
    car = ridelab.preset("sedan")
    road = f"iso8608:C,tracks={tracks}"
    wheels = vehicle_wheels(car)
    outputs = ["tire.fl.load", "susp.rl.travel", "body.z", "seat.fl.a"]
    weighting = {"seat.fl.a": "Wk", "seat.rr.a": "Wk"}
    models = _designs(car, [{"suspension.front.damping": 900.0},
                            {"suspension.front.damping": 2600.0,
                             "suspension.rear.stiffness": 31e3},
                            {"suspension.rear.damping": 3000.0}])
    case = _case(models[0], road, speed=SPEED, wheels=wheels, outputs=outputs,
                 weighting=weighting, band=None)
    plan = CovariancePlan.of(case)
    variances, done = plan.variances(*_stack(plan, models))
    assert done.all()
    for model, got in zip(models, variances, strict=True):
        A, B, C = _stacked(plan, model)
        P = solve_continuous_lyapunov(A, -B @ B.T)
        assert_allclose(got, np.einsum("ij,jk,ik->i", C, P, C), rtol=RTOL)
        ref = covariance_rms(model, road, speed=SPEED, wheels=wheels, outputs=outputs,
                             weighting=weighting)
        assert_allclose(np.sqrt(got), [ref[k] for k in case.keys], rtol=RTOL)


def test_defective_unstable_or_non_finite_designs_are_left_to_the_schur_method():
    car = ridelab.preset("mathworks-quarter").modified({"suspension.actuator": "none"})
    model = car.linear_model()
    case = _case(model, "iso8608:C", speed=SPEED, wheels=None, outputs=["body.a", "tire.load"],
                 weighting={"body.a": "Wk"}, band=None)
    plan = CovariancePlan.of(case)
    A, B, C, D = _stack(plan, [model] * 4)
    n = A.shape[1]
    A[1] = -2.0 * np.eye(n) + np.eye(n, k=1)  # one Jordan block: no eigenvector basis
    A[2] = model.A + 100.0 * np.eye(n)  # unstable
    A[3, 0, 0] = np.nan
    variances, done = plan.variances(A, B, C, D)
    assert done.tolist() == [True, False, False, False]
    assert np.isnan(variances[1:]).all()
    ref = covariance_rms(model, "iso8608:C", speed=SPEED, outputs=["body.a", "tire.load"],
                         weighting={"body.a": "Wk"})
    assert_allclose(np.sqrt(variances[0]), [ref[k] for k in case.keys], rtol=1e-10)
    defective = ridelab.LinearModel(A=A[1], B=model.B, C=model.C, D=model.D,
                                    states=model.states, inputs=model.inputs,
                                    outputs=model.outputs)
    # the Schur method takes the defective design (its answer is the dense solution's)
    full = covariance_rms(defective, "iso8608:C", speed=SPEED, outputs=["body.a"])
    assert np.isfinite(full["body.a"])


def test_a_wheel_without_a_road_velocity_input_equals_covariance_rms():
    """A model whose tyre has no damping input (no ``road.v``): the velocity rows drop out."""
    car = ridelab.preset("mathworks-quarter").modified({"suspension.actuator": "none"})
    full = car.linear_model()
    keep = [i for i, name in enumerate(full.inputs) if name != "road.v"]
    model = ridelab.LinearModel(A=full.A, B=full.B[:, keep], C=full.C, D=full.D[:, keep],
                                states=full.states, inputs=[full.inputs[i] for i in keep],
                                outputs=full.outputs)
    outputs = ["body.a", "susp.travel", "tire.defl"]
    case = _case(model, "iso8608:D", speed=SPEED, wheels=None, outputs=outputs,
                 weighting=None, band=None)
    assert case.wheels[0].v_input is None
    plan = CovariancePlan.of(case)
    variances, done = plan.variances(*_stack(plan, [model]))
    assert done.all()
    ref = covariance_rms(model, "iso8608:D", speed=SPEED, outputs=outputs)
    assert_allclose(np.sqrt(variances[0]), [ref[k] for k in outputs], rtol=1e-10)  # round-off
