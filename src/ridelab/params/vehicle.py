"""Vehicle parameters: reading and validating vehicle files (TOML, `conventions.md`).

A file describes one vehicle. Unknown keys are errors; every error is an `InputError` whose one
line names the file, the key, the value and the rule.

Per-corner sections of half and full cars are layered: keys written directly in
``[suspension]`` apply to every corner, ``[suspension.front]`` (``rear``; ``left``/``right`` in a
roll half car) to an axle or side, ``[suspension.fl]`` (``f``, ``r``, ``l`` ...) to one corner;
the most specific wins. The same holds for ``[wheel]`` and ``[tire]``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from ..elements import CURVE_KINDS, curves
from ..errors import InputError
from .passenger import ResolvedPassenger, resolve_passenger
from .schema import (
    BodyParams,
    GeometryParams,
    ModelKind,
    PassengerParams,
    SeatParams,
    SteeringParams,
    SuspensionParams,
    TireParams,
    WheelParams,
)

__all__ = ["Corner", "VehicleParams", "overriding_keys", "parse_vehicle", "read_vehicle_file"]

MODELS: tuple[str, ...] = ("quarter", "quarter-seat", "half-pitch", "half-roll", "full")

#: corner -> layers (sub-table names) from least to most specific, per model
_LAYERS: dict[str, dict[str, tuple[str, ...]]] = {
    "quarter": {"": ()},
    "quarter-seat": {"": ()},
    "half-pitch": {"f": ("front", "f"), "r": ("rear", "r")},
    "half-roll": {"l": ("left", "l"), "r": ("right", "r")},
    "full": {"fl": ("front", "left", "fl"), "fr": ("front", "right", "fr"),
             "rl": ("rear", "left", "rl"), "rr": ("rear", "right", "rr")},
}
_COMMON_KEYS = {"name", "model", "source", "description", "passenger"}
_SECTION_KEYS = {
    "quarter": {"body", "wheel", "suspension", "tire"},
    "quarter-seat": {"body", "wheel", "suspension", "tire", "seat"},
    "half-pitch": {"body", "geometry", "wheel", "suspension", "tire"},
    "half-roll": {"body", "geometry", "wheel", "suspension", "tire"},
    "full": {"body", "geometry", "wheel", "suspension", "tire", "steering"},
}
#: the [geometry] keys each model uses (any other would be silently ignored: refused)
_GEOMETRY_KEYS = {
    "half-pitch": {"cg_to_front_axle", "cg_to_rear_axle", "pitch_center_height"},
    "half-roll": {"track", "cg_lateral_offset", "roll_center_height"},
    "full": {"cg_to_front_axle", "cg_to_rear_axle", "track_front", "track_rear", "track",
             "cg_lateral_offset", "roll_center_height_front", "roll_center_height_rear",
             "pitch_center_height"},
}
_REQUIRED_GEOMETRY = {
    "half-pitch": ("cg_to_front_axle", "cg_to_rear_axle"),
    "half-roll": ("track",),
    "full": ("cg_to_front_axle", "cg_to_rear_axle", "track_front", "track_rear"),
}


@dataclass(frozen=True)
class Corner:
    """One wheel station: where it is and what it is made of.

    Attributes
    ----------
    name : str
        location suffix (``""`` for a quarter car, ``f``/``r``, ``l``/``r``, ``fl`` ...).
    x, y : float
        position from the body's CG [m] (x forward, y left).
    axle : str
        ``front`` or ``rear`` (``front`` for quarter and roll half cars).
    suspension, wheel, tire
        the corner's parameters.
    """

    name: str
    x: float
    y: float
    axle: str
    suspension: SuspensionParams
    wheel: WheelParams
    tire: TireParams


@dataclass(frozen=True)
class VehicleParams:
    """A validated vehicle: everything a model builder needs, in SI units.

    Attributes
    ----------
    name : str
        the vehicle's name.
    model : str
        ``quarter``, ``quarter-seat``, ``half-pitch``, ``half-roll`` or ``full``.
    source : str
        where the values come from (a citation).
    body : BodyParams
        the ``[body]`` table.
    geometry : GeometryParams
        the ``[geometry]`` table.
    corners : tuple of Corner
        each corner's resolved suspension, wheel and tyre (layered tables applied).
    seat : SeatParams or None
        the quarter-seat model's ``[seat]``.
    passengers : tuple of ResolvedPassenger
        the ``[[passenger]]`` entries with their seated bodies.
    raw : mapping
        the file's tables as read (for `Vehicle.modified`).
    origin : str
        the file or preset it was read from.
    steering : SteeringParams or None
        the ``[steering]`` table (full cars driven in the road plane).
    """

    name: str
    model: ModelKind
    source: str
    body: BodyParams
    geometry: GeometryParams
    corners: tuple[Corner, ...]
    seat: SeatParams | None
    passengers: tuple[ResolvedPassenger, ...]
    raw: Mapping[str, Any]
    origin: str = "vehicle"
    steering: SteeringParams | None = None

    @property
    def pitch_inertia(self) -> float:
        """Body pitch inertia [kg m^2]: given, or from the corners' static mass split."""
        if self.body.pitch_inertia is not None:
            return self.body.pitch_inertia
        return sum(m * c.x**2 for m, c in zip(self.corner_masses(), self.corners, strict=True))

    @property
    def roll_inertia(self) -> float:
        """Body roll inertia [kg m^2]: given, or from the corners' static mass split."""
        if self.body.roll_inertia is not None:
            return self.body.roll_inertia
        return sum(m * c.y**2 for m, c in zip(self.corner_masses(), self.corners, strict=True))

    def corner_masses(self) -> tuple[float, ...]:
        """The body mass split statically onto the corners [kg] (lever rule in x and y)."""
        xs = sorted({c.x for c in self.corners})
        ys = sorted({c.y for c in self.corners})
        return tuple(self.body.mass * _share(c.x, xs) * _share(c.y, ys) for c in self.corners)


