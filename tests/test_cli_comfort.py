"""`ridelab comfort` on CSV files: the ISO 2631-1 metrics and every bad-file answer."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from ridelab.metrics.weighting import weighting_magnitude


def _sine_csv(path, *, f=4.0, amplitude=1.0, fs=500.0, seconds=20.0, extra=False):
    t = np.arange(int(fs * seconds)) / fs
    frame = pd.DataFrame({"time": t, "seat.a": amplitude * np.sin(2 * np.pi * f * t)})
    if extra:
        frame["other"] = 0.0
    frame.to_csv(path, index=False)
    return path


def test_comfort_of_a_sine_is_its_weighted_rms(run_json, tmp_path):
    path = _sine_csv(tmp_path / "s.csv")
    data = run_json("comfort", str(path))
    expected = weighting_magnitude("Wk", np.array([4.0]))[0] / np.sqrt(2)  # ISO 2631-1 eq. 1
    assert data["weighted_rms"] == pytest.approx(expected, rel=0.01)
    # sqrt(2) for a sine; the weighting filter's start-up transient raises the peak a little
    assert data["crest_factor"] == pytest.approx(np.sqrt(2), rel=0.05)
    assert {"weighted_rms", "vdv", "mtvv", "crest_factor", "comfort"} <= set(data)
    assert "uncomfortable" in data["comfort"]


def test_comfort_column_and_weighting_options(run_json, tmp_path):
    path = _sine_csv(tmp_path / "s.csv", f=1.0, extra=True)
    data = run_json("comfort", str(path), "--column", "seat.a", "--weighting", "Wd")
    expected = weighting_magnitude("Wd", np.array([1.0]))[0] / np.sqrt(2)
    assert data["weighted_rms"] == pytest.approx(expected, rel=0.01)


@pytest.mark.parametrize(("make", "args", "needle"), [
    (lambda p: _sine_csv(p, extra=True), (), "--column"),
    (lambda p: _sine_csv(p), ("--column", "head.a"), "head.a"),
    (lambda p: _sine_csv(p), ("--weighting", "Wz"), "Wz"),
    (lambda p: pd.DataFrame({"t": [0, 1], "a": [0, 1]}).to_csv(p, index=False), (), "time"),
    (lambda p: pd.DataFrame({"time": [0, 0.1, 0.3] + [0.4 + 0.1 * i for i in range(20)],
                             "a": np.zeros(23)}).to_csv(p, index=False), (), "uniform"),
    (lambda p: pd.DataFrame({"time": np.arange(20) * 0.01, "a": ["x"] + [0.0] * 19}).to_csv(
        p, index=False), (), "line 2"),
    (lambda p: p.write_bytes(b"\x00\xff\xfe"), (), "s.csv"),
])
def test_bad_comfort_input_exits_2_naming_it(run_cli, tmp_path, make, args, needle):
    path = tmp_path / "s.csv"
    make(path)
    code, out, err = run_cli("comfort", str(path), *args)
    assert code == 2, err
    assert needle in err
    assert out == ""
    assert len(err.strip().splitlines()) == 1


def test_missing_file(run_cli, tmp_path):
    code, _, err = run_cli("comfort", str(tmp_path / "none.csv"))
    assert code == 2
    assert "none.csv" in err


def test_start_option_chooses_the_window_and_both_commands_agree(run_json, tmp_path):
    """`comfort` judges a record after the settling time by default; `--start rest` counts every
    sample. `compare-measured` takes the same rule with the same option, so one file gives one
    VDV in both (measured record: the 200 Hz seat signal of a simulation)."""
    from ridelab.metrics.comfort import evaluate_comfort

    path = _sine_csv(tmp_path / "s.csv", f=4.0, fs=200.0, seconds=10.0)
    a = pd.read_csv(path)["seat.a"].to_numpy()
    for start in ("unknown", "rest"):
        data = run_json("comfort", str(path), "--start", start)
        ref = evaluate_comfort(a, 200.0, start=start)  # the API on the same samples
        # the same computation; the rate comes from the CSV's printed time column (~1e-9)
        assert data["vdv"] == pytest.approx(ref.vdv, rel=1e-7)
        assert data["duration"] == pytest.approx(ref.duration, rel=1e-7)
        both = run_json("compare-measured", "youb-quarter-seat", str(path),
                        "--road", "flat", "--speed", "10", "--start", start)
        assert both["start"] == start
        assert both["measured"]["vdv"] == pytest.approx(data["vdv"], rel=1e-12)
    unknown = run_json("comfort", str(path))
    rest = run_json("comfort", str(path), "--start", "rest")
    assert unknown["duration"] < rest["duration"]  # the settling time left out


def test_bad_start_and_a_record_too_short_for_it_exit_2(run_cli, tmp_path):
    path = _sine_csv(tmp_path / "s.csv", fs=200.0, seconds=2.0)  # shorter than Wk's 3.89 s
    code, out, err = run_cli("comfort", str(path), "--start", "sometimes")
    assert code == 2
    assert "--start" in err
    assert len(err.strip().splitlines()) == 1
    code, out, err = run_cli("compare-measured", "youb-quarter-seat", str(path), "--road",
                             "flat", "--start", "unknown")
    assert code == 2
    assert "s.csv" in err
    assert "settling" in err, err
    assert len(err.strip().splitlines()) == 1
    assert out == ""
    code, out, err = run_cli("compare-measured", "youb-quarter-seat", str(path), "--road",
                             "flat")  # from rest (the default) a 2 s record is judged whole
    assert code == 0, err
