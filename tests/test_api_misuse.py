"""The Python API refuses an argument of the wrong type with an `InputError` naming the argument,
never a TypeError or AttributeError from inside ridelab (issue 11: a new user's first calls)."""

from __future__ import annotations

import pathlib
import re

import numpy as np
import pytest

import ridelab
from ridelab import analysis
from ridelab.errors import InputError
from ridelab.units import parse_quantity

QUARTER = "mathworks-quarter"


@pytest.fixture(scope="module")
def car():
    return ridelab.preset(QUARTER)


@pytest.fixture(scope="module")
def result(car):
    return ridelab.simulate(car, road="sine:amplitude=0.01,wavelength=10", speed=10.0,
                            duration=1.0)


@pytest.mark.parametrize(("kwargs", "where", "message"), [
    # each used to end in an AttributeError or TypeError from inside simulate
    ({"car": QUARTER}, "car", "ridelab.preset('mathworks-quarter')"),
    ({"car": 5}, "car", "not a Vehicle"),
    ({"car": None}, "car", "not a Vehicle"),
    ({"speed": None}, "speed", "not a speed"),
    ({"speed": True}, "speed", "not a speed"),  # was taken as 1 m/s
    ({"speed": float("nan")}, "speed", "finite number >= 0"),  # said only ">= 0"
    ({"maneuver": 5}, "maneuver", "not a manoeuvre spec"),
    ({"outputs": [5]}, "outputs", "5 is of type int, not a signal name"),
    ({"outputs": 5}, "outputs", "must be a sequence of signal names"),
    ({"linear": "no"}, "linear", "must be True or False"),  # was truthy: a linear run
    ({"duration": True}, "duration", "not a time"),  # was a 1 s run
    ({"dt": True}, "dt", "not a time"),
    ({"x0": np.zeros(3)}, "x0", "the model has 4 states"),  # was numpy's gufunc ValueError
    ({"x0": "abc"}, "x0", "not an array of numbers"),
    ({"x0": np.full(4, np.nan)}, "x0", "must be finite"),  # was "the loop may be unstable"
])
def test_simulate_refuses_a_wrong_argument_type_naming_it(car, kwargs, where, message):
    args = {"car": car, "road": "flat", "speed": 10.0, "duration": 0.5, **kwargs}
    with pytest.raises(InputError, match=re.escape(message)) as info:
        ridelab.simulate(args.pop("car"), **args)
    assert info.value.where == where


def test_simulate_still_takes_numpy_and_string_speeds(car):
    a = ridelab.simulate(car, road="flat", speed=np.float64(20.0), duration=0.1)
    b = ridelab.simulate(car, road="flat", speed="72kmh", duration=0.1)
    assert a.metadata["speed"] == pytest.approx(b.metadata["speed"], rel=1e-12)


@pytest.mark.parametrize(("call", "message"), [
    # one name used to be read letter by letter: "unknown signal 'b'"
    (lambda r: r.metrics("body.a"), "not one str"),
    (lambda r: r.metrics(5), "not one int"),
    (lambda r: r.metrics([5]), "5 is of type int, not a signal name"),
    (lambda r: r.to_pandas("body.a"), "not one str"),
    (lambda r: r.sampled("body.a"), "not one str"),
    (lambda r: r.rms(5), "not a signal name"),
    (lambda r: r.peak(None), "not a signal name"),
])
def test_result_methods_refuse_names_of_the_wrong_type(result, call, message):
    with pytest.raises(InputError, match=message):
        call(result)


def test_result_metrics_of_a_list_still_work(result):
    m = result.metrics(["body.a"])
    assert m["rms"]["body.a"] == pytest.approx(result.rms("body.a"), rel=1e-12)


@pytest.mark.parametrize("method", ["to_csv", "to_parquet", "to_mat", "report", "write"])
@pytest.mark.parametrize("path", [5, None, 1.5])
def test_result_writers_refuse_a_path_that_is_not_a_path(result, tmp_path, monkeypatch, method,
                                                         path):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError, match="not a path"):
        getattr(result, method)(path)
    assert list(tmp_path.iterdir()) == []


