"""Ride meets handling: the driver's manoeuvre in the road plane and the full car, one run.

The road plane (`ridelab.maneuvers.road_plane`: steering mechanism, single track, tyres) gives
the lateral acceleration that loads the full car (``load.ay``); the full car gives the tyres'
dynamic vertical loads (``tire.<c>.total_load``: road roughness, load transfer, lift-off) on
which Magic-Formula tyres' side forces depend. The two are solved alternately over the whole
run (Gauss-Seidel waveform relaxation): the road plane on the loads of the last full-car pass,
then the full car on its lateral acceleration, until the loads the road plane used and those
the full car then computes agree to ``LOAD_TOLERANCE`` (0.1 % of the mean static tyre load,
about 5 N on the sedan) at every sample; each pass shrinks the difference 3-5 times. With
linear tyres the side force does not depend on the load and one pass is exact. The metadata
records the passes (``coupling.passes``) and the last load difference
(``coupling.load_residual`` [N]).

The speed may vary (a speed profile, or the manoeuvre's ``ax``: braking or accelerating in the
turn): the road plane runs at ``v(t)``, the road is traversed at it, and ``a_x = v'`` loads the
full car (``load.ax``: pitch and longitudinal load transfer) together with ``a_y``.

With load-dependent tyres the outer tyre of an axle carries more side force than the inner:
the roll-centre links then jack the body up by ``J = (F_y,right - F_y,left) 2 h_rc / t``
(`ridelab.maneuvers.loads.jacking_force`), fed to the full car as ``load.jack.<axle>``
[N] on each pass. With linear tyres both tyres of an axle have the same slip and force, and
``J = 0``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from ..catalogue import signal_name
from ..errors import ComputationError, InputError
from ..vehicle import Vehicle
from .result import SimResult

if TYPE_CHECKING:
    from .signals import Signals

__all__ = ["LOAD_TOLERANCE", "MAX_PASSES", "simulate_driven"]

LOAD_TOLERANCE = 1e-3
"""Largest difference between the loads the road plane used and the full car's, as a share of
the mean static tyre load [-]."""
MAX_PASSES = 12
"""Passes of the relaxation before the run is given up as not converging."""

def simulate_driven(car: Vehicle, spec: str, time: np.ndarray, speed: float | np.ndarray,
                    run: Callable[[dict[str, np.ndarray]], SimResult],
                    outputs: Sequence[str] | None = None, *,
                    ax: np.ndarray | None = None) -> SimResult:
    """A driver manoeuvre on a full car (module docstring).

    Parameters
    ----------
    car : Vehicle
        a full car with a ``[steering]`` section.
    spec : str
        a driver manoeuvre (`ridelab.maneuvers.library.DRIVER_KINDS`).
    time : ndarray
        uniform time grid [s].
    speed : float or ndarray
        forward speed [m/s], constant or on the time grid (the profile the road inputs were
        made at).
    run : callable
        the full-car simulation for given ``load.*`` histories.
    outputs : sequence of str, optional
        the road-plane signals to keep (default all).
    ax : ndarray, optional
        the longitudinal acceleration of that speed profile [m/s^2] (``load.ax`` of the full
        car); default: from the spec and speed (`ridelab.maneuvers.library.driver_speed`).

    Raises
    ------
    InputError
        not a full car, no ``[steering]``, a tyre without a lateral model, bad spec.
    ComputationError
        the road plane and the full car did not agree within `MAX_PASSES` passes.
    """
    from ..maneuvers import chassis_geometry
    from ..maneuvers.library import driver_input, driver_speed, maneuver_kind
    from ..maneuvers.loads import jacking_force
    from ..maneuvers.road_plane import GRIP_QUANTITIES, PLANE_CATALOGUE, drive
    from ..maneuvers.tire import LinearTire
    from ..maneuvers.vehicle import road_plane_tires, steering_mechanism

    if car.model != "full":
        raise InputError(f"manoeuvre {maneuver_kind(spec)!r} is driven in the road plane "
                         f"(steering, yaw, sideslip): it needs a full car, this vehicle is model "
                         f"{car.model!r}", where="maneuver")
    if ax is None:
        v, ax = driver_speed(spec, time, speed)
    else:
        v = np.broadcast_to(np.asarray(speed, float), time.shape).astype(float)
    geom = chassis_geometry(car.params)
    steering = steering_mechanism(car.params)
    tires = road_plane_tires(car.params)
    driver = driver_input(spec, time, speed=v, geom=geom, ratio=steering.ratio)
    longitudinal = {"load.ax": np.asarray(ax, float)} if np.any(ax) else {}
    static = car.linear_model().static
    loads = {c: np.full(time.shape, static[signal_name("tire.static_load", corner=c)])
             for c in tires}
    coupled = not all(isinstance(t, LinearTire) for t in tires.values())
    jacking = coupled and bool(car.linear_model().signals("load.jack", kind="input"))
    axles = {"front": ("fl", "fr", geom.roll_center_height_front, geom.track_front),
             "rear": ("rl", "rr", geom.roll_center_height_rear, geom.track_rear)}
    linear = {c for c, t in tires.items() if isinstance(t, LinearTire)}
    asked = [PLANE_CATALOGUE[k] for k in outputs or () if k in PLANE_CATALOGUE]
    missing = [s.name for s in asked if s.quantity in GRIP_QUANTITIES
               and (s.corner in linear if s.corner else not coupled)]
    if missing:
        raise InputError(f"{', '.join(missing)}: the lateral force capacity needs Magic-Formula "
                         "tyres (tire.lateral_model = \"magic-formula\" or \"mf61\")",
                         where="outputs")
    tolerance = LOAD_TOLERANCE * float(np.mean([lo[0] for lo in loads.values()]))
    residual, passes = 0.0, 0
    while True:
        passes += 1
        plane = drive(geom, steering, tires, time=time, speed=v, loads=loads, driver=driver)
        side = {c: plane[signal_name("tire.side_force", corner=c)] for c in tires}
        jack = {signal_name("load.jack", corner=axle): jacking_force(side[lc], side[rc], h, t)
                for axle, (lc, rc, h, t) in axles.items()} if jacking else {}
        res = run({"load.ay": plane["lat.a"], **longitudinal, **jack})
        if not coupled:
            break
        new = {c: np.maximum(np.asarray(res[signal_name("tire.total_load", corner=c)],
                                        float), 0.0) for c in tires}
        residual = max(float(np.max(np.abs(new[c] - loads[c]))) for c in tires)
        if residual <= tolerance:
            break
        if passes == MAX_PASSES:
            raise ComputationError(f"manoeuvre {spec!r}: the road plane and the full car did "
                                   f"not agree on the tyre loads within {MAX_PASSES} passes "
                                   f"(last difference {residual:.3g} N)")
        loads = new
    kept = {k: x for k, x in plane.items() if outputs is None or k in outputs}
    cast("Signals", res.signals).update(kept)  # SimResult makes its signals a Signals
    cast("dict[str, str]", res.units).update({k: PLANE_CATALOGUE[k].unit for k in kept})
    cast("dict[str, Any]", res.metadata).update({"coupling": {
        "passes": passes, "load_residual": residual,
        "tyres": {c: type(t).__name__ for c, t in tires.items()}}})
    return res
