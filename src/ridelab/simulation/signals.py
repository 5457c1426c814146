"""`Signals`: a run's signals by name, computed from the stored states when first asked for.

A simulation keeps its kernel's history ``Z = [x, e, h]`` (states, exogenous inputs, held
inputs; one row per step). Every model output is one row of ``W = [C, D_e, D_h]`` applied to
it, so the signals asked for together come out of one matrix product, and the ones never asked
for cost nothing. Derived signals (actuator power and energy, total tyre loads) follow from
their sources. Signals given as arrays (road inputs, a manoeuvre's speed) are stored as they
are.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, MutableMapping, Sequence

import numpy as np

from ..linear import unknown_name

__all__ = ["Signals"]

_CHUNK_BYTES = 4 * 2**20 - 4096  # below numpy's 4 MiB threshold for huge-page advice
Derivation = tuple[tuple[str, ...], Callable[..., np.ndarray]]


class Signals(MutableMapping[str, np.ndarray]):
    """Signals by name (1-D arrays on the run's time grid), in a fixed order.

    Parameters
    ----------
    stored : mapping of str to ndarray, optional
        signals given as arrays.
    history : ndarray, optional
        ``Z`` (nt, nz): the kernel's states and inputs, one row per step.
    rows : mapping of str to ndarray, optional
        for each output computed from ``history``, its row of ``W`` (nz,).
    derived : mapping of str to (sources, function), optional
        signals computed from other signals: ``function(*[signal of each source])``.
    """

    def __init__(self, stored: MutableMapping[str, np.ndarray] | None = None, *,
                 history: np.ndarray | None = None,
                 rows: dict[str, np.ndarray] | None = None,
                 derived: dict[str, Derivation] | None = None) -> None:
        self._values: dict[str, np.ndarray] = {}
        self._order: list[str] = []
        self._history = history
        self._rows = dict(rows or {})
        self._derived = dict(derived or {})
        for name in self._rows:
            self._order.append(name)
        for name, value in (stored or {}).items():
            self[name] = value
        for name in self._derived:
            if name not in self._order:
                self._order.append(name)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self._values:
            if name not in self._rows and name not in self._derived:
                raise KeyError(name)
            self.compute([name])
        return self._values[name]

    def __setitem__(self, name: str, value: np.ndarray) -> None:
        if name not in self._order:
            self._order.append(name)
        self._rows.pop(name, None)
        self._derived.pop(name, None)
        self._values[name] = np.asarray(value)

    def __delitem__(self, name: str) -> None:
        if name not in self._order:
            raise KeyError(name)
        self._order.remove(name)
        for store in (self._values, self._rows, self._derived):
            store.pop(name, None)  # type: ignore[attr-defined]

    def __iter__(self) -> Iterator[str]:
        return iter(list(self._order))

    def __len__(self) -> int:
        return len(self._order)

    def __contains__(self, name: object) -> bool:
        return name in self._values or name in self._rows or name in self._derived

    def _needed(self, names: Iterable[str]) -> list[str]:
        """``names`` and their sources, sources first, leaving out those already computed."""
        out: list[str] = []

        def visit(name: str) -> None:
            if name in self._values or name in out:
                return
            if name in self._derived:
                for source in self._derived[name][0]:
                    visit(source)
            elif name not in self._rows:
                raise unknown_name("signal", name, self._order)
            out.append(name)

        for name in names:
            visit(name)
        return out

    def compute(self, names: Sequence[str] | None = None) -> None:
        """Compute the signals ``names`` (default all) not yet computed, the outputs among
        them in one matrix product."""
        needed = self._needed(self._order if names is None else names)
        linear = [n for n in needed if n in self._rows]
        if linear:
            Zt = self._history.T  # type: ignore[union-attr]
            # products of at most _CHUNK_BYTES: larger arrays get transparent huge pages,
            # whose first touch stalled for tens of ms on the 2-core machines (compaction)
            per = max(1, _CHUNK_BYTES // (8 * Zt.shape[1]))
            for lo in range(0, len(linear), per):
                chunk = linear[lo: lo + per]
                W = np.array([self._rows[n] for n in chunk])
                with np.errstate(invalid="ignore", over="ignore"):  # a diverged run is reported
                    Y = W @ Zt
                for i, name in enumerate(chunk):
                    self._values[name] = Y[i]  # rows of Y: contiguous
        for name in needed:
            if name in self._derived:
                sources, fn = self._derived[name]
                self._values[name] = fn(*[self._values[s] for s in sources])
