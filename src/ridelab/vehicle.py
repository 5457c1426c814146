"""`Vehicle`: a validated vehicle description and the models built from it."""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping
from functools import cached_property
from typing import TYPE_CHECKING, Any

from .errors import InputError
from .fileio import as_path
from .linear import LinearModel
from .models import build_linear_model
from .params import VehicleParams, parse_vehicle, preset_names, preset_text, read_vehicle_file
from .params.vehicle import overriding_keys

if TYPE_CHECKING:
    from .roads.wheels import WheelPosition

__all__ = ["Vehicle", "load_vehicle", "preset", "track_width", "vehicle_wheels"]


class Vehicle:
    """A vehicle: its parameters and, on demand, its linear model.

    Parameters
    ----------
    params : VehicleParams
        validated parameters (use `load_vehicle` or `preset` to make one).
    """

    def __init__(self, params: VehicleParams) -> None:
        self.params = params

    def __repr__(self) -> str:
        p = self.params
        def count(n: int, what: str) -> str:
            return f"{n} {what}" + ("" if n == 1 else "s")

        return (f"Vehicle({self.name!r}, model={self.model!r}, "
                f"{count(len(p.corners), 'corner')}, {count(len(p.passengers), 'passenger')})")

    def _repr_html_(self) -> str:
        from ._html import html_table, key_values

        p = self.params
        model = self.linear_model()
        items = {"model": self.model, "body mass [kg]": p.body.mass,
                 "passengers": ", ".join(f"{q.params.seat} ({q.params.body_mass:g} kg)"
                                         for q in p.passengers) or "none",
                 "states / inputs / outputs": f"{len(model.states)} / {len(model.inputs)} / "
                                              f"{len(model.outputs)}"}
        corners = [{"corner": c.name or "-", "spring [N/m]": c.suspension.stiffness,
                    "damper [N s/m]": c.suspension.damping,
                    "anti-roll bar [N m/rad]": c.suspension.anti_roll_bar,
                    "actuator": c.suspension.actuator, "wheel [kg]": c.wheel.mass,
                    "tyre [N/m]": c.tire.stiffness} for c in p.corners]
        return key_values(f"Vehicle {self.name}", items) + html_table(corners)

    @property
    def name(self) -> str:
        """The vehicle's name."""
        return self.params.name

    @property
    def model(self) -> str:
        """Model kind: quarter, quarter-seat, half-pitch, half-roll or full."""
        return self.params.model

    @cached_property
    def _linear(self) -> LinearModel:
        return build_linear_model(self.params)

    def linear_model(self) -> LinearModel:
        """The vehicle's continuous `LinearModel` (built once, then cached)."""
        return self._linear

    @cached_property
    def _simulation(self) -> LinearModel:
        return build_linear_model(self.params, nonlinear=True)

    def simulation_model(self) -> LinearModel:
        """The linear model plus the correction-force inputs of the nonlinear elements
        (``nl.*.force``: tyre lift-off, bump stops) that the simulation drives."""
        return self._simulation

    def modified(self, changes: Mapping[str, Any], *, name: str | None = None) -> Vehicle:
        """A copy with some file keys changed, validated like a file.

        Parameters
        ----------
        changes : mapping
            dotted file keys to new values, e.g. ``{"suspension.actuator": "velocity",
            "suspension.front.damping": 2000.0}``; an entry of an array of tables by its index
            (``{"passenger.0.seated_mass": 90.0}``); a value of None deletes the key.
        name : str, optional
            the new vehicle's name.

        Examples
        --------
        >>> lb = preset("mathworks-quarter").modified({"suspension.actuator": "velocity"})
        >>> "act.velocity" in lb.linear_model().inputs
        True
        """
        if not isinstance(changes, Mapping):
            raise InputError(f"changes={changes!r} must be a mapping of dotted file keys to "
                             "values (e.g. {'body.mass': 320.0})", where="changes")
        for dotted in changes:
            if not isinstance(dotted, str):
                raise InputError(f"{dotted!r} is of type {type(dotted).__name__}, not a dotted "
                                 "file key (e.g. 'body.mass')", where="changes")
        raw = _copy_tree(self.params.raw)
        where = f"{self.name} (modified)"
        for dotted, value in changes.items():
            *path, last = dotted.split(".")
            node: Any = raw
            for key in path:
                if isinstance(node, list):  # an array of tables: [[passenger]] by index
                    if not (key.isdigit() and int(key) < len(node)):
                        raise InputError(f"key {dotted!r}: {key!r} is not an index of the "
                                         f"{len(node)} entries before it (0 to "
                                         f"{len(node) - 1})", where=where)
                    node = node[int(key)]
                else:
                    node = node.setdefault(key, {})
                if isinstance(node, list) and key == path[-1]:
                    raise InputError(f"key {dotted!r}: {key!r} is an array of tables: name "
                                     f"one by its index, e.g. '{key}.0.{last}'", where=where)
                if not isinstance(node, dict | list):
                    raise InputError(f"key {dotted!r}: {key!r} is not a table", where=where)
            if value is None:
                node.pop(last, None)
            else:
                node[last] = value
        if name is not None:
            raw["name"] = name
        for dotted, value in changes.items():
            shadow = overriding_keys(raw, str(raw.get("model", "")), dotted)
            if value is not None and shadow:
                raise InputError(f"key {dotted!r} would change nothing: {', '.join(shadow)} "
                                 "override it at every corner (change those)", where=where)
        return Vehicle(parse_vehicle(raw, where=where, changed=changes))


