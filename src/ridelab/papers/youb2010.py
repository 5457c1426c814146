"""Youb et al. (2010), "A comparative study of passive and active suspension for automobile
applications": the three-mass quarter car with seat and driver, passive vs optimal (LQR).

Regenerates the comparison the paper claims (peak overshoot of sprung displacement, sprung
acceleration, suspension travel and tyre deflection, all lower with LQR within the stroke
limit) as a table and a figure, plus the short-bump counter-case and the actuator's power.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt

from ..compare import BUMP, CompareRow, compare, design_controller
from ..metrics.summary import metric_parts
from ..simulation import simulate
from ..vehicle import preset
from .common import PaperOutput

__all__ = ["reproduce_youb2010"]

PEAKS = ("peak.body.z", "peak.body.a", "peak.susp.travel", "peak.tire.defl")
SHORT_BUMP = "bump:height=0.05,length=2.0,start=2.0"


def _peak_rows(rows: Sequence[CompareRow]) -> list[dict[str, object]]:
    table: dict[str, dict[str, object]] = {}
    for r in rows:
        if r.metric in PEAKS or metric_parts(r.metric)[0] in ("rms", "aw", "mean_power"):
            entry = table.setdefault(r.metric, {"metric": r.metric, "unit": r.unit})
            entry[r.controller] = r.value
            if r.change_pct is not None:
                entry["change [%]"] = r.change_pct
    return list(table.values())


def _time_figure(car) -> plt.Figure:
    lqr = design_controller(car, "lqr")
    runs = {"passive": simulate(car, road=BUMP, speed=10.0, duration=4.0),
            "LQR (LQG, study's sensors)": simulate(car, road=BUMP, speed=10.0, duration=4.0,
                                                   controller=lqr)}
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    for ax, (name, unit) in zip(axes.ravel(), (("body.z", "m"), ("body.a", "m/s^2"),
                                               ("susp.travel", "m"), ("tire.defl", "m")),
                                strict=True):
        for label, res in runs.items():
            ax.plot(res.time, res[name], label=label)
        ax.set_ylabel(f"{name} [{unit}]")
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Youb et al. (2010): 5 cm, 5 m bump at 10 m/s, passive vs LQR")
    fig.tight_layout()
    return fig


def reproduce_youb2010(out: PaperOutput) -> list[Path]:
    """Write the comparison table, the time histories and the notes."""
    car = preset("youb-quarter-seat")
    rows = compare(car, ["lqr"], duration=20.0).rows
    limit = car.params.corners[0].suspension.travel_limit
    if limit is None:  # the claim is about the stroke limit: the preset must have one
        raise ValueError("the youb-quarter-seat preset lost its travel_limit")
    out.table("passive_vs_lqr", "Passive vs LQR: peaks on a bump, RMS on class C",
              _peak_rows(rows), f"""
**Matches the paper's claim:** with the default LQR (LQG from the study's sensor set: body and
wheel accelerometers and the suspension travel transducer; weights on body and seat
acceleration, travel and tyre deflection) all four peak overshoots are lower than passive, and
the peak travel stays inside the stroke limit of {limit * 1000:.0f} mm; the actuator supplies
energy (mean power > 0).

**Differs:** the paper's parameters, weights and road are lost in the truncated text; the
preset is composed from published parts (MathWorks corner, Stein & Mucka seat, 75 kg driver)
and the bump is a 5 cm, 5 m cosine at 10 m/s. On class C the RMS comfort gain comes with more
suspension travel and dynamic tyre load: the usual LQR trade, which the paper does not discuss.
""")
    short = compare(car, ["lqr"], duration=5.0, bump=SHORT_BUMP).rows
    out.table("short_bump_counter_case", "The same controllers on a short bump (2 m at 10 m/s)",
              [r for r in _peak_rows(short) if r["metric"] in PEAKS], """
A 2 m bump at 10 m/s is a 5 Hz event, between the seat and wheel-hop modes: the comfort-tuned
LQR still lowers body displacement and acceleration, but lets the suspension travel and the
tyre deflection grow. The paper's claim holds for events in the body-mode band; heavier travel
and tyre weights (`lqr:susp.travel=..,tire.defl=..`) trade some comfort back.
""")
    out.figure("bump_time_histories", _time_figure(car), "Bump response, passive vs LQR", """
**What it shows:** the four signals of the paper's comparison over time. The LQR's body
displacement and acceleration peaks are lower and settle faster; its travel and tyre
deflection peaks are lower too on this bump. Signals are measured from static equilibrium.

**Differs:** the paper's own time histories are lost with its truncated text; this is
ridelab's preset on ridelab's bump, so only the qualitative claim can be compared.
""")
    return out.finish("Youb et al. (2010) reproduced by ridelab")
