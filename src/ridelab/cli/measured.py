"""`ridelab compare-measured`: a measured seat acceleration beside the simulated one."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ..errors import InputError
from ..fileio import check_output_file
from ..units import parse_quantity
from .app import ForceOpt, JsonOpt, QuietOpt, command, emit_json, open_vehicle
from .comfort import (
    RateOpt,
    ResampleOpt,
    StartOpt,
    TimeColumnOpt,
    UnitOpt,
    check_start,
    read_measured,
)
from .progress import stage

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from ..linear import LinearModel
    from ..metrics.comfort import Start

MAX_STEPS = 20_000_000
"""Most simulation steps a comparison runs (a measured record sets the duration)."""

SIMULATION_STEP = 1e-3
"""Longest simulation step [s]: the measured step is divided into equal steps no longer than
this (the default step of ``simulate``), and the simulated signal is taken at the measured
samples."""


def default_signal(model: LinearModel) -> str:
    """The first seat's vertical acceleration, else the body's heave acceleration (asked of
    the model's catalogue)."""
    seats = model.signals("seat.a", kind="output")
    return seats[0].name if seats else "body.a"


def plot_overlay(time: NDArray[np.float64], measured: NDArray[np.float64],
                 simulated: NDArray[np.float64], *,
                 labels: tuple[str, str], path: Path) -> Path:
    """Measured and simulated accelerations on one axis [m/s²], saved as PNG/SVG/PDF."""
    from ..reports.figures import plt, save_figure  # the Agg backend, atomic saving

    fig, ax = plt.subplots(figsize=(7.5, 3.6))
    ax.plot(time, measured, label=labels[0], linewidth=0.9)
    ax.plot(time, simulated, label=labels[1], linewidth=0.9, alpha=0.85)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("acceleration [m/s^2]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    return save_figure(fig, path)


@command("compare-measured")
def compare_measured_cmd(
    file: Annotated[str, typer.Argument(help="Vehicle file or preset name.")],
    measured: Annotated[Path, typer.Argument(help="Logger CSV of the measured acceleration.")],
    road: Annotated[str, typer.Option(help="Road spec the car drove (e.g. file:road.csv or "
                                      "crg:road.crg).")] = "flat",
    speed: Annotated[str, typer.Option(help="Speed in m/s, or with a unit (72kmh).")] = "20",
    controller: Annotated[str, typer.Option(help="Controller spec.")] = "passive",
    signal: Annotated[str | None, typer.Option(help="Simulated signal to compare (default "
                                               "the first seat's seat.<s>.a, else body.a)."
                                               )] = None,
    column: Annotated[str | None, typer.Option(help="Measured column (needed if several)."
                                               )] = None,
    weighting: Annotated[str, typer.Option(help="ISO 2631-1 weighting of both signals.")
                         ] = "Wk",
    plot: Annotated[Path | None, typer.Option(help="Write the overlay here (.png, .svg, .pdf)."
                                              )] = None,
    time_column: TimeColumnOpt = None,
    rate: RateOpt = None,
    unit: UnitOpt = None,
    resample: ResampleOpt = False,
    start: StartOpt = "rest",
    json: JsonOpt = False,
    quiet: QuietOpt = False,
    force: ForceOpt = False,
) -> None:
    """Simulate the car for the measured record's duration at its sample rate; print both
    signals' ISO 2631-1 values and their ratio."""
    import numpy as np

    from ..metrics.comfort import evaluate_comfort, settled_samples
    from ..metrics.weighting import settling_time
    from ..simulation import simulate

    check_start(start)
    car = open_vehicle(file)
    v = parse_quantity(speed, "speed", name="--speed")
    if not (math.isfinite(v) and v >= 0.0):
        raise InputError(f"value {v!r} must be a finite number >= 0 [m/s]", where="--speed")
    if plot is not None:
        check_output_file(plot, option="--plot", suffixes=(".png", ".svg", ".pdf"),
                          force=force)
    record = read_measured(measured, None if column is None else [column],
                           time_column=time_column, rate=rate, unit=unit, resample=resample)
    name, a_measured = next(iter(record.signals.items()))
    steps = record.abscissa.size
    substeps = max(1, math.ceil(record.step / SIMULATION_STEP * (1 - 1e-9)))
    if steps * substeps > MAX_STEPS:
        raise InputError(f"{steps} samples at {substeps} simulation steps each: a comparison "
                         f"simulates at most {MAX_STEPS} steps", where=str(measured))
    fs = record.rate
    # by default the record is taken to start as the simulation does, at rest on the road's
    # flat lead-in: both are weighted from their first sample; with --start unknown both
    # leave out the weighting's settling time (the same window of each). The measured record
    # is too short for that is refused before the simulation.
    begin: Start = "rest" if start == "rest" else "unknown"
    try:
        settling_time(weighting)  # a known weighting
    except InputError as exc:
        raise InputError(str(exc).removeprefix("weighting: "), where="--weighting") from None
    try:
        settled_samples(steps, fs, weighting, begin)
    except InputError as exc:
        raise InputError(str(exc).partition(": ")[2], where=str(measured)) from None
    dt = record.step / substeps
    duration = record.step * (steps - 1)
    with stage(f"simulating {car.name} for {duration:.3g} s", quiet=quiet or json):
        chosen = signal if signal is not None else default_signal(car.linear_model())
        res = simulate(car, road=road, speed=v, duration=duration, dt=dt,
                       controller=controller, outputs=[chosen])
    a_sim = np.asarray(res[chosen])[::substeps][:steps]
    if a_sim.size != steps:
        raise InputError(f"the simulation gave {a_sim.size} samples for {steps} measured",
                         where=str(measured))
    try:
        meas = evaluate_comfort(a_measured, fs, weighting=weighting, start=begin)
    except InputError as exc:  # e.g. the weighting or the sample rate
        raise InputError(str(exc), where=str(measured)) from None
    sim = evaluate_comfort(a_sim, fs, weighting=weighting, start=begin)
    files = []
    if plot is not None:
        t = record.abscissa - record.abscissa[0]
        files.append(str(plot_overlay(
            t, a_measured, a_sim, path=plot,
            labels=(f"measured {name}: a_w {meas.weighted_rms:.3g} m/s^2",
                    f"simulated {chosen}: a_w {sim.weighted_rms:.3g} m/s^2"))))
    ratio = sim.weighted_rms / meas.weighted_rms if meas.weighted_rms > 0 else math.nan
    data = {"signal": chosen, "column": name, "unit": record.units[name],
            "duration": duration, "rate": fs, "resampled": record.resampled, "start": start,
            "measured": meas.to_dict(), "simulated": sim.to_dict(),
            "ratio": ratio, "files": files}
    if json:
        emit_json(data)
        return
    typer.echo(f"measured {name}: a_w = {meas.weighted_rms:.4g} m/s^2 ({meas.comfort}), "
               f"VDV = {meas.vdv:.4g} m/s^1.75")
    typer.echo(f"simulated {chosen}: a_w = {sim.weighted_rms:.4g} m/s^2 ({sim.comfort}), "
               f"VDV = {sim.vdv:.4g} m/s^1.75")
    window = f"{duration:.3g} s" if start == "rest" else \
        f"{meas.duration:.3g} s after {meas.settling_time:.3g} s of settling"
    typer.echo(f"simulated / measured a_w = {ratio:.3g} ({meas.weighting}, {window} "
               f"at {fs:.4g} Hz)")
    for f in files:
        typer.echo(f"wrote {f}", err=True)
