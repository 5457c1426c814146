"""Figures drawn from result objects (matplotlib, no display needed)."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Literal, overload

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from ..analysis.frequency import FrequencyResponse
from ..errors import InputError
from ..fileio import atomic_path

if TYPE_CHECKING:
    from ..simulation.result import SimResult
    from ..sweep.run import SweepResult

__all__ = ["FIGURE_FORMATS", "plot_frequency_responses", "plot_time_histories", "plot_trade_off",
           "save_figure"]

FIGURE_FORMATS = (".png", ".svg", ".pdf")


def save_figure(fig: plt.Figure, path: str | os.PathLike[str]) -> Path:
    """Save a figure atomically as PNG, SVG or PDF (by the file's suffix) and close it."""
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in FIGURE_FORMATS:
        plt.close(fig)
        raise InputError(f"figure format {suffix or '(none)'!r} is not one of "
                         f"{', '.join(FIGURE_FORMATS)}", where=str(target))
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(target) as tmp:
            fig.savefig(tmp, format=suffix[1:], dpi=150, bbox_inches="tight")
    finally:
        plt.close(fig)
    return target


@overload
def plot_frequency_responses(responses: Sequence[FrequencyResponse], path: None = None, *,
                             units: dict[str, str] | None = None,
                             xunit: Literal["hz", "rad/s"] = "hz",
                             db: bool = False, title: str = "") -> plt.Figure: ...
@overload
def plot_frequency_responses(responses: Sequence[FrequencyResponse],
                             path: str | os.PathLike[str], *,
                             units: dict[str, str] | None = None,
                             xunit: Literal["hz", "rad/s"] = "hz",
                             db: bool = False, title: str = "") -> Path: ...
def plot_frequency_responses(responses: Sequence[FrequencyResponse],
                             path: str | os.PathLike[str] | None = None, *,
                             units: dict[str, str] | None = None,
                             xunit: Literal["hz", "rad/s"] = "hz",
                             db: bool = False, title: str = "") -> plt.Figure | Path:
    """Bode magnitude (and phase) of several responses on one figure.

    Parameters
    ----------
    responses : sequence of FrequencyResponse
    path : path, optional
        where to save (PNG/SVG/PDF); without it the figure is returned.
    units : dict, optional
        signal units, for the axis label (e.g. ``{"body.a": "m/s^2", "act.force": "N"}``).
    xunit : {"hz", "rad/s"}
        frequency axis unit.
    db : bool
        magnitude in dB (20 log10) instead of a logarithmic axis.
    """
    units = units or {}
    fig, (ax_m, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(7.5, 6.0),
                                     gridspec_kw={"height_ratios": [2, 1]})
    scale = 2 * np.pi if xunit == "rad/s" else 1.0
    for r in responses:
        label = r.label or f"{r.output} / {r.input}"
        x = r.frequency_hz * scale
        mag = 20 * np.log10(np.maximum(r.magnitude, 1e-300)) if db else r.magnitude
        ax_m.plot(x, mag, label=label)
        ax_p.plot(x, r.phase_deg, label=label)
    ax_m.set_xscale("log")
    if not db:
        ax_m.set_yscale("log")
    pairs = sorted({(r.output, r.input) for r in responses})
    ratio = sorted({f"{units.get(o, '?')}/{units.get(i, '?')}" for o, i in pairs})
    what = f"{pairs[0][0]} / {pairs[0][1]}" if len(pairs) == 1 else "magnitude"
    unit = ratio[0] if len(ratio) == 1 else "output unit / input unit"
    ax_m.set_ylabel(f"{what} [dB re 1 {unit}]" if db else f"{what} [{unit}]")
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_xlabel("frequency [rad/s]" if xunit == "rad/s" else "frequency [Hz]")
    for ax in (ax_m, ax_p):
        ax.grid(True, which="both", alpha=0.3)
    ax_m.legend(fontsize=8)
    if title:
        ax_m.set_title(title)
    fig.tight_layout()
    return save_figure(fig, path) if path is not None else fig


@overload
def plot_time_histories(result: SimResult, names: Sequence[str], path: None = None, *,
                        title: str = "") -> plt.Figure: ...
@overload
def plot_time_histories(result: SimResult, names: Sequence[str],
                        path: str | os.PathLike[str], *, title: str = "") -> Path: ...
def plot_time_histories(result: SimResult, names: Sequence[str],
                        path: str | os.PathLike[str] | None = None, *,
                        title: str = "") -> plt.Figure | Path:
    """Time histories of signals of a `SimResult`, one axis per unit.

    Parameters
    ----------
    result : SimResult
    names : sequence of str
        signal names (unknown names raise `InputError` listing the known ones).
    path : path, optional
        where to save (PNG/SVG/PDF); without it the figure is returned.
    """
    if not names:
        raise InputError("name at least one signal to plot", where="plot")
    series = {n: result[n] for n in names}
    by_unit: dict[str, list[str]] = {}
    for n in names:
        by_unit.setdefault(result.units.get(n, ""), []).append(n)
    fig, axes = plt.subplots(len(by_unit), 1, sharex=True, squeeze=False,
                             figsize=(7.5, 2.2 + 1.8 * len(by_unit)))
    for ax, (unit, group) in zip(axes[:, 0], by_unit.items(), strict=True):
        for n in group:
            ax.plot(result.time, series[n], label=n, linewidth=1.0)
        ax.set_ylabel(f"[{unit}]" if unit else "[-]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    axes[0, 0].set_title(title or str(result.metadata.get("vehicle", "")))
    fig.tight_layout()
    return save_figure(fig, path) if path is not None else fig


@overload
def plot_trade_off(sweep: SweepResult, x: str, y: str, path: None = None) -> plt.Figure: ...
@overload
def plot_trade_off(sweep: SweepResult, x: str, y: str, path: str | os.PathLike[str]) -> Path: ...
def plot_trade_off(sweep: SweepResult, x: str, y: str, path: str | os.PathLike[str] | None = None
                   ) -> plt.Figure | Path:
    """Two objectives of a `SweepResult` against each other: every design, and the Pareto
    front of these two objectives as a line through its designs.

    Raises
    ------
    InputError
        ``x`` or ``y`` is not an objective of the sweep.
    """
    from ..linear import unknown_name
    from ..pareto import pareto_front

    for name in (x, y):
        if name not in sweep.objectives:
            raise unknown_name("objective", name, list(sweep.objectives))
    ok = [d for d in sweep.designs if np.isfinite(d[x]) and np.isfinite(d[y])]
    on = pareto_front([[d[x], d[y]] for d in ok]) if ok else np.zeros(0, bool)
    front = sorted((d for d, flag in zip(ok, on, strict=True) if flag), key=lambda d: d[x])
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    ax.scatter([d[x] for d in ok], [d[y] for d in ok], s=12, color="0.6", label="designs")
    ax.plot([d[x] for d in front], [d[y] for d in front], "o-", color="C3", markersize=4,
            linewidth=1.2, label="Pareto front of these two")
    units = sweep.metadata.get("units", {})
    ax.set_xlabel(f"{x} [{units.get(x, '-')}]")
    ax.set_ylabel(f"{y} [{units.get(y, '-')}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    meta = sweep.metadata
    ax.set_title(f"{meta.get('vehicle', '')}: {meta.get('road', '')} at "
                 f"{meta.get('speed', 0):g} m/s ({', '.join(sweep.parameters)})", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path) if path is not None else fig