def _share(v: float, grid: list[float]) -> float:
    """Lever-rule share of a load at 0 carried by the support at v among two supports."""
    if len(grid) == 1:
        return 1.0
    lo, hi = grid
    return (0.0 - lo) / (hi - lo) if v == hi else (hi - 0.0) / (hi - lo)


def read_vehicle_file(path: str | Path) -> VehicleParams:
    """Read and validate a vehicle file.

    Parameters
    ----------
    path : str or path-like
        a vehicle file (TOML).

    Raises
    ------
    InputError
        the file does not exist, does not parse or breaks a rule (message names the key).
    """
    from ..fileio import parse_toml, read_text

    p = Path(path)
    raw = parse_toml(read_text(p, what="vehicle file"), where=str(p))
    _read_curve_files(raw, p.parent, str(p))
    return parse_vehicle(raw, where=str(p))


#: curve keys that may name a CSV file (relative to the vehicle file), and its columns: the
#: element kinds' (`ridelab.elements`) and the semi-active damper's bounds
_CURVE_FILES = {**{key: columns for kind in CURVE_KINDS for key, columns in kind.files.items()},
                "damping_min_curve": ("velocity", "force"),
                "damping_max_curve": ("velocity", "force")}


def _read_curve_files(raw: dict[str, Any], folder: Path, where: str) -> None:
    """Replace each curve given as a file name by the file's ``[x, F]`` pairs, in place."""
    table = raw.get("suspension")
    if not isinstance(table, dict):
        return
    for path, section in [("suspension", table)] + [
            (f"suspension.{k}", v) for k, v in table.items() if isinstance(v, dict)]:
        for key, columns in _CURVE_FILES.items():
            if isinstance(section.get(key), str):
                try:
                    section[key] = curves.read_curve_csv(folder / section[key], columns)
                except ValueError as exc:
                    raise InputError(f"key '{path}.{key}': {exc}", where=where) from None


