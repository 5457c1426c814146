"""The memory budget: what a piece of work will hold, in bytes, checked before it allocates.

A run, a road, a batch or a sweep estimates the bytes it will hold at its peak (arrays of
float64, counted from the model's sizes) and calls `require` before allocating anything large.
Work over the limit is refused at once with the estimate and the limit, instead of dying with
a `MemoryError` part-way.

The limit is, in order:

1. the environment variable ``RIDELAB_MEMORY_LIMIT``: bytes with an optional unit
   (``8GB``, ``512MiB``, ``2e9``) or a share of the available memory (``50%``);
2. otherwise 80 % of the memory available when the work starts (``MemAvailable`` of
   ``/proc/meminfo`` on Linux, the physical pages the system reports elsewhere), at least
   256 MiB.

`simulation_bytes` is the estimate of a time simulation (see its formula); the others are
one-liners at their call sites, each citing what it counts.
"""

from __future__ import annotations

import math
import os
import re
from typing import TYPE_CHECKING

from .errors import InputError

if TYPE_CHECKING:
    from .vehicle import Vehicle

__all__ = ["DEFAULT_SHARE", "ENV", "FIXED", "MARGIN", "format_bytes", "limit", "parse_size",
           "require", "simulation_bytes", "step_bytes", "step_count"]

