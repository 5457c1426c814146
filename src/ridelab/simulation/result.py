"""`SimResult`: time, named signals with units, metadata; peaks, RMS, tables, files, plots."""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from ..fileio import atomic_path, atomic_write_text
from ..linear import unknown_name
from .signals import Signals

__all__ = ["SimResult"]


@dataclass(frozen=True)
class SimResult:
    """A time simulation's result.

    Attributes
    ----------
    time : ndarray
        [s], uniform.
    signals : Signals
        every output of the model (`conventions.md` names), the road inputs, actuator power
        ``act.<c>.power`` [W] (positive = supplied) and energy ``act.<c>.energy`` [J], total
        tyre loads ``tire.<c>.total_load`` [N]. A mapping of name to array; outputs are
        computed from the stored states when first asked for (a plain dict is converted).
    units : dict of str to str
    metadata : dict
        vehicle, road spec and seed, speed, dt, duration, controller, ridelab version.
    vehicle : Vehicle or None
        the simulated vehicle (for reports), when `ridelab.simulate` made the result.
    """

    time: np.ndarray
    signals: Mapping[str, np.ndarray]
    units: Mapping[str, str] = field(default_factory=dict)
    metadata: Mapping[str, Any] = field(default_factory=dict)
    vehicle: Any = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.signals, Signals):
            object.__setattr__(self, "signals", Signals(dict(self.signals)))

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.signals[name]
        except KeyError:
            raise unknown_name("signal", name, list(self.signals)) from None

    def __contains__(self, name: object) -> bool:
        return name in self.signals

    @property
    def names(self) -> tuple[str, ...]:
        """Signal names, in order."""
        return tuple(self.signals)

    def peak(self, name: str) -> float:
        """Largest absolute value over the run [signal unit]."""
        return float(np.max(np.abs(self[name])))

    def rms(self, name: str) -> float:
        """Root mean square over the run [signal unit]."""
        x = self[name]
        return float(np.sqrt(np.mean(x * x)))

    def _compute(self, names: Sequence[str]) -> None:
        """Compute the signals ``names`` together (one matrix product for the outputs)."""
        self.signals.compute(names)  # type: ignore[attr-defined]

    def metrics(self, names: Iterable[str] | None = None) -> dict[str, dict[str, float]]:
        """``{"peak": {name: value}, "rms": {name: value}}`` for the given (default all);
        outputs not yet computed are streamed from the stored states, not stored."""
        chosen = list(self.signals) if names is None else list(names)
        peak, rms = self.signals.statistics(chosen)  # type: ignore[attr-defined]
        return {"peak": peak, "rms": rms}

    def to_pandas(self, names: Sequence[str] | None = None):
        """A `pandas.DataFrame` with a first column ``time`` [s], one column per signal."""
        import pandas as pd

        chosen = list(self.signals) if names is None else list(names)
        self._compute(chosen)
        data = {"time": self.time, **{n: self[n] for n in chosen}}
        return pd.DataFrame(data)

    def to_csv(self, path: str | os.PathLike[str], names: Sequence[str] | None = None) -> Path:
        """Write the time series to CSV (first column ``time``), atomically."""
        frame = self.to_pandas(names)
        with atomic_path(path) as tmp:
            frame.to_csv(tmp, index=False, float_format="%.9g")
        return Path(path)

    def to_parquet(self, path: str | os.PathLike[str],
                   names: Sequence[str] | None = None) -> Path:
        """Write the time series to Parquet (needs the ``parquet`` extra: pyarrow)."""
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise InputError("Parquet output needs pyarrow: pip install 'ridelab[parquet]'",
                             where=str(path)) from None
        frame = self.to_pandas(names)
        with atomic_path(path) as tmp:
            frame.to_parquet(tmp, index=False)
        return Path(path)

    def write(self, folder: str | os.PathLike[str], *, stem: str = "simulation") -> list[Path]:
        """Write ``<stem>.csv`` (time series) and ``<stem>.json`` (metrics, metadata)."""
        out = Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        csv = self.to_csv(out / f"{stem}.csv")
        payload = {**self.metrics(), "units": dict(self.units),
                   "metadata": _jsonable(self.metadata)}
        js = atomic_write_text(out / f"{stem}.json", json.dumps(payload, indent=1))
        return [csv, js]

    def report(self, path: str | os.PathLike[str]) -> Path:
        """Write a self-contained HTML report of this run (`ridelab.reports`)."""
        from ..reports.simulation import simulation_report

        return simulation_report(self, path)

    def plot(self, names: Sequence[str], path: str | os.PathLike[str] | None = None):
        """Time histories of some signals, one axis per unit; saved when ``path`` is given."""
        from ..reports.figures import plot_time_histories

        return plot_time_histories(self, names, path)


def _jsonable(meta: Mapping[str, Any]) -> dict[str, Any]:
    out = {}
    for k, v in meta.items():
        if isinstance(v, np.generic):
            v = v.item()
        out[k] = v if isinstance(v, str | int | float | bool | type(None) | list | dict) \
            else str(v)
    return out
