"""Run histories kept for reuse once their results are gone.

The first touch of freshly mapped memory costs 0.4 to 2 ms per MB on the machines ridelab
runs on, more than the simulation itself (a 20 s run of the sedan writes 11 MB of history). A
study that simulates in a loop and keeps only metrics frees a history every run; the next run
of the same size takes it back instead of mapping new memory. Only histories no result refers
to any longer come back (`Signals` returns its own when it is collected), and at most
`MAX_BYTES` are kept.
"""

from __future__ import annotations

import threading
import weakref

import numpy as np

__all__ = ["MAX_BYTES", "empty_history", "give_back", "return_when_collected"]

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
