"""The report of a simulation: vehicle and modes, frequency responses, time histories,
comfort at every seat and head against the ISO 2631-1 bands, road holding, travel, actuators."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from ..analysis import frequency_response, modes
from ..fileio import as_path
from ..metrics.comfort import COMFORT_BANDS
from ..metrics.summary import metric_parts, summarize
from .figures import plot_frequency_responses, plot_time_histories
from .html import Report

__all__ = ["comfort_figure", "simulation_report"]


def comfort_figure(metrics: list, *, title: str = "") -> plt.Figure:
    """Weighted RMS accelerations as bars, under the (overlapping) ISO 2631-1 comfort-reaction
    bands of Annex C drawn as a strip on top."""
    rows = [m for m in metrics if metric_parts(m.metric)[0] == "aw"]
    top = max([m.value for m in rows] + [0.7]) * 1.15
    fig, (bands, ax) = plt.subplots(2, 1, sharex=True, figsize=(7.5, 0.3 * len(rows) + 2.6),
                                    gridspec_kw={"height_ratios": [1.4, max(len(rows), 2)]})
    for i, (label, lo, hi) in enumerate(COMFORT_BANDS):
        if lo >= top:
            continue
        right = min(hi, top)
        bands.barh(i, right - lo, left=lo, color=f"C{i % 10}", alpha=0.45, height=0.8)
        bands.text(lo + 0.01 * top, i, label, fontsize=7, va="center")
    bands.set_yticks([])
    bands.invert_yaxis()
    bands.set_title(title or "Comfort against the ISO 2631-1 reaction bands (Annex C.2.3)")
    y = np.arange(len(rows))
    ax.barh(y, [m.value for m in rows], color="C0")
    ax.set_yticks(y, [m.metric[3:] for m in rows], fontsize=7)
    ax.set_xlabel("ISO 2631-1 weighted RMS acceleration a_w [m/s^2]")
    ax.set_xlim(0, top)
    ax.invert_yaxis()
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    return fig


def _vehicle_section(report: Report, car: Any) -> None:
    p = car.params
    report.heading("Vehicle")
    report.table([{"name": car.name, "model": car.model, "body mass [kg]": p.body.mass,
                   "passengers": len(p.passengers)}])
    if p.source:
        report.text(f"Source: {p.source}", note=True)
    report.heading("Natural modes")
    report.table([m.to_dict() for m in modes(car.linear_model())])
    model = car.linear_model()
    road = model.inputs_of_kind("road.z")[0]
    outs = [o for o in ("body.a", "seat.fl.a", "head.fl.a", "susp.fl.travel")
            if o in model.outputs] or ["body.a"]
    f = np.logspace(-1, np.log10(50.0), 300)
    accel = [frequency_response(model, road, o, f) for o in outs if model.units[o] == "m/s^2"]
    report.figure(plot_frequency_responses(accel, units=dict(model.units)),
                  f"Acceleration per road displacement at {road}")


def simulation_report(result: Any, path: str | os.PathLike[str], *,
                      title: str | None = None) -> Path:
    """Write the HTML report of a simulation result (and its vehicle, when it carries one)."""
    as_path(path, what="report")  # a wrong type refused before the figures are drawn
    meta = result.metadata
    road = str(meta.get("road", "")).split(",")[0]
    report = Report(title or f"{meta.get('vehicle', 'Simulation')}: {road} "
                    f"at {meta.get('speed', 0):.3g} m/s")
    report.table([{k: meta.get(k) for k in ("vehicle", "road", "maneuver", "speed", "duration",
                                            "dt", "controller", "ridelab")}])
    if getattr(result, "vehicle", None) is not None:
        _vehicle_section(report, result.vehicle)
    metrics = summarize(result)
    report.heading("Comfort (ISO 2631-1)")
    report.figure(comfort_figure(metrics), "Weighted RMS at the body, floor, seats and heads")
    report.heading("Time histories")
    vertical = [n for n in ("body.a", "seat.fl.a", "head.fl.a") if n in result]
    travel = list(result.names_of("susp.travel"))
    loads = list(result.names_of("tire.total_load"))
    acts = list(result.names_of(("act.force", "act.power")))
    acts = acts if any(result.peak(n) > 0 for n in acts) else []
    figures = [(vertical, "Vertical accelerations"),
               (travel + loads, "Suspension travel and total tyre loads"),
               (acts, "Actuator force and power")]
    if not any(names for names, _ in figures):  # a run that kept other signals: those
        figures = [(list(result.names)[:8], "Signals of the run")]
    for names, caption in figures:
        if names:  # a run that kept some outputs (--outputs) draws the groups it has
            report.figure(plot_time_histories(result, names), caption)
    report.heading("Metrics")
    report.table([m.to_dict() for m in metrics])
    return report.write(path)
