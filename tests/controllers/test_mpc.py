"""Constrained MPC (condensed QP on OSQP) inside `simulate`: the unconstrained MPC is the discrete
LQR; the stepped runner equals one uninterrupted kernel run of the same sampled law; on a bump
that puts the full-state LQR on its bump stops the MPC keeps the travel and the force within
their limits; bad specs exit 2."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

import ridelab
from ridelab.controllers.mpc import MPC, design_mpc
from ridelab.errors import InputError
from ridelab.hook import KernelController, pack_linear
from ridelab.law_kinds import LAW_LINEAR

pytest.importorskip("osqp")

#: 15 cm over 10 m at 20 m/s: the full-state LQR reaches 0.108 m, beyond the 0.1 m stops
BUMP = "bump:height=0.15,length=10"
LIMIT, FORCE, RATE = 0.1, 3000.0, 2e5   # the preset's travel limit [m], [N], [N/s]


@pytest.fixture(scope="module")
def quarter():
    return ridelab.preset("mathworks-quarter")


def test_unconstrained_mpc_is_the_discrete_lqr(quarter):
    mpc = design_mpc(quarter, horizon=30, travel_limit=10.0, preview=False)  # no force limit
    rng = np.random.default_rng(1)
    for _ in range(3):
        x = rng.normal(scale=[0.01, 0.1, 0.005, 0.2])
        u = mpc.step(x, np.zeros((30, 1)), np.zeros(1))
        # the terminal weight is the DARE solution, so the QP's first move is -Kx x exactly;
        # rtol, atol: OSQP's tolerances 1e-4 on a cost scaled to O(1) (commands in kN)
        assert_allclose(u, -mpc.Kx @ x, rtol=2e-2, atol=2.0)


class _StateFeedback:
    """A stepped controller u = -K x (full state): the runner's segments against the kernel."""

    name = "state-feedback"

    def __init__(self, K, commands, sample_time):
        self.K, self.commands, self.sample_time = K, commands, sample_time

    def kernel_form(self, model, dt):
        return MPC.kernel_form(self, model, dt)  # the MPC's: a held command

    def sampler(self, model, exogenous, dt):
        return lambda k, x, E, u_prev: -self.K @ x

    def report(self):
        return {"solves": 0}


def test_stepped_runner_equals_one_kernel_run(quarter):
    """Segments between samples, the actuator's state and the bump stops carried over, give the
    uninterrupted run of the same law (a full-state gain held over 5 steps)."""
    mpc = design_mpc(quarter, sample_time=0.005)
    model = quarter.simulation_model()
    K = mpc.Kx
    states = tuple(f"state:{x}" for x in model.states)
    kernel = KernelController("state-feedback", states, mpc.commands, 0.005, LAW_LINEAR,
                              pack_linear(np.zeros((0, 0)), np.zeros((0, len(states))),
                                          np.zeros((1, 0)), -K))
    stepped = _StateFeedback(K, mpc.commands, 0.005)
    # a rate-limited actuator and a bump onto the stops: every nonlinear path crosses segments
    car = quarter.modified({"suspension.force_rate_limit": 5e4})
    a = ridelab.simulate(car, road=BUMP, speed=20.0, duration=1.0, controller=kernel)
    b = ridelab.simulate(car, road=BUMP, speed=20.0, duration=1.0, controller=stepped)
    assert a.peak("susp.travel") > LIMIT  # on the stops
    assert np.abs(np.diff(a["act.force"])).max() == pytest.approx(5e4 * 1e-3)  # rate-limited
    for name in ("susp.travel", "act.force", "body.a", "tire.load"):
        # rtol, atol: the same arithmetic in another order (the state from T @ xi per segment)
        assert_allclose(b[name], a[name], rtol=1e-9, atol=1e-9 * np.abs(a[name]).max())


