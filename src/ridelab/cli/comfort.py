"""`ridelab comfort`: ISO 2631-1 evaluation of measured acceleration signals (logger CSV)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ..errors import InputError
from ..units import parse_quantity
from .app import JsonOpt, command, emit_json

if TYPE_CHECKING:
    import numpy as np

    from ..logger import LoggerRecord

PURPOSES = ("comfort", "health")
"""The k-factor sets of `ridelab.metrics.seat_axes.SEAT_AXES`."""

MINIMUM_SAMPLES = 16
"""Fewest samples of a signal to evaluate (a weighting filter needs a few periods)."""

TimeColumnOpt = Annotated[str | None, typer.Option(
    "--time-column", help="Name of the time column, e.g. 'Time (s)' (default: a column named "
    "time or t).")]
RateOpt = Annotated[str | None, typer.Option(
    "--rate", help="Fixed sample rate [Hz] of a file without a time column (or 1kHz).")]
UnitOpt = Annotated[str | None, typer.Option(
    "--unit", help="Unit of the signal columns when the header gives none: m/s^2, mm/s^2, g, "
    "mg.")]
StartOpt = Annotated[str, typer.Option(
    "--start", help="unknown: a window of a longer drive, judged after the weighting's "
    "settling time (ISO 8041); rest: the record starts at rest, every sample counts.")]
ResampleOpt = Annotated[bool, typer.Option(
    "--resample", help="Interpolate non-uniform or gapped time onto a uniform grid instead "
    "of refusing the file.")]


def read_measured(path: Path, columns: list[str] | None, *, time_column: str | None = None,
                  rate: str | None = None, unit: str | None = None,
                  resample: bool = False) -> LoggerRecord:
    """Read acceleration columns of a logger file (options as the CLI gives them)."""
    from ..logger import read_logger

    fs = None if rate is None else parse_quantity(rate, "frequency", name="--rate")
    record = read_logger(path, columns, quantity="acceleration", time_column=time_column,
                         rate=fs, unit=unit, resample=resample,
                         minimum_samples=MINIMUM_SAMPLES)
    if columns is None and len(record.signals) != 1:
        names = ", ".join(repr(n) for n in list(record.signals)[:12])
        raise InputError(f"several signal columns ({names}): choose one with --column",
                         where=str(path))
    return record


def read_signal(path: Path, column: str | None) -> tuple[np.ndarray, float, str]:
    """One acceleration column of a logger file in SI: (values [m/s²], fs [Hz], name)."""
    record = read_measured(path, None if column is None else [column])
    name, values = next(iter(record.signals.items()))
    return values, record.rate, name


def check_start(start: str) -> None:
    """Refuse a ``--start`` other than ``unknown`` or ``rest``."""
    if start not in ("unknown", "rest"):
        raise InputError(f"{start!r} must be 'unknown' (a window of a longer drive) or 'rest' "
                         "(the record starts at rest)", where="--start")


def _axes(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",")]
    if len(names) != 3 or not all(names):
        raise InputError(f"{text!r} must name three columns, x,y,z (e.g. AccX,AccY,AccZ)",
                         where="--axes")
    return names


@command("comfort")
def comfort_cmd(
    csv: Annotated[Path, typer.Argument(help="Logger CSV: a time column and accelerations.")],
    column: Annotated[str | None, typer.Option(help="Signal column (needed if several); "
                                               "with or without its unit, e.g. AccZ.")] = None,
    weighting: Annotated[str, typer.Option(help="ISO 2631-1 weighting: Wk, Wd, Wf, Wc, We, Wj."
                                           )] = "Wk",
    axes: Annotated[str | None, typer.Option(
        help="Three seat columns x,y,z: each axis weighted (Wd, Wd, Wk) with its k factor, "
             "and the vector sum.")] = None,
    purpose: Annotated[str, typer.Option(help="k factors for --axes: comfort (1, 1, 1) or "
                                         "health (1.4, 1.4, 1).")] = "comfort",
    time_column: TimeColumnOpt = None,
    rate: RateOpt = None,
    unit: UnitOpt = None,
    resample: ResampleOpt = False,
    start: StartOpt = "unknown",
    json: JsonOpt = False,
) -> None:
    """ISO 2631-1 weighted RMS, VDV, MTVV, crest factor and comfort reaction of a signal."""
    import numpy as np

    from ..metrics.comfort import evaluate_comfort
    from ..metrics.seat_axes import evaluate_seat_axes
    from ..metrics.weighting import check_sample_rate

    check_start(start)
    if axes is not None:
        if column is not None:
            raise InputError("give either --column or --axes, not both", where="--axes")
        if purpose not in PURPOSES:
            raise InputError(f"{purpose!r} must be one of: {', '.join(PURPOSES)}",
                             where="--purpose")
        names = _axes(axes)
        record = read_measured(csv, names, time_column=time_column, rate=rate, unit=unit,
                               resample=resample)
        x, y, z = (record.signals[n] for n in names)
        check_sample_rate(record.rate, "Wk", where=str(csv))  # Wk and Wd: one band
        try:
            result = evaluate_seat_axes(x, y, z, record.rate,
                                        purpose="health" if purpose == "health" else "comfort",
                                        start="rest" if start == "rest" else "unknown")
        except InputError as exc:  # e.g. a record shorter than the settling time
            raise InputError(str(exc), where=str(csv)) from None
        data = {"signals": dict(zip("xyz", names, strict=True)), "resampled": record.resampled,
                **result.to_dict()}
        if json:
            emit_json(data)
            return
        for axis, name in zip("xyz", names, strict=True):
            r = result.axes[axis]
            typer.echo(f"{axis} {name} ({r.weighting}, k = {result.k[axis]:g}): a_w = "
                       f"{r.weighted_rms:.4g} m/s^2, VDV = {r.vdv:.4g} m/s^1.75")
        typer.echo(f"vector sum a_v = {result.vector_sum:.4g} m/s^2: {result.comfort}")
        return
    record = read_measured(csv, None if column is None else [column], time_column=time_column,
                           rate=rate, unit=unit, resample=resample)
    name, a = next(iter(record.signals.items()))
    check_sample_rate(record.rate, weighting, where=str(csv))
    try:
        res = evaluate_comfort(np.asarray(a), record.rate, weighting=weighting,
                               start="rest" if start == "rest" else "unknown")
    except InputError as exc:  # e.g. a record shorter than the settling time
        raise InputError(str(exc), where=str(csv)) from None
    data = {"signal": name, "unit": record.units[name], "resampled": record.resampled,
            **res.to_dict()}
    if json:
        emit_json(data)
        return
    typer.echo(f"{name} ({res.weighting}, {data['duration']:.3g} s): a_w = "
               f"{data['weighted_rms']:.4g} m/s^2, VDV = {data['vdv']:.4g} m/s^1.75, MTVV = "
               f"{data['mtvv']:.4g} m/s^2, crest factor {data['crest_factor']:.3g}: "
               f"{data['comfort']}")
