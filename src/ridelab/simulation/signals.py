"""`Signals`: a run's signals by name, computed from the stored states when first asked for.

A simulation keeps its kernel's history ``Z = [x, e, h]`` (states, exogenous inputs, held
inputs; one row per step). Every model output is one row of ``W = [C, D_e, D_h]`` applied to
it, so the signals asked for together come out of one matrix product, and the ones never asked
for cost nothing. Derived signals (actuator power and energy, total tyre loads) follow from
their sources. Signals given as arrays (road inputs, a manoeuvre's speed) are stored as they
are.

Statistics fold on one thread, a block of steps at a time: the 103 outputs of the sedan's 20 s
are about 5 ms of products, and a parallel region's second thread must be woken and joined (a
time slice on a busy machine; 2-3x the single-thread time at load 6), and with numba's default
OpenMP layer it spins afterwards, taking a core from the next run.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, MutableMapping, Sequence
from typing import cast

import numba as nb
import numpy as np

from ..linear import unknown_name
from .kernel import BLOCK, block_values

__all__ = ["INTEGRAL", "OFFSET", "PRODUCT", "Rule", "Signals", "fold_statistics"]

_CHUNK_BYTES = 4 * 2**20 - 4096  # below numpy's 4 MiB threshold for huge-page advice


@nb.njit(cache=True, fastmath={"reassoc", "contract"})
def _fold(Yt, n, peak, sumsq):  # pragma: no cover - compiled
    """Fold the first n rows of ``Yt`` (steps x signals) into the running peak |y| and sum
    of y^2 of each signal (a NaN peak stays NaN: the run failed)."""
    for k in range(n):
        y = Yt[k]
        for i in range(y.size):
            a = abs(y[i])
            peak[i] = a if (a > peak[i] or a != a) else peak[i]
            sumsq[i] += y[i] * y[i]


@nb.njit(cache=True)
def fold_statistics(Z, Wt, k0, k1, peak, sumsq):  # pragma: no cover - compiled
    """Fold the steps ``k0 .. k1 - 1`` of the signals ``y[k] = Z[k] @ Wt`` into their running
    peak |y| and sum of y^2, a block of steps at a time (never the whole signals)."""
    Yt = np.empty((BLOCK, Wt.shape[1]))
    for b in range(k0, k1, BLOCK):
        n = min(BLOCK, k1 - b)
        _fold(block_values(Z, b, n, Wt, Yt), n, peak, sumsq)


PRODUCT, INTEGRAL, OFFSET = 0, 1, 2  # the rules of derived signals (`Rule`)


@nb.njit(cache=True)
def _fold_program(Z, live, Wt, kinds, src_a, src_b, consts, steps, k0, k1, carry, peak,
                  sumsq):  # pragma: no cover - compiled
    """`fold_statistics` of the rows ``Wt`` (len(live), m) on the columns ``live`` of ``Z``
    only (the others are zero in this run: each block of steps gathered, then one product),
    then of the derived signals computed from them step by step (each a `Rule` of
    ``kinds``, reading earlier values by index ``src_a``, ``src_b``; ``consts`` the offsets;
    ``steps`` the time steps of the integrals). ``carry``
    holds the values of step k0 - 1 (the integrals' last values) and those of step k1 - 1 on
    return. Not reassociated: the integral's sums are numpy's (`Rule`) to the last bit."""
    m, n_live, nd = Wt.shape[1], live.size, kinds.size
    picked = np.empty((BLOCK, n_live))
    Yt = np.empty((BLOCK, m))
    V = np.empty((BLOCK, m + nd))
    for b in range(k0, k1, BLOCK):
        n = min(BLOCK, k1 - b)
        for k in range(n):
            row = Z[b + k]
            for j in range(n_live):
                picked[k, j] = row[live[j]]
        Y = block_values(picked, 0, n, Wt, Yt)
        for k in range(n):
            v = V[k]
            last = V[k - 1] if k > 0 else carry
            for i in range(m):
                v[i] = Y[k, i]
            for d in range(nd):
                i = m + d
                if kinds[d] == PRODUCT:
                    v[i] = v[src_a[d]] * v[src_b[d]]
                elif kinds[d] == OFFSET:
                    v[i] = consts[d] + v[src_a[d]]
                elif b + k == 0:
                    v[i] = 0.0
                else:  # INTEGRAL: the trapezoid of the step before this one
                    v[i] = last[i] + 0.5 * (v[src_a[d]] + last[src_a[d]]) * steps[b + k - 1]
        for i in range(m + nd):
            carry[i] = V[n - 1, i]
        _fold(V, n, peak, sumsq)


class Rule:
    """How a derived signal follows from its sources, sample by sample: ``PRODUCT`` of two
    (power = force x velocity), ``INTEGRAL`` of one over the time steps (energy [J] from
    power [W]: the trapezoidal running integral, 0 at the first sample), ``OFFSET``: one plus
    a constant (a total load from the dynamic one and the static). Called with the sources'
    arrays it gives the signal's; `Signals.statistics` folds it step by step instead.

    Parameters
    ----------
    kind : int
        ``PRODUCT``, ``INTEGRAL`` or ``OFFSET``.
    constant : float
        the offset [signal unit] (``OFFSET``).
    steps : ndarray, optional
        the time steps [s] (``INTEGRAL``): ``diff(time)``.
    """

    def __init__(self, kind: int, constant: float = 0.0, *,
                 steps: np.ndarray | None = None) -> None:
        if kind not in (PRODUCT, INTEGRAL, OFFSET) or (kind == INTEGRAL and steps is None):
            raise ValueError(f"rule {kind!r} (steps given: {steps is not None})")
        self.kind, self.constant = kind, float(constant)
        self.steps = np.zeros(0) if steps is None else np.ascontiguousarray(steps, dtype=float)

    def __call__(self, *sources: np.ndarray) -> np.ndarray:
        if self.kind == PRODUCT:
            return np.multiply(*sources)
        if self.kind == OFFSET:
            return np.add(self.constant, sources[0])
        power = sources[0]
        return np.concatenate(([0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * self.steps)))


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
    shown : sequence of str, optional
        the names the signals list, in order (default every row, stored and derived signal);
        the others stay computable as sources of derived signals but are not listed.
    live : ndarray of int, optional
        the columns of ``history`` that may be non-zero (default all): the statistics
        multiply only those.
    """

    def __init__(self, stored: MutableMapping[str, np.ndarray] | None = None, *,
                 history: np.ndarray | None = None,
                 rows: dict[str, np.ndarray] | None = None,
                 derived: dict[str, Derivation] | None = None,
                 shown: Sequence[str] | None = None,
                 live: np.ndarray | None = None) -> None:
        self._values: dict[str, np.ndarray] = {}
        self._live = live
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
        if shown is not None:
            self._order = list(shown)

    def show(self, names: Sequence[str]) -> None:
        """List exactly ``names``, in that order (each must be computable here)."""
        for name in names:
            if name not in self:
                raise unknown_name("signal", name, self._order)
        self._order = list(names)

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
            store.pop(name, None)

    def __iter__(self) -> Iterator[str]:
        return iter(list(self._order))

    def __len__(self) -> int:
        return len(self._order)

    def __contains__(self, name: object) -> bool:
        return name in self._values or name in self._rows or name in self._derived

    def needed(self, names: Iterable[str]) -> list[str]:
        """``names`` and their sources, sources first, leaving out those already computed.

        Parameters
        ----------
        names : iterable of str
            signal names.

        A method rather than a recursive closure: a closure that calls itself is a reference
        cycle holding ``self``, so the history went back to the pool only when the cyclic
        collector ran, and the next run of the same size mapped and first-touched fresh
        memory instead (40-250 ms for the sedan's 11 MB at load).
        """
        out: list[str] = []
        for name in names:
            self._visit(name, out)
        return out

    def _visit(self, name: str, out: list[str]) -> None:
        if name in self._values or name in out:
            return
        if name in self._derived:
            for source in self._derived[name][0]:
                self._visit(source, out)
        elif name not in self._rows:
            raise unknown_name("signal", name, self._order)
        out.append(name)

    def statistics(self, names: Sequence[str]) -> tuple[dict[str, float], dict[str, float]]:
        """Peak |value| and RMS of each signal ``names`` [signal units]. Outputs not yet
        computed are streamed from the history (their series never stored); the others come
        from their arrays."""
        for name in names:
            if name not in self:
                raise unknown_name("signal", name, self._order)
        rows, program = self._program(names)
        streamed = set(rows) | set(program)
        self.compute([n for n in names if n not in streamed])
        peak, rms = {}, {}
        if streamed:
            Z = self._stored_history()
            live = np.arange(Z.shape[1]) if self._live is None else self._live
            # signals with the same row are one column of the product (a suspension's rate
            # is its actuator's velocity; all seats share the body's ax and ay)
            index: dict[str, int] = {}
            unique: dict[bytes, int] = {}
            for n in rows:
                row = np.ascontiguousarray(self._rows[n][live])
                index[n] = unique.setdefault(row.tobytes(), len(unique))
            Wt = np.ascontiguousarray(np.frombuffer(b"".join(unique), dtype=float).reshape(
                len(unique), live.size).T)
            for d, n in enumerate(program):  # after the product's columns, in order
                index[n] = len(unique) + d
            sources = [self._derived[n][0] for n in program]
            rules = [cast(Rule, self._derived[n][1]) for n in program]  # `_program` checked
            kinds = np.array([r.kind for r in rules], dtype=np.int64)
            src_a = np.array([index[src[0]] for src in sources], dtype=np.int64)
            src_b = np.array([index[src[-1]] for src in sources], dtype=np.int64)
            consts = np.array([r.constant for r in rules])
            steps = next((r.steps for r in rules if r.kind == INTEGRAL), np.zeros(0))
            total = len(unique) + len(program)
            p, ss = np.zeros(total), np.zeros(total)
            with np.errstate(invalid="ignore", over="ignore"):  # one thread: see the module
                _fold_program(Z, live, Wt, kinds, src_a, src_b, consts, steps, 0, Z.shape[0],
                              np.zeros(total), p, ss)
            for n, i in index.items():
                peak[n], rms[n] = float(p[i]), float(np.sqrt(ss[i] / Z.shape[0]))
        for n in names:
            if n not in peak:
                x = self._values[n]
                peak[n], rms[n] = float(np.max(np.abs(x))), float(np.sqrt(np.mean(x * x)))
        return {n: peak[n] for n in names}, {n: rms[n] for n in names}

    def _program(self, names: Sequence[str]) -> tuple[list[str], list[str]]:
        """The signals whose statistics stream from the history without their series: the
        outputs not yet computed, and the derived signals (`Rule`) of those, in the order
        they are computed (sources first)."""
        rows: list[str] = []
        program: list[str] = []
        for name in self.needed(names):
            if name in self._rows:
                rows.append(name)
            elif isinstance(self._derived[name][1], Rule) and all(
                    s in rows or s in program for s in self._derived[name][0]):
                program.append(name)
        return rows, program

    def _stored_history(self) -> np.ndarray:
        """The history ``[x, e, h]`` the rows multiply (given whenever rows are)."""
        if self._history is None:
            raise RuntimeError("signals computed from rows need the history they multiply")
        return self._history

    def compute(self, names: Sequence[str] | None = None) -> None:
        """Compute the signals ``names`` (default all) not yet computed, the outputs among
        them in one matrix product."""
        needed = self.needed(self._order if names is None else names)
        linear = [n for n in needed if n in self._rows]
        if linear:
            Zt = self._stored_history().T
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
