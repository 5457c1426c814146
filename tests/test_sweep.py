"""Design sweeps: value parsing, the grid, the Pareto front against its definition, and a
damping sweep of the quarter car against the closed-form random-road variances."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import ridelab
from closed_forms import KS, KT, MS, MU, quarter_car_variances, white_velocity_intensity
from ridelab.cli import main
from ridelab.sweep import design_grid, pareto_front, parse_values, sweep_rms

WIDE = (1e-5, 1e3)  # cycles/m: nearly white road velocity, where the closed forms hold


def test_values_ranges_lists_and_words():
    assert parse_values("500:3000:6") == [500.0, 1000.0, 1500.0, 2000.0, 2500.0, 3000.0]
    assert parse_values("1, 2.5,4") == [1.0, 2.5, 4.0]
    assert parse_values("force,none") == ["force", "none"]
    assert parse_values("7") == [7.0]


@pytest.mark.parametrize(("text", "needle"), [
    ("", "no values"), ("1:2", "start:stop:count"), ("1:2:1", ">= 2"), ("1:2:x", ">= 2"),
    ("1:2:2.5", ">= 2"), ("a:2:3", "not a number"), ("1,,2", "empty item"),
    ("1,force", "mixes"), ("1:inf:3", "finite"), ("1:2:3,4", "start:stop:count"),
])
def test_bad_values_name_the_rule(text, needle):
    with pytest.raises(ridelab.InputError, match=needle):
        parse_values(text)


def test_grid_is_every_combination_last_fastest_and_bounded():
    grid = design_grid({"a": [1, 2], "b": ["x", "y", "z"]})
    assert grid[:4] == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 1, "b": "z"},
                        {"a": 2, "b": "x"}]
    assert len(grid) == 6
    with pytest.raises(ridelab.InputError, match="more than"):
        design_grid({"a": list(range(1000)), "b": list(range(1000))})
    with pytest.raises(ridelab.InputError, match="at least one parameter"):
        design_grid({})


def _dominated_by_definition(s: np.ndarray) -> np.ndarray:
    n = len(s)
    front = np.zeros(n, bool)
    for i in range(n):
        if not np.all(np.isfinite(s[i])):
            continue
        front[i] = not any(np.all(np.isfinite(s[j])) and np.all(s[j] <= s[i])
                           and np.any(s[j] < s[i]) for j in range(n) if j != i)
    return front


@pytest.mark.parametrize("seed", range(5))
def test_pareto_front_equals_its_definition(seed):
    rng = np.random.default_rng(seed)
    s = rng.integers(0, 6, size=(60, 3)).astype(float)  # many ties and duplicates
    s[rng.integers(0, 60, 5), rng.integers(0, 3, 5)] = np.nan  # failed designs
    np.testing.assert_array_equal(pareto_front(s), _dominated_by_definition(s))


def test_damping_sweep_of_the_quarter_car_equals_the_closed_forms():
    car = ridelab.preset("mathworks-quarter").modified({"suspension.actuator": "none"})
    dampings = parse_values("300:3000:28")
    res = sweep_rms(car, {"suspension.damping": dampings}, speed=20.0, band=WIDE,
                    objectives=["body.a", "susp.travel", "tire.defl"])
    q = white_velocity_intensity("C", 20.0)
    for design in res.designs:
        expected = quarter_car_variances(q, cs=design["suspension.damping"])
        # the band edges and the tyre's missing tail: below 1e-4 of each variance
        assert design["body.a"] == pytest.approx(math.sqrt(expected["body.a"]), rel=1e-4)
        assert design["susp.travel"] == pytest.approx(math.sqrt(expected["susp.travel"]),
                                                      rel=1e-4)
    # comfort is best at c = k sqrt((m_s + m_u) / k_t) (d var / dc = 0), road holding softer
    optimum = KS * math.sqrt((MS + MU) / KT)  # 696 N s/m
    assert abs(res.best("body.a")["suspension.damping"] - optimum) <= 50.0  # the grid step
    # softer is smoother but travels more: every design is on the (body.a, travel) front
    assert all(d["pareto"] for d in res.designs if d["suspension.damping"] >= optimum)
    front = res.front()
    assert [d["body.a"] for d in front] == sorted(d["body.a"] for d in front)


def test_failed_designs_keep_their_reason_and_leave_the_front():
    car = ridelab.preset("mathworks-quarter")
    res = sweep_rms(car, {"suspension.damping": [1000.0, -5.0, 2000.0]},
                    objectives=["body.a", "tire.load"])
    bad = res.designs[1]
    assert math.isnan(bad["body.a"])
    assert not bad["pareto"]
    assert "damping" in bad["error"]
    assert res.metadata["failed"] == 1
    assert res.to_dict()["designs"][1]["body.a"] is None  # JSON has no NaN


def test_a_linear_controller_is_designed_for_every_design():
    car = ridelab.preset("mathworks-quarter")
    res = sweep_rms(car, {"suspension.damping": [800.0, 1600.0]}, controller="lqr",
                    objectives=["body.a", "tire.load"])
    passive = sweep_rms(car, {"suspension.damping": [800.0, 1600.0]},
                        objectives=["body.a", "tire.load"])
    for active, base in zip(res.designs, passive.designs, strict=True):
        assert active["error"] == ""
        assert active["body.a"] < base["body.a"]  # the comfort-weighted LQR is smoother
    with pytest.raises(ridelab.InputError, match="nonlinear"):
        sweep_rms(car, {"suspension.damping": [800.0]}, controller="pid",
                  objectives=["body.a"])


def test_cli_sweep_json_files_and_bad_input(tmp_path, capsys):
    csv, png, html = tmp_path / "s.csv", tmp_path / "s.png", tmp_path / "s.html"
    code = main(["sweep", "mathworks-quarter", "--set", "suspension.damping=500:2500:5",
                 "--objectives", "body.a,tire.load", "--out", str(csv), "--plot", str(png),
                 "--report", str(html), "--json"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= {"parameters", "objectives", "designs", "best", "pareto", "files"}
    assert len(data["designs"]) == 5
    assert csv.read_text().splitlines()[0] == "suspension.damping,body.a,tire.load,pareto,error"
    assert png.stat().st_size > 1000
    page = html.read_text()
    assert "Pareto front" in page
    assert "data:image/png;base64" in page  # self-contained: figures inline, no scripts
    assert "<script" not in page
    for args, needle in (
        (["--set", "suspension.damping"], "KEY=VALUES"),
        (["--set", "suspension.dampin=1,2"], "dampin"),
        (["--set", "suspension.damping=1:2"], "start:stop:count"),
        (["--set", "suspension.damping=1000,2000", "--objectives", "body.q"], "body.q"),
        (["--set", "suspension.damping=1000,2000", "--road", "bump"], "ISO 8608"),
        (["--set", "suspension.damping=1000,2000", "--objectives", "body.a@Wz"], "Wz"),
        ([], "at least one parameter"),
    ):
        assert main(["sweep", "mathworks-quarter", *args]) == 2
        err = capsys.readouterr().err
        assert needle in err
        assert err.count("\n") == 1  # one line, no traceback


def test_a_key_that_a_more_specific_table_overrides_is_refused():
    car = ridelab.preset("sedan")  # sets suspension.front.damping and suspension.rear.damping
    with pytest.raises(ridelab.InputError, match=r"suspension\.front\.damping.*override it"):
        sweep_rms(car, {"suspension.damping": [1000.0, 2000.0]}, objectives=["body.a"])
    with pytest.raises(ridelab.InputError, match="does not depend on it"):
        sweep_rms(car, {"suspension.front.travel_limit": [0.05, 0.08]}, objectives=["body.a"])


def test_a_linked_parameter_sets_every_key_it_names():
    car = ridelab.preset("sedan")
    linked = "suspension.front.damping+suspension.rear.damping"
    res = sweep_rms(car, {linked: [1200.0, 2400.0]}, objectives=["seat.fl.a@Wk"])
    for design in res.designs:
        both = car.modified({"suspension.front.damping": design[linked],
                             "suspension.rear.damping": design[linked]})
        expected = ridelab.analysis.covariance_rms(both, "iso8608:C", speed=20.0,
                                                   weighting={"seat.fl.a": "Wk"})
        assert design["seat.fl.a@Wk"] == pytest.approx(expected["seat.fl.a@Wk"], rel=1e-12)


def test_spectral_method_takes_any_waviness_and_agrees_with_covariance():
    car = ridelab.preset("mathworks-quarter")
    grid = {"suspension.damping": [800.0, 2000.0]}
    cov = sweep_rms(car, grid, objectives=["body.a", "tire.load"])
    spec = sweep_rms(car, grid, objectives=["body.a", "tire.load"], method="spectral")
    for a, b in zip(cov.designs, spec.designs, strict=True):
        for o in ("body.a", "tire.load"):
            assert a[o] == pytest.approx(b[o], rel=5e-4)  # the methods' documented agreement
    wavy = sweep_rms(car, grid, objectives=["body.a"], road="iso8608:C,waviness=2.5",
                     method="spectral")
    assert all(math.isfinite(d["body.a"]) for d in wavy.designs)
    with pytest.raises(ridelab.InputError, match=r"waviness 2\.5"):
        sweep_rms(car, grid, objectives=["body.a"], road="iso8608:C,waviness=2.5")
    with pytest.raises(ridelab.InputError, match="method"):
        sweep_rms(car, grid, objectives=["body.a"], method="monte-carlo")


def test_cli_sweep_prints_the_front_as_a_table(capsys):
    assert main(["sweep", "mathworks-quarter", "--set", "suspension.damping=500:2500:3",
                 "--objectives", "body.a,tire.load", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "Pareto front of 3" in out  # the title wraps to the table's width
    assert "suspension.damping" in out


def test_a_controller_parameter_fills_the_spec_of_every_design():
    from ridelab.analysis import covariance_rms
    from ridelab.controllers import closed_loop, parse_controller
    from ridelab.simulation import vehicle_wheels

    car = ridelab.preset("mathworks-quarter")
    res = sweep_rms(car, {"controller.w": [1e3, 1e6]}, controller="lqr:tire.defl={w}",
                    objectives=["body.a", "tire.load"])
    for design in res.designs:
        spec = f"lqr:tire.defl={design['controller.w']}"
        direct = covariance_rms(closed_loop(car.linear_model(), parse_controller(spec, car)),
                                "iso8608:C", speed=20.0, wheels=vehicle_wheels(car))
        assert design["tire.load"] == pytest.approx(direct["tire.load"], rel=1e-12)
    # weighting the tyre deflection more holds the road better and rides harder
    soft, firm = res.designs
    assert firm["tire.load"] < soft["tire.load"]
    assert firm["body.a"] > soft["body.a"]
    with pytest.raises(ridelab.InputError, match=r"controller\.q"):
        sweep_rms(car, {"controller.w": [1.0, 2.0]}, controller="lqr:tire.defl={q}",
                  objectives=["body.a"])
    with pytest.raises(ridelab.InputError, match=r"controller\.w"):
        sweep_rms(car, {"controller.w": [1.0, 2.0]}, controller="lqr", objectives=["body.a"])


def _affine_grid():
    return design_grid({"suspension.front.damping": [900.0, 1500.0, 2600.0],
                        "suspension.rear.stiffness": [18e3, 25e3, 31e3],
                        "tire.front.stiffness": [180e3, 240e3]})


def test_the_affine_model_of_every_design_equals_the_rebuilt_one():
    from ridelab.sweep.run import _AffineModels, _changes

    car = ridelab.preset("sedan")
    grid = _affine_grid()
    affine = _AffineModels.probe(car, grid)
    assert affine is not None  # stiffness and damping enter the matrices affinely
    for values in grid:
        rebuilt = car.modified(_changes(values)).linear_model()
        fast = affine.model(values)
        assert (fast.states, fast.inputs, fast.outputs) == (rebuilt.states, rebuilt.inputs,
                                                            rebuilt.outputs)
        for m in "ABCD":
            built, combined = getattr(rebuilt, m), getattr(fast, m)
            scale = np.max(np.abs(built), axis=1, keepdims=True) + 1e-300
            assert np.all(np.abs(combined - built) <= 1e-12 * scale), m  # round-off, per row


def test_masses_are_not_affine_and_every_model_is_built():
    from ridelab.sweep.run import _AffineModels

    car = ridelab.preset("sedan")
    grid = design_grid({"body.mass": [1100.0, 1300.0, 1500.0, 1700.0],
                        "suspension.front.damping": [900.0, 1500.0]})
    assert _AffineModels.probe(car, grid) is None  # M^-1: the check design refuses it


def test_a_sweep_by_affine_models_equals_the_sweep_by_rebuilt_models(monkeypatch):
    import ridelab.sweep.run as run

    car = ridelab.preset("sedan")
    parameters = {"suspension.front.damping": [900.0, 1500.0, 2600.0],
                  "suspension.rear.stiffness": [18e3, 25e3, 31e3]}
    objectives = ["seat.fl.a@Wk", "tire.fl.load", "susp.rl.travel"]
    fast = sweep_rms(car, parameters, objectives=objectives)
    monkeypatch.setattr(run._AffineModels, "probe", classmethod(lambda cls, car, grid: None))
    slow = sweep_rms(car, parameters, objectives=objectives)
    for a, b in zip(fast.designs, slow.designs, strict=True):
        for o in objectives:
            # the matrices agree to 1e-13; the seat's RMS moves by up to 7e-9 for a relative
            # 1e-14 change of A (the covariance's conditioning: Padé and passenger modes)
            assert a[o] == pytest.approx(b[o], rel=1e-7)


def test_batched_sweep_keeps_each_designs_own_error_and_equals_the_rebuilt_sweep(monkeypatch):
    """The batched covariance (affine models) leaves an unstable design (no damper: modes on
    the imaginary axis) and an invalid one to the design-by-design path: the same errors,
    the same RMS."""
    import ridelab.sweep.run as run

    car = ridelab.preset("mathworks-quarter").modified({"suspension.actuator": "none"})
    parameters = {"suspension.damping": [0.0, 800.0, 1600.0, 2400.0, -5.0],
                  "suspension.stiffness": [12e3, 20e3]}
    objectives = ["body.a@Wk", "tire.load"]
    from ridelab.analysis._batch_covariance import CovariancePlan

    batched = []
    original = CovariancePlan.variances
    monkeypatch.setattr(CovariancePlan, "variances",
                        lambda self, *m: batched.append(original(self, *m)) or batched[-1])
    fast = sweep_rms(car, parameters, objectives=objectives)
    assert batched[0][1].tolist() == [False, False, True, True, True, True, True, True]
    monkeypatch.setattr(run._AffineModels, "probe", classmethod(lambda cls, car, grid: None))
    slow = sweep_rms(car, parameters, objectives=objectives)
    assert [d["error"] for d in fast.designs] == [d["error"] for d in slow.designs]
    assert "not asymptotically stable" in fast.designs[0]["error"]
    assert "damping" in fast.designs[8]["error"]
    for a, b in zip(fast.designs, slow.designs, strict=True):
        for o in objectives:
            # two exact methods (modal and Schur) on a 2-mass model: round-off only
            assert a[o] == pytest.approx(b[o], rel=1e-10, nan_ok=True)
