"""Design sweeps: a grid of vehicle parameters, each design's random-road RMS, the Pareto front.

`sweep_rms` evaluates every design of a grid (`design_grid`, values from `parse_values`) by
covariance analysis on an ISO 8608 road, optionally under a linear controller designed for each
design, and returns a `SweepResult`; `pareto_front` finds the designs no other design beats on
every objective.
"""

from __future__ import annotations

from ..pareto import pareto_front
from .grid import MAX_DESIGNS, design_grid, parse_values
from .run import SweepResult, sweep_report, sweep_rms
from .tune import TuneResult, parse_limit, tune

__all__ = ["MAX_DESIGNS", "SweepResult", "TuneResult", "design_grid", "pareto_front",
           "parse_limit", "parse_values", "sweep_report", "sweep_rms", "tune"]