def parse_vehicle(raw: Mapping[str, Any], *, where: str = "vehicle",
                  changed: Mapping[str, Any] | None = None) -> VehicleParams:
    """Validate a vehicle description given as a dict (the parsed TOML).

    Parameters
    ----------
    raw : mapping
        the vehicle file's tables (as `tomllib` reads them).
    where : str
        the file or preset, for error messages.
    changed : mapping, optional
        dotted keys to values: ``raw`` is a validated vehicle with only these changed, so the
        magnitudes of these alone are checked (`ridelab.Vehicle.modified`; a sweep design's
        file check); every other rule applies to the whole.
    """
    model = raw.get("model")
    if model not in MODELS:
        raise InputError(f"key 'model': value {model!r} is not one of {', '.join(MODELS)}",
                         where=where)
    allowed = _COMMON_KEYS | _SECTION_KEYS[model]
    for key in raw:
        if key not in allowed:
            raise InputError(f"unknown key {key!r} for model {model!r} (allowed: "
                             f"{', '.join(sorted(allowed))})", where=where)
    for key in ("name", "source", "description"):
        if key in raw and not isinstance(raw[key], str):
            raise InputError(f"key {key!r}: value {raw[key]!r} must be a string", where=where)
    if changed is None:
        _check_magnitudes(raw, "", where)
    else:
        for dotted, value in changed.items():
            _check_magnitudes(value, dotted, where)
    body = _section(BodyParams, raw, "body", where)
    geometry = _section(GeometryParams, raw, "geometry", where, required=False)
    _check_geometry(geometry, model, where)
    _check_geometry_keys(raw.get("geometry", {}), model, where)
    _check_centres(body, geometry, model, where)
    _check_rollover(body, geometry, model, where)
    corners = _axle_values(_corners(raw, model, geometry, where), where)
    _check_axles(corners, where)
    seat = _section(SeatParams, raw, "seat", where) if model == "quarter-seat" else None
    steering = _section(SteeringParams, raw, "steering", where) if "steering" in raw else None
    params = VehicleParams(
        name=str(raw.get("name", model)), model=model, source=str(raw.get("source", "")),
        body=body, geometry=geometry, corners=corners, seat=seat, passengers=(), raw=raw,
        origin=where, steering=steering)
    passengers = _passengers(raw, params, where)
    return VehicleParams(**{**params.__dict__, "passengers": passengers})


#: (word in the key, lowest, highest, unit): the range of any road vehicle's values, wide
#: enough for a toy model and a mining truck, narrow enough that the model stays computable
#: (a mass of 1e-300 kg gives modes at 1e150 Hz; 1e308 kg overflows the static loads).
MAGNITUDES: tuple[tuple[str, float, float, str], ...] = (
    ("inertia", 1e-6, 1e9, "kg m^2"),
    ("mass", 1e-3, 1e7, "kg"),
    ("stiffness", 1e-3, 1e12, "N/m (N/rad for cornering)"),
    ("damping", 0.0, 1e10, "N s/m"),
    ("anti_roll_bar", 0.0, 1e10, "N m/rad"),
    ("force_limit", 1e-6, 1e9, "N"),
    ("height", -1e3, 1e3, "m"),
    ("track", 1e-3, 1e3, "m"),
    ("axle", 1e-3, 1e3, "m"),
    ("travel_limit", 1e-6, 1e3, "m"),
    ("position", -1e3, 1e3, "m"),
)


def _check_magnitudes(value: Any, key: str, where: str) -> None:
    """Refuse a number outside `MAGNITUDES` for its kind of key, naming the key."""
    if isinstance(value, Mapping):
        for k, v in value.items():
            _check_magnitudes(v, f"{key}.{k}" if key else str(k), where)
        return
    if isinstance(value, list):
        for i, v in enumerate(value):
            _check_magnitudes(v, f"{key}[{i}]", where)
        return
    if isinstance(value, bool) or not isinstance(value, int | float):
        return
    rule = _magnitude_rule(key.rpartition(".")[2].split("[")[0])
    if rule is None:
        return
    low, high, unit = rule
    size = abs(value)
    if math.isfinite(value) and (size > high or (value != 0 and size < max(low, 0.0))):
        raise InputError(f"key {key!r}: value {value!r} is outside the range "
                         f"{low:g} to {high:g} {unit} of a road vehicle", where=where)


@functools.lru_cache(maxsize=1024)
def _magnitude_rule(leaf: str) -> tuple[float, float, str] | None:
    """The first `MAGNITUDES` rule whose word is in a key's last part, or None."""
    for word, low, high, unit in MAGNITUDES:
        if word in leaf:
            return low, high, unit
    return None


def _format_error(exc: ValidationError, prefix: str, where: str,
                  origin: Mapping[str, str] | None = None) -> InputError:
    err = exc.errors(include_url=False)[0]
    loc = [str(part) for part in err["loc"]]
    key = ".".join(loc)
    if origin and loc and loc[0] in origin:
        key = origin[loc[0]] + ("." + ".".join(loc[1:]) if len(loc) > 1 else "")
    elif prefix:
        key = f"{prefix}.{key}" if key else prefix
    if err["type"] == "missing":
        return InputError(f"key {key!r} is required but missing", where=where)
    msg = err["msg"].removeprefix("Value error, ")
    first = msg.split(" ", 1)[0]
    if not loc and first in (origin or {}):  # a rule of the section naming one of its keys
        return InputError(f"key {origin[first]!r}: {msg}", where=where)  # type: ignore[index]
    if err["type"] == "extra_forbidden":
        return InputError(f"unknown key {key!r}", where=where)
    value = err.get("input")
    shown = "" if isinstance(value, dict) else f" value {value!r}:"
    return InputError(f"key {key!r}:{shown} {msg}", where=where)


