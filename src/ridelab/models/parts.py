"""Building blocks shared by every model: body, corners, passengers, named outputs.

Each function adds elements to a `Network` and registers the outputs `conventions.md` names;
the model modules only choose which blocks to put where.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from ..catalogue import Catalogue, ElementInfo, Signal, describe
from ..elements import CURVE_KINDS, kinds_of
from ..errors import InputError
from ..linear import LinearModel
from ..network import Assembly, Network
from ..params.passenger import ResolvedPassenger
from ..params.vehicle import Corner, VehicleParams
from ..units import G

__all__ = ["ModelBuilder", "carried_mass", "roll_axis_height"]

RowFn = Callable[[Assembly], tuple[np.ndarray, np.ndarray]]

_BODY_COORDS = {"z": ("body.z", "m"), "theta": ("body.theta", "rad"),
                "phi": ("body.phi", "rad")}


@dataclass
class ModelBuilder:
    """A network plus the outputs to name once it is assembled.

    Parameters
    ----------
    params : VehicleParams
    body_dofs : tuple of str
        which body motions the model has: ``("z",)``, ``("z", "theta")``, ``("z", "phi")`` or
        all three.
    nonlinear : bool
        add the simulation's correction-force inputs (see `build_linear_model`).
    """

    params: VehicleParams
    body_dofs: tuple[str, ...]
    nonlinear: bool = False
    net: Network = field(default_factory=Network)
    _outputs: list[tuple[Signal, RowFn]] = field(default_factory=list)
    _static: list[tuple[str, RowFn]] = field(default_factory=list)
    _inputs: dict[str, Signal] = field(default_factory=dict)
    _elements: list[ElementInfo] = field(default_factory=list)
    _axles: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.params.model in ("half-pitch", "full"):  # the axles of a car with two
            self._axles = {c.name: c.axle for c in self.params.corners}

    # -- the catalogue -----------------------------------------------------------------------
    def output(self, name: str, unit: str, rows: RowFn, *, quantity: str | None = None,
               corner: str = "", seat: str = "", member: str = "") -> None:
        """Register an output computed from the assembly, with what it measures and where.

        Parameters
        ----------
        name : str
            its name (`docs/nomenclature.md`).
        unit : str
        rows : callable
            assembly -> its rows ``(cx, cw)`` on the states and inputs.
        quantity : str, optional
            what it measures (``tire.load``); default the name (a signal at the CG).
        corner, seat, member : str
            where.
        """
        self._outputs.append((Signal(name, quantity or name, unit, "output", corner, seat,
                                     member), rows))

    def input(self, name: str, unit: str, *, quantity: str | None = None,
              corner: str = "") -> str:
        """Record what a network input is (the network made it); returns its name.

        Parameters
        ----------
        name : str
        unit : str
        quantity : str, optional
            default the name.
        corner : str
        """
        self._inputs[name] = Signal(name, quantity or name, unit, "input", corner)
        return name

    def element(self, name: str, kind: str, *, corner: str = "", seat: str = "",
                axle: str = "", between: tuple[str, ...] = (), input: str = "",
                reads: Mapping[str, str] | None = None, **values: float) -> None:
        """Record an element of the network (`ridelab.catalogue.ElementInfo`).

        Parameters
        ----------
        name, kind : str
        corner, seat, axle : str
            where (an axle: ``front``, ``rear``).
        between : tuple of str
            the points it acts between.
        input : str
            the input it acts through.
        reads : mapping, optional
            argument -> the output its characteristic reads.
        **values : float
            its linear parameters (``stiffness`` [N/m], ``damping`` [N s/m]).
        """
        if corner and not axle:
            axle = self._axles.get(corner, "")
        self._elements.append(ElementInfo(name, kind, corner, seat, axle, between,
                                          dict(values), input, dict(reads or {})))

    def _point_outputs(self, point: str, names: Mapping[str, str], *, part: str,
                       corner: str = "", seat: str = "", member: str = "") -> None:
        kinds = {"z": ("displacement", "m"), "v": ("velocity", "m/s"),
                 "a": ("acceleration", "m/s^2")}
        for qty, name in names.items():
            method, unit = kinds[qty]
            self.output(name, unit, partial(getattr(Assembly, method), point=point),
                        quantity=f"{part}.{qty}", corner=corner, seat=seat, member=member)

    def _relative(self, name: str, unit: str, a: str, b: str, method: str, *, quantity: str,
                  corner: str = "", seat: str = "") -> None:
        def rows(asm: Assembly) -> tuple[np.ndarray, np.ndarray]:
            ax, aw = getattr(asm, method)(a)
            bx, bw = getattr(asm, method)(b)
            return ax - bx, aw - bw

        self.output(name, unit, rows, quantity=quantity, corner=corner, seat=seat)

    # -- body --------------------------------------------------------------------------------
    def add_body(self, mass: float, inertias: Mapping[str, float]) -> None:
        """Body coordinates with their inertias, and the CG outputs."""
        self.net.coordinate("body.z", mass)
        for dof in self.body_dofs[1:]:
            self.net.coordinate(_BODY_COORDS[dof][0], inertias[dof], kind="rotation")
        self.output("body.z", "m", lambda asm: asm.coordinate_rows("body.z", 0))
        self.output("body.v", "m/s", lambda asm: asm.coordinate_rows("body.z", 1))
        self.output("body.a", "m/s^2", lambda asm: asm.coordinate_rows("body.z", 2))
        for dof in self.body_dofs[1:]:
            coord = _BODY_COORDS[dof][0]
            for order, suffix, unit in ((0, "", "rad"), (1, "_dot", "rad/s"),
                                        (2, "_ddot", "rad/s^2")):
                self.output(coord + suffix, unit,
                            partial(Assembly.coordinate_rows, coord=coord, order=order))

    def body_point(self, name: str, x: float, y: float) -> str:
        """A point of the rigid body at (x, y) from the CG [m]: z + x theta + y phi."""
        terms = {"body.z": 1.0}
        if "theta" in self.body_dofs:
            terms["body.theta"] = x
        if "phi" in self.body_dofs:
            terms["body.phi"] = y
        return self.net.point(name, terms)

    def add_inertial_loads(self) -> None:
        """Inputs ``load.ax``, ``load.ay`` [m/s^2]: the inertial loads of a manoeuvre.

        The carried mass ``m`` (body and passengers, CG at the body's height ``h`` and at the
        passengers' mean floor position) and each wheel (``m_u`` at ``wheel.cg_height``) feel
        ``-m a``. Their moments about the ground are what the tyres must carry; the network
        passes them on the way real suspensions do (Gillespie, *Fundamentals of Vehicle
        Dynamics*, 1992, the roll-centre method of "roll moment distribution"):

        * the body gets the moment ``m h a_y`` (left side up) and ``m h a_x`` (nose up);
        * the links carry the part below the roll centre (height ``h_rc`` of the axle) straight
          to the wheels: on each axle a vertical force ``m_axle h_rc a_y / t`` up on the body
          and down on the wheel at the right corner, and the reverse at the left (``m_axle``
          the carried mass's static share of the axle, ``t`` the track). The body is left with
          ``m h1 a_y``, ``h1`` its CG's height above the roll axis. Longitudinally the pitch
          centre (``h_pc``) does the same: ``-m h_pc a_x / l`` up on the front of the body and
          down on the front wheels (anti-dive when braking), the reverse at the rear, shared
          between the sides of an axle by the static lever rule;
        * each wheel's own inertial moment goes straight to the tyres: ``m_u h_u a_y / t`` down
          on the right wheel and up on the left, ``m_u h_u a_x / l`` on the wheels of its side
          (down at the front when braking, up at the rear);
        * gravity's destabilising moments ``m g h1`` per radian of roll and ``m g (h - h_pc)``
          per radian of pitch (the CG moves over its axis).

        A full car also has, per axle, the input ``load.jack.<axle>`` [N]: the jacking force of
        its links, up on the body and down on the wheels, half at each side. The links above
        pass each wheel's side force ``F_y`` to the body along the line from the contact patch
        to the roll centre, ``2 h_rc / t`` of it upward at the outer wheel and downward at the
        inner; ``load.ay`` assumes equal side forces on the two wheels, so the difference
        ``J = (F_y,right - F_y,left) 2 h_rc / t`` (zero for equal forces) lifts the axle's body
        (Milliken & Milliken, *Race Car Vehicle Dynamics*, 1995, the jacking force of the
        roll-centre geometry). The driven manoeuvres feed it from the road plane's side forces
        (`ridelab.simulation.coupled`).

        In steady state the tyre loads are then the quasi-static ones of
        `ridelab.maneuvers.wheel_loads` (exactly, tyre compliance included) and the attitude
        that of the full-car paper's eq. 7.
        """
        p = self.params
        g = p.geometry
        h = p.body.cg_height
        mass, x_c, y_c = carried_mass(p)
        by = {c.name: c for c in p.corners}
        for dof, name in (("theta", "ax"), ("phi", "ay")):
            if dof in self.body_dofs:  # what the car's accelerometers measure
                self.output(f"body.{name}", "m/s^2",
                            partial(Assembly.input_row, name=f"load.{name}"))
        if "theta" in self.body_dofs:
            front = [c for c in p.corners if c.axle == "front"]
            rear = [c for c in p.corners if c.axle == "rear"]
            length = front[0].x - rear[0].x
            points: dict[str, float] = {}
            for axle, sign in ((front, 1.0), (rear, -1.0)):
                for c, share in _side_shares(axle, y_c):
                    geo = sign * mass * g.pitch_center_height / length * share
                    points[f"body@{c.name}"] = points.get(f"body@{c.name}", 0.0) - geo
                    points[f"wheel.{c.name}.z"] = geo
            for c in p.corners:  # each wheel's moment onto the front and rear wheel of its side
                partner = min((q for q in p.corners if q.axle != c.axle),
                              key=lambda q: abs(q.y - c.y))
                u = c.wheel.mass * c.wheel.cg_height / length
                fwd = c if c.axle == "front" else partner
                back = partner if c.axle == "front" else c
                points[f"wheel.{fwd.name}.z"] += u
                points[f"wheel.{back.name}.z"] -= u
            self.net.load(self.input("load.ax", "m/s^2"), {"body.theta": mass * h},
                          points=points)
            self.net.coordinate_stiffness("body.theta",
                                          -mass * G * (h - g.pitch_center_height))
        if "phi" in self.body_dofs:
            points = {}
            axles = ([[by["l"], by["r"]]] if p.model == "half-roll"
                     else [[by["fl"], by["fr"]], [by["rl"], by["rr"]]])
            axis = 0.0
            for left, right in axles:
                share = _axle_share(p, left, x_c)
                h_rc = _roll_center(p, left)
                axis += share * h_rc
                track = left.y - right.y
                geo = mass * share * h_rc / track
                own = (left.wheel.mass * left.wheel.cg_height
                       + right.wheel.mass * right.wheel.cg_height) / track
                points.update({f"body@{right.name}": geo, f"wheel.{right.name}.z": -geo - own,
                               f"body@{left.name}": -geo, f"wheel.{left.name}.z": geo + own})
            self.net.load(self.input("load.ay", "m/s^2"), {"body.phi": mass * h},
                          points=points)
            self.net.coordinate_stiffness("body.phi", -mass * G * (h - axis))
            if p.model == "full":
                for left, right in axles:
                    jack = self.input(f"load.jack.{left.axle}", "N", quantity="load.jack",
                                      corner=left.axle)
                    self.net.load(jack, {}, points={
                        f"body@{left.name}": 0.5, f"body@{right.name}": 0.5,
                        f"wheel.{left.name}.z": -0.5, f"wheel.{right.name}.z": -0.5})

    # -- corners -----------------------------------------------------------------------------
    def add_corner(self, corner: Corner, body_point: str) -> None:
        """Wheel, suspension (with its actuator), tyre and road input of one corner."""
        c = corner.name
        s = f".{c}" if c else ""
        wheel, road = f"wheel{s}.z", f"road{s}"
        self.net.coordinate(wheel, corner.wheel.mass)
        self.net.ground(road)
        self.input(f"{road}.z", "m", quantity="road.z", corner=c)
        self.input(f"{road}.v", "m/s", quantity="road.v", corner=c)
        self._suspension(corner, s, body_point, wheel)
        self.net.tire(f"tire{s}", wheel, road, corner.tire.stiffness, corner.tire.damping)
        self.element(f"tire{s}", "tyre", corner=c, between=(wheel, road),
                     stiffness=corner.tire.stiffness, damping=corner.tire.damping)
        if self.nonlinear:
            inp = self.net.force_actuator(f"nl.tire{s}", wheel, road)
            self.input(inp, "N", quantity="nl.tire.force", corner=c)
            self.element(f"nl.tire{s}", "lift_off", corner=c, between=(wheel, road), input=inp,
                         reads={"load": f"tire{s}.load"})
            if any(k.present((corner,)) for k in kinds_of("suspension_curve")):
                inp = self.net.force_actuator(f"nl.susp{s}", body_point, wheel)
                self.input(inp, "N", quantity="nl.susp.force", corner=c)
                self.element(f"nl.susp{s}", "suspension_curve", corner=c,
                             between=(body_point, wheel), input=inp,
                             reads={"travel": f"susp{s}.travel", "rate": f"susp{s}.rate"})
        if s:
            self._point_outputs(body_point, {"z": f"body.z{s}", "v": f"body.v{s}",
                                             "a": f"body.a{s}"}, part="body", corner=c)
        self._point_outputs(wheel, {"z": f"wheel{s}.z", "v": f"wheel{s}.v", "a": f"wheel{s}.a"},
                            part="wheel", corner=c)
        self._relative(f"susp{s}.travel", "m", body_point, wheel, "displacement",
                       quantity="susp.travel", corner=c)
        self._relative(f"susp{s}.rate", "m/s", body_point, wheel, "velocity",
                       quantity="susp.rate", corner=c)
        self.output(f"susp{s}.force", "N",
                    partial(_sum_forces, names=(f"susp{s}", f"act{s}", f"nl.susp{s}")),
                    quantity="susp.force", corner=c)
        self._relative(f"tire{s}.defl", "m", wheel, road, "displacement",
                       quantity="tire.defl", corner=c)
        self.output(f"tire{s}.load", "N",
                    partial(_sum_forces, names=(f"tire{s}", f"nl.tire{s}")),
                    quantity="tire.load", corner=c)
        self._static.append((f"tire{s}.static_load",
                             partial(Assembly.element_force, name=f"tire{s}")))
        self._static.append((f"susp{s}.static_force",
                             partial(_sum_forces, names=(f"susp{s}", f"act{s}"))))
        self._static.append((f"susp{s}.static_travel",  # from the unloaded length [m]
                             partial(Assembly.relative, a=body_point, b=wheel)))
        self._static.append((f"tire{s}.static_defl",
                             partial(Assembly.relative, a=wheel, b=road)))

    def _suspension(self, corner: Corner, s: str, body_point: str, wheel: str) -> None:
        sp = corner.suspension
        c = corner.name
        name, act = f"susp{s}", f"act{s}"
        between = (body_point, wheel)
        if sp.actuator == "velocity":
            inp = self.net.velocity_actuator(act, body_point, wheel, sp.stiffness, sp.damping)
            self.input(inp, "m/s", quantity="act.velocity", corner=c)
            self.element(act, "velocity_actuator", corner=c, between=between, input=inp,
                         stiffness=sp.stiffness, damping=sp.damping)
            self.output(f"{act}.force", "N", partial(Assembly.element_force, name=act),
                        quantity="act.force", corner=c)
            self.output(f"{act}.velocity", "m/s",
                        partial(Assembly.input_row, name=f"{act}.velocity"),
                        quantity="act.velocity", corner=c)
            return
        self.net.spring(name, body_point, wheel, sp.stiffness)
        self.net.damper(name, body_point, wheel, sp.damping)
        self.element(name, "spring", corner=c, between=between, stiffness=sp.stiffness)
        self.element(name, "damper", corner=c, between=between, damping=sp.damping)
        if sp.actuator in ("force", "semi-active"):
            inp = self.net.force_actuator(act, body_point, wheel)
            self.input(inp, "N", quantity="act.force", corner=c)
            if sp.actuator == "force":
                self.element(act, "force_actuator", corner=c, between=between, input=inp)
                self.output(f"{act}.force", "N", partial(Assembly.input_row, name=inp),
                            quantity="act.force", corner=c)
            else:  # the semi-active device's whole force: nominal damper plus increment
                self.element(act, "semi_active_damper", corner=c, between=between,
                             input=inp,
                             reads={"rate": f"{act}.velocity"}, damping=sp.damping)
                self.output(f"{act}.force", "N",
                            partial(_sum_forces_of, elements=((name, "damper"), (act, None))),
                            quantity="act.force", corner=c)
            self._relative(f"{act}.velocity", "m/s", body_point, wheel, "velocity",
                           quantity="act.velocity", corner=c)

    def add_anti_roll_bar(self, axle: str, left: Corner, right: Corner) -> None:
        """Anti-roll bar of an axle (its value in ``suspension.<axle>.anti_roll_bar``), and
        the mounts of the element kinds that act on an axle (`ridelab.elements`: a bar's
        characteristic)."""
        for kind in CURVE_KINDS:
            kind.add_axle_mount(self, axle, left, right)
        k = left.suspension.anti_roll_bar  # equal on both sides (checked with the file)
        if k > 0.0:
            pairs = ((f"body@{left.name}", f"wheel.{left.name}.z"),
                     (f"body@{right.name}", f"wheel.{right.name}.z"))
            self.net.anti_roll_bar(f"arb.{axle}", *pairs, k, abs(left.y - right.y))
            self.element(f"arb.{axle}", "anti_roll_bar",
                         axle=axle if axle in ("front", "rear") else "",
                         between=(*pairs[0], *pairs[1]), roll_stiffness=k)

    # -- passengers --------------------------------------------------------------------------
    def add_passenger(self, p: ResolvedPassenger) -> None:
        """A seated body on its seat at the passenger's floor position."""
        x, y = p.params.position
        s = p.name
        floor = self.body_point(f"floor@{s}", x, y)
        if p.rigid_mass > 0.0:
            self.net.mass(floor, p.rigid_mass)
        coord = {m: self.net.coordinate(f"pass.{s}.{m}.z", mass)
                 for m, mass in p.masses.items()}
        coord["floor"] = floor
        top = p.topology
        self.net.spring(f"seat.{s}", coord[top.seat_surface], floor, p.params.seat_stiffness)
        self.net.damper(f"seat.{s}", coord[top.seat_surface], floor, p.params.seat_damping)
        self.element(f"seat.{s}", "seat", seat=s, between=(coord[top.seat_surface], floor),
                     stiffness=p.params.seat_stiffness, damping=p.params.seat_damping)
        for link in top.links:
            name = f"pass.{s}.{link.a}-{link.b}"
            self.net.spring(name, coord[link.a], coord[link.b], link.stiffness)
            self.net.damper(name, coord[link.a], coord[link.b], link.damping)
            self.element(name, "body_link", seat=s, between=(coord[link.a], coord[link.b]),
                         stiffness=link.stiffness, damping=link.damping)
        self._point_outputs(floor, {"a": f"floor.{s}.a"}, part="floor", seat=s)
        self._point_outputs(coord[top.seat_surface], {"a": f"seat.{s}.a"}, part="seat", seat=s)
        self._point_outputs(coord[top.head], {"a": f"head.{s}.a"}, part="head", seat=s)
        self._relative(f"seat.{s}.travel", "m", coord[top.seat_surface], floor, "displacement",
                       quantity="seat.travel", seat=s)
        for m in p.masses:
            self._point_outputs(coord[m], {"z": f"pass.{s}.{m}.z"}, part="pass", seat=s,
                                member=m)

    def add_passenger_horizontal(self, p: ResolvedPassenger) -> None:
        """Horizontal accelerations a seat-fixed accelerometer feels in manoeuvres.

        ``seat.<s>.ax = a_x - h theta'' + g theta`` and ``seat.<s>.ay = a_y - h phi'' + g phi``
        [m/s^2]: the vehicle's acceleration, the body's rotation about its pitch (roll) axis at
        the height ``h`` of the body CG above that axis (the seat height is not in the vehicle
        file), and gravity seen by the tilted body.
        """
        g = self.params.geometry
        h = self.params.body.cg_height
        for dof, coord, load, arm in (
                ("theta", "body.theta", "load.ax", h - g.pitch_center_height),
                ("phi", "body.phi", "load.ay", h - roll_axis_height(self.params))):
            if dof not in self.body_dofs:
                continue

            def rows(asm: Assembly, c=coord, u=load, h_=arm) -> tuple[np.ndarray, np.ndarray]:
                ux, uw = asm.input_row(u)
                ax_, aw = asm.coordinate_rows(c, 2)
                zx, zw = asm.coordinate_rows(c, 0)
                return ux - h_ * ax_ + G * zx, uw - h_ * aw + G * zw

            self.output(f"seat.{p.name}.{load[-2:]}", "m/s^2", rows,
                        quantity=f"seat.{load[-2:]}", seat=p.name)

    # -- result ------------------------------------------------------------------------------
    def linear_model(self) -> LinearModel:
        """Assemble the network and evaluate every registered output."""
        asm = self.net.assemble()
        rows = [fn(asm) for _, fn in self._outputs]
        C = np.array([r[0] for r in rows])
        D = np.array([r[1] for r in rows])
        x0 = asm.static_state()
        w0 = np.zeros(len(asm.inputs))
        static = {name: float(fn(asm)[0] @ x0 + fn(asm)[1] @ w0) for name, fn in self._static}
        inputs = [self._inputs.get(u) or describe(u, kind="input") for u in asm.inputs]
        signals = [sig for sig, _ in self._outputs]
        units = {sig.name: sig.unit for sig in signals}
        units.update({sig.name: sig.unit for sig in inputs})
        return LinearModel(asm.A, asm.B, C, D, asm.state_names, asm.inputs,
                           tuple(sig.name for sig in signals), units, self.params.name,
                           asm, static, Catalogue([*signals, *inputs], self._elements))


def _sum_forces(asm: Assembly, names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Total force of all elements with these names on the body (spring, damper, actuator)."""
    cx = np.zeros(asm.n_states)
    cw = np.zeros(len(asm.inputs))
    for e in asm.elements:
        if e.name in names:
            fx, fw = asm.element_force(e.name, e.kind)
            cx, cw = cx + fx, cw + fw
    return cx, cw


def _sum_forces_of(asm: Assembly, elements: tuple[tuple[str, str | None], ...]
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Total force of the given (name, kind) elements on the body; kind None: any."""
    cx = np.zeros(asm.n_states)
    cw = np.zeros(len(asm.inputs))
    for name, kind in elements:
        fx, fw = asm.element_force(name, kind)
        cx, cw = cx + fx, cw + fw
    return cx, cw


def carried_mass(params: VehicleParams) -> tuple[float, float, float]:
    """The mass the body carries and its CG: body plus passengers, ``(m [kg], x [m], y [m])``
    from the body's CG (x forward, y left)."""
    people = [(p.params.body_mass, *p.params.position) for p in params.passengers]
    mass = params.body.mass + sum(m for m, _, _ in people)
    x = sum(m * px for m, px, _ in people) / mass
    y = sum(m * py for m, _, py in people) / mass
    return mass, x, y


def _axle_share(params: VehicleParams, corner: Corner, x: float) -> float:
    """Static share of a load at ``x`` [m] carried by the axle of ``corner`` (lever rule)."""
    xs = sorted({c.x for c in params.corners})
    if len(xs) == 1:
        return 1.0
    lo, hi = xs
    return (x - lo) / (hi - lo) if corner.x == hi else (hi - x) / (hi - lo)


def _side_shares(axle: list[Corner], y: float) -> list[tuple[Corner, float]]:
    """Static shares of a load at ``y`` [m] between the corners of one axle (lever rule)."""
    if len(axle) == 1:
        return [(axle[0], 1.0)]
    left, right = sorted(axle, key=lambda c: -c.y)
    t = left.y - right.y
    return [(left, (y - right.y) / t), (right, (left.y - y) / t)]


def _roll_center(params: VehicleParams, corner: Corner) -> float:
    g = params.geometry
    if params.model == "half-roll":
        return g.roll_center_height
    return g.roll_center_height_front if corner.axle == "front" else g.roll_center_height_rear


def roll_axis_height(params: VehicleParams) -> float:
    """Height of the roll axis under the carried mass's CG [m] (linear between the axles'
    roll centres)."""
    g = params.geometry
    if params.model == "half-roll":
        return g.roll_center_height
    _, x, _ = carried_mass(params)
    to_front, to_rear = g.cg_to_front_axle, g.cg_to_rear_axle
    if to_front is None or to_rear is None:  # a two-axle car's file gives both
        raise InputError("the roll axis needs geometry.cg_to_front_axle and "
                         "geometry.cg_to_rear_axle [m]", where=params.name)
    lf, lr = to_front - x, to_rear + x
    return (g.roll_center_height_front * lr + g.roll_center_height_rear * lf) / (lf + lr)
