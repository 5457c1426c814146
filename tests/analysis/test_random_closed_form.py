"""Random-road RMS against closed forms: the quarter car on white road velocity, the road
shaping filter's moments, the coherence fit and the block Lyapunov solver."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.linalg import schur, solve_continuous_lyapunov

import ridelab
from closed_forms import CS, KS, KT, MS, MU, quarter_car_variances, white_velocity_intensity
from ridelab.analysis._shaping import _track_filter
from ridelab.analysis.covariance import _block_covariance, _Subsystem
from ridelab.analysis.random import covariance_rms, fitted_track_coherence, spectral_rms
from ridelab.roads import N0, class_level, iso8608_variance, track_coherence

SPEED = 20.0  # m/s
WIDE = (1e-5, 1e3)  # cycles/m: the ISO road over 8 decades, nearly white road velocity

def test_closed_forms_solve_the_quarter_car_lyapunov_equation():
    """The formulas, checked against the 4-state equations written out here (not ridelab)."""
    q = white_velocity_intensity("C", SPEED)
    # x = (zs - zu, zu - zr, żs, żu), input ż_r
    A = np.array([[0.0, 0.0, 1.0, -1.0], [0.0, 0.0, 0.0, 1.0],
                  [-KS / MS, 0.0, -CS / MS, CS / MS], [KS / MU, -KT / MU, CS / MU, -CS / MU]])
    b = np.array([0.0, -1.0, 0.0, 0.0])
    P = solve_continuous_lyapunov(A, -q * np.outer(b, b))
    body_a = np.array([-KS / MS, 0.0, -CS / MS, CS / MS])
    expected = quarter_car_variances(q)
    assert body_a @ P @ body_a == pytest.approx(expected["body.a"], rel=1e-12)  # rounding
    assert P[0, 0] == pytest.approx(expected["susp.travel"], rel=1e-12)  # rounding
    assert P[1, 1] == pytest.approx(expected["tire.defl"], rel=1e-12)  # rounding


@pytest.mark.parametrize("method", [covariance_rms, spectral_rms])
def test_quarter_car_on_white_road_velocity_matches_closed_forms(method):
    car = ridelab.preset("mathworks-quarter").modified({"suspension.actuator": "none"})
    q = white_velocity_intensity("C", SPEED)
    expected = quarter_car_variances(q)
    # above the band (n > 1e3 cycles/m) the road is missing; there the tyre deflection is
    # -z_r, of PSD 2q / (2π f)²: its tail q / (2π² v n_max) is 8.6e-5 of the variance
    expected["tire.defl"] -= q / (2.0 * math.pi**2 * SPEED * WIDE[1])
    result = method(car, "iso8608:C", speed=SPEED, outputs=list(expected), band=WIDE)
    for name, variance in expected.items():
        # the band edges leave O((f_mode / f_edge)^2) ~ 1e-9 of each variance
        assert result[name] ** 2 == pytest.approx(variance, rel=1e-6), name


def test_tire_load_is_stiffness_times_deflection_without_tyre_damping():
    car = ridelab.preset("mathworks-quarter")
    r = covariance_rms(car, "iso8608:C", speed=SPEED, outputs=["tire.load", "tire.defl"])
    assert r["tire.load"] == pytest.approx(KT * r["tire.defl"], rel=1e-9)  # linear algebra


@pytest.mark.parametrize("speed", [5.0, 20.0, 40.0])
def test_track_filter_has_the_band_limited_moments(speed):
    """Displacement variance and velocity variance equal the hard-band ISO values; the PSD
    equals G_d(n) / v in the band."""
    band = (1.0 / 2000.0, 10.0)
    level = class_level("C")
    sys = _track_filter(level, band, speed)
    P = solve_continuous_lyapunov(sys.A, -np.outer(sys.B, sys.B))
    var_z, var_v = (row @ P @ row for row in sys.C)
    # the two edges interact at O(n_min / n_max) ~ 5e-5
    assert var_z == pytest.approx(iso8608_variance("C", *band), rel=2e-4)
    velocity = 4.0 * math.pi**2 * level * N0**2 * speed * speed * (band[1] - band[0])
    assert var_v == pytest.approx(velocity, rel=2e-4)  # same edge interaction
    n = np.array([0.05, 0.1, 0.5])
    f = n * speed
    psd = 2.0 * np.abs(sys.response(2j * np.pi * f)[0]) ** 2
    # flat to fourth order at each edge: 0.66 (n / (0.83 n_max))^4 = 9e-6 at 0.5 cycles/m
    assert_allclose(psd, level * (n / N0) ** -2 / speed, rtol=1e-5)


def test_coherence_fit_error_is_as_documented():
    x = np.geomspace(0.005, 300.0, 3000)
    n = x / (2.0 * np.pi * 1.5)
    fitted, auto = fitted_track_coherence(n, 1.5)
    gamma = track_coherence(n, 1.5)
    assert_allclose(auto, 1.0, atol=1e-9)  # |P|² + |Q|² = 1 by the spectral factorisation
    assert np.max(np.abs(fitted - gamma)) < 1.8e-3  # the documented bound
    half_sum, half_diff = (1.0 + gamma) / 2.0, (1.0 - gamma) / 2.0
    assert np.max(np.abs((1.0 + fitted) / 2.0 / half_sum - 1.0)) < 2e-3  # documented 0.2 %
    assert np.max(np.abs((1.0 - fitted) / 2.0 / half_diff - 1.0)) < 6e-3  # documented 0.6 %


def _stable(rng: np.random.Generator, n: int) -> np.ndarray:
    return rng.standard_normal((n, n)) - 6.0 * np.eye(n)


def test_block_solver_equals_the_dense_lyapunov_solution():
    rng = np.random.default_rng(7)
    sizes = (5, 4, 3)
    A_blocks = [_stable(rng, k) for k in sizes]
    B0 = rng.standard_normal((sizes[0], 2))
    couplings = [[], [rng.standard_normal((sizes[1], sizes[0]))],
                 [rng.standard_normal((sizes[2], sizes[0])),
                  rng.standard_normal((sizes[2], sizes[1]))]]
    schurs = [schur(A, output="real") for A in A_blocks]
    P00 = solve_continuous_lyapunov(A_blocks[0], -B0 @ B0.T)
    blocks = [_Subsystem(A_blocks[0], *schurs[0], B0, P00)]
    blocks += [_Subsystem(A, *s) for A, s in zip(A_blocks[1:], schurs[1:], strict=True)]
    P = _block_covariance(blocks, couplings)
    A = np.block([[A_blocks[0], np.zeros((5, 7))],
                  [couplings[1][0], A_blocks[1], np.zeros((4, 3))],
                  [couplings[2][0], couplings[2][1], A_blocks[2]]])
    B = np.vstack([B0, np.zeros((7, 2))])
    dense = solve_continuous_lyapunov(A, -B @ B.T)
    full = np.block([[P[k][j] if j <= k else P[j][k].T for j in range(3)] for k in range(3)])
    assert_allclose(full, dense, rtol=1e-10, atol=1e-12 * np.abs(dense).max())  # rounding
