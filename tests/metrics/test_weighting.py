"""ISO 2631-1 frequency weightings against the standard's tables: analytic magnitude, continuous
blocks, digital filters and their error, weighting names."""

from __future__ import annotations

import math
from decimal import Decimal

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ridelab.errors import InputError
from ridelab.metrics import comfort, weighting

# Nominal third-octave band centres 0.1 ... 80 Hz (ISO 2631-1:1997 Tables 3 and 4).
BANDS = (0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5,
         3.15, 4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0)

# ISO 2631-1:1997 Table 3, weighting factors x 1000, as printed (strings keep the printed digits).
TABLE3_WK = ("31.2", "48.6", "79.0", "121", "182", "263", "352", "418", "459", "477", "482",
             "484", "494", "531", "631", "804", "967", "1039", "1054", "1036", "988", "902",
             "768", "636", "513", "405", "314", "246", "186", "132")
TABLE3_WD = ("62.4", "97.3", "158", "243", "365", "530", "713", "853", "944", "992", "1011",
             "1008", "968", "890", "776", "642", "512", "409", "323", "253", "212", "161",
             "125", "100", "80.0", "63.2", "49.4", "38.8", "29.5", "21.1")
# Table 3 prints Wd(10 Hz) = 212, a misprint: its neighbours follow the 1/f asymptote of Wd
# (253 x 8/10 = 202, 161 x 12.5/10 = 201) and the Annex A formula gives 201.7.
WD_MISPRINT = {10.0: "202"}

# ISO 2631-1:1997 Table 3 (Wf, 0.02 ... 4 Hz) and Table 4 (Wc, We, Wj): selected points x 1000.
TABLE3_WF = {0.02: "24.2", 0.04: "97.1", 0.063: "267", 0.1: "695", 0.16: "1006", 0.25: "854",
             0.5: "224", 1.0: "23.5", 2.0: "1.55", 4.0: "0.097"}
TABLE4 = {
    "Wc": {0.1: "62.4", 0.5: "843", 1.0: "991", 2.0: "1012", 4.0: "1024", 8.0: "891",
           16.0: "512", 31.5: "256", 80.0: "84.4"},
    "We": {0.1: "62.5", 0.5: "862", 1.0: "880", 2.0: "512", 5.0: "202", 10.0: "100",
           25.0: "39.9", 80.0: "10.5"},
    "Wj": {0.1: "31.0", 0.5: "417", 1.0: "484", 2.0: "482", 5.0: "793", 10.0: "1030",
           31.5: "1001", 80.0: "843"},
}


def _one_printed_unit(printed: str) -> float:
    """One unit in the last printed digit of a table entry (x 1000 scale)."""
    return float(Decimal(1).scaleb(Decimal(printed).as_tuple().exponent))


def _assert_table(name: str, points: dict[float, str]) -> None:
    f = np.array(list(points))
    table = np.array([float(v) for v in points.values()])
    # table rounding: +-1 in the last printed digit (the standard's own evaluation differs from
    # the exact formula by up to 0.7 of a unit, e.g. Wk at 16 Hz: 768.7 printed as 768)
    tol = np.array([_one_printed_unit(v) for v in points.values()])
    got = 1000 * weighting.weighting_magnitude(name, f)
    bad = {float(fi): (t, round(g, 3)) for fi, t, g, e in zip(f, table, got, tol, strict=True)
           if abs(g - t) > e}
    assert not bad, f"{name} differs from the ISO 2631-1 table at {bad}"


def test_wk_reproduces_table3_at_every_band():
    _assert_table("Wk", dict(zip(BANDS, TABLE3_WK, strict=True)))


def test_wd_reproduces_table3_at_every_band():
    points = dict(zip(BANDS, TABLE3_WD, strict=True)) | WD_MISPRINT
    _assert_table("Wd", points)


def test_wk_is_not_the_shifted_table():
    # a public script tabulates Wk three bands too low (0.482 at 0.5 Hz); the standard has
    # 0.418 at 0.5 Hz, 0.482 at 1 Hz and 0.967 at 4 Hz (1.024 at 4 Hz is Wc)
    got = weighting.weighting_magnitude("Wk", [0.5, 1.0, 4.0])
    assert_allclose(got, [0.418, 0.482, 0.967], atol=1e-3)  # table rounding
    assert_allclose(weighting.weighting_magnitude("Wc", 4.0), 1.024, atol=1e-3)  # table rounding


def test_wf_reproduces_table3_points():
    _assert_table("Wf", TABLE3_WF)


@pytest.mark.parametrize("name", ["Wc", "We", "Wj"])
def test_additional_weightings_reproduce_table4_points(name):
    _assert_table(name, TABLE4[name])


