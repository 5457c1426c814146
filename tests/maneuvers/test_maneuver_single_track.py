"""Single-track (bicycle) model: textbook matrices, steady gains, time responses.

The 2-DOF model (e.g. Gillespie 1992, "Steady-State Cornering"; any vehicle-dynamics text):
    m (v_y' + v r) = C_f (delta - (v_y + a r)/v) - C_r (v_y - b r)/v
    I_z r'         = a C_f (delta - (v_y + a r)/v) + b C_r (v_y - b r)/v
Steady yaw-rate gain r/delta = v / (l + K v^2).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from ridelab.errors import InputError
from ridelab.maneuvers import (
    lateral_response,
    single_track_matrices,
    single_track_model,
    single_track_statespace,
    understeer_gradient,
)

from .conftest import make_car

# sedan as a single track: m = 1550 kg, I_z = 2500 kg m^2, C_f = 120000, C_r = 130000 N/rad,
# whole-car CG a = 1.2 - (80 * 1.2 - 70 * 1.5)/1550 = 1.2058065 m behind the front axle, b = 2.7 - a
M, IZ, CF, CR = 1550.0, 2500.0, 120000.0, 130000.0
A_CG = 1.2 - (80 * 1.2 - 70 * 1.5) / 1550
B_CG = 2.7 - A_CG


def test_matrices_are_the_textbook_equations(sedan):
    v = 20.0
    A, B, C, D = single_track_matrices(sedan, v)
    expected_A = [
        [-(CF + CR) / (M * v), -(A_CG * CF - B_CG * CR) / (M * v) - v],
        [-(A_CG * CF - B_CG * CR) / (IZ * v), -(A_CG**2 * CF + B_CG**2 * CR) / (IZ * v)],
    ]
    np.testing.assert_allclose(A, expected_A, rtol=1e-12)
    # hand values: A = [[-8.06452, -18.40166], [0.99097, -9.29432]]
    np.testing.assert_allclose(A, [[-8.06452, -18.40166], [0.99097, -9.29432]], atol=1e-5)
    np.testing.assert_allclose(B, [[CF / M], [A_CG * CF / IZ]], rtol=1e-12)
    # outputs: yaw_rate, lat.a = (F_yf + F_yr)/m, lat.v, sideslip v_y/v, F_yf, F_yr
    front, rear = [-CF / v, -CF * A_CG / v], [-CR / v, CR * B_CG / v]
    expected_C = [[0.0, 1.0], [(front[0] + rear[0]) / M, (front[1] + rear[1]) / M],
                  [1.0, 0.0], [1.0 / v, 0.0], front, rear]
    np.testing.assert_allclose(C, expected_C, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(D, [[0.0], [CF / M], [0.0], [0.0], [CF], [0.0]], rtol=1e-12,
                               atol=1e-12)


@pytest.mark.parametrize("speed", [5.0, 20.0, 40.0])
@pytest.mark.parametrize("tyres", [(60000.0, 65000.0), (80000.0, 40000.0), (60000.0, 60000.0)])
def test_steady_yaw_rate_gain(speed, tyres):
    car = make_car(cornering_stiffness_front=tyres[0], cornering_stiffness_rear=tyres[1])
    K = understeer_gradient(car)
    model = single_track_model(car, speed)
    if 2.7 + K * speed**2 <= 0:  # above the critical speed: no steady state, unstable
        assert np.any(np.linalg.eigvals(model.A).real > 0)
        return
    gain = model.C @ np.linalg.solve(-model.A, model.B) + model.D
    yaw = gain[model.output_index("yaw_rate"), 0]
    assert yaw == pytest.approx(speed / (2.7 + K * speed**2), rel=1e-10)
    lat_a = gain[model.output_index("lat.a"), 0]
    assert lat_a == pytest.approx(speed**2 / (2.7 + K * speed**2), rel=1e-10)


def test_control_statespace_names_and_gain(sedan):
    sys = single_track_statespace(sedan, 20.0)
    assert sys.input_labels == ["steer_delta"]
    assert sys.output_labels[:4] == ["yaw_rate", "lat_a", "lat_v", "sideslip"]
    K = understeer_gradient(sedan)
    assert sys.dcgain()[0, 0] == pytest.approx(20.0 / (2.7 + K * 400.0), rel=1e-10)


def test_linear_model_uses_ridelab_names(sedan):
    model = single_track_model(sedan, 20.0)
    assert model.inputs == ("steer.delta",)
    assert model.outputs[:4] == ("yaw_rate", "lat.a", "lat.v", "sideslip")
    assert model.units["lat.a"] == "m/s^2"


def test_oversteer_above_critical_speed_is_unstable():
    over = make_car(cornering_stiffness_front=80000.0, cornering_stiffness_rear=40000.0)
    # critical speed 28.64 m/s (test_maneuver_steering)
    assert np.all(np.linalg.eigvals(single_track_matrices(over, 25.0)[0]).real < 0)
    assert np.any(np.linalg.eigvals(single_track_matrices(over, 32.0)[0]).real > 0)


def test_step_steer_response(sedan):
    t = np.linspace(0.0, 6.0, 601)
    res = lateral_response(sedan, speed=20.0, time=t, wheel_angle=0.02)
    K = understeer_gradient(sedan)
    # the yaw rate settles at v delta / (l + K v^2) = 20 * 0.02 / 3.429345 = 0.116640 rad/s
    assert res["yaw_rate"][-1] == pytest.approx(0.116640, abs=1e-6)
    assert res["yaw_rate"][-1] == pytest.approx(20.0 * 0.02 / (2.7 + K * 400.0), rel=1e-9)
    # at the step the front tyres act at once: a_y(0) = C_f delta / m = 120000 * 0.02 / 1550
    assert res["lat.a"][0] == pytest.approx(120000 * 0.02 / 1550)
    assert res["yaw_rate"][0] == 0.0
    np.testing.assert_allclose(res["sideslip"], res["lat.v"] / 20.0)
    assert res.to_pandas().columns[0] == "time"


def test_response_agrees_with_scipy_lsim(sedan):
    t = np.linspace(0.0, 3.0, 301)
    delta = 0.01 * np.sin(2 * np.pi * 0.5 * t)
    res = lateral_response(sedan, speed=25.0, time=t, wheel_angle=delta)
    A, B, C, D = single_track_matrices(sedan, 25.0)
    _, y, _ = signal.lsim((A, B, C, D), delta, t)
    np.testing.assert_allclose(res["yaw_rate"], y[:, 0], rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(res["lat.a"], y[:, 1], rtol=1e-7, atol=1e-10)


def test_single_track_input_errors(sedan):
    with pytest.raises(InputError, match="must be positive"):
        single_track_statespace(sedan, -10.0)
    with pytest.raises(InputError, match="must be positive"):
        single_track_matrices(sedan, 0.0)
    with pytest.raises(InputError, match=r"body\.yaw_inertia"):
        single_track_model(make_car(yaw_inertia=None), 20.0)
    with pytest.raises(InputError, match=r"tire\.front\.cornering_stiffness"):
        lateral_response(make_car(cornering_stiffness_front=None), speed=20.0,
                         time=[0.0, 1.0], wheel_angle=0.01)
    with pytest.raises(InputError, match="time"):
        lateral_response(sedan, speed=20.0, time=[0.0], wheel_angle=0.01)
    with pytest.raises(InputError, match="wheel_angle"):
        lateral_response(sedan, speed=20.0, time=[0.0, 1.0, 2.0], wheel_angle=[0.0, 0.01])
    res = lateral_response(sedan, speed=20.0, time=[0.0, 1.0], wheel_angle=0.0)
    with pytest.raises(InputError, match="unknown signal"):
        res["body.a"]
