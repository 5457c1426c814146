"""The modules that used to read signal names ask the catalogue, and agree with the names.

The names' layout (`docs/nomenclature.md`) is the independent reference here: each test reads
the names itself (regular expressions written out below) and checks that the catalogue query
that replaced the parsing picks the same signals.
"""

from __future__ import annotations

import re

import pytest

import ridelab
from ridelab.analysis import modes
from ridelab.catalogue import describe
from ridelab.controllers import closed_loop, parse_controller
from ridelab.fmu import EXOGENOUS_PREFIXES, FmuModel
from ridelab.maneuvers.road_plane import GRIP_QUANTITIES, PLANE_CATALOGUE, PLANE_SIGNALS
from ridelab.network.modes import network_modes
from ridelab.params import preset_names
from ridelab.study.objectives import parse_objective

TIRE_LOAD = re.compile(r"^tire(\.[a-z]+)?\.load$")


@pytest.mark.parametrize("name", preset_names())
def test_lift_off_reads_the_tyre_loads(name):
    model = ridelab.preset(name).simulation_model()
    lift_off = parse_objective("lift_off", "simulate")
    expected = [n for n in model.outputs if TIRE_LOAD.match(n)]
    assert expected  # every preset has a tyre
    assert lift_off.outputs(model.outputs, model.catalogue) == expected
    assert lift_off.outputs(model.outputs) == expected  # the names read, without a catalogue


def test_the_fmu_splits_inputs_as_the_simulation_does():
    assert EXOGENOUS_PREFIXES == ("road.", "load.")  # the FMU's documented contract
    quarter = ridelab.preset("mathworks-quarter")
    loop = closed_loop(quarter.linear_model(), parse_controller("lqr", quarter))
    for model in (ridelab.preset("sedan").linear_model(), loop):  # roads, loads, actuators
        fmu = FmuModel(model, 1e-3, model.outputs[:3])
        assert fmu.exogenous == tuple(u for u in model.inputs if u.startswith(("road.", "load.")))
        assert fmu.held == tuple(u for u in model.inputs if u.startswith("act."))
        assert set(fmu.exogenous) == set(model.catalogue.exogenous())


def test_the_road_plane_states_its_signals():
    assert frozenset(PLANE_CATALOGUE) == PLANE_SIGNALS
    for name, sig in PLANE_CATALOGUE.items():
        read = describe(name)
        assert (sig.name, sig.quantity, sig.corner) == (name, read.quantity, read.corner)
        unit = {"steer.rate": "rad/s", "steer.moment": "N m", "driver.torque": "N m",
                "yaw_rate": "rad/s", "lat.a": "m/s^2", "lat.v": "m/s", "lat.y": "m",
                "grip.used": "-"}.get(name)
        if unit is None:
            angle = name in ("steer.delta", "steer.sw_angle", "yaw", "sideslip") or \
                name.endswith(".slip")
            unit = "rad" if angle else "N"
        assert sig.unit == unit, name
    grip = sorted(n for n, s in PLANE_CATALOGUE.items() if s.quantity in GRIP_QUANTITIES)
    assert grip == sorted(["grip.capacity", "grip.used",
                           *(f"tire.{c}.grip" for c in ("fl", "fr", "rl", "rr"))])


def test_a_models_summary_shows_its_modes_without_the_analysis_package():
    car = ridelab.preset("sedan")
    lm = car.linear_model()
    found = network_modes(lm)
    assert found == modes(car) == modes(lm)
    assert repr(lm).endswith(f"; {len(found)} modes {found[0].undamped_hz:.3g}-"
                             f"{found[-1].undamped_hz:.3g} Hz)")
    assert "<table" in lm._repr_html_()
