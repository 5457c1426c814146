"""HTML reports: self-contained, every figure embedded; rendered in Chromium when installed."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest

import ridelab
from ridelab.metrics.summary import summarize


@pytest.fixture(scope="module")
def result():
    return ridelab.simulate(ridelab.preset("sedan"), road="iso8608:C,seed=1", duration=4.0)


def test_summary_names_comfort_road_holding_travel_and_actuators(result):
    names = {m.metric for m in summarize(result)}
    assert {"aw.seat.fl.a@Wk", "aw.head.rr.a@Wk", "vdv.seat.fl.a@Wk", "aw.seat.fl.ay@Wd",
            "tire_load_ratio.fl", "lift_off.rr", "travel_used.fl", "mean_power.act.fl",
            "rms.body.a"} <= names


def test_simulation_report_is_self_contained(result, tmp_path, run_cli):
    path = result.report(tmp_path / "r" / "report.html")
    text = path.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>")
    assert "http://" not in text
    assert "https://" not in text
    assert "<script" not in text
    assert len(re.findall(r'src="data:image/png;base64,', text)) >= 4
    assert "m3.z" in text  # the modes table (a seated-mass mode)
    code, _out, err = run_cli("simulate", "mathworks-quarter", "--road", "bump", "--duration",
                             "1", "--report", str(tmp_path / "q.html"), "--json")
    assert code == 0, err
    assert (tmp_path / "q.html").stat().st_size > 20000


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Chromium is not installed")
def test_report_renders_in_headless_chromium(result, tmp_path):
    path = result.report(tmp_path / "report.html")
    shot = tmp_path / "shot.png"
    cmd = ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
           "--no-first-run", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}",
           f"--screenshot={shot}", "--window-size=1200,3000", path.as_uri()]
    subprocess.run(cmd, check=True, capture_output=True, timeout=120)
    assert shot.stat().st_size > 20000
    dom = subprocess.run([*cmd[:-3], "--dump-dom", path.as_uri()], check=True,
                         capture_output=True, text=True, timeout=120).stdout
    assert dom.count("<img") >= 4


def test_report_of_a_run_that_kept_some_outputs(run_cli, tmp_path):
    """A run that kept some outputs draws the groups it has (it exited 2, "name at least one
    signal to plot"); one with none of the usual groups draws its own signals."""
    path = tmp_path / "r.html"
    code, _out, err = run_cli("simulate", "sedan", "--duration", "2", "--outputs",
                              "act.fl.force,seat.fl.a", "--report", str(path))
    assert code == 0, err
    assert "Vertical accelerations" in path.read_text(encoding="utf-8")
    # 40 s: a chunked run, which keeps only the output named (a shorter one computes any)
    res = ridelab.simulate(ridelab.preset("sedan"), duration=40.0, outputs=["wheel.fl.z"])
    assert res.names == ("wheel.fl.z",)
    assert "body.a" not in res
    html = res.report(tmp_path / "w.html").read_text(encoding="utf-8")
    assert "Signals of the run" in html
    assert "Vertical accelerations" not in html