def _section(cls: type[BaseModel], raw: Mapping[str, Any], key: str, where: str, *,
             required: bool = True) -> Any:
    data = raw.get(key, None if required else {})
    if data is None:
        raise InputError(f"section [{key}] is required but missing", where=where)
    if not isinstance(data, dict):
        raise InputError(f"key {key!r} must be a table ([{key}]), got {data!r}", where=where)
    try:
        return cls.model_validate(data)
    except ValidationError as exc:
        raise _format_error(exc, key, where) from None


def _check_geometry(g: GeometryParams, model: str, where: str) -> None:
    for key in _REQUIRED_GEOMETRY.get(model, ()):
        if getattr(g, key) is None and not (key.startswith("track_") and g.track is not None):
            raise InputError(f"key 'geometry.{key}' is required for model {model!r} but "
                             "missing", where=where)
    if model == "full" and abs(g.cg_lateral_offset) >= 0.5 * min(_tracks(g)):
        raise InputError(f"key 'geometry.cg_lateral_offset': value {g.cg_lateral_offset!r} "
                         "must lie inside the track", where=where)


def _check_geometry_keys(table: Mapping[str, Any], model: str, where: str) -> None:
    """A [geometry] key the model does not use would change nothing: refuse it."""
    used = _GEOMETRY_KEYS.get(model, set())
    for key in table:
        if key not in used:
            raise InputError(f"key 'geometry.{key}' does not apply to model {model!r} (its "
                             f"geometry keys: {', '.join(sorted(used))})", where=where)


def _check_centres(body: BodyParams, g: GeometryParams, model: str, where: str) -> None:
    """Roll and pitch centres lie below the body's CG: above it, a lateral (longitudinal)
    acceleration would lean the body into the turn (tip it backwards under braking)."""
    keys = {"half-roll": ("roll_center_height",), "half-pitch": ("pitch_center_height",),
            "full": ("roll_center_height_front", "roll_center_height_rear",
                     "pitch_center_height")}.get(model, ())
    for key in keys:
        value = getattr(g, key)
        if value >= body.cg_height:
            raise InputError(f"key 'geometry.{key}': value {value!r} m must lie below the "
                             f"body's centre of gravity (body.cg_height = {body.cg_height!r} m)"
                             ": a centre at or above the CG is not a car's", where=where)


#: the least static stability factor track / (2 cg_height) [g] a vehicle file may give: heavy
#: trucks, the least stable road vehicles, have rigid-vehicle factors of about 0.5-0.8 and
#: rollover thresholds of 0.25-0.4 g with their roll compliance (Winkler, "Rollover of heavy
#: commercial vehicles", UMTRI Research Review 31(4), 2000); below 0.25 g a vehicle would tip
#: over in ordinary driving, and the figure is almost always a mistyped cg_height or track
MIN_STABILITY_FACTOR = 0.25


def _check_rollover(body: BodyParams, g: GeometryParams, model: str, where: str) -> None:
    """Refuse a CG so high over the track that the vehicle would roll over at a lateral
    acceleration below `MIN_STABILITY_FACTOR` g, rigid (track / (2 cg_height))."""
    if model not in ("half-roll", "full"):
        return
    tracks = [t for t in _tracks(g) if t > 0.0]
    if not tracks:
        return
    track = min(tracks)
    factor = track / (2.0 * body.cg_height)
    if factor < MIN_STABILITY_FACTOR:
        raise InputError(f"key 'body.cg_height': value {body.cg_height!r} m over a {track:g} m "
                         f"track tips the vehicle over at {factor:.2g} g (track / (2 cg_height));"
                         f" a road vehicle's is at least {MIN_STABILITY_FACTOR:g} g: check "
                         "cg_height and the track", where=where)


def _tracks(g: GeometryParams) -> tuple[float, float]:
    front = g.track_front if g.track_front is not None else g.track
    rear = g.track_rear if g.track_rear is not None else g.track
    return float(front or 0.0), float(rear or 0.0)


