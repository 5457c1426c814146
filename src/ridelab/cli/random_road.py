"""`ridelab rms`: every output's RMS on a stationary ISO 8608 road, without simulating."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.table import Table

from ..errors import InputError
from ..fileio import check_output_file
from ..units import parse_quantity
from .app import ForceOpt, JsonOpt, command, emit_json, open_vehicle, print_table, warn

if TYPE_CHECKING:
    from ..linear import LinearModel
    from ..vehicle import Vehicle


@command("rms")
def rms_cmd(
    file: Annotated[str, typer.Argument(help="Vehicle file or preset name.")],
    road: Annotated[str, typer.Option(help="ISO 8608 road spec, e.g. iso8608:C.")
                    ] = "iso8608:C",
    speed: Annotated[str, typer.Option(help="Speed [m/s] (or 72kmh).")] = "20",
    controller: Annotated[str, typer.Option(help="Linear controller spec (closed loop).")
                          ] = "passive",
    method: Annotated[str, typer.Option(help="covariance (Lyapunov) or spectral.")
                      ] = "covariance",
    weighting: Annotated[str, typer.Option(help="ISO 2631-1 weighting for the seat, head and "
                                           "floor accelerations ('none' to skip).")] = "Wk",
    linearisation: Annotated[str, typer.Option(
        help="tangent (the curves' slopes at rest) or statistical (equivalent rates on this "
             "road, iterated to the RMS rates).")] = "tangent",
    report: Annotated[Path | None, typer.Option(help="Write an HTML report here.")] = None,
    json: JsonOpt = False,
    force: ForceOpt = False,
) -> None:
    """Stationary random-road RMS of every output, exactly, without simulation."""
    if report is not None:
        check_output_file(report, option="--report", suffixes=(".html",), force=force)
    from ..analysis import covariance_rms, spectral_rms

    if method not in ("covariance", "spectral"):
        raise InputError(f"--method {method!r} must be covariance or spectral", where="--method")
    if linearisation not in ("tangent", "statistical"):
        raise InputError(f"--linearisation {linearisation!r} must be tangent or statistical",
                         where="--linearisation")
    if linearisation == "statistical" and (method != "covariance" or controller != "passive"):
        raise InputError("--linearisation statistical works with --method covariance and "
                         "the passive car", where="--linearisation")
    if weighting != "none":
        from ..metrics.weighting import _canonical

        try:
            weighting = _canonical(weighting)
        except InputError as exc:
            raise InputError(str(exc).partition(": ")[2], where="--weighting") from None
    car = open_vehicle(file)
    v = parse_quantity(speed, "speed", name="--speed")
    if not v > 0:
        raise InputError(f"--speed {speed!r} must be > 0", where="--speed")
    enveloping = [c.name or "the tyre" for c in car.params.corners
                  if c.tire.enveloping != "point"]
    if enveloping:  # a nonlinear geometric filter: no linear analysis has it
        warn(f"tandem-cam enveloping ({', '.join(enveloping)}) is not in the linear analysis: "
             "the RMS are the point contact's (ridelab simulate has it)")
    model = car.linear_model()
    target: Vehicle | LinearModel = car
    if controller != "passive":
        from ..controllers import (
            DEFAULT_SAMPLE_TIME,
            LinearController,
            closed_loop,
            parse_controller,
        )
        from ..simulation import vehicle_wheels

        ctrl = parse_controller(controller, car)
        if not isinstance(ctrl, LinearController):
            # a sampled law (preview's shift register of road samples, the MPC's QP) has no
            # continuous realisation for the Lyapunov or spectral analysis
            raise InputError(f"controller {controller!r} is a sampled or nonlinear law without "
                             "a continuous state-space form: its RMS needs a simulation "
                             "(ridelab simulate)", where="--controller")
        target = closed_loop(model, ctrl)
        if ctrl.sample_time is not None and ctrl.sample_time > DEFAULT_SAMPLE_TIME * (1 + 1e-9):
            warn(f"controller {controller!r} is analysed in continuous time: its sample time "
                 f"{ctrl.sample_time:g} s is not applied; at {DEFAULT_SAMPLE_TIME * 1e3:g} ms "
                 "the two agree within ~2 % on the sedan, at coarser sample times the "
                 "sampled loop can be far worse (ridelab simulate runs it sampled)")
    weights = {} if weighting == "none" else {
        s.name: weighting
        for s in model.signals(("floor.a", "seat.a", "head.a"), kind="output")}
    fn = covariance_rms if method == "covariance" else spectral_rms
    # a closed loop is a LinearModel: it needs the car's wheel positions
    wheels = vehicle_wheels(car) if target is not car else None
    if linearisation == "statistical":
        from ..analysis.equivalent import equivalent_rms

        res = equivalent_rms(car, road, speed=v, weighting=weights or None)
    else:
        res = fn(target, road, speed=v, weighting=weights or None, wheels=wheels)
    data = res.to_dict()
    data["units"] = {k: model.units.get(k.partition("@")[0], "") for k in res.rms}
    if report is not None:
        from ..reports.html import Report

        r = Report(f"{car.name}: RMS on {road} at {v:g} m/s ({method}, {controller})")
        r.table([{"signal": k, "unit": model.units.get(k.partition("@")[0], ""), "rms": val}
                 for k, val in res.rms.items()])
        r.write(report)
        data["files"] = [str(report)]
    if json:
        emit_json(data)
        return
    table = Table(title=f"{car.name}: {road} at {v:g} m/s, {controller} ({res.method})")
    table.add_column("signal")
    table.add_column("unit")
    table.add_column("rms", justify="right")
    for name, value in res.rms.items():  # a weighted key (seat.fl.a@Wk) has its signal's unit
        table.add_row(name, model.units.get(name.partition("@")[0], ""), f"{value:.4g}")
    print_table(table)
