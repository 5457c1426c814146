"""A vehicle file's full car as the `ChassisGeometry` of the load-transfer and steering models.

The passengers ride with the body: their whole mass joins the sprung mass, at their floor
positions (which moves the sprung CG in x and y) and at the body's CG height (an assumption:
the seated masses' heights are not in the vehicle file), as in the dynamic model. Roll
stiffness per axle is the suspension's ``k t^2 / 2 + k_arb``; pitch stiffness
``2 k_f l_f^2 + 2 k_r l_r^2`` less the heave coupling ``K_zt^2 / K_zz`` (the body pitches about
its elastic centre, free to heave); the tyres' vertical rates are given too, so that the loads
and the roll and pitch angles are the body's relative to the ground, the dynamic model's steady
state. Yaw inertia: ``body.yaw_inertia``, or ``m l_f l_r`` (dynamic index 1) when absent.
A Magic-Formula tyre's cornering stiffness is its slope at the static load.
"""

from __future__ import annotations

from ..errors import InputError
from ..params.schema import TireParams
from ..params.vehicle import VehicleParams
from ..units import G
from .loads import ChassisGeometry, pitch_stiffness, roll_stiffness
from .road_plane import Steering
from .tire import BAKKER_1987_C, BAKKER_1987_LATERAL, LinearTire, MagicFormulaTire, MF61Tire

__all__ = ["chassis_geometry", "road_plane_tires", "steering_mechanism"]


def _tire(tire: TireParams, *, left: bool = True
          ) -> LinearTire | MagicFormulaTire | MF61Tire | None:
    if tire.lateral_model == "mf61":  # the file's tyre on the left, its mirror on the right
        return MF61Tire(mirrored=not left, friction=tire.friction or 1.0)
    if tire.lateral_model == "magic-formula":
        return MagicFormulaTire(tuple(tire.magic_formula or BAKKER_1987_LATERAL),
                                tire.magic_formula_c or BAKKER_1987_C, tire.friction or 1.0)
    if tire.cornering_stiffness is None:
        return None
    return LinearTire(tire.cornering_stiffness)


def road_plane_tires(params: VehicleParams
                     ) -> dict[str, LinearTire | MagicFormulaTire | MF61Tire]:
    """The lateral tyre of each corner ``fl fr rl rr`` of a full car.

    Raises
    ------
    InputError
        a tyre has neither a cornering stiffness nor the Magic Formula.
    """
    out = {}
    for c in params.corners:
        tire = _tire(c.tire, left=c.y > 0.0)
        if tire is None:
            raise InputError(f"tire.{c.name}: the road plane needs the tyre's "
                             "cornering_stiffness [N/rad] or lateral_model = "
                             "\"magic-formula\" or \"mf61\"",
                             where=f"tire.{c.name}.cornering_stiffness")
        out[c.name] = tire
    return out


def steering_mechanism(params: VehicleParams) -> Steering:
    """The ``[steering]`` section as the road plane's mechanism.

    Raises
    ------
    InputError
        the vehicle file has no ``[steering]`` section.
    """
    s = params.steering
    if s is None:
        raise InputError("the driver's steering needs a [steering] section (ratio, inertia, "
                         "trail, servo_gain; docs/conventions.md)", where=params.origin)
    return Steering(ratio=s.ratio, inertia=s.inertia, trail=s.trail, servo_gain=s.servo_gain,
                    rim_radius=s.rim_radius, column_stiffness=s.column_stiffness,
                    damping=s.damping)


def chassis_geometry(params: VehicleParams) -> ChassisGeometry:
    """The quasi-static chassis of a full-car vehicle.

    Parameters
    ----------
    params : VehicleParams
        a full car's parameters.

    Raises
    ------
    InputError
        the vehicle is not a full car.
    """
    if params.model != "full":
        raise InputError(f"load transfer and steering need a full car (model = \"full\"), "
                         f"this vehicle is model {params.model!r}", where=params.name)
    c = {k.name: k for k in params.corners}
    g = params.geometry
    people = [(p.params.body_mass, *p.params.position) for p in params.passengers]
    m_body = params.body.mass
    sprung = m_body + sum(m for m, _, _ in people)
    dx = sum(m * x for m, x, _ in people) / sprung
    dy = sum(m * y for m, _, y in people) / sprung
    to_front, to_rear = g.cg_to_front_axle, g.cg_to_rear_axle
    if to_front is None or to_rear is None:  # a full car's file gives both (params.vehicle)
        raise InputError("load transfer and steering need geometry.cg_to_front_axle and "
                         "geometry.cg_to_rear_axle [m]", where=params.name)
    lf, lr = to_front - dx, to_rear + dx
    tf = c["fl"].y - c["fr"].y
    tr = c["rl"].y - c["rr"].y
    front, rear = c["fl"].suspension, c["rl"].suspension
    unsprung = c["fl"].wheel.mass, c["rl"].wheel.mass
    static_front = (sprung * lr / (lf + lr) / 2.0 + unsprung[0]) * G  # per tyre [N]
    static_rear = (sprung * lf / (lf + lr) / 2.0 + unsprung[1]) * G
    return ChassisGeometry(
        sprung_mass=sprung, unsprung_mass_front=c["fl"].wheel.mass,
        unsprung_mass_rear=c["rl"].wheel.mass, cg_height=params.body.cg_height,
        l_f=lf, l_r=lr, track_front=tf, track_rear=tr,
        cg_lateral_offset=g.cg_lateral_offset + dy,
        roll_center_height_front=g.roll_center_height_front,
        roll_center_height_rear=g.roll_center_height_rear,
        pitch_center_height=g.pitch_center_height,
        roll_stiffness_front=roll_stiffness(front.stiffness, tf, front.anti_roll_bar),
        roll_stiffness_rear=roll_stiffness(rear.stiffness, tr, rear.anti_roll_bar),
        pitch_stiffness=_pitch(front.stiffness, rear.stiffness, lf, lr),
        unsprung_cg_height=c["fl"].wheel.cg_height,
        unsprung_cg_height_rear=c["rl"].wheel.cg_height,
        tire_stiffness_front=c["fl"].tire.stiffness,
        tire_stiffness_rear=c["rl"].tire.stiffness,
        cornering_stiffness_front=_cornering(c["fl"].tire, static_front),
        cornering_stiffness_rear=_cornering(c["rl"].tire, static_rear),
        yaw_inertia=params.body.yaw_inertia or sprung * lf * lr,
    )


def _cornering(tire: TireParams, load: float) -> float | None:
    """Cornering stiffness per tyre [N/rad]: the file's, or the Magic Formula's at the static
    load (what linear analysis uses)."""
    model = _tire(tire)
    if isinstance(model, MagicFormulaTire | MF61Tire):
        return float(model.stiffness(load))
    return tire.cornering_stiffness


def _pitch(kf: float, kr: float, lf: float, lr: float) -> float:
    """Pitch stiffness with the body free to heave (about its elastic centre) [N m/rad]:
    ``K_tt - K_zt^2 / K_zz`` with ``K_zz = 2(kf + kr)``, ``K_zt = 2(kf lf - kr lr)``."""
    k_zz = 2.0 * (kf + kr)
    k_zt = 2.0 * (kf * lf - kr * lr)
    return pitch_stiffness(kf, kr, lf, lr) - k_zt**2 / k_zz