def _given(value: float | None) -> float:
    """A [geometry] value the model requires (`_REQUIRED_GEOMETRY`, checked at load)."""
    assert value is not None, "required geometry is checked when the file is read"
    return value


def _position(name: str, model: str, g: GeometryParams) -> tuple[float, float, str]:
    """Corner position from the CG [m] and its axle."""
    if model in ("quarter", "quarter-seat"):
        return 0.0, 0.0, "front"
    tf, tr = _tracks(g)
    e = g.cg_lateral_offset
    if model == "half-pitch":
        return ((_given(g.cg_to_front_axle), 0.0, "front") if name == "f"
                else (-_given(g.cg_to_rear_axle), 0.0, "rear"))
    if model == "half-roll":
        track = _given(g.track)
        return (0.0, 0.5 * track - e, "front") if name == "l" else (0.0, -0.5 * track - e,
                                                                     "front")
    front = name[0] == "f"
    x = _given(g.cg_to_front_axle) if front else -_given(g.cg_to_rear_axle)
    t = tf if front else tr
    y = 0.5 * t - e if name[1] == "l" else -0.5 * t - e
    return x, y, "front" if front else "rear"


_Part = TypeVar("_Part", SuspensionParams, WheelParams, TireParams)


def _corner_part(raw: Mapping[str, Any], section: str, cls: type[_Part], names: tuple[str, ...],
                 layer_names: set[str], where: str) -> _Part:
    """One corner's [suspension], [wheel] or [tire], merged from its layers and validated."""
    merged, origin = _merge_layers(raw, section, names, layer_names, where)
    try:
        return cls.model_validate(merged)
    except ValidationError as exc:
        raise _corner_error(exc, section, names, where, origin) from None


def _corners(raw: Mapping[str, Any], model: str, g: GeometryParams,
             where: str) -> tuple[Corner, ...]:
    layers = _LAYERS[model]
    layer_names = {name for names in layers.values() for name in names}
    out = []
    for corner, names in layers.items():
        suspension = _corner_part(raw, "suspension", SuspensionParams, names, layer_names,
                                  where)
        wheel = _corner_part(raw, "wheel", WheelParams, names, layer_names, where)
        tire = _corner_part(raw, "tire", TireParams, names, layer_names, where)
        x, y, axle = _position(corner, model, g)
        out.append(Corner(corner, x, y, axle, suspension=suspension, wheel=wheel, tire=tire))
    return tuple(out)


def _corner_error(exc: ValidationError, section: str, names: tuple[str, ...], where: str,
                  origin: Mapping[str, str]) -> InputError:
    err = exc.errors(include_url=False)[0]
    if err["type"] == "missing" and names:
        key = str(err["loc"][0])
        tables = ", ".join(f"[{t}]" for t in (section, *(f"{section}.{n}" for n in names)))
        return InputError(f"key '{section}.{names[-1]}.{key}' is required but missing (give "
                          f"{key} in one of {tables})", where=where)
    return _format_error(exc, f"{section}.{names[-1]}" if names else section, where, origin)


def _check_axles(corners: tuple[Corner, ...], where: str) -> None:
    """An anti-roll bar belongs to an axle: both of its corners must give the same value."""
    by_axle: dict[float, list[Corner]] = {}
    for c in corners:
        by_axle.setdefault(c.x, []).append(c)
    for pair in by_axle.values():
        values = {c.suspension.anti_roll_bar for c in pair}
        if len(values) > 1:
            names = " and ".join(f"suspension.{c.name}.anti_roll_bar" for c in pair)
            raise InputError(f"{names} differ ({', '.join(f'{v:g}' for v in sorted(values))} "
                             "N m/rad): an anti-roll bar belongs to the axle", where=where)


def _axle_values(corners: tuple[Corner, ...], where: str) -> tuple[Corner, ...]:
    """The corners with the suspension values the element kinds derive from an axle's keys
    (`ridelab.elements.kind.CurveKind.axle_values`: an anti-roll bar's rate from its
    curve)."""
    by_axle: dict[float, list[Corner]] = {}
    for c in corners:
        by_axle.setdefault(c.x, []).append(c)
    values: dict[str, dict[str, float]] = {}
    for pair in by_axle.values():
        place = tuple(sorted(pair, key=lambda c: -c.y))
        for kind in CURVE_KINDS:
            try:
                found = kind.axle_values(place)
            except ValueError as exc:
                raise InputError(str(exc), where=where) from None
            for c in place:
                values.setdefault(c.name, {}).update(found)
    return tuple(dataclasses.replace(c, suspension=c.suspension.model_copy(
        update=values[c.name])) if values.get(c.name) else c for c in corners)