def test_result_writers_still_take_str_and_pathlib(result, tmp_path):
    assert result.to_csv(str(tmp_path / "a.csv")).is_file()
    assert result.to_csv(pathlib.Path(tmp_path / "b.csv")).is_file()


@pytest.mark.parametrize("call", [
    lambda: analysis.spectral_rms(QUARTER, "iso8608:C", speed=20.0),
    lambda: analysis.covariance_rms(5, "iso8608:C", speed=20.0),
    lambda: analysis.modes(QUARTER),
    lambda: analysis.modes(None),
    lambda: analysis.frequency_response(QUARTER, "road.z", "body.a", [1.0]),
])
def test_analyses_refuse_a_model_that_is_neither_a_vehicle_nor_a_linear_model(call):
    with pytest.raises(InputError, match="not a Vehicle or a LinearModel") as info:
        call()
    assert info.value.where == "model"


def test_modes_and_frequency_response_take_a_vehicle_as_the_rms_functions_do(car):
    # modes(car) used to raise AttributeError: 'Vehicle' object has no attribute 'assembly'
    lm = car.linear_model()
    assert [m.undamped_hz for m in analysis.modes(car)] == pytest.approx(
        [m.undamped_hz for m in analysis.modes(lm)], rel=1e-12)
    f = [0.5, 1.0, 8.0]
    np.testing.assert_allclose(analysis.frequency_response(car, "road.z", "body.a", f).response,
                               analysis.frequency_response(lm, "road.z", "body.a", f).response,
                               rtol=1e-12)


@pytest.mark.parametrize(("call", "where", "message"), [
    (lambda c: analysis.spectral_rms(c, "iso8608:C", speed=None), "speed", "NoneType"),
    (lambda c: analysis.covariance_rms(c, "iso8608:C", speed=None), "speed", "NoneType"),
    (lambda c: analysis.spectral_rms(c, "iso8608:C", speed=20.0, outputs="body.a"), "outputs",
     "not one string"),  # was "unknown output 'b'"
    (lambda c: analysis.covariance_rms(c, "iso8608:C", speed=20.0, outputs=[1]), "outputs",
     "not an output name"),
    (lambda c: analysis.frequency_response(c, 5, "body.a", [1.0]), "input", "not a signal"),
    (lambda c: analysis.frequency_response(c, "road.z", "body.a", "abc"), "frequency_hz",
     "not a list of numbers"),  # was a ValueError from numpy
])
def test_analyses_refuse_arguments_of_the_wrong_type(car, call, where, message):
    with pytest.raises(InputError, match=message) as info:
        call(car)
    assert info.value.where == where


@pytest.mark.parametrize("value", [None, True, [20.0], {"v": 1}])
def test_parse_quantity_refuses_what_is_neither_a_number_nor_a_string(value):
    with pytest.raises(InputError, match="not a number or a string") as info:
        parse_quantity(value, "speed", name="--speed")  # type: ignore[arg-type]
    assert info.value.where == "--speed"


def test_parse_quantity_takes_numpy_numbers():
    assert parse_quantity(np.float32(2.5), "time") == 2.5
    assert parse_quantity(np.int64(3), "time") == 3.0


@pytest.mark.parametrize(("changes", "message"), [
    (5, "must be a mapping"), ("body.mass=320", "must be a mapping"),
    ({5: 3.0}, "not a dotted file key"),  # each was an AttributeError
])
def test_modified_refuses_changes_that_are_not_a_mapping_of_keys(car, changes, message):
    with pytest.raises(InputError, match=message) as info:
        car.modified(changes)
    assert info.value.where == "changes"


@pytest.mark.parametrize(("path", "message"), [
    (5, "not a path"), (None, "not a path"), ("", "empty path"),  # "'.' is a folder" before
])
def test_load_vehicle_refuses_what_is_not_a_path(path, message):
    with pytest.raises(InputError, match=message) as info:
        ridelab.load_vehicle(path)
    assert info.value.where == "vehicle file"


def test_a_negative_speed_profile_is_named_without_numpy_reprs(car):
    with pytest.raises(InputError, match=r"sample 0 is -1 *$") as info:
        ridelab.simulate(car, duration=0.1, speed=[-1.0] * 101)
    assert "np.float64" not in str(info.value)  # was "sample 0 is np.float64(-1.0)"


