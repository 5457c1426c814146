"""Vehicle files: every bad case answered with exit code 2 and one line naming the key."""

from __future__ import annotations

import copy
import string

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ridelab
from ridelab.params import preset_names, seated_mass
from vehicles import preset_dict, write_toml


def _bad(raw_change, name="sedan"):
    raw = copy.deepcopy(preset_dict(name))
    raw_change(raw)
    return raw


BAD_CASES = {
    "unknown top-level key": (lambda r: r.update(colour="red"), "colour"),
    "unknown key in section": (lambda r: r["body"].update(mas=1.0), "body.mas"),
    "unknown corner sub-table": (lambda r: r["suspension"].update(middle={"stiffness": 1.0}),
                                 "suspension.middle"),
    "wrong type": (lambda r: r["body"].update(mass="heavy"), "body.mass"),
    "bool for a number": (lambda r: r["body"].update(mass=True), "body.mass"),
    "missing required key": (lambda r: r["wheel"]["front"].pop("mass"), "[wheel.front]"),
    "missing section": (lambda r: r.pop("tire"), "[tire]"),
    "non-positive mass": (lambda r: r["body"].update(mass=0.0), "body.mass"),
    "negative stiffness": (lambda r: r["suspension"]["rear"].update(stiffness=-5.0),
                           "suspension.rear.stiffness"),
    "negative damping at a corner": (lambda r: r["suspension"].update(fl={"damping": -1.0}),
                                     "suspension.fl.damping"),
    "unknown model": (lambda r: r.update(model="tricycle"), "model"),
    "unknown actuator": (lambda r: r["suspension"]["front"].update(actuator="magic"),
                         "suspension.front.actuator"),
    "semi-active without bounds": (lambda r: r["suspension"]["front"].update(
        actuator="semi-active"), "damping_min"),
    "passenger outside footprint": (lambda r: r["passenger"][0].update(position=[2.5, 0.0]),
                                    "passenger[0].position"),
    "passenger beside the car": (lambda r: r["passenger"][1].update(position=[0.0, -0.9]),
                                 "passenger[1].position"),
    "passenger mass out of range": (lambda r: r["passenger"][2].update(body_mass=500.0),
                                    "passenger[2].body_mass"),
    "two passengers on one seat": (lambda r: r["passenger"][3].update(seat="fl"),
                                   "passenger[3].seat"),
    "passenger not a table": (lambda r: r.update(passenger=3), "passenger"),
    "nan value": (lambda r: r["body"].update(mass=float("nan")), "body.mass"),
    "geometry missing": (lambda r: r["geometry"].pop("cg_to_front_axle"),
                         "geometry.cg_to_front_axle"),
    "body too high to stand": (lambda r: r["body"].update(cg_height=8.0), "body.cg_height"),
    "different bars on one axle": (lambda r: r["suspension"].update(
        fr={"anti_roll_bar": 100.0}), "anti_roll_bar"),
    "front roll centre above the CG": (lambda r: r["geometry"].update(
        roll_center_height_front=0.6), "geometry.roll_center_height_front"),
    "rear roll centre at the CG": (lambda r: r["geometry"].update(
        roll_center_height_rear=0.55), "geometry.roll_center_height_rear"),
    "pitch centre above the CG": (lambda r: r["geometry"].update(pitch_center_height=0.9),
                                  "geometry.pitch_center_height"),
    "CG lowered below a roll centre": (lambda r: r["body"].update(cg_height=0.08),
                                       "geometry.roll_center_height_rear"),
    "half-roll key in a full car": (lambda r: r["geometry"].update(roll_center_height=0.1),
                                    "geometry.roll_center_height"),
}


@pytest.mark.parametrize("case", sorted(BAD_CASES))
def test_bad_vehicle_file_gives_exit_2_and_one_line_naming_the_key(case, tmp_path, run_cli):
    change, key = BAD_CASES[case]
    path = write_toml(tmp_path / "car.toml", _bad(change))
    code, out, err = run_cli("modes", str(path))
    assert code == 2, err
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert str(path) in lines[0]
    assert key in lines[0]


