"""Run histories kept for reuse once their results are gone.

The first touch of freshly mapped memory costs 0.4 to 2 ms per MB on the machines ridelab
runs on, more than the simulation itself (a 20 s run of the sedan writes 11 MB of history). A
study that simulates in a loop and keeps only metrics frees a history every run; the next run
of the same size takes it back instead of mapping new memory. Only histories no result refers
to any longer come back (`Signals` returns its own when it is collected), and at most
`MAX_BYTES` are kept.
"""

from __future__ import annotations

import contextlib
import threading
import weakref
from collections.abc import Iterator

import numpy as np

__all__ = ["MAX_BYTES", "empty_history", "give_back", "return_when_collected", "small_pages"]

MAX_BYTES = 256 * 2**20

_lock = threading.Lock()
_free: list[np.ndarray] = []


def empty_history(shape: tuple[int, int]) -> np.ndarray:
    """An uninitialised float64 array of this shape: a freed history when one fits exactly."""
    with _lock:
        for i, buf in enumerate(_free):
            if buf.shape == shape:
                return _free.pop(i)
    return np.empty(shape)


def give_back(buf: np.ndarray) -> None:
    """Keep ``buf`` for a later run (nothing may refer to it any longer)."""
    with _lock:
        if sum(b.nbytes for b in _free) + buf.nbytes <= MAX_BYTES:
            _free.append(buf)


def return_when_collected(owner: object, buf: np.ndarray) -> None:
    """Return ``buf`` to the pool when ``owner``, its only holder, is collected."""
    weakref.finalize(owner, give_back, buf)


def _advice_switch():  # numpy's switch of its huge-page advice (numpy >= 1.20, private)
    for where in ("numpy._core.multiarray", "numpy.core.multiarray"):
        with contextlib.suppress(ImportError, AttributeError):
            module = __import__(where, fromlist=["_set_madvise_hugepage"])
            return module._set_madvise_hugepage
    return None


_switch = _advice_switch()
_depth = 0
_before = True


@contextlib.contextmanager
def small_pages() -> Iterator[None]:
    """Allocate without numpy's transparent-huge-page advice inside (arrays of 4 MiB and
    more otherwise ask the kernel for 2 MiB pages; where it compacts memory to find them,
    their first touch stalled: an hour of the sedan took 9.5 s with the advice, 2.9 s
    without, the wheel inputs 6.0 s against 1.6 s). Nested and concurrent uses restore the
    advice when the last one leaves."""
    global _depth, _before
    if _switch is None:
        yield
        return
    with _lock:
        if _depth == 0:
            _before = bool(_switch(False))
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                _switch(_before)
