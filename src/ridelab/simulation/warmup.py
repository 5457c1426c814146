"""Compile the simulation kernels once, on both cores, before the first run needs them.

numba compiles a kernel on its first call and keeps it in an on-disk cache
(`ridelab.simulation._cache`); a fresh install therefore spends its first run compiling. The
kernels fall into two groups that share little: the linear modal recursion (`linear_kernel`,
one pass, one thread) and the general recursion with its control laws (`kernel`, `laws`). Each
group is compiled by running a tiny representative simulation, so the compiled signatures are
exactly those of a real run: one group in a child process, the other in this one, at the same
time. A later process loads both from the cache. A stamp beside the cache records that the
current sources were compiled; `refresh_kernel_cache` removes it with the stale kernels.

``python -m ridelab.simulation.warmup`` compiles ahead (an image build, a CI cache step); the
command line calls `compile_kernels` itself before its first simulation.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

from ._cache import kernel_cache_folder, kernel_digest

__all__ = ["GROUPS", "compile_kernels", "kernels_compiled"]

#: the kernel groups, compiled independently
GROUPS = ("linear", "general")
_STAMP = "ridelab-kernels.compiled"


def _stamp() -> Path:
    return kernel_cache_folder() / _STAMP


def kernels_compiled() -> bool:
    """Whether the cache holds the kernels of the current sources (numba will not compile)."""
    try:
        return _stamp().read_text(encoding="ascii") == kernel_digest()
    except OSError:
        return False


def _compile_group(group: str) -> None:
    """Run the tiny simulation that compiles one group's kernels (the linear group also
    compiles the signals' statistics folds and the road spline's loop, which balances the
    two)."""
    from ..vehicle import preset
    from .run import simulate

    car = preset("mathworks-quarter")
    if group == "linear":
        res = simulate(car, road="bump:height=0.01,length=1", speed=10.0, duration=0.3,
                       linear=True)
        res.metrics()
        from ..roads._sampling import warm_up

        warm_up()  # the road spline's loop (`ridelab.roads._sampling`), small: it fits here
    else:
        semi = car.modified({"suspension.actuator": "semi-active",
                             "suspension.damping_min": 300.0,
                             "suspension.damping_max": 3000.0})
        simulate(semi, road="bump:height=0.01,length=1", speed=10.0, duration=0.3,
                 controller="skyhook")


def compile_kernels(progress: Callable[[str], None] | None = None) -> bool:
    """Compile every kernel group unless the cache already holds them; True if it compiled.

    Parameters
    ----------
    progress : callable, optional
        Called with one line of text as each group finishes (``"compiled 1/2 ..."``).
    """
    if kernels_compiled():
        return False
    say = progress or (lambda _text: None)
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    child = subprocess.Popen([sys.executable, "-m", __name__, GROUPS[0]], env=env,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _compile_group(GROUPS[1])
    say(f"compiled 1/{len(GROUPS)} kernel groups ({GROUPS[1]})")
    _, err = child.communicate()
    if child.returncode != 0:  # this process compiles it when needed instead
        last = (err.decode(errors="replace").strip().splitlines() or ["no message"])[-1]
        say(f"the {GROUPS[0]} kernels did not compile ahead ({last}): they compile when used")
        return True
    say(f"compiled 2/{len(GROUPS)} kernel groups ({GROUPS[0]})")
    with contextlib.suppress(OSError):  # a read-only install: numba compiles in memory
        _stamp().parent.mkdir(parents=True, exist_ok=True)
        _stamp().write_text(kernel_digest(), encoding="ascii")
    return True


if __name__ == "__main__":
    for name in sys.argv[1:] or GROUPS:
        _compile_group(name)
