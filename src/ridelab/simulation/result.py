"""`SimResult`: time, named signals with units, metadata; peaks, RMS, tables, files, plots."""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..catalogue import Catalogue, Signal, describe
from ..errors import InputError
from ..fileio import as_path, atomic_path, check_replaceable
from ..linear import unknown_name
from .signals import Signals

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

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
    catalogue : Catalogue or None
        what each signal is (`ridelab.catalogue`), from the simulated model; None for a result
        read back from files (its names are then read, `ridelab.catalogue.describe`).
    """

    time: np.ndarray
    signals: Mapping[str, np.ndarray]
    units: Mapping[str, str] = field(default_factory=dict)
    metadata: Mapping[str, Any] = field(default_factory=dict)
    vehicle: Any = field(default=None, repr=False, compare=False)
    catalogue: Catalogue | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.signals, Signals):
            object.__setattr__(self, "signals", Signals(dict(self.signals)))

    # -- what the signals are ----------------------------------------------------------------
    def signal_info(self, name: str) -> Signal:
        """What a signal of the result is (its quantity, location and unit).

        Parameters
        ----------
        name : str
            a signal name (`names`).
        """
        found = self.catalogue.signal(name) if self.catalogue is not None else None
        return found or describe(name, self.units.get(name, ""))

    def names_of(self, quantity: str | Sequence[str], *, corner: str | None = None,
                 seat: str | None = None) -> tuple[str, ...]:
        """The result's signals of a quantity (or several), in the result's order.

        Parameters
        ----------
        quantity : str or sequence of str
            ``susp.travel``, ``tire.total_load``, ``seat.a`` ...
        corner, seat : str, optional
            only at this location (``""``: none).

        Examples
        --------
        >>> import ridelab
        >>> ridelab.simulate(ridelab.preset("sedan"), duration=0.1).names_of("susp.travel")
        ('susp.fl.travel', 'susp.fr.travel', 'susp.rl.travel', 'susp.rr.travel')
        """
        wanted = (quantity,) if isinstance(quantity, str) else tuple(quantity)
        found = []
        for name in self.names:
            sig = self.signal_info(name)
            if sig.quantity in wanted and (corner is None or sig.corner == corner) \
                    and (seat is None or sig.seat == seat):
                found.append(name)
        return tuple(found)

    # -- views in a console and a notebook ---------------------------------------------------
    def _key_names(self) -> list[str]:
        names = list(self.signals)
        keys: list[str] = [n for n in ("body.a", "body.z") if n in names]
        keys += list(self.names_of("seat.a"))[:2]
        keys += list(self.names_of("susp.travel"))[:1]
        keys += list(self.names_of("tire.load"))[:1]
        return keys

    def _span(self) -> str:
        t = self.time
        step = f" at {1e3 * (t[1] - t[0]):.3g} ms" if t.size > 1 else ""
        return f"{t[-1] - t[0]:.4g} s{step}" if t.size else "0 s"

    def __repr__(self) -> str:
        meta = self.metadata
        keys = self._key_names()[:2]
        peaks = ", ".join(f"peak {n} {self.peak(n):.4g} {self.units.get(n, '')}".rstrip()
                          for n in keys)
        return (f"SimResult({self._span()}, {len(self.signals)} signals, "
                f"controller {meta.get('controller', '?')!r}" + (f"; {peaks})" if peaks
                                                                   else ")"))

    def _repr_html_(self) -> str:
        from .._html import html_table, key_values

        meta = self.metadata
        items = {"vehicle": meta.get("vehicle", ""), "road": meta.get("road", ""),
                 "speed [m/s]": meta.get("speed", ""), "controller": meta.get("controller", ""),
                 "duration": self._span(), "signals": len(self.signals)}
        keys = self._key_names()
        stats = self.metrics(keys)
        rows = [{"signal": n, "unit": self.units.get(n, ""), "peak": stats["peak"][n],
                 "rms": stats["rms"][n]} for n in keys]
        return key_values("SimResult", items) + html_table(rows, caption="key metrics")

    def _chosen(self, names: Iterable[str] | None) -> list[str]:
        """The signals asked for (all when None): one name is a mistake (its letters would be
        read as names), as is anything but a collection of strings."""
        if names is None:
            return list(self.signals)
        if isinstance(names, str) or not isinstance(names, Iterable):
            raise InputError(f"names={names!r} must be a sequence of signal names, not one "
                             f"{type(names).__name__} (e.g. ['body.a'])", where="names")
        chosen = list(names)
        for name in chosen:
            if not isinstance(name, str):
                raise InputError(f"{name!r} is of type {type(name).__name__}, not a signal "
                                 "name", where="names")
        return chosen

    def __getitem__(self, name: str) -> np.ndarray:
        if not isinstance(name, str):
            raise InputError(f"{name!r} is of type {type(name).__name__}, not a signal name",
                             where="signal")
        try:
            return self.signals[name]
        except KeyError:
            kept = self.metadata.get("kept")
            if kept and self.catalogue is not None and self.catalogue.signal(name) is not None:
                raise InputError(f"{name!r} was not kept: {kept}", where="signal") from None
            raise unknown_name("signal", name, list(self.signals)) from None

    def __contains__(self, name: object) -> bool:
        return name in self.signals

    @property
    def names(self) -> tuple[str, ...]:
        """Signal names, in order."""
        return tuple(self.signals)

    def peak(self, name: str) -> float:
        """Largest absolute value over the run [signal unit].

        Parameters
        ----------
        name : str
            a signal name (`names`; see the signal glossary).
        """
        return float(np.max(np.abs(self[name])))

    def rms(self, name: str) -> float:
        """Root mean square over the run [signal unit].

        Parameters
        ----------
        name : str
            a signal name (`names`; see the signal glossary).
        """
        x = self[name]
        return float(np.sqrt(np.mean(x * x)))

    def _compute(self, names: Sequence[str]) -> None:
        """Compute the signals ``names`` together (one matrix product for the outputs)."""
        self.signals.compute(names)  # type: ignore[attr-defined]

    def metrics(self, names: Iterable[str] | None = None) -> dict[str, dict[str, float]]:
        """``{"peak": {name: value}, "rms": {name: value}}`` for the given (default all);
        outputs not yet computed are streamed from the stored states, not stored.

        Parameters
        ----------
        names : iterable of str, optional
            the signals (all when None).
        """
        chosen = self._chosen(names)
        peak, rms = self.signals.statistics(chosen)  # type: ignore[attr-defined]
        return {"peak": peak, "rms": rms}

    def comfort(self) -> pd.DataFrame:
        """Each passenger's seat and head comfort, a `pandas.DataFrame` with columns
        ``passenger``, ``location`` (seat, head), ``signal``, ``weighting`` (Wk), ``a_w``
        (ISO 2631-1 weighted r.m.s. [m/s^2]), ``vdv`` [m/s^1.75] and ``comfort`` (the band of
        ISO 2631-1 Annex C); no rows for a vehicle without seats."""
        import pandas as pd

        from ..metrics.summary import passenger_comfort

        columns = ["passenger", "location", "signal", "weighting", "a_w", "vdv", "comfort"]
        return pd.DataFrame(passenger_comfort(self), columns=columns)

    def to_pandas(self, names: Sequence[str] | None = None) -> pd.DataFrame:
        """A `pandas.DataFrame` with a first column ``time`` [s], one column per signal.

        ``frame.attrs`` holds ``units`` (signal -> unit, ``time`` -> ``s``) and ``metadata``.

        Parameters
        ----------
        names : sequence of str, optional
            the signals (all when None).
        """
        import pandas as pd

        chosen = self._chosen(names)
        self._compute(chosen)
        data = {"time": self.time, **{n: self[n] for n in chosen}}
        frame = pd.DataFrame(data)
        frame.attrs = {"units": {"time": "s", **{n: self.units.get(n, "") for n in chosen}},
                       "metadata": _jsonable(self.metadata)}
        return frame

    def sampled(self, names: Sequence[str] | None = None, *, every: int | None = None,
                rate: float | None = None) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Time [s] and the named signals, decimated by `every` or to `rate` [Hz] through a
        zero-phase anti-alias filter (`ridelab.results_io.decimate`).

        Parameters
        ----------
        names : sequence of str, optional
            the signals (all when None).
        every : int, optional
            keep every N-th sample, after a zero-phase anti-alias filter.
        rate : float, optional
            or decimate to this rate [Hz] (it must divide the sampling rate).
        """
        from ..results_io import decimate, decimation_factor

        chosen = self._chosen(names)
        fs = 1.0 / float(self.time[1] - self.time[0]) if self.time.size > 1 else 1.0
        factor = decimation_factor(fs, every=every, rate=rate)
        self._compute(chosen)
        return decimate(self.time, {n: self[n] for n in chosen}, factor)

    def to_csv(self, path: str | os.PathLike[str], names: Sequence[str] | None = None, *,
               every: int | None = None, rate: float | None = None,
               units: str = "none") -> Path:
        """Write the time series to CSV (first column ``time``), atomically; `units`
        ``"names"`` writes ``name [unit]`` headers, ``"row"`` a second header line.

        Parameters
        ----------
        path : str or path-like
            the CSV file.
        names : sequence of str, optional
            the signals (all when None).
        every : int, optional
            keep every N-th sample, after a zero-phase anti-alias filter.
        rate : float, optional
            or decimate to this rate [Hz] (it must divide the sampling rate).
        units : {"none", "names", "row"}
            no units, ``name [unit]`` headers, or a second header line of units.
        """
        from ..results_io import write_csv

        time, columns = self.sampled(names, every=every, rate=rate)
        return write_csv(path, time, columns, self.units, csv_units=units)  # type: ignore[arg-type]

    def to_parquet(self, path: str | os.PathLike[str],
                   names: Sequence[str] | None = None, *, every: int | None = None,
                   rate: float | None = None) -> Path:
        """Write the time series to Parquet (needs the ``parquet`` extra: pyarrow), the units
        in each field's metadata and the file's ``ridelab`` metadata.

        Parameters
        ----------
        path : str or path-like
            the Parquet file.
        names : sequence of str, optional
            the signals (all when None).
        every : int, optional
            keep every N-th sample, after a zero-phase anti-alias filter.
        rate : float, optional
            or decimate to this rate [Hz] (it must divide the sampling rate).
        """
        from ..results_io import write_parquet

        time, columns = self.sampled(names, every=every, rate=rate)
        return write_parquet(path, time, columns, self.units, self.metadata)

    def to_mat(self, path: str | os.PathLike[str], names: Sequence[str] | None = None, *,
               every: int | None = None, rate: float | None = None) -> Path:
        """Write the time series to a MATLAB ``.mat`` file: MATLAB names (``seat_fl_a``),
        structs ``units``, ``names`` and ``metadata`` (`ridelab.results_io.write_mat`).

        Parameters
        ----------
        path : str or path-like
            the ``.mat`` file.
        names : sequence of str, optional
            the signals (all when None).
        every : int, optional
            keep every N-th sample, after a zero-phase anti-alias filter.
        rate : float, optional
            or decimate to this rate [Hz] (it must divide the sampling rate).
        """
        from ..results_io import write_mat

        time, columns = self.sampled(names, every=every, rate=rate)
        return write_mat(path, time, columns, self.units, self.metadata)

    def write(self, folder: str | os.PathLike[str], *, stem: str = "simulation",
              format: str = "csv", every: int | None = None, rate: float | None = None,
              csv_units: str = "none") -> list[Path]:
        """Write ``<stem>.csv`` (or ``.parquet``, ``.mat``: the time series, decimated on
        request) and ``<stem>.json`` (metrics of the full-rate run, units, metadata).

        Parameters
        ----------
        folder : str or path-like
            an existing folder.
        stem : str
            the files' name before their suffix.
        format : str
            ``csv``, ``parquet`` or ``mat`` (`ridelab.results_io.FORMATS`).
        every : int, optional
            keep every N-th sample, after a zero-phase anti-alias filter.
        rate : float, optional
            or decimate to this rate [Hz] (it must divide the sampling rate).
        csv_units : {"none", "names", "row"}
            units in the CSV headers (see `to_csv`).
        """
        from ..results_io import FORMATS

        if format not in FORMATS:
            raise InputError(f"{format!r} is not one of {', '.join(FORMATS)}", where="--format")
        out = as_path(folder, what="folder")
        if not (isinstance(stem, str) and stem and os.sep not in stem and stem not in (".", "..")
                and (os.altsep is None or os.altsep not in stem)):
            raise InputError(f"stem={stem!r} must be a file name without a folder (e.g. "
                             "'simulation')", where="stem")
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"cannot create the folder ({exc.strerror})", where=str(out)) \
                from None
        target, js = out / f"{stem}.{format}", out / f"{stem}.json"
        # one result: the old JSON goes first, the data file next, the new JSON last, so a
        # kill part-way never leaves a new data file beside the JSON of another run
        from ..metrics.summary import passenger_comfort

        payload = {**self.metrics(), "comfort": passenger_comfort(self),
                   "units": dict(self.units), "metadata": _jsonable(self.metadata)}
        check_replaceable(target, js)
        with contextlib.suppress(FileNotFoundError):
            js.unlink()
        if format == "csv":
            data = self.to_csv(target, every=every, rate=rate, units=csv_units)
        elif format == "parquet":
            data = self.to_parquet(target, every=every, rate=rate)
        else:
            data = self.to_mat(target, every=every, rate=rate)
        payload["files"] = {data.name: {"bytes": data.stat().st_size}}
        with atomic_path(js) as tmp:
            tmp.write_text(json.dumps(_finite(payload), indent=1, allow_nan=False),
                           encoding="utf-8")
        return [data, js]

    def report(self, path: str | os.PathLike[str]) -> Path:
        """Write a self-contained HTML report of this run (`ridelab.reports`).

        Parameters
        ----------
        path : str or path-like
            the HTML file.
        """
        from ..reports.simulation import simulation_report

        return simulation_report(self, path)

    def plot(self, names: Sequence[str], path: str | os.PathLike[str] | None = None
             ) -> Figure | Path:
        """Time histories of some signals, one axis per unit; saved when ``path`` is given.

        Parameters
        ----------
        names : sequence of str
            the signals to plot.
        path : str or path-like, optional
            save the figure there (PNG, SVG or PDF by suffix) and return the path.
        """
        from ..reports.figures import plot_time_histories

        chosen = self._chosen(names)  # one name as a string would be read letter by letter
        if path is not None:
            as_path(path, what="path")
        return plot_time_histories(self, chosen, path)


def _finite(value: Any) -> Any:
    """JSON-ready: NaN and infinities become None (null), numpy scalars Python numbers."""
    if isinstance(value, dict):
        return {str(k): _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def _jsonable(meta: Mapping[str, Any]) -> dict[str, Any]:
    out = {}
    for k, v in meta.items():
        if isinstance(v, np.generic):
            v = v.item()
        out[k] = v if isinstance(v, str | int | float | bool | type(None) | list | dict) \
            else str(v)
    return out
