"""The ride summary of a simulation result: comfort, road holding, packaging, energy.

One flat list of named metrics (``metric``, ``value``, ``unit``) that `simulate`, `compare` and
the reports print. It reads a `SimResult` only (signals and metadata), never a model.
Names: ``aw.<signal>@Wk`` (ISO 2631-1 weighted RMS), ``vdv.<signal>@Wk``, ``rms.<signal>``,
``peak.<signal>``, ``travel_used.<c>`` (peak travel / travel limit), ``tire_load_ratio.<c>``
(dynamic-load RMS / static load), ``lift_off.<c>`` (fraction of time off the ground),
``mean_power.<actuator>`` [W], ``energy.<actuator>`` [J]; in driver manoeuvres
``peak.yaw_rate``, ``peak.lat.a``, ``peak.driver.torque``, and with Magic-Formula tyres the
lateral force capacity ``mean.grip.capacity``, ``min.grip.capacity`` [N] (grip lost to road
roughness: compare them with a smooth road's at the same steering input).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ..catalogue import signal_name
from ..errors import InputError
from .comfort import comfort_label, evaluate_comfort, vdv, weighted_signal
from .ride import actuator_metrics, tire_load_metrics, travel_metrics
from .weighting import check_sample_rate

__all__ = ["Metric", "metric_parts", "passenger_comfort", "summarize"]


@dataclass(frozen=True)
class Metric:
    """One summary value."""

    metric: str
    value: float
    unit: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return asdict(self)


def metric_parts(metric: str) -> tuple[str, str, str]:
    """The statistic, the signal (or location) and the weighting of a metric's name (module
    docstring): the one reader of metric names.

    Parameters
    ----------
    metric : str
        a metric name, e.g. ``aw.seat.fl.a@Wk``.

    Examples
    --------
    >>> metric_parts("aw.seat.fl.a@Wk"), metric_parts("travel_used.fl")
    (('aw', 'seat.fl.a', 'Wk'), ('travel_used', 'fl', ''))
    """
    head, _, weighting = metric.partition("@")
    statistic, _, signal = head.partition(".")
    return statistic, signal, weighting


def _comfort(result: Any, fs: float) -> list[Metric]:
    """Weighted r.m.s. and VDV of the accelerations, from rest (a run starts at equilibrium);
    none when the step is too coarse for the weighting's band."""
    out: list[Metric] = []
    try:
        check_sample_rate(fs, "Wk")
    except InputError:
        return out
    for name in result.names:
        sig = result.signal_info(name)
        vertical = sig.quantity in ("seat.a", "head.a", "floor.a")
        if vertical or name == "body.a":
            c = evaluate_comfort(result[name], fs, weighting="Wk", start="rest")
            out += [Metric(f"aw.{name}@Wk", c.weighted_rms, "m/s^2"),
                    Metric(f"vdv.{name}@Wk", c.vdv, "m/s^1.75")]
        elif sig.quantity in ("seat.ax", "seat.ay") and np.any(result[name] != 0.0):
            c = evaluate_comfort(result[name], fs, weighting="Wd", start="rest")
            out.append(Metric(f"aw.{name}@Wd", c.weighted_rms, "m/s^2"))
    return out


def passenger_comfort(result: Any) -> list[dict[str, Any]]:
    """Each passenger's seat and head comfort: ISO 2631-1 a_w (Wk, vertical), VDV and the
    comfort band of Annex C, one row per seat and location.

    Rows ``{"passenger", "location" (seat | head), "signal", "weighting", "a_w" [m/s^2],
    "vdv" [m/s^1.75], "comfort"}``, passengers in the order of the result's signals; empty
    for a vehicle without seats.
    """
    fs = 1.0 / float(result.time[1] - result.time[0])
    rows: list[dict[str, Any]] = []
    try:
        check_sample_rate(fs, "Wk")
    except InputError:
        return rows  # a step too coarse for the weighting's band: no comfort figures
    for name in result.names:
        sig = result.signal_info(name)
        if sig.quantity not in ("seat.a", "head.a"):
            continue
        a_w = weighted_signal(result[name], fs, "Wk", start="rest")  # a run starts at rest
        value = float(np.sqrt(np.mean(a_w * a_w)))
        rows.append({"passenger": sig.seat or "driver",
                     "location": sig.part, "signal": name, "weighting": "Wk", "a_w": value,
                     "vdv": vdv(a_w, fs), "comfort": comfort_label(value)})
    order = list(dict.fromkeys(r["passenger"] for r in rows))
    rows.sort(key=lambda r: (order.index(r["passenger"]), r["location"] != "seat"))
    return rows


def summarize(result: Any) -> list[Metric]:
    """Comfort, road-holding, travel and actuator metrics of a simulation result.

    Parameters
    ----------
    result : SimResult
        travel limits are read from ``result.metadata["travel_limit"]`` (corner -> m).
    """
    fs = 1.0 / float(result.time[1] - result.time[0])
    out = _comfort(result, fs)
    limits = result.metadata.get("travel_limit", {}) or {}
    for name in result.names:
        sig = result.signal_info(name)
        c = sig.corner
        if sig.quantity == "susp.travel":
            t = travel_metrics(result[name], limit=limits.get(c))
            out += [Metric(f"rms.{name}", t.rms, "m"), Metric(f"peak.{name}", t.peak, "m")]
            if t.peak_ratio is not None:
                out.append(Metric(f"travel_used.{c or 'susp'}", t.peak_ratio, "-"))
        elif sig.quantity == "tire.load":
            total = signal_name("tire.total_load", corner=c)
            static = float(np.median(result[total] - result[name])) if total in result \
                else None
            out.append(Metric(f"rms.{name}", float(np.sqrt(np.mean(result[name] ** 2))), "N"))
            if static:
                m = tire_load_metrics(result[name], static)
                out += [Metric(f"tire_load_ratio.{c or 'tire'}", m.rms_ratio, "-"),
                        Metric(f"lift_off.{c or 'tire'}", m.lift_off_fraction, "-")]
        elif sig.quantity == "act.force":
            base = f"act.{c}" if c else "act"  # the metric keys of conventions.md
            velocity = signal_name("act.velocity", corner=c)
            if velocity not in result:  # a long run in chunks kept only the force
                force = np.asarray(result[name], float)
                out += [Metric(f"rms.{name}", float(np.sqrt(np.mean(force**2))), "N"),
                        Metric(f"peak.{name}", float(np.max(np.abs(force))), "N")]
                continue
            a = actuator_metrics(result[name], result[velocity], result.time)
            out += [Metric(f"rms.{name}", a.force_rms, "N"),
                    Metric(f"peak.{name}", a.force_peak, "N"),
                    Metric(f"mean_power.{base}", a.power_mean, "W"),
                    Metric(f"energy.{base}", a.energy, "J")]
    for name in ("yaw_rate", "lat.a", "driver.torque"):
        if name in result:
            out.append(Metric(f"peak.{name}", result.peak(name), result.units.get(name, "")))
    if "grip.capacity" in result:
        capacity = np.asarray(result["grip.capacity"], float)
        out += [Metric("mean.grip.capacity", float(np.mean(capacity)), "N"),
                Metric("min.grip.capacity", float(np.min(capacity)), "N")]
    for name in ("body.a", "body.z"):
        if name in result:
            out += [Metric(f"rms.{name}", result.rms(name), result.units.get(name, "")),
                    Metric(f"peak.{name}", result.peak(name), result.units.get(name, ""))]
    return out
