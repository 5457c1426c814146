"""`ridelab simulate` and `ridelab road`: JSON keys, files, bad input."""

from __future__ import annotations

import json

import pandas as pd
import pytest

import ridelab


def test_simulate_json_has_peak_and_rms_of_every_output(run_json):
    data = run_json("simulate", "mathworks-quarter", "--road", "bump:height=0.05",
                    "--speed", "36kmh", "--duration", "2")
    model = ridelab.preset("mathworks-quarter").linear_model()
    assert set(model.outputs) <= set(data["peak"]) == set(data["rms"])
    res = ridelab.simulate(ridelab.preset("mathworks-quarter"),
                                    road="bump:height=0.05", speed=10.0, duration=2.0)
    assert data["peak"]["body.a"] == pytest.approx(res.peak("body.a"), rel=1e-12)
    assert data["files"] == []


def test_simulate_out_writes_csv_and_metrics_json(run_json, tmp_path):
    out = tmp_path / "run"
    data = run_json("simulate", "sedan", "--road", "iso8608:C,seed=1", "--duration", "1",
                    "--out", str(out))
    assert sorted(p.name for p in out.iterdir()) == ["simulation.csv", "simulation.json"]
    frame = pd.read_csv(out / "simulation.csv")
    assert frame.columns[0] == "time"
    assert "seat.fl.a" in frame.columns
    metrics = json.loads((out / "simulation.json").read_text())
    assert metrics["rms"]["head.rr.a"] == pytest.approx(data["rms"]["head.rr.a"])
    assert metrics["metadata"]["road"].startswith("iso8608:C")


@pytest.mark.parametrize(("args", "needle"), [
    (("--road", "iso8608:Q"), "Q"),
    (("--road", "pyramid:height=1"), "pyramid"),
    (("--road", "bump:height=abc"), "abc"),
    (("--road", "bump", "--speed", "-3"), "speed"),
    (("--road", "bump", "--speed", "fast"), "fast"),
    (("--road", "bump", "--duration", "0"), "--duration"),
    (("--road", "bump", "--duration", "-2"), "--duration"),
    (("--road", "bump", "--dt", "0"), "--dt"),
    (("--road", "bump", "--dt", "1kmh"), "kmh"),
    (("--road", "file:/no/such/road.csv"), "road.csv"),
])
def test_bad_simulate_input_exits_2_naming_the_value(run_cli, args, needle, tmp_path):
    out = tmp_path / "never"
    code, stdout, err = run_cli("simulate", "mathworks-quarter", *args, "--out", str(out))
    assert code == 2, err
    assert needle in err
    assert len(err.strip().splitlines()) == 1
    assert stdout == ""
    assert not out.exists()


def test_road_command_writes_a_profile_that_reads_back(run_cli, tmp_path):
    path = tmp_path / "road.csv"
    code, _, err = run_cli("road", "--spec", "iso8608:D,seed=4", "--length", "50",
                           "--dx", "0.1", "--out", str(path))
    assert code == 0, err
    frame = pd.read_csv(path)
    assert list(frame.columns) == ["x", "left", "right"]
    assert frame["x"].iloc[-1] == pytest.approx(50.0)
    code, _, err = run_cli("simulate", "mathworks-quarter", "--road", f"file:{path}",
                           "--duration", "1", "--json")
    assert code == 0, err


def test_road_command_bad_values(run_cli, tmp_path):
    code, _, err = run_cli("road", "--spec", "bump", "--length", "-1", "--out",
                           str(tmp_path / "r.csv"))
    assert code == 2
    assert "--length" in err
    assert not (tmp_path / "r.csv").exists()


def test_simulate_json_carries_the_ride_summary(run_json):
    data = run_json("simulate", "sedan", "--road", "iso8608:C,seed=1", "--duration", "2")
    names = {m["metric"] for m in data["summary"]}
    assert {"aw.seat.fl.a@Wk", "tire_load_ratio.fl", "travel_used.rr"} <= names


def test_a_run_too_long_for_memory_is_refused(run_cli):
    code, _, err = run_cli("simulate", "mathworks-quarter", "--road", "bump", "--duration",
                           "1e9")
    assert code == 2
    assert "steps" in err


def test_outsized_requests_exit_2(run_cli, tmp_path):
    code, _, err = run_cli("road", "--spec", "bump", "--length", "1e9", "--out",
                           str(tmp_path / "r.csv"))
    assert code == 2
    assert "samples" in err
    code, _, err = run_cli("freq", "sedan", "-i", "road.fl.z", "-o", "body.a", "--points",
                           "100000000")
    assert code == 2
    assert "--points" in err


def test_simulate_outputs_option(run_json):
    data = run_json("simulate", "sedan", "--road", "bump", "--duration", "1", "--outputs",
                    "body.a,seat.fl.a")
    assert {"body.a", "seat.fl.a"} <= set(data["peak"])
    assert "head.fl.a" not in data["peak"]


def test_written_files_get_the_usual_permissions(tmp_path):
    import os

    from ridelab.fileio import atomic_write_text

    path = atomic_write_text(tmp_path / "out.txt", "x")
    mask = os.umask(0o022)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask  # not mkstemp's 0600
