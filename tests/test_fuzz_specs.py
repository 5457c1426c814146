"""Random road, manoeuvre and controller specs: an answer or an InputError, never a crash."""

from __future__ import annotations

import string

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ridelab
from ridelab.maneuvers import maneuver_inputs
from ridelab.roads import parse_road
from ridelab.simulation import time_grid

KINDS = ["bump", "step", "pothole", "hump", "sine", "chirp", "iso8608", "flat", "file", "warp"]
KEYS = ["height", "length", "start", "depth", "ramp", "amplitude", "wavelength", "seed",
        "tracks", "waviness", "dx", "track", "fade", "wavelength_start", "colour"]
VALUES = st.one_of(st.sampled_from(["-1", "0", "1e9", "nan", "inf", "abc", "", "C", "Z",
                                    "coherent", "left", "3mm", "2km", "1e-12", "1e-310",
                                    "1e308"]),
                   st.floats(-1e3, 1e3).map(lambda v: f"{v:g}"),
                   st.text(string.ascii_letters + string.digits + ".-", max_size=5))


def _attempt(fn, *args, errors=(ridelab.InputError,), **kwargs):
    """(result, None) or (None, the error's message)."""
    try:
        return fn(*args, **kwargs), None
    except errors as exc:
        return None, str(exc)


@st.composite
def specs(draw, kinds, keys):
    kind = draw(st.sampled_from(kinds))
    pairs = draw(st.lists(st.tuples(st.sampled_from(keys), VALUES), max_size=3))
    head = kind if kind != "iso8608" else f"iso8608:{draw(st.sampled_from('ACHQ'))}"
    sep = ":" if ":" not in head else ","
    body = ",".join(f"{k}={v}" for k, v in pairs)
    return head + (sep + body if body else "")


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spec=specs(KINDS, KEYS))
def test_road_specs_parse_or_explain(spec):
    road, message = _attempt(parse_road, spec)
    if message is not None:
        assert message  # one line naming what is wrong
        return
    x = np.linspace(0.0, 50.0, 101)
    assert np.all(np.isfinite(road.elevation(x)))
    assert np.all(np.isfinite(road.slope(x)))


MANEUVERS = ["brake", "accelerate", "step-steer", "sine-steer", "lane-change",
             "brake-in-turn", "drift"]
MKEYS = ["ax", "ay", "angle", "start", "ramp", "hold", "frequency", "cycles", "offset", "lag"]


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spec=specs(MANEUVERS, MKEYS))
def test_maneuver_specs_give_inputs_or_explain(spec):
    man, message = _attempt(maneuver_inputs, spec, time_grid(2.0, 1e-2), speed=20.0, geom=None)
    if message is not None:
        assert message
        return
    assert np.all(np.isfinite(man.ax))
    assert np.all(np.isfinite(man.ay))


FAMILIES = ["passive", "lqr", "hinf", "skyhook", "pid", "smc", "fuzzy", "attitude", "nope"]
CKEYS = ["feedback", "force", "beta", "mode", "c_sky", "kp", "rho", "u_max", "sample_time",
         "body.a", "layout", "colour"]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spec=specs(FAMILIES, CKEYS))
def test_controller_specs_design_or_explain(spec):
    from ridelab.controllers import parse_controller

    car = ridelab.preset("mathworks-quarter")
    ctrl, message = _attempt(parse_controller, spec, car,
                             errors=(ridelab.InputError, ridelab.ComputationError))
    assert message or ctrl is not None


@settings(max_examples=300, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(string.ascii_letters + string.digits + ".,:-+e ", max_size=24))
def test_sweep_values_parse_or_name_the_rule(text):
    from ridelab.sweep import parse_values

    values, message = _attempt(parse_values, text)
    if message is None:
        assert values  # never an empty list
        assert all(isinstance(v, float) and np.isfinite(v) for v in values) or \
            all(isinstance(v, str) and v for v in values)
    else:
        assert "\n" not in message
