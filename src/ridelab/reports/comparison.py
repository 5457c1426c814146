"""The report of a controller comparison: the table, the changes as bars, the bump and
random-road responses and the comfort of every controller."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from ..analysis import modes
from ..catalogue import describe
from ..metrics.summary import metric_parts, summarize
from .html import Report
from .simulation import comfort_figure

__all__ = ["change_figure", "comparison_report"]

_KEY = ("peak.body.z", "peak.body.a", "peak.susp.travel", "peak.tire.defl", "rms.body.a",
        "rms.susp.travel", "rms.tire.load")


def change_figure(rows: list, *, title: str = "") -> plt.Figure:
    """Change against passive [%] of the key metrics, grouped by controller."""
    ctrls = [c for c in dict.fromkeys(r.controller for r in rows) if c != "passive"]
    metrics = [m for m in _KEY if any(r.metric == m for r in rows)]
    comfort = [r.metric for r in rows if metric_parts(r.metric)[0] == "aw"]
    seat = {m: describe(metric_parts(m)[1]).seat for m in comfort}  # rows carry names only
    front = [m for m in dict.fromkeys(comfort) if seat[m] in ("fl", "rl")]  # the left seats
    metrics += front[:4] or list(dict.fromkeys(comfort))[:4]
    cell = {(r.controller, r.metric): r.change_pct for r in rows}
    fig, ax = plt.subplots(figsize=(8.5, 0.42 * len(metrics) * max(1, len(ctrls)) / 2 + 2.0))
    height = 0.8 / max(1, len(ctrls))
    y = np.arange(len(metrics))
    for i, c in enumerate(ctrls):
        values = [cell.get((c, m)) or 0.0 for m in metrics]
        ax.barh(y + i * height, values, height=height, label=c)
    ax.axvline(0, color="k", linewidth=0.8)
    ax.set_yticks(y + 0.4 - height / 2, metrics, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("change against passive [%] (negative = better)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or "Active and semi-active suspension against passive")
    fig.tight_layout()
    return fig


def _pivot(rows: list) -> list[dict[str, Any]]:
    """One row per metric, one column per controller: value and change against passive."""
    out: dict[str, dict[str, Any]] = {}
    for r in rows:
        entry = out.setdefault(r.metric, {"metric": r.metric, "unit": r.unit})
        change = "" if r.change_pct is None else f" ({r.change_pct:+.0f} %)"
        entry[r.controller] = f"{r.value:.4g}{change}"
    return list(out.values())


def _overlay(results: dict, name: str, unit: str, title: str) -> plt.Figure:
    fig, ax = plt.subplots(figsize=(8.0, 3.2))
    for label, res in results.items():
        if name in res:
            ax.plot(res.time, res[name], label=label, linewidth=1.0)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"{name} [{unit}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title)
    fig.tight_layout()
    return fig


def comparison_report(car: Any, comparison: Any, path: str | os.PathLike[str], *,
                      title: str | None = None) -> Path:
    """Write the HTML report of a `ridelab.compare.Comparison`."""
    report = Report(title or f"{car.name}: passive vs active")
    report.heading("Vehicle")
    report.table([{"name": car.name, "model": car.model, "body mass [kg]": car.params.body.mass,
                   "passengers": len(car.params.passengers)}])
    if car.params.source:
        report.text(f"Source: {car.params.source}", note=True)
    report.table([m.to_dict() for m in modes(car.linear_model())][:8])
    report.heading("Comparison")
    report.figure(change_figure(comparison.rows), "Change of the key metrics against passive")
    report.table(_pivot(comparison.rows))
    first = next(iter(comparison.bump.values()))
    seats = [s for s in ("seat.fl.a", "seat.a") if s in first][:1]
    travel = "susp.fl.travel" if "susp.fl.travel" in first else "susp.travel"
    report.heading("Bump")
    for name, unit in (("body.z", "m"), ("body.a", "m/s^2"), *((s, "m/s^2") for s in seats),
                       (travel, "m")):
        report.figure(_overlay(comparison.bump, name, unit, f"{name} on the bump"),
                      f"{name} on the bump")
    report.heading("Comfort on the random road (ISO 2631-1)")
    for label, res in comparison.random.items():
        report.figure(comfort_figure(summarize(res), title=f"{label}: comfort"), label)
    return report.write(path)