@pytest.mark.parametrize("name", weighting.WEIGHTINGS)
def test_transfer_function_equals_analytic_magnitude(name):
    f = np.geomspace(0.01, 1000.0, 60)
    tf = weighting.weighting_tf(name)
    got = np.array([abs(tf(2j * math.pi * fi)) for fi in f])
    assert_allclose(got, weighting.weighting_magnitude(name, f), rtol=1e-9)  # polynomial rounding


@pytest.mark.parametrize("name", weighting.WEIGHTINGS)
def test_statespace_block_frequency_response_equals_analytic(name):
    f = np.geomspace(0.01, 1000.0, 60)
    ss = weighting.weighting_statespace(name)
    got = np.array([ss(2j * math.pi * fi) for fi in f])
    assert_allclose(got, weighting.weighting_response(name, f), rtol=1e-9)  # floating point
    # minimal: two states per second-order section, no pole cancelled by a zero
    assert ss.nstates == len(weighting.weighting_tf(name).den[0][0]) - 1
    gap = np.min(np.abs(ss.poles()[:, None] - ss.zeros()[None, :]))
    assert gap > 1e-3


@pytest.mark.parametrize("name", weighting.WEIGHTINGS)
def test_digital_filter_is_stable(name):
    for fs in (200.0, 1000.0):
        sos = weighting.weighting_filter(name, fs)
        assert sos.shape[1] == 6
        assert max(np.max(np.abs(np.roots(row[3:]))) for row in sos) < 1.0


def _steady_sine_rms(name: str, fs: float, f: float, amplitude: float) -> float:
    settle, periods = 60.0, max(10, round(10 * f))
    t = np.arange(round((settle + periods / f) * fs)) / fs
    a_w = comfort.weighted_signal(amplitude * np.sin(2 * math.pi * f * t), fs, name)
    tail = a_w[-round(periods / f * fs):]
    return float(np.sqrt(np.mean(tail**2)))


@pytest.mark.parametrize("fs", [200.0, 1000.0])
@pytest.mark.parametrize("name", ["Wk", "Wd", "Wc", "We", "Wj"])
def test_sine_through_digital_filter_gives_weighted_rms(name, fs):
    amplitude = 1.7
    for f in (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0, 80.0):
        expected = amplitude / math.sqrt(2) * weighting.weighting_magnitude(name, f)
        got = _steady_sine_rms(name, fs, f, amplitude)
        assert_allclose(got, expected, rtol=1e-2, err_msg=f"{name} {f} Hz")  # 1 % required


def test_sine_through_wf_digital_filter():
    for f in (0.1, 0.2, 0.5, 1.0):
        expected = weighting.weighting_magnitude("Wf", f) / math.sqrt(2)
        assert_allclose(_steady_sine_rms("Wf", 20.0, f, 1.0), expected, rtol=1e-2)  # 1 %


@pytest.mark.parametrize("name", weighting.WEIGHTINGS)
def test_digital_filter_error_at_1khz(name):
    band = (0.02, 4.0) if name == "Wf" else (0.5, 80.0)
    err = weighting.weighting_filter_error(name, 1000.0, f_min=band[0], f_max=band[1])
    assert err.max_error_pct < 0.05  # measured 0.013 % or less; margin for platform rounding
    assert err.max_error_db == pytest.approx(-20 * math.log10(1 - err.max_error_pct / 100),
                                             rel=0.05)  # dB and % of the same deviation


@pytest.mark.parametrize("name", weighting.WEIGHTINGS)
def test_digital_filter_error_at_200hz(name):
    band = (0.02, 4.0) if name == "Wf" else (0.5, 80.0)
    err = weighting.weighting_filter_error(name, 200.0, f_min=band[0], f_max=band[1])
    assert err.max_error_pct < 0.5  # measured 0.37 % (Wj) or less near 0.8 x Nyquist


def test_filter_error_band_is_clipped_below_nyquist():
    err = weighting.weighting_filter_error("Wk", 100.0)
    assert err.f_max == pytest.approx(49.9)
    with pytest.raises(InputError, match="f_min"):
        weighting.weighting_filter_error("Wk", 100.0, f_min=60.0)


@pytest.mark.parametrize("call", [
    lambda: weighting.weighting_tf("Wz"),
    lambda: weighting.weighting_magnitude("Wz", 1.0),
    lambda: weighting.weighting_filter("Wz", 1000.0),
    lambda: comfort.evaluate_comfort(np.zeros(2000), 1000.0, weighting="Wz"),
])
def test_unknown_weighting_raises_input_error(call):
    with pytest.raises(InputError) as info:
        call()
    message = str(info.value)
    assert "'Wz'" in message
    assert "Wk, Wd, Wf, Wc, We, Wj" in message


def test_weighting_name_is_case_insensitive():
    assert weighting.weighting_magnitude("wk", 2.0) == weighting.weighting_magnitude("Wk", 2.0)