ENV = "RIDELAB_MEMORY_LIMIT"
DEFAULT_SHARE = 0.8
"""Share of the available memory a piece of work may hold by default."""
_FLOOR = 256 * 2**20  # below this nothing useful runs; the estimate is refused honestly
_FALLBACK = 4 * 2**30  # when the system does not say what is available
_UNITS = {"": 1, "b": 1, "k": 1e3, "kb": 1e3, "m": 1e6, "mb": 1e6, "g": 1e9, "gb": 1e9,
          "t": 1e12, "tb": 1e12, "kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40}
_SIZE = re.compile(r"^\s*([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*([a-zA-Z]*|%)\s*$")
FLOAT = 8  # bytes of one float64
MARGIN = 1.25
"""Factor on a simulation's count of arrays for numpy's temporaries (measured: the sedan holds
540 B a step at its peak, 1,350 B with every signal; a quarter car 179 and 242 B)."""
FIXED = 64 * 2**20
"""Bytes a run holds whatever its length (models, discretisations, caches) [bytes]."""


def available() -> int | None:
    """Memory available to a new allocation now [bytes], or None when the system does not
    say."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def parse_size(text: str, *, where: str = ENV) -> tuple[int, str]:
    """A size ``8GB``, ``512MiB``, ``2e9`` or ``50%`` -> (bytes, how it was set).

    Parameters
    ----------
    text : str
        the size: a number with a decimal (``kB``, ``MB``, ``GB``, ``TB``) or binary (``KiB``
        ... ``TiB``) unit, plain bytes, or a share of the available memory (``50%``).
    where : str
        the input to blame in an error (default the environment variable).

    Returns
    -------
    tuple of (int, str)
        the size [bytes] and a phrase saying how it was set.

    Raises
    ------
    InputError
        not a positive size with a known unit.
    """
    match = _SIZE.match(text)
    unit = match.group(2).lower() if match else ""
    if not match or (unit != "%" and unit not in _UNITS):
        raise InputError(f"{text!r} is not a size (e.g. 8GB, 512MiB, 2e9 or 50%)", where=where)
    value = float(match.group(1))
    if unit == "%":
        if not 0.0 < value <= 100.0:
            raise InputError(f"{text!r}: a share must lie in (0, 100] %", where=where)
        free = available()
        base = _FALLBACK if free is None else free
        return int(base * value / 100.0), f"{value:g} % of the available memory ({where})"
    size = value * _UNITS[unit]
    if not (math.isfinite(size) and size >= 1):
        raise InputError(f"{text!r} must be a positive size", where=where)
    return int(size), f"set by {where}"


def limit() -> tuple[int, str]:
    """The memory a piece of work may hold [bytes], and where that figure comes from."""
    text = os.environ.get(ENV, "").strip()
    if text:
        return parse_size(text)
    free = available()
    if free is None:
        return _FALLBACK, f"ridelab's default (the system does not report its memory; set {ENV})"
    return max(_FLOOR, int(DEFAULT_SHARE * free)), (
        f"{100 * DEFAULT_SHARE:g} % of the {format_bytes(free)} available; set {ENV} to change")


def format_bytes(n: float) -> str:
    """``1.5 GB``: decimal units, three significant digits.

    Parameters
    ----------
    n : float
        a size [bytes].
    """
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def require(nbytes: float, what: str, *, where: str, hint: str = "") -> None:
    """Refuse work that would hold more than the limit.

    Parameters
    ----------
    nbytes : float
        the estimate [bytes] (may be huge or inf).
    what : str
        the work, for the message (``"duration 1e+05 s at dt 0.001 s: 1e+08 steps"``).
    where : str
        the input to blame (``"duration"``, ``"--length"``).
    hint : str
        what to do instead (``"shorten it or enlarge dt"``).

    Raises
    ------
    InputError
        the estimate exceeds the limit.
    """
    cap, source = limit()
    if not nbytes <= cap:
        need = "more memory than any machine has" if not math.isfinite(nbytes) or nbytes > 1e18 \
            else f"about {format_bytes(nbytes)} of memory"
        raise InputError(f"{what} would hold {need}; the limit is {format_bytes(cap)} "
                         f"({source})" + (f": {hint}" if hint else ""), where=where)


def simulation_bytes(steps: float, *, states: int, exogenous: int, held: int,
                     wheels: int, signals: int = 0, history: bool = True) -> float:
    """Peak bytes of a time simulation of ``steps`` steps.

    Per step, in float64: the time (1); each wheel's position, elevation, velocity and a
    temporary (4 per wheel); the speed profile, travelled distance and the road's own samples
    (4); the exogenous inputs twice
    (their named arrays and the kernel's input matrix); the kernel's history
    ``[x, e, h]`` (states + exogenous + held; none for a run in chunks, whose few chunk
    buffers `FIXED` covers); and ``signals`` output series kept at once
    (computed outputs: the command line computes every signal for its summary and files);
    all times `MARGIN` for numpy's temporaries.

    Parameters
    ----------
    steps : float
        time steps of the run [-] (a float: an estimate may exceed any integer).
    states, exogenous, held : int
        the simulation model's states, exogenous inputs (road, loads) and held inputs
        (actuators, nonlinear elements).
    wheels : int
        wheels on the road.
    signals : int
        output series stored together.
    history : bool
        the whole history is held (False: a long run in chunks,
        `ridelab.simulation.engine.chunked`).

    Returns
    -------
    float
        [bytes].
    """
    per_step = 1 + 4 * wheels + 4 + 2 * exogenous + signals + (
        states + exogenous + held if history else 0)
    return float(steps) * FLOAT * per_step * MARGIN


def step_count(duration: float, dt: float) -> float:
    """Samples of the grid ``0, dt, ..., duration`` (inf when beyond 2**52).

    Parameters
    ----------
    duration : float
        [s], > 0.
    dt : float
        the step [s], > 0.

    Raises
    ------
    InputError
        duration or dt not finite and > 0, or dt > duration.
    """
    for name, value in (("duration", duration), ("dt", dt)):
        if not (isinstance(value, int | float) and math.isfinite(value) and value > 0.0):
            raise InputError(f"{name} {value!r} must be a finite number > 0 [s]", where=name)
    if dt > duration:
        raise InputError(f"dt {dt!r} must not exceed the duration {duration!r}", where="dt")
    ratio = duration / dt
    return float(round(ratio) + 1) if ratio < 2.0**52 else math.inf


def step_bytes(car: Vehicle, *, linear: bool = False, keep: int | None = 0,
               history: bool = True) -> float:
    """Bytes a simulation of this vehicle holds per time step (`simulation_bytes`).

    Parameters
    ----------
    car : Vehicle
    linear : bool
        the linear model (no nonlinear-element inputs).
    keep : int or None
        0: no output series kept (what `simulate` itself holds); n: n outputs kept with the
        road inputs, actuator power and energy and total tyre loads; None: every signal a
        result can give, as the command line keeps for its summary and files.
    history : bool
        the whole history is held (False: a long run in chunks that keeps ``keep`` outputs
        and their sources).
    """
    model = car.linear_model() if linear else car.simulation_model()
    exo = len(model.catalogue.exogenous())
    held = len(model.inputs) - exo
    if not history:  # a run in chunks keeps its outputs and their sources, nothing else (an
        # energy needs its power, and the power a force and a velocity: four series at most)
        signals = 4 * (len(model.outputs) if keep is None else keep)
    else:
        signals = 0 if keep == 0 else (len(model.outputs) if keep is None else keep) + exo \
            + 2 * held
    return simulation_bytes(1, states=len(model.states), exogenous=exo, held=held,
                            wheels=len(car.params.corners), signals=signals, history=history)
