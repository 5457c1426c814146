"""FMU export: the FMU, run by FMPy, against ridelab.simulate and scipy's lsim."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

import ridelab

fmpy = pytest.importorskip("fmpy")  # the interchange extra, in `all`
from fmpy.fmi2 import FMU2Slave  # noqa: E402

if not any(shutil.which(c) for c in ("cc", "gcc", "clang")):  # export compiles C source
    pytest.skip("no C compiler on this machine", allow_module_level=True)

DT = 1e-3  # [s] the FMU's step and the communication step


def _run(path, inputs: dict[str, np.ndarray], time: np.ndarray):
    """Run an FMU with FMPy, the inputs linear between samples (their forward slopes set)."""
    md = fmpy.read_model_description(path, validate=True)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(path),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="car")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    ref = {v.name: v.valueReference for v in md.modelVariables}
    E = np.column_stack([inputs.get(n, np.zeros(time.size)) for n in names])
    ivr, ovr = [ref[n] for n in names], [ref[n] for n in outs]
    Y = np.empty((time.size, len(outs)))
    for k in range(time.size):
        fmu.setReal(ivr, list(E[k]))
        if k + 1 < time.size:
            fmu.setRealInputDerivatives(ivr, [1] * len(ivr), list((E[k + 1] - E[k]) / DT))
        Y[k] = fmu.getReal(ovr)
        if k + 1 < time.size:
            fmu.doStep(currentCommunicationPoint=time[k], communicationStepSize=DT)
    fmu.terminate()
    fmu.freeInstance()
    return names, outs, E, Y


def _relative(Y, R):
    return np.max(np.abs(Y - R), axis=0) / np.max(np.abs(R), axis=0)


def test_the_fmu_of_the_linear_car_matches_simulate(tmp_path, run_json):
    data = run_json("fmu", "mathworks-quarter", "-o", str(tmp_path / "q.fmu"))
    assert data["inputs"] == ["road.z", "road.v", "act.force"]
    assert "act.force_out" in data["outputs"]  # an output named like an input
    car = ridelab.preset("mathworks-quarter")
    res = ridelab.simulate(car, road="bump:height=0.05,length=2,start=3", speed=10.0,
                           duration=2.0, dt=DT, linear=True)
    _, outs, _, Y = _run(data["files"][0], {n: res[n] for n in ("road.z", "road.v")},
                         res.time)
    R = np.column_stack([res[n.removesuffix("_out")] for n in outs if n != "act.force_out"])
    Y = Y[:, [i for i, n in enumerate(outs) if n != "act.force_out"]]
    # 1e-6 relative to each signal's peak (the brief); the same exact recursion gives ~1e-13
    assert np.max(_relative(Y, R)) < 1e-6


def test_a_full_car_with_lqr_matches_the_closed_loop_by_lsim(tmp_path):
    import scipy.signal

    from ridelab.controllers import closed_loop, parse_controller
    from ridelab.fmu import export_fmu

    car = ridelab.preset("sedan")
    outputs = ["body.a", "seat.fl.a", "act.fl.force", "susp.rl.travel"]
    path = export_fmu(car, tmp_path / "sedan.fmu", controller="lqr", outputs=outputs, dt=DT)
    res = ridelab.simulate(car, road="iso8608:C,seed=3,tracks=independent", speed=15.0,
                           duration=0.6, dt=DT, linear=True, outputs=["body.a"])
    roads = [n for n in car.linear_model().inputs if n.startswith("road.")]
    names, outs, E, Y = _run(path, {n: res[n] for n in roads}, res.time)
    assert outs == outputs
    assert len(names) == 12  # four wheels' z and v, load.ax, load.ay, load.jack.front/rear
    loop = closed_loop(car.linear_model(), parse_controller("lqr", car))
    iu = [loop.input_index(n) for n in names]
    iy = [loop.output_index(n) for n in outs]
    system = scipy.signal.StateSpace(loop.A, loop.B[:, iu], loop.C[iy],
                                     loop.D[np.ix_(iy, iu)])
    _, expected, _ = scipy.signal.lsim(system, E, res.time)  # inputs linear between samples
    # scipy integrates the same first-order hold independently: 1e-9 relative to the peak
    assert np.max(_relative(Y, expected)) < 1e-9


def test_a_step_that_is_not_a_multiple_of_dt_is_refused_by_the_fmu(tmp_path):
    from ridelab.fmu import export_fmu

    path = export_fmu(ridelab.preset("mathworks-quarter"), tmp_path / "q.fmu",
                      outputs=["body.a"], dt=DT)
    md = fmpy.read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(path),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="car")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    with pytest.raises(Exception, match="fmi2DoStep"):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.5 * DT)
    fmu.freeInstance()


@pytest.mark.parametrize(("args", "needle"), [
    (["-o", "car.zip"], "ends in .fmu"),
    (["-o", "car.fmu", "--outputs", "body.q"], "body.q"),
    (["-o", "car.fmu", "--outputs", ","], "--outputs"),
    (["-o", "car.fmu", "--controller", "smc"], "not a continuous state-space controller"),
    (["-o", "car.fmu", "--controller", "pid"], "not a continuous state-space controller"),
    (["-o", "car.fmu", "--controller", "lqr:design=sampled"], "a SampledController"),
    (["-o", "car.fmu", "--dt", "0"], "--dt"),
    (["-o", "nowhere/car.fmu"], "does not exist"),
])
def test_bad_fmu_requests_exit_2_in_one_line(run_cli, tmp_path, monkeypatch, args, needle):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli("fmu", "mathworks-quarter", *args)
    assert code == 2, err
    assert out == ""
    assert needle in err
    assert len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())  # nothing written


def test_without_a_compiler_the_export_is_refused_before_writing(tmp_path, monkeypatch):
    from ridelab.errors import InputError
    from ridelab.fmu import export_fmu

    monkeypatch.setenv("PATH", str(tmp_path))  # no compiler here
    monkeypatch.delenv("CC", raising=False)
    with pytest.raises(InputError, match="C compiler"):
        export_fmu(ridelab.preset("mathworks-quarter"), tmp_path / "q.fmu", outputs=["body.a"])
    assert not (tmp_path / "q.fmu").exists()