def _copy_tree(value: Any) -> Any:
    """A copy of a parsed TOML tree: its tables and arrays new, its leaves (str, numbers, dates:
    immutable) shared — what `copy.deepcopy` gives, without its memo (a quarter of a sweep
    design's file check)."""
    if isinstance(value, Mapping):
        return {k: _copy_tree(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_copy_tree(v) for v in value]
    return value


def preset(name: str) -> Vehicle:
    """A shipped vehicle by name (see `ridelab.params.preset_names`).

    Parameters
    ----------
    name : str
        a shipped preset (`ridelab.preset_names`), e.g. ``"sedan"``.
    """
    raw = tomllib.loads(preset_text(name))
    return Vehicle(parse_vehicle(raw, where=f"preset {name}"))


def load_vehicle(path_or_preset: str | os.PathLike[str]) -> Vehicle:
    """Read a vehicle file, or take a preset when the argument names one.

    Parameters
    ----------
    path_or_preset : str or path-like
        a vehicle file (TOML), or the name of a shipped preset.

    Raises
    ------
    InputError
        the file does not exist and is not a preset name, does not parse, or breaks a rule.
    """
    p = as_path(path_or_preset, what="vehicle file")
    text = os.fspath(path_or_preset)
    if not p.exists() and text in preset_names():
        return preset(text)
    if not p.exists():
        raise InputError(f"no such vehicle file, and not a preset (presets: "
                         f"{', '.join(preset_names())})", where=text)
    return Vehicle(read_vehicle_file(p))


def vehicle_wheels(car: Vehicle) -> tuple[WheelPosition, ...]:
    """The vehicle's wheels for road inputs: name, x and y from the CG [m], track (y >= 0:
    left); a random road's coherence takes the track width from their y.

    Parameters
    ----------
    car : Vehicle
    """
    from .roads.wheels import WheelPosition

    return tuple(WheelPosition(c.name, c.x, "left" if c.y >= 0.0 else "right", c.y)
                 for c in car.params.corners)


def track_width(car: Vehicle) -> float:
    """Distance between the left and right wheel tracks [m], the mean over the axles; 0 for a
    vehicle with wheels on one track only (quarter car, pitch half car).

    Parameters
    ----------
    car : Vehicle
    """
    left = [c.y for c in car.params.corners if c.y >= 0.0]
    right = [c.y for c in car.params.corners if c.y < 0.0]
    if not left or not right:
        return 0.0
    return float(sum(left) / len(left) - sum(right) / len(right))
