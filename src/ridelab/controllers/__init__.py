"""Linear controllers, designed against a `LinearModel` (never a concrete car).

A `LinearController` is a continuous state-space map from named model outputs (its
measurements) to named actuator inputs (its commands); `closed_loop` interconnects it with the
model exactly. Designs: `design_lqr` (full-state LQR or LQG from declared sensors) and
`design_hinf` (the MathWorks active-suspension H∞ set-up, verified by its achieved norm).
`parse_controller` turns a spec such as ``lqr:feedback=state`` into a controller. Every
controller of every family implements the `Controller` protocol (what it measures, what it
commands, its sample time and its `KernelController`); every family is a `Family` declared in
its module's ``FAMILY`` and collected by the registry `FAMILIES` (`ridelab.controllers.spec`).

Sign convention: an actuator force acts upward on the body and downward on the wheel.
"""

from __future__ import annotations

from .base import (
    DEFAULT_SAMPLE_TIME,
    Controller,
    KernelController,
    LinearController,
    SampledController,
    passive,
    state_measurement,
)
from .closed_loop import closed_loop, hinf_norm
from .family import Family, Option
from .hinf import (
    GeneralizedPlant,
    HinfSolution,
    HinfWeights,
    LeadLag,
    design_hinf,
    mathworks_plant,
    synthesize,
)
from .lqr import (
    KalmanFilter,
    LQRDesign,
    QuadraticCost,
    RoadEquilibrium,
    default_sensors,
    default_weights,
    design_lqr,
    kalman_filter,
    lqr_gain,
    output_cost,
    road_equilibrium,
)
from .spec import FAMILIES, parse_controller, register_family

__all__ = [
    "DEFAULT_SAMPLE_TIME",
    "FAMILIES",
    "Controller",
    "Family",
    "GeneralizedPlant",
    "HinfSolution",
    "HinfWeights",
    "KalmanFilter",
    "KernelController",
    "LQRDesign",
    "LeadLag",
    "LinearController",
    "Option",
    "QuadraticCost",
    "RoadEquilibrium",
    "SampledController",
    "closed_loop",
    "default_sensors",
    "default_weights",
    "design_hinf",
    "design_lqr",
    "hinf_norm",
    "kalman_filter",
    "lqr_gain",
    "mathworks_plant",
    "output_cost",
    "parse_controller",
    "passive",
    "register_family",
    "road_equilibrium",
    "state_measurement",
    "synthesize",
]