def test_missing_file_and_unparsable_file(tmp_path, run_cli):
    code, _, err = run_cli("modes", str(tmp_path / "absent.toml"))
    assert code == 2
    assert "absent.toml" in err
    assert "no such vehicle file" in err
    broken = tmp_path / "broken.toml"
    broken.write_text("[body\nmass = 3\n", encoding="utf-8")
    code, _, err = run_cli("modes", str(broken))
    assert code == 2
    assert "not valid TOML" in err
    assert "line 1" in err
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    code, _, err = run_cli("modes", str(binary))
    assert code == 2
    assert "binary.toml" in err


def test_quarter_passenger_must_sit_on_the_single_point():
    raw = preset_dict("mathworks-quarter")
    raw["passenger"] = [{"seat": "driver", "position": [0.1, 0.0]}]
    with pytest.raises(ridelab.InputError, match=r"passenger\[0\]\.position.*footprint"):
        ridelab.Vehicle(ridelab.params.parse_vehicle(raw))


def test_seated_mass_rule_reproduces_the_paper_and_extends_linearly():
    assert [seated_mass(m) for m in (55.0, 75.0, 90.0)] == [30.0, 45.0, 56.0]
    assert seated_mass(65.0) == pytest.approx(37.5)  # halfway between 30 and 45
    assert seated_mass(45.0) == pytest.approx(30.0 - 10 * 0.75)
    assert seated_mass(105.0) == pytest.approx(56.0 + 15 * 11 / 15)


def test_every_preset_loads_cites_a_source_and_init_writes_it(tmp_path, run_cli):
    for name in preset_names():
        car = ridelab.preset(name)
        assert len(car.params.source) > 40, name
        target = tmp_path / f"{name}.toml"
        assert run_cli("init", "--preset", name, str(target))[0] == 0
        again = ridelab.load_vehicle(target)
        assert again.params.corners == car.params.corners
    code, _, err = run_cli("init", "--preset", "sedan", str(tmp_path / "sedan.toml"))
    assert code == 2
    assert "exists" in err
    code, _, err = run_cli("init", "--preset", "limousine", str(tmp_path / "x.toml"))
    assert code == 2
    assert "limousine" in err


def _mutations():
    keys = st.text(string.ascii_lowercase + "_.", min_size=1, max_size=12)
    values = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6),
                       st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8),
                       st.lists(st.floats(-5, 5), max_size=3),
                       st.dictionaries(st.text(string.ascii_lowercase, min_size=1,
                                               max_size=6), st.floats(-1e5, 1e5),
                                       max_size=3))
    return st.lists(st.tuples(st.sampled_from(["set", "delete", "truncate"]),
                              st.lists(keys, min_size=1, max_size=3), values),
                    min_size=1, max_size=4)


def _apply(raw: dict, mutations) -> dict:
    for action, path, value in mutations:
        node = raw
        for key in path[:-1]:
            nxt = node.get(key) if isinstance(node, dict) else None
            if not isinstance(nxt, dict):
                break
            node = nxt
        if not isinstance(node, dict):
            continue
        if action == "set":
            node[path[-1]] = value
        elif action == "delete" and node:
            node.pop(sorted(node)[len(path[-1]) % len(node)])
    return raw


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                   HealthCheck.function_scoped_fixture])
@given(base=st.sampled_from(["sedan", "mathworks-quarter", "youb-quarter-seat"]),
       mutations=_mutations(), cut=st.floats(0.0, 1.0), truncate=st.booleans())
def test_malformed_vehicle_files_never_give_a_traceback(base, mutations, cut, truncate,
                                                        tmp_path_factory, run_cli):
    raw = _apply(copy.deepcopy(preset_dict(base)), mutations)
    path = tmp_path_factory.mktemp("fuzz") / "car.toml"
    try:
        write_toml(path, raw)
    except (TypeError, ValueError):
        return
    if truncate:
        text = path.read_text(encoding="utf-8")
        path.write_text(text[: int(cut * len(text))], encoding="utf-8")
    code, _, err = run_cli("modes", str(path), "--json")
    assert code in (0, 2), err
    assert "Traceback" not in err
    if code == 2:
        assert len(err.strip().splitlines()) == 1, err


