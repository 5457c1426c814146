"""The studio's design and answers, without a browser: checks, files, and the numbers against
independent routes (spectral integration, simulation)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import trapezoid

import ridelab
from ridelab.analysis import covariance_rms, output_psd, spectral_rms
from ridelab.controllers.spec import read_spec_file, split_spec
from ridelab.simulation import vehicle_wheels
from ridelab.studio import answers as ans
from ridelab.studio.design import Design, controller_toml, vehicle_toml


@pytest.fixture(scope="module")
def sedan():
    return ridelab.preset("sedan")


def test_typed_values_are_checked_with_ridelabs_rules(sedan):
    d = Design(sedan)
    message = d.set("front.damping", "-5")
    assert message.startswith("front damper [N s/m]: ")
    assert "suspension.front.damping" in message
    assert "greater than or equal to 0" in message
    assert "is not a number" in d.set("rear.stiffness", "stiff")
    assert "must be > 0" in d.set("speed", "0")
    assert "unit 'kg'" in d.set("speed", "3kg")
    assert "between 30" not in d.set("passenger.0.body_mass", "120")  # within the file's rule
    assert "less than or equal to 200" in d.set("passenger.1.body_mass", "250")
    assert "must be one of" in d.set("road_class", "Z")
    assert "strictly between 0 and 1" in d.set("hinf.beta", "1")
    assert d.changes() == {"passenger": d.changes()["passenger"]}  # only the good value kept
    assert d.set("speed", "72kmh") == ""
    assert d.speed == pytest.approx(20.0)


def test_the_settings_make_the_vehicle_and_the_controller(sedan):
    d = Design(sedan)
    assert d.vehicle() is sedan  # nothing changed: the vehicle itself
    for name, value in (("front.damping", "2000"), ("rear.anti_roll_bar", "9000"),
                        ("front.tire_stiffness", "210000"), ("passenger.3.seated", False),
                        ("passenger.0.body_mass", "90")):
        assert d.set(name, value) == ""
    car = d.vehicle()
    fl, rl = car.params.corners[0], car.params.corners[2]
    assert fl.suspension.damping == 2000.0
    assert rl.suspension.damping == 1600.0
    assert rl.suspension.anti_roll_bar == 9000.0
    assert fl.tire.stiffness == 210000.0
    assert [p.params.seat for p in car.params.passengers] == ["fl", "fr", "rl"]
    # Kruczek & Stribrsky (2004), sec. IV-A: a 90 kg passenger's seated mass is 56 kg
    assert car.params.passengers[0].masses["m3"] == 56.0
    assert d.controller() == "passive"
    d.set("controller", "hinf")
    d.set("hinf.beta", "0.3")
    assert d.controller() == "hinf:beta=0.3,method=bisection"
    d.set("controller", "lqr")
    family, pairs = split_spec(d.controller())
    assert family == "lqr"
    assert pairs["susp.rr.travel"] == "1000"
    assert pairs["tire.fl.defl"] == "10000"
    d.set("controller", "skyhook")
    assert {c.suspension.actuator for c in d.vehicle().params.corners} == {"semi-active"}
    quarter = Design(ridelab.preset("mathworks-quarter").modified({"suspension.actuator": "none"}))
    quarter.set("controller", "lqr")
    assert "force actuators" in quarter.needs_actuators()


def test_saved_files_read_back_as_the_same_design(sedan, tmp_path):
    d = Design(sedan)
    d.set("front.damping", "2100")
    d.set("passenger.2.body_mass", "55")
    path = tmp_path / "design.toml"
    path.write_text(vehicle_toml(d.vehicle()), encoding="utf-8")
    back = ridelab.load_vehicle(path)
    for m in "ABCD":
        np.testing.assert_array_equal(getattr(back.linear_model(), m),
                                      getattr(d.vehicle().linear_model(), m))
    d.set("controller", "lqr")
    d.set("lqr.force", "2e-8")
    spec = tmp_path / "controller.toml"
    spec.write_text(controller_toml(d.controller()), encoding="utf-8")
    family, pairs = read_spec_file(str(spec))
    want_family, want = split_spec(d.controller())
    assert family == want_family
    assert {k: float(v) if k != "feedback" else v for k, v in pairs.items()} == \
        {k: float(v) if k != "feedback" else v for k, v in want.items()}


def test_comfort_table_agrees_with_spectral_integration(sedan):
    res = ans.random_answers(sedan, "passive", road="iso8608:C", speed=20.0)
    seats = [p.params.seat for p in sedan.params.passengers]
    weights = {f"{w}.{s}.a": "Wk" for s in seats for w in ("seat", "head")}
    spectral = spectral_rms(sedan, "iso8608:C", speed=20.0, weighting=weights, outputs=[])
    for row in res.comfort.rows:
        # covariance and spectral RMS agree within 0.7 % on the ISO band (covariance module)
        assert row["seat_aw"] == pytest.approx(spectral[f"seat.{row['seat']}.a@Wk"], rel=7e-3)
        assert row["head_aw"] == pytest.approx(spectral[f"head.{row['seat']}.a@Wk"], rel=7e-3)
        assert row["seat_comfort"] == ridelab.metrics.comfort.comfort_label(row["seat_aw"])
    # ISO 2631-1 Annex C: 0.315 to 0.63 m/s^2 is "a little uncomfortable"
    assert res.comfort.rows[0]["seat_comfort"].startswith("a little uncomfortable")
    assert "4 passengers" in repr(res.comfort)
    assert "<table" in res.comfort._repr_html_()
    assert list(res.comfort.to_pandas().columns)[:3] == ["seat", "body_mass", "seat_aw"]


def test_mean_actuator_power_by_covariance_matches_a_simulation(sedan):
    spec = "lqr:feedback=state"
    res = ans.random_answers(sedan, spec, road="iso8608:C", speed=20.0)
    ctrl = ans.design_controller(sedan, spec)
    run = ridelab.simulate(sedan, road="iso8608:C,seed=1,length=4000", speed=20.0,
                           duration=190.0, controller=ctrl, linear=True,
                           outputs=["act.fl.force", "act.fl.velocity", "susp.fl.travel"])
    power = float(np.mean(run["act.fl.force"] * run["act.fl.velocity"]))  # conventions.md
    corner = res.corners[0]
    # the simulation's controller is discrete (1 ms hold) and its record 190 s of one road:
    # seeds 1-3 came 3-6 % from the covariance values here
    assert corner["act_power"] == pytest.approx(power, rel=0.08)
    assert corner["act_force"] == pytest.approx(run.rms("act.fl.force"), rel=0.08)
    assert corner["travel"] == pytest.approx(run.rms("susp.fl.travel"), rel=0.08)
    assert corner["act_power"] > 0  # an active suspension on a rough road takes energy


def test_output_psd_integrates_to_the_covariance_rms(sedan):
    psd = output_psd(sedan, "iso8608:C", speed=20.0, outputs=["seat.fl.a"],
                     weighting={"seat.fl.a": "Wk"}, points=4001)
    cov = covariance_rms(sedan, "iso8608:C", speed=20.0, outputs=["seat.fl.a"],
                         weighting={"seat.fl.a": "Wk"})
    for key in ("seat.fl.a", "seat.fl.a@Wk"):
        var = trapezoid(psd.psd[key], psd.frequency_hz)
        assert np.sqrt(var) == pytest.approx(cov[key], rel=7e-3)  # as above: 0.7 % on ISO band
    with pytest.raises(ridelab.InputError, match="points"):
        output_psd(sedan, "iso8608:C", speed=20.0, points=1)


def test_the_quick_sweep_holds_the_design_itself(sedan):
    sweep = ans.quick_sweep(sedan, "passive", road="iso8608:C", speed=20.0)
    assert len(sweep.designs) == 25
    centre = ans.sweep_centre(sweep, sedan)
    res = ans.random_answers(sedan, "passive", road="iso8608:C", speed=20.0)
    # the sweep's batched covariance and covariance_rms are two exact methods; the seat's RMS
    # moves by up to 4e-9 for a relative 1e-15 change of A (the stack's conditioning)
    assert centre["seat.fl.a@Wk"] == pytest.approx(res.comfort.rows[0]["seat_aw"], rel=2e-8)
    assert centre["tire.fl.load"] == pytest.approx(res.corners[0]["tire_load"], rel=2e-8)
    with pytest.raises(ridelab.InputError, match="linear controller"):
        ans.quick_sweep(sedan, "skyhook", road="iso8608:C", speed=20.0)


def test_spectral_route_for_other_waviness(sedan):
    d = Design(sedan)
    assert d.set("waviness", "2.5") == ""
    assert d.road == "iso8608:C,waviness=2.5"
    res = ans.random_answers(d.vehicle(), "passive", road=d.road, speed=d.speed)
    want = spectral_rms(sedan, d.road, speed=20.0, weighting={"seat.fl.a": "Wk"},
                        outputs=[], wheels=vehicle_wheels(sedan))
    assert res.method == "spectral"
    assert res.comfort.rows[0]["seat_aw"] == pytest.approx(want["seat.fl.a@Wk"], rel=1e-9)


@pytest.mark.parametrize(("args", "what"), [
    (["no-such-car.toml"], "no such vehicle file"),
    (["sedan", "--host", "example.org"], "--host"),
    (["sedan", "--port", "70000"], "--port"),
])
def test_studio_command_refuses_bad_input(run_cli, args, what):
    pytest.importorskip("panel")
    code, out, err = run_cli("studio", *args, "--no-browser")
    assert code == 2
    assert out == ""
    assert what in err
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


def test_the_report_and_the_files_of_a_session(sedan, tmp_path):
    pytest.importorskip("panel")
    from ridelab.studio.app import Studio

    studio = Studio(sedan)  # outside a server: every stage runs at once
    studio.knobs["front.damping"].text.value = "2200"
    assert studio.design.values["front.damping"] == 2200.0
    assert "data-generation=\"2\"" in studio.comfort.object
    text = studio._report_file().getvalue().decode("utf-8")
    assert "ridelab studio" in text
    assert text.count("data:image/png;base64,") >= 3  # responses, bump, front
    assert "suspension.front.damping" in text
    path = tmp_path / "design.toml"
    path.write_bytes(studio._vehicle_file().getvalue())
    assert ridelab.load_vehicle(path).params.corners[0].suspension.damping == 2200.0
    studio.knobs["front.damping"].text.value = "-1"
    assert "greater than or equal to 0" in studio.knobs["front.damping"].message.object
    assert studio.design.values["front.damping"] == 2200.0
    studio.knobs["controller"].value = "skyhook"
    assert "simulation" in studio.comfort.object
    assert "not for skyhook" in studio.front_note.object


def test_random_answers_refuse_a_road_without_a_spectrum(sedan):
    # a bump or flat road has no waviness: it used to end in an AttributeError
    with pytest.raises(ridelab.InputError, match=r"road 'bump.*ISO 8608 random road"):
        ans.random_answers(sedan, "passive", road="bump:height=0.05,length=2", speed=20.0)


def test_random_rms_weighting_must_be_a_mapping(sedan):
    # weighting=True used to end in an AttributeError deep in the case set-up
    with pytest.raises(ridelab.InputError, match="weighting=True must map output names"):
        spectral_rms(sedan, "iso8608:C", speed=20.0, weighting=True)
