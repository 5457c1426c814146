"""`LinearController`: a continuous state-space controller from named measurements to commands.

Sign conventions (`conventions.md`): an actuator force ``act.<corner>.force`` [N] acts **upward
on the body and downward on the wheel** (a positive force extends the suspension); an actuator
velocity ``act.<corner>.velocity`` [m/s] is the extension rate of a low-bandwidth actuator in
series with the spring. A controller's commands are added to nothing: they *are* the actuator
inputs of the model.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from ..hook import (
    STATE_PREFIX,
    Controller,
    KernelController,
    discretise_linear,
    linear_law,
    state_measurement,
)

if TYPE_CHECKING:
    from ..linear import LinearModel

__all__ = [
    "DEFAULT_SAMPLE_TIME",
    "STATE_PREFIX",
    "Controller",
    "KernelController",
    "LinearController",
    "SampledController",
    "passive",
    "state_measurement",
    "static_controller",
]

#: the rate the simulator runs a controller at unless the controller says otherwise [s]
DEFAULT_SAMPLE_TIME = 1e-3


def _matrix(value: Any, shape: tuple[int, int], key: str, where: str) -> np.ndarray:
    array = np.array(value, dtype=float)
    if array.size == 0:
        array = array.reshape(shape)
    if array.shape != shape:
        raise InputError(f"{key} has shape {array.shape}, want {shape}", where=where)
    if not np.all(np.isfinite(array)):
        raise InputError(f"{key} has a NaN or infinite entry", where=where)
    array.setflags(write=False)
    return array


def _check_law(law: Any, keys: tuple[str, str, str, str]) -> str:
    """Validate a state-space law in place (`LinearController`, `SampledController`): its
    names as tuples, unique; its four matrices ``keys`` (dynamics, measurement input, command
    output, feedthrough) finite, read-only and shaped by its states, measurements and commands.
    Returns the ``where`` of its messages."""
    where = f"controller {law.name}"
    object.__setattr__(law, "measurements", tuple(law.measurements))
    object.__setattr__(law, "commands", tuple(law.commands))
    a = getattr(law, keys[0])
    nc = int(np.shape(a)[0]) if np.ndim(a) == 2 else 0
    ny, nu = len(law.measurements), len(law.commands)
    for key, shape in zip(keys, ((nc, nc), (nc, ny), (nu, nc), (nu, ny)), strict=True):
        object.__setattr__(law, key, _matrix(getattr(law, key), shape, key, where))
    for kind, names in (("measurement", law.measurements), ("command", law.commands)):
        if len(set(names)) != len(names):
            raise InputError(f"{kind} names must be unique: {names}", where=where)
    return where


@dataclass(frozen=True, eq=False)
class LinearController:
    """Continuous linear controller ``xc' = A xc + B y_m``, ``u = C xc + D y_m``.

    ``y_m`` are the model signals named in `measurements` (in that order, in the model's units)
    and ``u`` the model inputs named in `commands`. A purely static controller (full-state LQR)
    has no states: ``A`` is 0×0 and ``u = D y_m``.

    Attributes
    ----------
    name : str
        the controller's name (its states are called ``ctrl.<name>.x<i>`` in a closed loop).
    A : ndarray, shape (nc, nc)
        controller dynamics [1/s].
    B : ndarray, shape (nc, len(measurements))
        measurement input matrix [1/s per measurement unit, in the controller's states].
    C : ndarray, shape (len(commands), nc)
        command output matrix [command unit per controller state].
    D : ndarray, shape (len(commands), len(measurements))
        direct feedthrough from measurements to commands, e.g. [N/m] for a travel-to-force gain.
    measurements : tuple of str
        model output names the controller reads (``body.a``, ``susp.fl.travel``); a name
        ``state:<state>`` reads a model state itself (full-state feedback).
    commands : tuple of str
        model input names the controller drives: ``act.<corner>.force`` [N] or
        ``act.<corner>.velocity`` [m/s]; the force acts upward on the body, downward on the wheel.
    sample_time : float or None
        the rate the simulator will run the controller at [s]; None runs it in continuous time.
    info : mapping
        design data (weights, ``gamma``, ``achieved_norm``, method, ...), for reports.
    """

    name: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    measurements: tuple[str, ...]
    commands: tuple[str, ...]
    sample_time: float | None = DEFAULT_SAMPLE_TIME
    info: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        where = _check_law(self, ("A", "B", "C", "D"))
        if self.sample_time is not None and not self.sample_time > 0.0:
            raise InputError(f"sample_time must be positive or None, got {self.sample_time}",
                             where=where)

    @property
    def n_states(self) -> int:
        """Number of controller states."""
        return int(self.A.shape[0])

    @property
    def is_passive(self) -> bool:
        """True when the controller drives no actuator."""
        return not self.commands

    def state_names(self) -> tuple[str, ...]:
        """Names of the controller states in a closed loop: ``ctrl.<name>.x0`` ..."""
        return tuple(f"ctrl.{self.name}.x{i}" for i in range(self.n_states))

    def poles(self) -> np.ndarray:
        """Eigenvalues of the controller's own dynamics [1/s] (empty for a static gain)."""
        return np.linalg.eigvals(self.A) if self.n_states else np.zeros(0, dtype=complex)

    def frequency_response(self, s: complex) -> np.ndarray:
        """Controller transfer matrix ``C (sI - A)^-1 B + D`` at one complex frequency [rad/s].

        Parameters
        ----------
        s : array_like
            complex frequencies [rad/s].
        """
        if not self.n_states:
            return self.D.astype(complex)
        resolvent = np.linalg.solve(s * np.eye(self.n_states) - self.A, self.B)
        return self.C @ resolvent + self.D

    def kernel_form(self, model: LinearModel, dt: float) -> KernelController:
        """The discrete linear law the kernel runs: the ramp-invariant equivalent at the
        sample time (`ridelab.hook`), or at ``dt`` when `sample_time` is None.

        Parameters
        ----------
        model : LinearModel
            the simulated model (unused: the measurements are resolved by the engine).
        dt : float
            the simulation step [s].
        """
        return discretise_linear(self.name, self.A, self.B, self.C, self.D, self.measurements,
                                 self.commands, self.sample_time or dt)

    def with_info(self, **entries: Any) -> LinearController:
        """A copy with more design data in `info`.

        Parameters
        ----------
        **entries
            added to (or replacing) `info`.
        """
        return LinearController(self.name, self.A, self.B, self.C, self.D, self.measurements,
                                self.commands, self.sample_time, {**self.info, **entries})


@dataclass(frozen=True, eq=False)
class SampledController:
    """Discrete linear controller designed at its sample time ``Ts``:
    ``u[k] = Cd xc[k] + Dd y[k]``, ``xc[k+1] = Ad xc[k] + Bd y[k]``, the command held over
    the sample (zero-order hold) — the form the kernel runs (`ridelab.simulation.laws`), so it
    runs as designed, with no discretisation of its own. It has no continuous closed loop:
    linear analyses (covariance RMS, modes, frequency responses) refuse it; simulate it.

    Attributes
    ----------
    name : str
        the controller's name.
    Ad, Bd, Cd, Dd : ndarray
        the discrete law [state per state, state per measurement unit, command unit per
        state, command unit per measurement unit].
    measurements, commands : tuple of str
        as `LinearController`'s.
    sample_time : float
        Ts [s], a multiple of the simulation step.
    info : mapping
        design data, for reports.
    """

    name: str
    Ad: np.ndarray
    Bd: np.ndarray
    Cd: np.ndarray
    Dd: np.ndarray
    measurements: tuple[str, ...]
    commands: tuple[str, ...]
    sample_time: float
    info: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        where = _check_law(self, ("Ad", "Bd", "Cd", "Dd"))
        if not (isinstance(self.sample_time, int | float) and self.sample_time > 0.0):
            raise InputError(f"sample_time must be positive [s], got {self.sample_time!r}",
                             where=where)

    @property
    def n_states(self) -> int:
        """Number of controller states."""
        return int(self.Ad.shape[0])

    @property
    def is_passive(self) -> bool:
        """True when the controller drives no actuator."""
        return not self.commands

    def poles(self) -> np.ndarray:
        """The law's own eigenvalues as continuous ones, ``ln(z) / Ts`` [1/s]."""
        if not self.n_states:
            return np.zeros(0, dtype=complex)
        return np.log(np.linalg.eigvals(self.Ad).astype(complex)) / self.sample_time

    def kernel_form(self, model: LinearModel, dt: float) -> KernelController:
        """Its own matrices as the kernel's linear law (the engine checks that the sample
        time is a multiple of ``dt``).

        Parameters
        ----------
        model : LinearModel
            the simulated model (unused).
        dt : float
            the simulation step [s] (unused).
        """
        return linear_law(self.name, self.Ad, self.Bd, self.Cd, self.Dd, self.measurements,
                          self.commands, self.sample_time)


def static_controller(name: str, gain: np.ndarray, measurements: Sequence[str],
                      commands: Sequence[str], *, info: Mapping[str, Any] | None = None,
                      sample_time: float | None = DEFAULT_SAMPLE_TIME) -> LinearController:
    """A controller without states: ``u = gain @ y_m``."""
    gain = np.atleast_2d(np.asarray(gain, dtype=float))
    return LinearController(name, np.zeros((0, 0)), np.zeros((0, len(measurements))),
                            np.zeros((len(commands), 0)), gain, tuple(measurements),
                            tuple(commands), sample_time, dict(info or {}))


def passive() -> LinearController:
    """The passive suspension: no measurements, no commands (the actuators, if any, stay idle)."""
    return static_controller("passive", np.zeros((0, 0)), (), (), info={"family": "passive"})