@pytest.mark.parametrize("preview", ["true", "false"])
def test_mpc_keeps_the_limits_where_lqr_hits_the_stops(quarter, preview):
    lqr = ridelab.simulate(quarter, road=BUMP, speed=20.0, duration=2.0,
                           controller="lqr:feedback=state")
    assert lqr.peak("susp.travel") > LIMIT * 1.05
    res = ridelab.simulate(quarter, road=BUMP, speed=20.0, duration=2.0,
                           controller=f"mpc:horizon=40,force={FORCE},rate={RATE},"
                                      f"preview={preview}")
    assert res.peak("susp.travel") <= LIMIT
    force = np.asarray(res["act.force"])
    assert np.abs(force).max() <= FORCE
    # the command changes at the 5 ms samples only, by at most the rate limit times 5 ms (the
    # file has no force_rate_limit of its own: the actuator follows each command at once)
    # (atol: the output's round-off in modal coordinates)
    between = np.diff(force)[np.arange(force.size - 1) % 5 != 4]
    assert_allclose(between, 0.0, atol=1e-9 * FORCE)
    assert np.abs(np.diff(force[::5])).max() <= RATE * 5e-3 * (1 + 1e-12)
    info = res.metadata["solver"]
    assert info["solves"] == 401      # t = 0 ... 2 s every 5 ms
    assert info["not_solved"] <= 0.02 * info["solves"]
    assert info["slack_used"] == 0
    assert info["per_step_ms"]["median"] > 0.0
    if preview == "true":  # the road ahead: less travel than without (0.084 against 0.098 m)
        assert res.peak("susp.travel") < 0.09


def test_mpc_in_compare_and_on_the_command_line(tmp_path):
    from typer.testing import CliRunner

    from ridelab.cli import app

    out = CliRunner().invoke(app, [
        "compare", "mathworks-quarter", "--controllers",
        "lqr:feedback=state,preview:distance=2,mpc:force=3000,rate=2e5",
        "--bump", BUMP, "--bump-speed", "20", "--duration", "2", "--quiet", "--json"])
    assert out.exit_code == 0, out.output
    import json

    rows = json.loads(out.stdout)["rows"]
    cell = {(r["controller"], r["metric"]): r["value"] for r in rows}
    names = ["passive", "lqr:feedback=state", "preview:distance=2", "mpc:force=3000,rate=2e5"]
    assert list(dict.fromkeys(r["controller"] for r in rows)) == names
    assert cell[(names[1], "peak.susp.travel")] > LIMIT
    assert cell[(names[3], "peak.susp.travel")] <= LIMIT
    assert cell[(names[3], "solver.not_solved")] == 0.0
    assert (names[1], "solver.median_ms") not in cell
    text = CliRunner().invoke(app, [
        "simulate", "mathworks-quarter", "--road", BUMP, "--duration", "0.5",
        "--controller", "mpc:force=3000", "--quiet"])
    assert text.exit_code == 0, text.output
    assert "solver: 101 solves" in text.stdout


@pytest.mark.parametrize(("spec", "match"), [
    ("mpc:horizon=0", "horizon"), ("mpc:force=-1", "force"), ("mpc:travel=0", "travel"),
    ("mpc:sample_time=0", "sample_time"), ("mpc:margin=0.2", "margin"),
    ("mpc:preview=maybe", "preview")])
def test_bad_mpc_specs_exit_2(spec, match):
    from typer.testing import CliRunner

    from ridelab.cli import app

    out = CliRunner().invoke(app, ["simulate", "mathworks-quarter", "--controller", spec,
                                   "--duration", "0.1", "--quiet"])
    assert out.exit_code == 2
    assert match in out.stderr
    assert "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def test_mpc_refuses_what_it_does_not_model(quarter):
    with pytest.raises(InputError, match="force actuators"):
        design_mpc(quarter.modified({"suspension.actuator": "velocity"}))
    with pytest.raises(InputError, match="dead time"):
        design_mpc(quarter.modified({"suspension.actuator_delay": 0.01}))
    other = dataclasses.replace(design_mpc(quarter), model=ridelab.preset("sedan").linear_model())
    with pytest.raises(InputError, match="another vehicle"):
        ridelab.simulate(quarter, duration=0.1, controller=other)
