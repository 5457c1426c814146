"""`LinearModel`: a continuous state-space model with named states, inputs and outputs."""

from __future__ import annotations

import difflib
import functools
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .catalogue import Catalogue, Signal, SignalKind
from .errors import InputError
from .fileio import atomic_path

if TYPE_CHECKING:
    import control

    from .network import Assembly

__all__ = ["LinearModel", "control_name", "unknown_name"]


def control_name(name: str, separator: str = "_") -> str:
    """A ridelab signal name as python-control accepts it (no ``.``): ``body.a`` -> ``body_a``.

    Parameters
    ----------
    name : str
        a ridelab signal name.
    separator : str
        replaces ``.``.
    """
    return name.replace(".", separator)


def unknown_name(kind: str, name: str, known: Sequence[str]) -> InputError:
    """An `InputError` for an unknown signal name, suggesting the closest known names.

    Parameters
    ----------
    kind : str
        what was looked up (``input``, ``output``, ...).
    name : str
        the name not found.
    known : sequence of str
        the valid names (the closest are suggested).
    """
    if not isinstance(name, str):  # e.g. an index given for a name
        article = "an" if kind[:1] in "aeiou" else "a"
        return InputError(f"{kind} {name!r} is of type {type(name).__name__}: {article} {kind} "
                          f"is named by a string, e.g. {known[0]!r}" if known else
                          f"{kind} {name!r} is of type {type(name).__name__}, not a name")
    close = difflib.get_close_matches(name, known, n=3)
    hint = f" (did you mean {', '.join(close)}?)" if close else ""
    listing = ", ".join(known[:40]) + (" ..." if len(known) > 40 else "")
    return InputError(f"unknown {kind} {name!r}{hint}; known {kind}s: {listing}")