@pytest.mark.parametrize(("call", "where"), [
    (lambda r: r.plot("body.a"), "names"),  # was "unknown signal 'b'"
    (lambda r: r.plot(["body.a"], 5), "path"),  # was a TypeError from os.fspath
    (lambda r: r.to_csv("x.csv", rate="x"), "--rate"),  # was a TypeError from math.isfinite
    (lambda r: r.write(".", stem=""), "stem"),  # wrote the hidden files .csv and .json
    (lambda r: r.write(".", stem="a/b"), "stem"),
    (lambda r: r.write(".", stem=5), "stem"),
])
def test_result_plot_and_writers_refuse_wrong_arguments(result, tmp_path, monkeypatch, call,
                                                         where):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError) as info:
        call(result)
    assert info.value.where == where
    assert list(tmp_path.iterdir()) == []


def test_a_numpy_rate_is_a_rate(result, tmp_path):
    assert result.to_csv(tmp_path / "a.csv", rate=np.int64(100)).is_file()


@pytest.mark.parametrize(("args", "message"), [
    ((5, "sedan-car"), r"5 is of type int, not a controller spec"),
    (("lqr", 5), r"5 is of type int, not a Vehicle or a LinearModel"),
])
def test_parse_controller_refuses_what_is_not_a_spec_or_a_model(args, message):
    # both used to end in an AttributeError ('int' object has no attribute 'strip' / 'outputs')
    from ridelab.controllers import parse_controller

    spec, model = args
    car = ridelab.preset("sedan") if model == "sedan-car" else model
    with pytest.raises(ridelab.InputError, match=message):
        parse_controller(spec, car)


@pytest.mark.parametrize("lookup", ["output_index", "input_index"])
def test_a_signal_index_given_for_a_name_is_refused_naming_it(lookup):
    model = ridelab.preset("mathworks-quarter").linear_model()
    with pytest.raises(ridelab.InputError, match=r"5 is of type int: an? (output|input) is "
                                                 r"named by a string"):
        getattr(model, lookup)(5)


def test_a_cg_that_tips_the_car_over_in_ordinary_driving_is_refused():
    """body.cg_height = 5.5 m (0.55 mistyped) on the sedan's 1.56 m track: static rollover at
    1.56 / (2 x 5.5) = 0.14 g, below any road vehicle's; 1.2 m (0.65 g, a van) is accepted."""
    car = ridelab.preset("sedan")
    with pytest.raises(InputError, match=r"body\.cg_height.*5\.5 m over a 1\.56 m track tips "
                                         r"the vehicle over at 0\.14 g"):
        car.modified({"body.cg_height": 5.5})
    assert car.modified({"body.cg_height": 1.2}).params.body.cg_height == 1.2


def test_one_passenger_is_changed_by_its_index():
    """`[[passenger]]` is an array of tables: `passenger.0.body_mass` changes the first one
    only (the front-left occupant of the sedan, 75 -> 90 kg: the static seat loads rise by the
    added seated share); without an index, or beyond the array, the key is refused by name."""
    car = ridelab.preset("sedan")
    heavier = car.modified({"passenger.0.body_mass": 90.0})
    assert heavier.params.raw["passenger"][0]["body_mass"] == 90.0
    assert [p["body_mass"] for p in heavier.params.raw["passenger"][1:]] == \
        [p["body_mass"] for p in car.params.raw["passenger"][1:]]
    assert car.params.raw["passenger"][0]["body_mass"] == 75.0  # the original is unchanged
    def total(p):  # the seated masses and the rigid remainder [kg]
        return sum(p.masses.values()) + p.rigid_mass

    assert total(heavier.params.passengers[0]) == pytest.approx(90.0, rel=1e-12)
    assert [total(p) for p in heavier.params.passengers[1:]] == pytest.approx(
        [total(p) for p in car.params.passengers[1:]], rel=1e-12)
    with pytest.raises(InputError, match=r"'passenger' is an array of tables: name one by its "
                                         r"index, e\.g\. 'passenger\.0\.body_mass'"):
        car.modified({"passenger.body_mass": 90.0})
    with pytest.raises(InputError, match=r"'7' is not an index of the 4 entries"):
        car.modified({"passenger.7.body_mass": 90.0})
