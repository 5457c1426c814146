"""ISO 8608 random roads: class levels, PSD, synthesis, seeds, band RMS, PSD fitting."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad

from ridelab.errors import InputError
from ridelab.roads import (
    ROAD_CLASSES,
    Iso8608Road,
    class_level,
    classify_level,
    fit_road_psd,
    iso8608_psd,
    iso8608_variance,
    parse_road,
)

from .helpers import central_difference, one_period

# ISO 8608:2016 Table 1, geometric mean of each class, G_d(n0 = 0.1 cycles/m) in 1e-6 m^3
ISO_TABLE_MEANS = {"A": 16, "B": 64, "C": 256, "D": 1024, "E": 4096, "F": 16384,
                   "G": 65536, "H": 262144}

SEEDS_PER_FIT = 8  # 8 seeds x 2 independent tracks x 1000 m: ~140 Welch segments


@pytest.mark.parametrize(("road_class", "level"), ISO_TABLE_MEANS.items())
def test_class_levels_are_the_iso_means(road_class, level):
    assert class_level(road_class) == pytest.approx(level * 1e-6, rel=1e-15)
    assert class_level(road_class.lower()) == class_level(road_class)
    assert classify_level(level * 1e-6) == road_class
    # the class spans a factor 2 each side of its mean
    assert classify_level(level * 1e-6 * 1.9) == road_class
    assert classify_level(level * 1e-6 / 1.9) == road_class


def test_psd_is_the_power_law():
    n = np.array([0.01, 0.1, 1.0, 2.83])
    assert_allclose(iso8608_psd(n, "C"), 256e-6 * (n / 0.1) ** -2.0, rtol=1e-15)
    assert_allclose(iso8608_psd(n, "C", waviness=2.5), 256e-6 * (n / 0.1) ** -2.5, rtol=1e-15)
    assert iso8608_psd(0.1, "E") == pytest.approx(4096e-6, rel=1e-15)


@pytest.mark.parametrize("waviness", [1.0, 2.0, 2.5, 3.0])
def test_band_variance_is_the_integral_of_the_psd(waviness):
    reference, _ = quad(lambda n: float(iso8608_psd(n, "D", waviness=waviness)), 0.05, 3.0,
                        epsabs=0, epsrel=1e-12)
    assert iso8608_variance("D", 0.05, 3.0, waviness=waviness) == pytest.approx(reference,
                                                                                rel=1e-9)


def _profiles(road_class: str, waviness: float, first_seed: int) -> tuple[np.ndarray, float]:
    rows = []
    for seed in range(first_seed, first_seed + SEEDS_PER_FIT):
        road = Iso8608Road(road_class=road_class, seed=seed, waviness=waviness,
                           track_mode="independent")
        rows.extend(road.tracks(one_period(road)))
    return np.array(rows), road.sample_spacing


@pytest.mark.parametrize("waviness", [2.0, 2.5])
@pytest.mark.parametrize("road_class", ["A", "C", "E"])
def test_synthesised_profiles_have_the_class_psd(road_class, waviness):
    first_seed = 100 * ROAD_CLASSES.index(road_class) + int(10 * waviness)
    z, dx = _profiles(road_class, waviness, first_seed)
    fit = fit_road_psd(z, dx, n_min=0.05, n_max=2.0)
    # the brief's acceptance limits: 5 % on the level, 0.05 on the waviness
    assert fit.level == pytest.approx(class_level(road_class), rel=0.05)
    assert fit.waviness == pytest.approx(waviness, abs=0.05)
    assert fit.road_class == road_class


def test_fit_recovers_an_independent_random_walk():
    """A random walk (integrated white noise) has G(n) = 2 s^2 / (dx (2 pi n)^2): w = 2."""
    dx, target = 0.05, class_level("D")
    sigma = np.sqrt(target * dx * (2 * np.pi * 0.1) ** 2 / 2)
    steps = np.random.default_rng(7).normal(0.0, sigma, size=(16, 20_000))
    z = np.cumsum(steps, axis=1)
    fit = fit_road_psd(z, dx, n_min=0.05, n_max=1.0)
    # 16 x 20,000 samples: estimator scatter ~1 %; discrete-walk sinc^2 bias < 1 % below 1 c/m
    assert fit.level == pytest.approx(target, rel=0.05)
    assert fit.waviness == pytest.approx(2.0, abs=0.05)


def test_rms_over_the_synthesis_band_is_exact():
    road = Iso8608Road(road_class="C", seed=3)
    z = road.elevation(one_period(road))
    expected = np.sqrt(iso8608_variance("C", *road.band))
    # harmonics are orthogonal over one period (Parseval): equal to rounding
    assert np.sqrt(np.mean(z**2)) == pytest.approx(expected, rel=1e-9)


def test_rms_over_a_sub_band_equals_the_psd_integral():
    road = Iso8608Road(road_class="C", seed=4, length=2000.0)
    z = road.elevation(one_period(road))
    n = np.fft.rfftfreq(z.size, road.sample_spacing)
    spectrum = np.fft.rfft(z)
    spectrum[(n < 0.1) | (n > 1.0)] = 0.0
    band_rms = np.sqrt(np.mean(np.fft.irfft(spectrum, n=z.size) ** 2))
    expected = np.sqrt(iso8608_variance("C", 0.1, 1.0))
    # the kept bins span [0.1 - 1/(2L), 1 + 1/(2L)]: 0.25 % more band at the low edge
    assert band_rms == pytest.approx(expected, rel=0.01)


def test_band_stays_below_nyquist_and_spacing_divides_length():
    road = Iso8608Road(road_class="B", length=100.0, dx=0.03)
    assert road.sample_spacing <= 0.03
    assert road.length / road.sample_spacing == pytest.approx(round(road.length / 0.03 + 0.5))
    assert road.band[1] < 0.5 / road.sample_spacing
    assert road.band[0] == pytest.approx(0.5 / 100.0)


def test_same_seed_same_profile_other_seed_different():
    x = np.linspace(0.0, 500.0, 5001)
    one = Iso8608Road(road_class="C", seed=11).tracks(x)
    again = Iso8608Road(road_class="C", seed=11).tracks(x)
    other = Iso8608Road(road_class="C", seed=12).tracks(x)
    assert np.array_equal(one[0], again[0])
    assert np.array_equal(one[1], again[1])
    assert not np.allclose(one[0], other[0])
    assert Iso8608Road(road_class="C", seed=11) == Iso8608Road(road_class="C", seed=11)
    assert Iso8608Road(road_class="C", seed=11).seed == 11


def test_flat_before_zero_and_fades_in():
    road = Iso8608Road(road_class="E", seed=1, fade=5.0)
    assert np.all(road.elevation(np.linspace(-50.0, -1e-12, 100)) == 0.0)
    assert road.elevation(0.0) == 0.0
    x = np.linspace(5.0, 30.0, 50)
    assert_allclose(road.elevation(x), road.elevation(x + road.period), rtol=1e-12, atol=1e-15)
    assert np.std(road.elevation(np.linspace(0, 1000, 10_000))) > 0.01
    abrupt = Iso8608Road(road_class="E", seed=1, fade=0.0)
    assert abrupt.elevation(1e-9) == pytest.approx(abrupt.elevation(road.period), abs=1e-9)


@pytest.mark.parametrize("track", ["left", "right"])
def test_slope_is_the_derivative_of_the_elevation(track):
    road = Iso8608Road(road_class="D", seed=2, length=200.0)
    x = np.concatenate([np.linspace(0.01, 7.0, 300), np.linspace(195.0, 205.0, 300)])
    numeric = central_difference(lambda s: road.elevation(s, track=track), x, h=1e-5)
    scale = np.max(np.abs(numeric))
    # cubic spline: truncation h^2 z''' / 6 with h = 1e-5 m, far below 1e-6 of the peak slope
    assert_allclose(road.slope(x, track=track), numeric, atol=1e-6 * scale)


@pytest.mark.parametrize(
    ("kwargs", "text"),
    [
        ({"road_class": "J"}, "'J'"),
        ({"road_class": "C", "seed": -1}, "seed=-1"),
        ({"road_class": "C", "waviness": 0.0}, "waviness=0.0"),
        ({"road_class": "C", "length": -5.0}, "length=-5.0"),
        ({"road_class": "C", "dx": 0.0}, "dx=0.0"),
        ({"road_class": "C", "length": 1.0, "dx": 0.5}, "dx=0.5"),
        ({"road_class": "C", "track_width": 0.0}, "track_width=0.0"),
        ({"road_class": "C", "fade": -1.0}, "fade=-1.0"),
        ({"road_class": "C", "track_mode": "mirror"}, "mirror"),
    ],
)
def test_bad_parameters_are_input_errors(kwargs, text):
    with pytest.raises(InputError, match=text.replace(".", r"\.")):
        Iso8608Road(**kwargs)


def test_bad_psd_arguments_are_input_errors():
    with pytest.raises(InputError, match="> 0"):
        iso8608_psd([0.0, 0.1], "C")
    with pytest.raises(InputError, match="'Z'"):
        class_level("Z")
    with pytest.raises(InputError, match="n_min < n_max"):
        iso8608_variance("C", 1.0, 0.5)
    with pytest.raises(InputError, match="1/\\(2 dx\\)"):
        fit_road_psd(np.zeros(1000), 0.05, n_max=20.0)


def test_profile_equals_scipy_spline_value_and_derivative():
    road = parse_road("iso8608:D,seed=3,length=200,fade=5")
    x = np.concatenate([np.linspace(-2.0, 12.0, 701), np.linspace(150.0, 650.0, 999)])  # wraps
    z, dz = road.profile(x, track="right")
    spline = road._spline("right")
    wrapped = np.mod(np.maximum(x, 0.0), road.length)
    taper, taper_slope = road._taper(x), road._taper_slope(x)
    np.testing.assert_allclose(z, taper * spline(wrapped), rtol=0, atol=1e-15)
    np.testing.assert_allclose(dz, taper * spline(wrapped, 1) + taper_slope * spline(wrapped),
                               rtol=0, atol=1e-13)
    np.testing.assert_allclose(road.elevation(x, track="right"), z, rtol=0, atol=1e-15)
    np.testing.assert_allclose(road.slope(x, track="right"), dz, rtol=0, atol=0)
    # the interval comes from x / spacing, no search: at every breakpoint, and on a run's
    # range (-length, length) that is not folded, it is still scipy's spline
    knots = np.arange(-50, 4001) * road.sample_spacing
    for points in (knots, np.linspace(-150.0, 199.99, 20001)):
        zk, dk = road.profile(points)
        inside = np.maximum(points, 0.0)
        np.testing.assert_allclose(zk, road._taper(points) * road._spline("left")(inside),
                                   rtol=0, atol=1e-15)  # round-off of the polynomials
        np.testing.assert_allclose(
            dk, road._taper(points) * road._spline("left")(inside, 1)
            + road._taper_slope(points) * road._spline("left")(inside), rtol=0, atol=1e-13)
        assert np.all(zk[points < 0.0] == 0.0)
        assert np.all(dk[points < 0.0] == 0.0)
    bump = parse_road("bump+iso8608:C,seed=1")  # a superposition adds its parts' profiles
    zb, db = bump.profile(x)
    np.testing.assert_allclose(zb, bump.elevation(x), rtol=0, atol=1e-15)
    np.testing.assert_allclose(db, bump.slope(x), rtol=0, atol=1e-13)


def test_compiled_profile_loop_gives_the_numpy_paths_numbers(monkeypatch):
    """`roads._sampling` (used once numba is loaded) repeats the numpy Horner path operation
    for operation: the same numbers to the last bit, inside, beyond and before one period,
    at every breakpoint and on both tracks; the numpy path stays what a process without
    numba uses."""
    import ridelab.roads.iso8608 as iso
    from ridelab.roads._sampling import spline_profile

    road = parse_road("iso8608:D,seed=3,length=200,fade=5,tracks=independent")
    knots = np.arange(-50, 4001) * road.sample_spacing
    sets = (np.linspace(-150.0, 199.99, 20001), knots,
            np.concatenate([np.linspace(-2.0, 12.0, 701), np.linspace(150.0, 650.0, 999)]),
            np.array([-450.0, -200.0, 0.0, 200.0, 400.0, 1e6 + 0.3]))
    for track in ("left", "right"):
        spline = road._fast(track)
        for x in sets:
            compiled = spline_profile(spline.c3, spline.c2, spline.c1, spline.c0, spline.h,
                                      road.period, x)
            # the folded positions are the numpy path's own (np.mod where it folds)
            ahead = x >= 0.0
            numpy_path = spline.value_and_slope(np.mod(x[ahead], road.period))
            for got, want in zip(compiled, numpy_path, strict=True):
                np.testing.assert_array_equal(got[ahead], want)  # same operations, same order
            fast = road.profile(x, track=track)
            monkeypatch.setattr(iso, "_COMPILED_FROM", 10**12)  # the numpy path
            slow = road.profile(x, track=track)
            monkeypatch.undo()
            for got, want in zip(fast, slow, strict=True):
                np.testing.assert_array_equal(got, want)
