"""The kernel's arrays, packed from the model's catalogue: the one list of what the kernel takes.

The compiled recursion (`ridelab.simulation.kernel.run`) and the batch kernel take the model's
nonlinear elements, actuators and controller as four groups of arrays, each a tuple in the
order stated here once: `TYRES` (the unilateral tyres), `CURVES` (the suspensions'
correction curves: bump stops, damper characteristics), `ACTUATORS` and `CONTROL`.
`pack_elements`, `pack_actuators` and `pack_controller` build them, by name, from the model's
catalogue (`ridelab.catalogue`: which input each element acts through, which output it reads)
and the vehicle's parameters; `kernel_groups` orders them into the kernel's tuples, and `pick`
takes one variant's tuple out of a batch's stacked group inside compiled code.

Adding an element kind: a correction curve is a module of `ridelab.elements` (its curve, the
mount it acts through, what it reads); `pack_elements` packs every kind's curves into
`CURVES` and the kernel needs no change. A force that is not a curve of one row needs a
group here and its force in `ridelab.simulation.kernel`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba.core import types
from numba.extending import overload

from ..catalogue import Signal, describe, signal_name
from ..elements import MOUNTS, lift_off, placed_curves
from ..errors import InputError
from ..hook import KernelController, measured_state
from ..linear import LinearModel
from ..params.vehicle import Corner
from .kernel import ACT_FORCE, ACT_SEMI, ACT_VELOCITY

__all__ = [
    "ACTUATORS",
    "COMMANDS",
    "CONTROL",
    "CORRECTIONS",
    "CURVES",
    "ELEMENT_ARRAYS",
    "GROUPS",
    "ROW_ARRAYS",
    "TYRES",
    "Rows",
    "Split",
    "exogenous_inputs",
    "kernel_groups",
    "pack_actuators",
    "pack_controller",
    "pack_elements",
    "pad_curves",
    "pick",
]

#: the unilateral tyres: load rows on the states and the exogenous inputs, static loads,
#: lift-off on, the held input each corrects
TYRES = ("tyre_rows", "tyre_de", "tyre_static", "tyre_on", "tyre_h")
#: the correction curves: argument rows (travel or travel rate), breakpoints, held input
CURVES = ("bs_rows", "bs_de", "bs_x", "bs_f", "bs_h")
#: the actuators: kind, held input, lag, rate limit, bounds, nominal damping, travel-rate rows
#: (semi-active), initial value, dead time [steps]
ACTUATORS = ("act_kind", "act_h", "act_alpha", "act_rate", "act_lo", "act_hi", "act_cnom",
             "act_vrows", "act_vde", "act_init", "act_delay")
#: the controller: measurement rows, period [steps], law kind and parameters, initial state,
#: commanded actuators
CONTROL = ("meas_rows", "meas_de", "meas_h", "ctrl_every", "ctrl_kind", "ctrl_p", "xc0",
           "cmd_act")
#: where the commanded actuators are in `CONTROL` (an empty array: nothing commanded)
COMMANDS = CONTROL.index("cmd_act")
#: the kernel's groups, in its argument order
GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("tyres", TYRES), ("curves", CURVES), ("actuators", ACTUATORS), ("control", CONTROL))
#: every array of the groups, by name
ELEMENT_ARRAYS: tuple[str, ...] = (*TYRES, *CURVES, *ACTUATORS, *CONTROL)
#: the arrays of rows on the states (transformed with the states into modal coordinates)
ROW_ARRAYS = ("tyre_rows", "bs_rows", "act_vrows", "meas_rows")
#: the element kinds the simulation corrects through an input of their own (the mounts of
#: `ridelab.elements`)
CORRECTIONS = MOUNTS


def kernel_groups(arrays: Mapping[str, Any]) -> dict[str, tuple[Any, ...]]:
    """The kernel's group arguments (`GROUPS`) of a run's arrays, by group name.

    Parameters
    ----------
    arrays : mapping
        every name of `ELEMENT_ARRAYS` (the arrays of one run, or a batch's stacked ones).
    """
    return {group: tuple(arrays[name] for name in names) for group, names in GROUPS}


def pick(group: tuple[Any, ...], v: int) -> tuple[Any, ...]:
    """One variant's group out of a batch's stacked group: ``tuple(a[v] for a in group)``
    (in compiled code, where a tuple cannot be built in a loop).

    Parameters
    ----------
    group : tuple of ndarray
        stacked over the variants (first axis).
    v : int
        the variant.
    """
    return tuple(a[v] for a in group)


@overload(pick)
def _pick(group: Any, v: Any) -> Any:  # pragma: no cover - compiled
    if not isinstance(group, types.BaseTuple):
        return None
    items = ", ".join(f"group[{i}][v]" for i in range(len(group)))
    namespace: dict[str, Any] = {}
    # the implementation's parameters must read as the overload's, annotations included
    # (exec inherits this module's postponed annotations: both are the text "Any")
    exec(f"def impl(group: Any, v: Any):\n    return ({items},)\n", namespace)
    return namespace["impl"]


@dataclass(frozen=True)
class Split:
    """The model's inputs split into exogenous (FOH) and held (ZOH) columns.

    Attributes
    ----------
    exo, held : tuple of str
        the input names of each part, in the model's order.
    iexo, iheld : ndarray of int
        their columns of B and D.
    """

    exo: tuple[str, ...]
    held: tuple[str, ...]
    iexo: np.ndarray
    iheld: np.ndarray

    @classmethod
    def of(cls, model: LinearModel) -> Split:
        """The split of a model's inputs (`exogenous_inputs` and the rest).

        Parameters
        ----------
        model : LinearModel
        """
        exo = exogenous_inputs(model)
        held = tuple(u for u in model.inputs if u not in exo)
        return cls(exo, held, np.array([model.input_index(u) for u in exo], dtype=np.int64),
                   np.array([model.input_index(u) for u in held], dtype=np.int64))


def exogenous_inputs(model: LinearModel) -> tuple[str, ...]:
    """The model's exogenous inputs (roads and loads, first-order hold), in its order.

    Parameters
    ----------
    model : LinearModel
    """
    return model.catalogue.exogenous()


def _input(model: LinearModel, name: str) -> Signal:
    return model.catalogue.signal(name, "input") or describe(name, kind="input")


class Rows:
    """Output rows of the model split into state, exogenous and held parts (``cx, de, dh``:
    ``y = cx @ x + de @ e + dh @ h``).

    Parameters
    ----------
    model : LinearModel
    split : Split
    """

    def __init__(self, model: LinearModel, split: Split) -> None:
        self.model, self.split = model, split

    def state(self, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The rows of an output, or of ``state:<name>`` (a state itself).

        Parameters
        ----------
        name : str
        """
        state = measured_state(name)
        if state is not None:
            cx = np.zeros(len(self.model.states))
            try:
                cx[self.model.states.index(state)] = 1.0
            except ValueError:
                raise InputError(f"unknown state {state!r} in measurement {name!r}") from None
            return cx, np.zeros(self.split.iexo.size), np.zeros(self.split.iheld.size)
        i = self.model.output_index(name)
        d = self.model.D[i]
        return self.model.C[i].copy(), d[self.split.iexo].copy(), d[self.split.iheld].copy()


def _stack(rows: list[np.ndarray], width: int) -> np.ndarray:
    return np.ascontiguousarray(np.array(rows, dtype=float).reshape(len(rows), width))


def pad_curves(curves_: Sequence[tuple[np.ndarray, np.ndarray]],
               width: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Breakpoint arrays ``(n, width)`` of several curves, the shorter ones extended along
    their last segment (the same curve: the kernel extrapolates along it anyway).

    Parameters
    ----------
    curves_ : sequence of (ndarray, ndarray)
        breakpoints ``(x, f)`` of each curve.
    width : int, optional
        at least this many breakpoints.
    """
    width = max([width or 2] + [x.size for x, _ in curves_])
    X, F = np.zeros((len(curves_), width)), np.zeros((len(curves_), width))
    for i, (x, f) in enumerate(curves_):
        slope = (f[-1] - f[-2]) / (x[-1] - x[-2])
        extra = x[-1] + np.arange(1, width - x.size + 1)
        X[i] = np.concatenate([x, extra])
        F[i] = np.concatenate([f, f[-1] + slope * (extra - x[-1])])
    return X, F


def pack_elements(rows: Rows, corners: Mapping[str, Corner]
                  ) -> tuple[dict[str, Any], tuple[tuple[int, float], ...]]:
    """The kernel's arrays of the unilateral tyres (`TYRES`, the model's ``lift_off``
    elements) and of the correction curves (`CURVES`: every curve of the element kinds of
    `ridelab.elements` on the model's mounts, in the order of the held inputs, kind by kind);
    and the travel bounds of the curves that have one (the bump stops' limits) by curve index.

    Parameters
    ----------
    rows : Rows
    corners : mapping of str to Corner
        the vehicle's corners by name.
    """
    split, model = rows.split, rows.model
    t_rows, t_exo, t_static, t_on, t_h = [], [], [], [], []
    for j, name in enumerate(split.held):
        element = model.catalogue.element_of_input(name)
        if element is not None and element.kind == lift_off.MOUNT:
            cx, ce, _ = rows.state(element.reads[lift_off.ARGUMENT])
            t_rows.append(cx)
            t_exo.append(ce)
            t_static.append(model.static[signal_name("tire.static_load",
                                                     corner=element.corner)])
            t_on.append(lift_off.on(corners[element.corner]))
            t_h.append(j)
    c_rows: list[np.ndarray] = []
    c_exo: list[np.ndarray] = []
    c_curves: list[tuple[np.ndarray, np.ndarray]] = []
    c_h: list[int] = []
    stops: list[tuple[int, float]] = []
    held = {name: j for j, name in enumerate(split.held)}
    for element, kind, place, curve in placed_curves(model.catalogue, corners,
                                                     inputs=split.held):
        cx, ce, _ = rows.state(element.reads[kind.argument])
        reach = kind.reach(place)
        if reach is not None:
            stops.append((len(c_h), reach))
        c_rows.append(cx)
        c_exo.append(ce)
        c_curves.append(curve)
        c_h.append(held[element.input])
    nx, ne = len(model.states), split.iexo.size
    bs_x, bs_f = pad_curves(c_curves)
    return {
        "tyre_rows": _stack(t_rows, nx), "tyre_de": _stack(t_exo, ne),
        "tyre_static": np.array(t_static, float), "tyre_on": np.array(t_on, np.bool_),
        "tyre_h": np.array(t_h, np.int64),
        "bs_rows": _stack(c_rows, nx), "bs_de": _stack(c_exo, ne), "bs_x": bs_x, "bs_f": bs_f,
        "bs_h": np.array(c_h, np.int64),
    }, tuple(stops)


def pack_actuators(rows: Rows, corners: Mapping[str, Corner] | None,
                   dt: float) -> dict[str, Any]:
    """The kernel's arrays of the actuators (`ACTUATORS`): each held ``act`` input's kind,
    lag, rate limit, saturation, dead time and (semi-active) the travel-rate row.

    Parameters
    ----------
    rows : Rows
    corners : mapping of str to Corner, optional
        the vehicle's corners (None: ideal force or velocity sources).
    dt : float
        the simulation step [s].
    """
    split = rows.split
    nx, ne = len(rows.model.states), split.iexo.size
    ints: dict[str, list[int]] = {"act_kind": [], "act_h": [], "act_delay": []}
    floats: dict[str, list[float]] = {k: [] for k in ("act_alpha", "act_rate", "act_lo",
                                                     "act_hi", "act_cnom", "act_init")}
    vrows: list[np.ndarray] = []
    vexo: list[np.ndarray] = []
    for j, name in enumerate(split.held):
        signal = _input(rows.model, name)
        if signal.part != "act":
            continue
        sp = corners[signal.corner].suspension if corners else None
        kind = {"force": ACT_FORCE, "velocity": ACT_VELOCITY, "semi-active": ACT_SEMI}[
            sp.actuator if sp else ("velocity" if signal.quantity == "act.velocity"
                                    else "force")]
        bw = sp.actuator_bandwidth if sp else None
        a = 1.0 - math.exp(-2 * math.pi * bw * dt) if bw else 1.0
        limit = (sp.velocity_limit if kind == ACT_VELOCITY else sp.force_limit) if sp else None
        r = sp.force_rate_limit * dt if sp and sp.force_rate_limit and kind == ACT_FORCE \
            else math.inf
        if kind == ACT_SEMI and sp is not None and sp.damping_min is not None \
                and sp.damping_max is not None:
            tau = sp.damper_time_constant
            a = 1.0 - math.exp(-dt / tau) if tau else 1.0
            lo_, hi_, c0 = sp.damping_min, sp.damping_max, sp.damping
            element = rows.model.catalogue.element_of_input(name)
            rate_of = element.reads["rate"] if element is not None and "rate" in \
                element.reads else signal_name("act.velocity", corner=signal.corner)
            cx, ce, _ = rows.state(rate_of)
        else:
            lo_, hi_, c0 = (-limit, limit, 0.0) if limit else (-math.inf, math.inf, 0.0)
            cx, ce = np.zeros(nx), np.zeros(ne)
        steps = round(sp.actuator_delay / dt) if sp and sp.actuator_delay else 0
        for key, i in (("act_kind", kind), ("act_h", j), ("act_delay", steps)):
            ints[key].append(i)
        for key, x in (("act_alpha", a), ("act_rate", r), ("act_lo", lo_), ("act_hi", hi_),
                       ("act_cnom", c0), ("act_init", c0)):
            floats[key].append(x)
        vrows.append(cx)
        vexo.append(ce)
    return {**{k: np.array(v, np.int64) for k, v in ints.items()},
            **{k: np.array(v, float) for k, v in floats.items()},
            "act_vrows": _stack(vrows, nx), "act_vde": _stack(vexo, ne)}



def pack_controller(ctrl: KernelController, rows: Rows, dt: float) -> dict[str, Any]:
    """The kernel's arrays of the controller (`CONTROL`): its measurement rows, sample period
    in steps, law and parameters, and the actuators it commands.

    Parameters
    ----------
    ctrl : KernelController
    rows : Rows
    dt : float
        the simulation step [s].

    Raises
    ------
    InputError
        a sample time that is not a multiple of dt, or a command that is not an actuator.
    """
    split = rows.split
    every = max(1, round(ctrl.sample_time / dt))
    if abs(every * dt - ctrl.sample_time) > 1e-9 * ctrl.sample_time:
        raise InputError(f"controller sample time {ctrl.sample_time:g} s is not a multiple "
                         f"of dt {dt:g} s", where=ctrl.name)
    acts = [u for u in split.held if _input(rows.model, u).part == "act"]
    cmd = []
    for c in ctrl.commands:
        if c not in acts:
            raise InputError(f"controller {ctrl.name!r} commands {c!r}, which is not an "
                             f"actuator input of this vehicle ({', '.join(acts) or 'none'})")
        cmd.append(acts.index(c))
    meas = [rows.state(m) for m in ctrl.measurements]
    nx, ne, nh = len(rows.model.states), split.iexo.size, split.iheld.size
    return {
        "meas_rows": _stack([m[0] for m in meas], nx),
        "meas_de": _stack([m[1] for m in meas], ne),
        "meas_h": _stack([m[2] for m in meas], nh), "ctrl_every": every,
        "ctrl_kind": ctrl.law, "ctrl_p": np.ascontiguousarray(ctrl.params, dtype=float),
        "xc0": np.ascontiguousarray(ctrl.state0, dtype=float),
        "cmd_act": np.array(cmd, np.int64),
    }