@dataclass(frozen=True)
class LinearModel:
    """Continuous linear model ``x' = A x + B u``, ``y = C x + D u`` with named signals.

    Attributes
    ----------
    A, B, C, D : ndarray
        state-space matrices [SI: each entry in the unit of its row's state derivative or
        output per unit of its column's state or input].
    states, inputs, outputs : tuple of str
        signal names (`conventions.md`): e.g. ``body.z``, ``road.fl.z``, ``susp.fl.travel``.
    units : dict
        unit of every input and output name, e.g. ``{"body.a": "m/s^2"}``.
    name : str
        the vehicle's name.
    assembly : Assembly or None
        the network assembly the model came from (element data for simulation).
    static : dict
        static quantities: ``tire.<corner>.static_load`` [N], ``susp.<corner>.static_force``.
    catalogue : Catalogue
        what every input and output is and where (`ridelab.catalogue`), and the model's
        elements; given by the model builder, else read from the names.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    units: Mapping[str, str] = field(default_factory=dict)
    name: str = ""
    assembly: Assembly | None = field(default=None, repr=False, compare=False)
    static: Mapping[str, float] = field(default_factory=dict)
    catalogue: Catalogue = field(default=None, repr=False, compare=False)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        nx, nu, ny = len(self.states), len(self.inputs), len(self.outputs)
        shapes = {"A": (nx, nx), "B": (nx, nu), "C": (ny, nx), "D": (ny, nu)}
        for key, shape in shapes.items():
            if getattr(self, key).shape != shape:
                raise ValueError(f"{key} has shape {getattr(self, key).shape}, want {shape}")
        for names in (self.inputs, self.outputs):
            if len(set(names)) != len(names):
                raise ValueError("signal names must be unique")
        if self.catalogue is None:
            object.__setattr__(self, "catalogue",
                               Catalogue.of_names(self.inputs, self.outputs, self.units))

    @functools.cached_property
    def derived_catalogue(self) -> Catalogue:
        """The catalogue with the signals a simulation derives from the outputs
        (`ridelab.catalogue.DERIVED`: actuator power and energy, total tyre loads)."""
        return self.catalogue.with_derived(self.static)

    # -- views in a console and a notebook ---------------------------------------------------
    def _mode_range(self) -> str:
        if self.assembly is None:
            return ""
        try:
            from .network.modes import network_modes

            found = network_modes(self)
        except Exception:  # a summary must never fail
            return ""
        if not found:
            return ""
        return f"; {len(found)} modes {found[0].undamped_hz:.3g}-{found[-1].undamped_hz:.3g} Hz"

    def __repr__(self) -> str:
        return (f"LinearModel({self.name!r}, {len(self.states)} states, {len(self.inputs)} "
                f"inputs, {len(self.outputs)} outputs{self._mode_range()})")

    def _repr_html_(self) -> str:
        from ._html import html_table, key_values

        def listing(names: Sequence[str], limit: int = 24) -> str:
            more = f" … ({len(names) - limit} more)" if len(names) > limit else ""
            return ", ".join(names[:limit]) + more

        items = {"states": len(self.states), "inputs": listing(self.inputs),
                 "outputs": listing(self.outputs)}
        out = key_values(f"LinearModel {self.name}", items)
        if self.assembly is not None:
            try:
                from .network.modes import network_modes

                out += html_table([m.to_dict() for m in network_modes(self)], caption="modes")
            except Exception:  # a summary must never fail
                pass
        return out

    # -- names -------------------------------------------------------------------------------
    def input_index(self, name: str) -> int:
        """Index of an input; `InputError` naming the known inputs if unknown.

        Parameters
        ----------
        name : str
            an input name (`inputs`).
        """
        try:
            return self.inputs.index(name)
        except ValueError:
            raise unknown_name("input", name, self.inputs) from None

    def output_index(self, name: str) -> int:
        """Index of an output; `InputError` naming the known outputs if unknown.

        Parameters
        ----------
        name : str
            an output name (`outputs`).
        """
        try:
            return self.outputs.index(name)
        except ValueError:
            raise unknown_name("output", name, self.outputs) from None

    def signals(self, quantity: str | Sequence[str] | None = None, *,
                kind: SignalKind | None = None, corner: str | None = None,
                seat: str | None = None, part: str | None = None) -> tuple[Signal, ...]:
        """The model's inputs and outputs matching every criterion given (`Catalogue.find`).

        Parameters
        ----------
        quantity : str or sequence of str, optional
            ``tire.load``, ``susp.travel``, ``body.a``, ``seat.a``, ``road.z`` ...
        kind : {"output", "input"}, optional
        corner, seat : str, optional
            the location (``""``: none, e.g. the body's CG).
        part : str, optional
            ``body``, ``tire``, ``act``, ``road``, ``load``, ``nl.tire`` ...

        Examples
        --------
        >>> import ridelab
        >>> [s.name for s in ridelab.preset("sedan").linear_model().signals("tire.load")]
        ['tire.fl.load', 'tire.fr.load', 'tire.rl.load', 'tire.rr.load']
        """
        return self.catalogue.find(quantity, kind=kind, corner=corner, seat=seat, part=part)

    def inputs_of_kind(self, kind: str) -> tuple[str, ...]:
        """Input names of a kind: ``road.z``, ``road.v``, ``actuator`` or ``load``.

        Parameters
        ----------
        kind : str
            ``road.z``, ``road.v``, ``actuator`` or ``load``.
        """
        query = {"road.z": {"quantity": "road.z"}, "road.v": {"quantity": "road.v"},
                 "actuator": {"part": "act"}, "load": {"part": "load"}}.get(kind)
        if query is None:
            raise InputError(f"unknown input kind {kind!r} (road.z, road.v, actuator, load)")
        return self.catalogue.names(kind="input", **query)

    # -- views -------------------------------------------------------------------------------
    def select(self, *, inputs: Sequence[str] | None = None,
               outputs: Sequence[str] | None = None) -> LinearModel:
        """The same model restricted to some inputs and/or outputs (names kept).

        Parameters
        ----------
        inputs : sequence of str, optional
            the inputs to keep (all when None).
        outputs : sequence of str, optional
            the outputs to keep (all when None).
        """
        iu = [self.input_index(u) for u in inputs] if inputs is not None else None
        iy = [self.output_index(y) for y in outputs] if outputs is not None else None
        B, D = (self.B, self.D) if iu is None else (self.B[:, iu], self.D[:, iu])
        C, D = (self.C, D) if iy is None else (self.C[iy], D[iy])
        return LinearModel(
            self.A, B, C, D, self.states,
            self.inputs if iu is None else tuple(self.inputs[i] for i in iu),
            self.outputs if iy is None else tuple(self.outputs[i] for i in iy),
            self.units, self.name, self.assembly, self.static,
            self.catalogue.restricted(inputs, outputs))

    def poles(self) -> np.ndarray:
        """Eigenvalues of A [1/s]."""
        return np.linalg.eigvals(self.A)

    def to_control(self, *, separator: str = "_") -> control.StateSpace:
        """A python-control `StateSpace` with the model's state, input and output names.

        python-control reserves ``.`` for ``system.signal`` in `control.interconnect`, so each
        ``.`` of a ridelab name becomes ``separator``: ``road.fl.z`` -> ``road_fl_z``
        (see `control_name`).

        Parameters
        ----------
        separator : str
            replaces ``.`` in the names (python-control reserves ``.``).
        """
        import control

        def names(items: Sequence[str]) -> list[str]:
            return [control_name(n, separator) for n in items]

        return control.ss(self.A, self.B, self.C, self.D, states=names(self.states),
                          inputs=names(self.inputs), outputs=names(self.outputs),
                          name=control_name(self.name.replace(" ", "_"), separator) or None)

    def to_mat(self, path: str | os.PathLike[str]) -> Path:
        """Write A, B, C, D and the names to a MATLAB ``.mat`` file (atomically).

        In MATLAB: ``s = load(path); sys = ss(s.A, s.B, s.C, s.D, 'StateName', cellstr(s.states),
        'InputName', cellstr(s.inputs), 'OutputName', cellstr(s.outputs))``.

        Parameters
        ----------
        path : str or path-like
            the ``.mat`` file to write.
        """
        from scipy.io import savemat

        data: dict[str, Any] = {
            "A": self.A, "B": self.B, "C": self.C, "D": self.D,
            "states": np.array(self.states, dtype=object).reshape(-1, 1),
            "inputs": np.array(self.inputs, dtype=object).reshape(-1, 1),
            "outputs": np.array(self.outputs, dtype=object).reshape(-1, 1),
            "name": self.name,
        }
        with atomic_path(path) as tmp:
            savemat(str(tmp), data, appendmat=False)  # tmp ends in .tmp, not .mat
        return Path(path)