def test_modified_refuses_a_key_that_more_specific_tables_override():
    car = ridelab.preset("sedan")  # gives suspension.front.damping and suspension.rear.damping
    with pytest.raises(ridelab.InputError, match=r"suspension\.front\.damping, "
                                                 r"suspension\.rear\.damping override it"):
        car.modified({"suspension.damping": 3000.0})
    changed = car.modified({"suspension.front.damping": 3000.0})
    assert {c.name: c.suspension.damping for c in changed.params.corners}["fl"] == 3000.0
    # a base value that still reaches some corners is fine: here the rear ones
    raw = preset_dict("sedan")
    raw["suspension"]["damping"] = raw["suspension"]["rear"].pop("damping")
    partial = ridelab.Vehicle(ridelab.params.parse_vehicle(raw, where="test"))
    damping = {c.name: c.suspension.damping
               for c in partial.modified({"suspension.damping": 2500.0}).params.corners}
    assert damping == {"fl": 1600.0, "fr": 1600.0, "rl": 2500.0, "rr": 2500.0}


@pytest.mark.parametrize(("model", "geometry", "key"), [
    ("half-pitch", {"cg_to_front_axle": 1.2, "cg_to_rear_axle": 1.5, "track": 1.5},
     "geometry.track"),
    ("half-roll", {"track": 1.5, "roll_center_height_front": 0.1},
     "geometry.roll_center_height_front"),
    ("half-roll", {"track": 1.5, "roll_center_height": 0.7}, "geometry.roll_center_height"),
    ("half-pitch", {"cg_to_front_axle": 1.2, "cg_to_rear_axle": 1.5,
                    "pitch_center_height": 0.6}, "geometry.pitch_center_height"),
])
def test_half_car_geometry_that_does_nothing_or_is_not_a_car_is_refused(
        model, geometry, key, tmp_path, run_cli):
    raw = {"model": model, "body": {"mass": 700.0, "cg_height": 0.55}, "geometry": geometry,
           "suspension": {"stiffness": 25000.0, "damping": 1500.0}, "wheel": {"mass": 40.0},
           "tire": {"stiffness": 200000.0}}
    code, out, err = run_cli("modes", str(write_toml(tmp_path / "car.toml", raw)))
    assert code == 2, err
    assert out == ""
    assert len(err.strip().splitlines()) == 1
    assert key in err
    assert "car.toml" in err
@pytest.mark.parametrize("actuator", ["none", "force", "velocity", "semi-active"])
def test_actuator_specific_keys_apply_only_to_their_actuators(actuator):
    from ridelab.params.schema import ACTUATOR_KEYS

    for key, kinds in ACTUATOR_KEYS.items():
        raw = preset_dict("mathworks-quarter")
        sp = raw["suspension"]
        sp["actuator"] = actuator
        if actuator == "semi-active":
            sp.update({"damping_min": 300.0, "damping_max": 4000.0})
        sp[key] = 0.05 if key != "damping_max" else 5000.0
        if actuator in kinds:
            ridelab.params.parse_vehicle(raw, where="car.toml")
        else:  # e.g. velocity_limit with actuator "none": it would be ignored
            with pytest.raises(ridelab.InputError, match=rf"car.toml: key 'suspension\.{key}': "
                                                         rf"{key} applies only to actuator"):
                ridelab.params.parse_vehicle(raw, where="car.toml")


def test_modified_checks_the_changed_values_as_a_file_would():
    """`Vehicle.modified` checks the magnitudes of the changed keys only (the rest was checked
    when the vehicle was read): the same refusals as the whole file's check, the same vehicle."""
    import numpy as np

    import ridelab
    from ridelab.errors import InputError
    from ridelab.params.vehicle import parse_vehicle

    car = ridelab.preset("sedan")
    for change in ({"body.mass": 1e-9}, {"suspension.front.damping": 1e11},
                   {"suspension.rear": {**car.params.raw["suspension"]["rear"],
                                        "stiffness": 1e13}}):
        with pytest.raises(InputError, match="outside the range"):
            car.modified(change)
    changed = car.modified({"suspension.front.damping": 2100.0, "body.mass": 1700.0})
    raw = {**car.params.raw, "body": {**car.params.raw["body"], "mass": 1700.0}}
    raw["suspension"] = {**raw["suspension"],
                         "front": {**raw["suspension"]["front"], "damping": 2100.0}}
    whole = parse_vehicle(raw, where="edited")  # every magnitude checked
    a, b = changed.linear_model(), ridelab.Vehicle(whole).linear_model()
    np.testing.assert_array_equal(a.A, b.A)
    np.testing.assert_array_equal(a.B, b.B)