def _merge_layers(raw: Mapping[str, Any], section: str, names: tuple[str, ...],
                  layer_names: set[str], where: str) -> tuple[dict[str, Any], dict[str, str]]:
    table = raw.get(section)
    if table is None:
        raise InputError(f"section [{section}] is required but missing", where=where)
    if not isinstance(table, dict):
        raise InputError(f"key {section!r} must be a table, got {table!r}", where=where)
    merged: dict[str, Any] = {}
    origin: dict[str, str] = {}
    for key, value in table.items():
        if isinstance(value, dict):
            if key not in layer_names:
                raise InputError(f"unknown sub-table [{section}.{key}] (allowed: "
                                 f"{', '.join(sorted(layer_names)) or 'none'})", where=where)
            continue
        merged[key], origin[key] = value, f"{section}.{key}"
    for layer in names:
        sub = table.get(layer, {})
        for key, value in sub.items():
            merged[key], origin[key] = value, f"{section}.{layer}.{key}"
    return merged, origin


def overriding_keys(raw: Mapping[str, Any], model: str, dotted: str) -> list[str]:
    """The more specific file keys that override a per-corner key at every corner it reaches.

    ``suspension.damping`` in a full car whose file also gives ``suspension.front.damping``
    and ``suspension.rear.damping`` reaches no corner: those two are returned. An empty list
    when the key takes effect at some corner, or is not a per-corner key (``suspension.``,
    ``wheel.`` or ``tire.`` then a key, or a layer and a key).
    """
    parts = dotted.split(".")
    layers = _LAYERS.get(model, {})
    if parts[0] not in ("suspension", "wheel", "tire") or len(parts) not in (2, 3):
        return []
    section, leaf, layer = parts[0], parts[-1], parts[1] if len(parts) == 3 else None
    table = raw.get(section)
    if not isinstance(table, dict):
        return []
    winners = set()
    for names in layers.values():
        if layer is not None and layer not in names:
            continue  # the key does not reach this corner at all
        origin = f"{section}.{leaf}" if leaf in table else None
        for name in names:
            sub = table.get(name)
            if isinstance(sub, dict) and leaf in sub:
                origin = f"{section}.{name}.{leaf}"
        if origin == dotted:
            return []
        if origin is not None:
            winners.add(origin)
    return sorted(winners)


def _passengers(raw: Mapping[str, Any], params: VehicleParams,
                where: str) -> tuple[ResolvedPassenger, ...]:
    items = raw.get("passenger", [])
    if not isinstance(items, list):
        raise InputError("key 'passenger' must be an array of tables ([[passenger]])",
                         where=where)
    out: list[ResolvedPassenger] = []
    for i, item in enumerate(items):
        key = f"passenger[{i}]"
        if not isinstance(item, dict):
            raise InputError(f"key {key!r} must be a table", where=where)
        try:
            p = PassengerParams.model_validate(item)
            resolved = resolve_passenger(p)
        except ValidationError as exc:
            raise _format_error(exc, key, where) from None
        except ValueError as exc:
            raise InputError(f"key {key!r}: {exc}", where=where) from None
        if any(q.name == p.seat for q in out):
            raise InputError(f"key '{key}.seat': value {p.seat!r} is used by two passengers",
                             where=where)
        _check_footprint(p, params, key, where)
        out.append(resolved)
    return tuple(out)


def _check_footprint(p: PassengerParams, params: VehicleParams, key: str, where: str) -> None:
    """A passenger must sit inside the rectangle spanned by the wheels."""
    x, y = p.position
    xs = [c.x for c in params.corners]
    ys = [c.y for c in params.corners]
    tol = 1e-9
    for value, lo, hi, axis in ((x, min(xs), max(xs), 0), (y, min(ys), max(ys), 1)):
        if not (lo - tol <= value <= hi + tol):
            span = "0" if math.isclose(lo, hi) else f"{lo:g} .. {hi:g} m"
            raise InputError(
                f"key '{key}.position': value {list(p.position)!r}: position[{axis}] must lie "
                f"within the body's footprint ({span}) for model {params.model!r}",
                where=where)
