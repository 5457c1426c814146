"""Validated parameter sections of a vehicle file (pydantic, unknown keys forbidden).

Every rate is *at the wheel*. Units are SI: kg, m, N/m, N s/m, N m/rad, kg m^2.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..elements import CURVE_KINDS, curves
from ..elements import damper_table as damper_kind

if TYPE_CHECKING:
    from ..roads.enveloping import TandemCam

__all__ = [
    "ACTUATOR_KEYS", "ActuatorKind", "BodyParams", "BodyTopology", "GeometryParams", "Link",
    "ModelKind", "PassengerParams", "SeatParams", "SteeringParams", "SuspensionParams",
    "TireParams", "WheelParams",
]

ModelKind = Literal["quarter", "quarter-seat", "half-pitch", "half-roll", "full"]
ActuatorKind = Literal["none", "force", "velocity", "semi-active"]

Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Finite = Annotated[float, Field(allow_inf_nan=False)]

#: Seat of the full-car paper (Stein & Mucka 2003, via Kruczek & Stribrsky 2004).
SEAT_STIFFNESS = 5.46e4
SEAT_DAMPING = 278.0


#: the actuator-specific suspension keys and the actuators they apply to (a key given for a
#: corner whose actuator it does not apply to would be ignored: refused instead)
ACTUATOR_KEYS: dict[str, tuple[str, ...]] = {
    "force_limit": ("force",),
    "force_rate_limit": ("force",),
    "velocity_limit": ("velocity",),
    "actuator_bandwidth": ("force", "velocity"),
    "actuator_delay": ("force", "velocity", "semi-active"),
    "damper_time_constant": ("semi-active",),
    "damping_min": ("semi-active",),
    "damping_max": ("semi-active",),
}


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class SuspensionParams(_Section):
    """Suspension of one corner: spring, damper and actuator, rates at the wheel.

    Keys: ``stiffness`` [N/m], ``damping`` [N s/m] (nominal for a semi-active damper),
    ``actuator`` (none, force, velocity, semi-active), ``travel_limit`` [m each way, bump stops
    beyond it], ``bump_stop_stiffness`` [N/m, default 10 x stiffness], ``damping_min`` /
    ``damping_max`` [N s/m, semi-active], ``anti_roll_bar`` [N m/rad, per axle],
    ``force_limit`` [N, actuator saturation], ``force_rate_limit`` [N/s],
    ``velocity_limit`` [m/s, low-bandwidth actuator], ``actuator_bandwidth`` [Hz, first-order
    lag], ``actuator_delay`` [s, dead time, e.g. of a pneumatic actuator],
    ``damper_time_constant`` [s, semi-active damper lag].

    Nonlinear characteristics (`ridelab.elements.curves`): ``damper_curve`` [[m/s, N], ...]
    (force resisting the extension rate; rebound > 0, compression < 0; or a CSV file with
    columns ``velocity``, ``force``), or the parametric ``damping_rebound`` /
    ``damping_compression`` [N s/m] with optional blow-off knees ``blowoff_rebound`` /
    ``blowoff_compression`` [m/s] and the rates beyond them ``damping_rebound_blowoff`` /
    ``damping_compression_blowoff`` [N s/m]; ``damping`` is then the curve's tangent at rest
    (not given). ``bump_stop_curve`` [[m, N], ...]: the stops' force against their
    deflection from contact at ``travel_limit`` (or a CSV file with columns ``deflection``,
    ``force``), instead of ``bump_stop_stiffness``. ``spring_curve`` [[m, N], ...]: the
    spring's (with its helper springs) force against the travel from the static position
    (extension > 0; the force's change from the static preload, resisting the travel; or a
    CSV file with columns ``travel``, ``force``); ``stiffness`` is then its tangent at the
    static position (not given), and the preload is the corner's static load (the weight).
    A semi-active damper's bounds as curves: ``damping_min_curve`` / ``damping_max_curve``
    [[m/s, N], ...] (the soft and the firm characteristic; CSV columns ``velocity``,
    ``force``) instead of ``damping_min`` / ``damping_max``, which are then the least and the
    greatest of their force-per-rate ratios (the kernel's clip).
    ``anti_roll_bar_curve`` [[m, N], ...] (per axle): the anti-roll bar's force at each wheel
    against the difference of the left and right travels; ``anti_roll_bar`` is then its
    tangent at 0 times the track squared (`ridelab.elements.anti_roll_bar` has its rules).
    """

    stiffness: Positive
    damping: NonNegative
    actuator: ActuatorKind = "none"
    travel_limit: Positive | None = None
    bump_stop_stiffness: Positive | None = None
    damping_min: NonNegative | None = None
    damping_max: Positive | None = None
    anti_roll_bar: NonNegative = 0.0
    force_limit: Positive | None = None
    force_rate_limit: Positive | None = None
    velocity_limit: Positive | None = None
    actuator_bandwidth: Positive | None = None
    actuator_delay: Positive | None = None
    damper_time_constant: Positive | None = None
    damper_curve: list[list[float]] | None = None
    damping_rebound: NonNegative | None = None
    damping_compression: NonNegative | None = None
    blowoff_rebound: Positive | None = None
    blowoff_compression: Positive | None = None
    damping_rebound_blowoff: NonNegative | None = None
    damping_compression_blowoff: NonNegative | None = None
    bump_stop_curve: list[list[float]] | None = None
    spring_curve: list[list[float]] | None = None
    damping_min_curve: list[list[float]] | None = None
    damping_max_curve: list[list[float]] | None = None
    anti_roll_bar_curve: list[list[float]] | None = None

    @model_validator(mode="before")
    @classmethod
    def _kind_rules(cls, data: Any) -> Any:
        """The rules of the element kinds on their keys (`ridelab.elements`)."""
        if not isinstance(data, dict):
            return data
        data = dict(data)
        for kind in CURVE_KINDS:
            data = kind.file_rules(data)
        return data

    @model_validator(mode="before")
    @classmethod
    def _bounds_from_curves(cls, data: Any) -> Any:
        """The semi-active bounds of curves are their ratios' range."""
        if not isinstance(data, dict):
            return data
        data = dict(data)
        for side, pick in (("min", 0), ("max", 1)):
            key = f"damping_{side}_curve"
            if data.get(key) is not None and data.get("actuator") == "semi-active":
                if f"damping_{side}" in data:
                    raise ValueError(f"{key} replaces damping_{side}: give one of them")
                data[f"damping_{side}"] = max(0.0, curves.secant_range(
                    *curves.damper_table(data[key], key))[pick])
        return data

    def damper_table(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The damper's force-velocity curve [m/s, N], or None for a linear damper."""
        return damper_kind.table_of(self.model_dump(exclude_none=True))

    def spring_table(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The spring's force-travel curve from the static position [m, N], or None."""
        if self.spring_curve is None:
            return None
        return curves.spring_table(self.spring_curve)

    def semi_active_curves(self) -> tuple[tuple[np.ndarray, np.ndarray],
                                          tuple[np.ndarray, np.ndarray]] | None:
        """The semi-active damper's soft and firm force-velocity curves [m/s, N]: from the
        curve keys, or the lines of ``damping_min`` / ``damping_max``; None when neither
        curve is given."""
        if self.damping_min_curve is None and self.damping_max_curve is None:
            return None

        def line(c: float | None) -> tuple[np.ndarray, np.ndarray]:
            return np.array([-1.0, 0.0, 1.0]), np.array([-1.0, 0.0, 1.0]) * float(c or 0.0)

        soft = (curves.damper_table(self.damping_min_curve, "damping_min_curve")
                if self.damping_min_curve is not None else line(self.damping_min))
        firm = (curves.damper_table(self.damping_max_curve, "damping_max_curve")
                if self.damping_max_curve is not None else line(self.damping_max))
        return soft, firm

    def stop_table(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The bump stops' force-deflection curve from contact [m, N], or None."""
        if self.bump_stop_curve is None:
            return None
        return curves.stop_table(self.bump_stop_curve)

    @model_validator(mode="after")
    def _curves(self) -> SuspensionParams:
        if self.damper_curve is not None and self.damping_rebound is not None:
            raise ValueError("damper_curve and damping_rebound both give the damper: give one")
        if (self.damping_rebound is None) != (self.damping_compression is None) and (
                self.damping_rebound is not None or self.damping_compression is not None):
            raise ValueError("damping_rebound and damping_compression come together")
        for side in ("rebound", "compression"):
            knee = getattr(self, f"blowoff_{side}")
            after = getattr(self, f"damping_{side}_blowoff")
            if (knee is None) != (after is None):
                raise ValueError(f"blowoff_{side} and damping_{side}_blowoff come together")
            if knee is not None and self.damping_rebound is None:
                raise ValueError(f"blowoff_{side} needs damping_rebound and "
                                 "damping_compression")
        if self.damper_table() is not None and self.actuator in ("velocity", "semi-active"):
            raise ValueError(f"damper_curve applies to a passive damper, not to actuator "
                             f"{self.actuator!r}")
        if self.spring_curve is not None and self.actuator == "velocity":
            raise ValueError("spring_curve applies to a spring, not to actuator 'velocity' "
                             "(its stiffness is in series with the actuator)")
        soft_firm = self.semi_active_curves()
        if soft_firm is not None:
            if self.actuator != "semi-active":
                raise ValueError("damping_min_curve and damping_max_curve apply only to "
                                 "actuator 'semi-active'")
            (xs, fs), (xf, ff) = soft_firm
            v = np.unique(np.concatenate([xs, xf, [xs[0] - 1.0, xs[-1] + 1.0,
                                                    xf[0] - 1.0, xf[-1] + 1.0]]))
            gap = (_extrapolated(xf, ff, v) - _extrapolated(xs, fs, v)) * np.sign(v)
            if np.any(gap < -1e-9 * (1.0 + np.abs(_extrapolated(xf, ff, v)))):
                at = float(v[np.argmax(gap < 0.0)])
                raise ValueError(f"damping_max_curve must lie outside damping_min_curve (at "
                                 f"{at:g} m/s the firm force is below the soft one)")
        if self.bump_stop_curve is not None:
            if self.travel_limit is None:
                raise ValueError("bump_stop_curve needs travel_limit (where the stops engage)")
            if self.bump_stop_stiffness is not None:
                raise ValueError("bump_stop_curve replaces bump_stop_stiffness: give one")
            self.stop_table()
        return self

    @model_validator(mode="after")
    def _semi_active_bounds(self) -> SuspensionParams:
        if self.actuator == "semi-active":
            if self.damping_min is None or self.damping_max is None:
                raise ValueError("actuator 'semi-active' needs damping_min and damping_max")
            if not self.damping_min <= self.damping <= self.damping_max:
                raise ValueError(f"damping {self.damping} must lie between damping_min "
                                 f"{self.damping_min} and damping_max {self.damping_max}")
        for key, kinds in ACTUATOR_KEYS.items():
            if getattr(self, key) is not None and self.actuator not in kinds:
                raise ValueError(f"{key} applies only to actuator "
                                 f"{' or '.join(repr(k) for k in kinds)}, not to actuator "
                                 f"{self.actuator!r}: remove it, or move it to the table of "
                                 "the corners that have such an actuator")
        return self


def _extrapolated(x: np.ndarray, f: np.ndarray, s: np.ndarray) -> np.ndarray:
    """A piecewise-linear curve at s, extrapolated along its end segments (as the kernel)."""
    slopes = np.diff(f) / np.diff(x)
    j = np.clip(np.searchsorted(x, s) - 1, 0, slopes.size - 1)
    return np.asarray(f[j] + slopes[j] * (s - x[j]))


class WheelParams(_Section):
    """Unsprung mass of one corner: ``mass`` [kg] and ``cg_height`` [m above the ground, about
    the wheel's loaded radius; default 0.3], the height at which its inertia acts in manoeuvres.
    """

    mass: Positive
    cg_height: Positive = 0.3


class TireParams(_Section):
    """Tyre of one corner: vertical ``stiffness`` [N/m], ``damping`` [N s/m], ``lift_off``;
    in the road plane either linear, ``cornering_stiffness`` [N/rad], or
    ``lateral_model = "magic-formula"`` (Bakker, Nyborg & Pacejka 1987; ``magic_formula`` its
    coefficients a1..a8 with F_z in kN, alpha in deg, F_y in N, default their car tyre's;
    ``magic_formula_c`` the shape factor, default 1.30; ``friction`` the scale of its peak,
    default 1), or ``lateral_model = "mf61"`` (MF-Tyre 6.1 pure lateral force of the TNO
    205/60 R15 tyre, Pacejka 2012 appendix 3; the right tyres its mirror image; ``friction``
    as above), whose side force follows the tyre's dynamic load.

    Radial enveloping of short obstacles (`ridelab.roads.enveloping`): ``enveloping`` is
    ``"point"`` (default: the road under the wheel centre) or ``"tandem-cam"`` (Schmeitz's
    two-point follower: two super-elliptical cams ``cam_base`` [m] apart, default 0.10, each
    ``cam_half_length`` [m, default 0.31] long and ``cam_half_height`` [m, default 0.31] high
    each way, of exponent ``cam_order`` [-, >= 1, default 1.8]); lift-off acts on top of it."""

    stiffness: Positive
    damping: NonNegative = 0.0
    lift_off: bool = True
    enveloping: Literal["point", "tandem-cam"] = "point"
    cam_half_length: Positive | None = None
    cam_half_height: Positive | None = None
    cam_order: Annotated[float, Field(ge=1.0, allow_inf_nan=False)] | None = None
    cam_base: NonNegative | None = None
    cornering_stiffness: Positive | None = None
    lateral_model: Literal["linear", "magic-formula", "mf61"] = "linear"
    magic_formula: Annotated[list[Finite], Field(min_length=8, max_length=8)] | None = None
    magic_formula_c: Annotated[float, Field(gt=1.0, lt=2.0, allow_inf_nan=False)] | None = None
    friction: Positive | None = None

    def tandem_cam(self) -> TandemCam | None:
        """The tyre's tandem of cams (its defaults filled in), or None for a point contact."""
        if self.enveloping == "point":
            return None
        from ..roads.enveloping import TandemCam  # numba: not for reading a file

        return TandemCam(*(CAM_DEFAULTS[k] if getattr(self, k) is None else getattr(self, k)
                           for k in CAM_DEFAULTS))

    @model_validator(mode="after")
    def _cams(self) -> TireParams:
        given = [k for k in CAM_DEFAULTS if getattr(self, k) is not None]
        if given and self.enveloping == "point":
            raise ValueError(f"{', '.join(given)} apply only to enveloping 'tandem-cam'")
        return self

    @model_validator(mode="after")
    def _lateral(self) -> TireParams:
        if self.lateral_model == "linear":
            extra = [k for k in ("magic_formula", "magic_formula_c", "friction")
                     if getattr(self, k) is not None]
            if extra:
                raise ValueError(f"{', '.join(extra)} apply only to lateral_model "
                                 "'magic-formula'")
        elif self.cornering_stiffness is not None:
            raise ValueError("cornering_stiffness is given by the Magic Formula at the static "
                             f"load when lateral_model is {self.lateral_model!r}: give one of "
                             "the two")
        elif self.lateral_model == "mf61" and (self.magic_formula is not None
                                               or self.magic_formula_c is not None):
            raise ValueError("magic_formula and magic_formula_c apply only to lateral_model "
                             "'magic-formula' (mf61 has the TNO 205/60 R15 coefficients)")
        return self


#: the tandem-cam keys and their defaults, a passenger-car tyre of unloaded radius about
#: 0.31 m: the cams' half axes one radius each and their exponent 1.8 (the MF-Tyre/MF-Swift
#: property files' ELLIPS_LENGTH = ELLIPS_HEIGHT = 1 and ELLIPS_ORDER = 1.8, in radii), the
#: cams 0.8 contact lengths apart (ELLIPS_SHIFT = 0.8, a 0.125 m contact) [m, m, -, m]
CAM_DEFAULTS: dict[str, float] = {"cam_half_length": 0.31, "cam_half_height": 0.31,
                                  "cam_order": 1.8, "cam_base": 0.10}


class SteeringParams(_Section):
    """The steering mechanism with servo of the full-car paper (eq. 11-12), ``[steering]``.

    Keys: ``ratio`` [-] overall steering ratio i (steering-wheel angle per road-wheel angle);
    ``inertia`` [kg m^2] J_steer, mechanism, steering wheel and road wheels about the steering
    axes referred to the road-wheel angle; ``trail`` [m] n_s, lever of the front side force
    about the steering axes (caster and pneumatic trail); ``servo_gain`` [-] k_servo, the
    servo adds k_servo times the driver's moment (default 0, manual); ``rim_radius`` [m] the
    steering wheel's radius, where the driver's force acts (R_steer = rim_radius x ratio
    referred to the road wheels; default 0.19); ``column_stiffness`` [N m/rad at the steering
    wheel], optional: the column's torsional compliance (absent: rigid); ``damping``
    [N m s/rad] viscous damping of the mechanism about the steering axes at the road wheels
    (default 0, the paper's mechanism; a compliant column rings without it).
    """

    ratio: Positive
    inertia: Positive
    trail: NonNegative
    servo_gain: NonNegative = 0.0
    rim_radius: Positive = 0.19
    column_stiffness: Positive | None = None
    damping: NonNegative = 0.0


class SeatParams(_Section):
    """Seat with driver of the quarter-seat model (lumped mass on spring and damper)."""

    mass: Positive
    stiffness: Positive
    damping: NonNegative


class BodyParams(_Section):
    """Sprung body: ``mass`` [kg], for half/full cars ``pitch_inertia``, ``roll_inertia``
    [kg m^2] (derived from the corners' static mass split when absent), ``yaw_inertia``
    [kg m^2, single-track model; default m l_f l_r] and ``cg_height`` [m]."""

    mass: Positive
    pitch_inertia: Positive | None = None
    roll_inertia: Positive | None = None
    yaw_inertia: Positive | None = None
    cg_height: Positive = 0.55


class GeometryParams(_Section):
    """Wheel and centre positions relative to the body's centre of gravity [m]."""

    cg_to_front_axle: Positive | None = None
    cg_to_rear_axle: Positive | None = None
    track_front: Positive | None = None
    track_rear: Positive | None = None
    track: Positive | None = None
    cg_lateral_offset: Finite = 0.0
    roll_center_height_front: NonNegative = 0.0
    roll_center_height_rear: NonNegative = 0.0
    roll_center_height: NonNegative = 0.0
    pitch_center_height: NonNegative = 0.0


class Link(_Section):
    """A spring-damper link of a passenger body model between two of its masses (or the seat
    frame, named ``floor``)."""

    a: str
    b: str
    stiffness: NonNegative
    damping: NonNegative


class BodyTopology(_Section):
    """A seated-body model as data: masses [kg] and links; ``seated`` names the mass whose
    value is the passenger's seated mass (set from ``body_mass`` when given as 0)."""

    masses: dict[str, NonNegative]
    links: list[Link]
    seat_surface: str = "m0"
    head: str = "m2"
    seated: str = "m3"

    @model_validator(mode="after")
    def _names(self) -> BodyTopology:
        known = {*self.masses, "floor"}
        for link in self.links:
            for end in (link.a, link.b):
                if end not in known:
                    raise ValueError(f"link end {end!r} is not a mass of the body "
                                     f"({', '.join(sorted(known))})")
        for role in ("seat_surface", "head", "seated"):
            if getattr(self, role) not in self.masses:
                raise ValueError(f"{role} {getattr(self, role)!r} is not a mass of the body")
        return self


class PassengerParams(_Section):
    """A seated passenger: ISO 5982 body (or a user body model) on a seat on the floor."""

    seat: Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_]+$")]
    position: Annotated[list[Finite], Field(min_length=2, max_length=2)] = [0.0, 0.0]
    body_mass: Annotated[float, Field(ge=30.0, le=200.0, allow_inf_nan=False)] = 75.0
    seated_mass: Positive | None = None
    seat_stiffness: Positive = SEAT_STIFFNESS
    seat_damping: NonNegative = SEAT_DAMPING
    body: BodyTopology | None = None
