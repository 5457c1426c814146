"""The controller hook of the simulation kernel.

A controller runs inside the compiled kernel as a law of `ridelab.simulation.laws`
(``step(y, xc, params, u)``, chosen by an integer kind) called every ``sample_time`` on the
measurements it declares
(``y``: model outputs, or ``state:<name>`` for a state), updating its state ``xc`` in place and
writing its commands ``u`` (one per actuator input it drives: a force [N] for ``act.*.force``
on a force actuator, a velocity [m/s] for ``act.*.velocity``, a damping coefficient [N s/m] for
the ``act.*.force`` input of a semi-active damper). Linear controllers are discretised here at
their sample time by the ramp-invariant (first-order-hold, triangle-hold) equivalent: exact for
measurements that vary linearly between samples, the poles mapped by ``exp(s Ts)``, and a
feedthrough, so a command answers the measurement taken at the same sample. (The zero-order-
hold equivalent assumes the *measurement* is held: a strictly proper controller then answers a
sample only at the next one, a whole period late, on top of the command's own hold; an LQG at
``Ts = 0.2 s`` first acted after a bump's body peak.) The command is held over the sample
(the kernel's zero-order hold): its latency of ``Ts / 2`` is the sampled controller's own.
Nonlinear families bring their own step function. Every controller implements the `Controller`
protocol; `as_kernel_controller` asks it for its `KernelController`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from .errors import InputError
from .law_kinds import LAW_LINEAR, LAW_PASSIVE

if TYPE_CHECKING:
    from .linear import LinearModel

__all__ = ["STATE_PREFIX", "Controller", "KernelController", "as_kernel_controller",
           "discretise_linear", "linear_law", "measured_state", "pack_linear", "passive_kernel",
           "state_measurement"]

#: prefix of a measurement name that reads a model state itself: ``state:body.z``
STATE_PREFIX = "state:"


def state_measurement(state: str) -> str:
    """The measurement name that reads a model state directly: ``body.z`` -> ``state:body.z``.

    Parameters
    ----------
    state : str
        a state name of the model.
    """
    return f"{STATE_PREFIX}{state}"


def measured_state(measurement: str) -> str | None:
    """The state a measurement reads itself (``state:body.z`` -> ``body.z``), or None for a
    measurement of a model output (the inverse of `state_measurement`).

    Parameters
    ----------
    measurement : str
        a measurement a controller declares.
    """
    return measurement[len(STATE_PREFIX):] if measurement.startswith(STATE_PREFIX) else None


@runtime_checkable
class Controller(Protocol):
    """What every controller of every family is: the one interface the simulator, the spec
    parser, `compare` and the reports rely on.

    A controller reads model signals (`measurements`), drives actuator inputs (`commands`)
    every `sample_time`, and says how it runs inside the compiled kernel (`kernel_form`).
    `ridelab.controllers.LinearController` and `KernelController` (what the nonlinear
    families build) implement it; a new family's controller type implements these four
    members and nothing else is needed for ``simulate``.

    Attributes
    ----------
    name : str
        the controller's name (reports, error messages, ``ctrl.<name>.*`` states).
    measurements : tuple of str
        model outputs it reads, or ``state:<name>`` for a model state [the model's units].
    commands : tuple of str
        actuator inputs it drives: ``act.<corner>.force`` [N] (a damping coefficient
        [N s/m] for a semi-active damper) or ``act.<corner>.velocity`` [m/s].
    sample_time : float or None
        [s]; None runs it at the simulation step.
    """

    @property
    def name(self) -> str: ...

    @property
    def measurements(self) -> tuple[str, ...]: ...

    @property
    def commands(self) -> tuple[str, ...]: ...

    @property
    def sample_time(self) -> float | None: ...

    def kernel_form(self, model: LinearModel, dt: float) -> KernelController:
        """The controller as the kernel runs it.

        Parameters
        ----------
        model : LinearModel
            the simulated model (its signals are what the controller measures and commands).
        dt : float
            the simulation step [s]; the sample time must be a multiple of it.
        """
        ...


@dataclass(frozen=True)
class KernelController:
    """A controller in the form the kernel runs (a `Controller` itself: the nonlinear
    families build it directly).

    Attributes
    ----------
    name : str
    measurements : tuple of str
        model outputs (or ``state:<name>``) it reads.
    commands : tuple of str
        actuator inputs it drives.
    sample_time : float
        [s], a multiple of the simulation step.
    law : int
        the law's kind in `ridelab.law_kinds` (``LAW_PASSIVE``, ``LAW_LINEAR``, ...).
    params : ndarray
        the law's parameters, packed [SI, as the law's kind reads them].
    state0 : ndarray
        the law's initial internal state [SI].
    look_ahead : float
        where it reads ``road.<track>.ahead``: this distance ahead of the front axle [m]
        (`ridelab.simulation.sensors`).
    """

    name: str
    measurements: tuple[str, ...]
    commands: tuple[str, ...]
    sample_time: float
    law: int
    params: np.ndarray = field(default_factory=lambda: np.zeros(1))
    state0: np.ndarray = field(default_factory=lambda: np.zeros(0))
    look_ahead: float = 0.0

    def kernel_form(self, model: LinearModel, dt: float) -> KernelController:
        """Itself: it is already in the kernel's form (the engine checks that its sample time
        is a multiple of ``dt``).

        Parameters
        ----------
        model : LinearModel
            the simulated model (unused).
        dt : float
            the simulation step [s] (unused).
        """
        return self


def pack_linear(Ad: np.ndarray, Bd: np.ndarray, Cd: np.ndarray, Dd: np.ndarray) -> np.ndarray:
    """Pack discrete controller matrices for `ridelab.simulation.laws.linear_step`:
    ``xc[k+1] = Ad xc[k] + Bd y[k]``, ``u[k] = Cd xc[k] + Dd y[k]``.

    Parameters
    ----------
    Ad, Bd, Cd, Dd : ndarray
        the discrete controller's matrices [the units of its states, measurements and
        commands].
    """
    nc, ny, nu = Ad.shape[0], Bd.shape[1], Cd.shape[0]
    return np.concatenate([[nc, ny, nu], Ad.ravel(), Bd.ravel(), Cd.ravel(), Dd.ravel()])


def passive_kernel(dt: float) -> KernelController:
    """The passive car's controller: no measurements, no commands.

    Parameters
    ----------
    dt : float
        the simulation step [s].
    """
    return KernelController("passive", (), (), dt, LAW_PASSIVE)


def as_kernel_controller(controller: Controller | str | None, model: LinearModel,
                         dt: float) -> KernelController:
    """The kernel's form of ``None``/``"passive"`` or any `Controller`.

    Parameters
    ----------
    controller : Controller, str or None
        a controller, or ``None``/``"passive"`` for none.
    model : LinearModel
        the simulated model.
    dt : float
        the simulation step [s].

    Raises
    ------
    InputError
        a spec string other than ``passive`` (parse it first), or an object that is not a
        `Controller`.
    """
    if controller is None or (isinstance(controller, str) and controller == "passive"):
        return passive_kernel(dt)
    if isinstance(controller, str):
        raise InputError(f"controller spec {controller!r} must be parsed first "
                         "(ridelab.controllers.parse_controller)")
    if not isinstance(controller, Controller):
        raise InputError(f"cannot simulate a controller of type {type(controller).__name__} "
                         "(a controller has measurements, commands, sample_time and "
                         "kernel_form)")
    return controller.kernel_form(model, dt)


def discretise_linear(name: str, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray,
                      measurements: tuple[str, ...], commands: tuple[str, ...],
                      sample_time: float) -> KernelController:
    """A continuous linear controller ``xc' = A xc + B y``, ``u = C xc + D y`` as the kernel's
    discrete linear law at ``sample_time`` [s] (ramp-invariant equivalent, module docstring).

    Parameters
    ----------
    name : str
        the controller's name.
    A, B, C, D : ndarray
        the continuous controller's matrices [the units of its states, measurements and
        commands; per second for ``A`` and ``B``].
    measurements : tuple of str
        the model outputs it reads (``y``), in order.
    commands : tuple of str
        the actuator inputs it drives (``u``), in order.
    sample_time : float
        [s].
    """
    A, B, C, D = (np.atleast_2d(np.asarray(m, float)) for m in (A, B, C, D))
    nc = A.shape[0] if A.size else 0
    if nc == 0:
        Ad, Bd = np.zeros((0, 0)), np.zeros((0, len(measurements)))
        Cd = np.zeros((len(commands), 0))
        Dd = D.reshape(len(commands), len(measurements))
    else:
        import scipy.signal

        Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete((A, B, C, D), sample_time,
                                                       method="foh")
    return linear_law(name, Ad, Bd, Cd, Dd, measurements, commands, sample_time)


def linear_law(name: str, Ad: np.ndarray, Bd: np.ndarray, Cd: np.ndarray, Dd: np.ndarray,
               measurements: tuple[str, ...], commands: tuple[str, ...],
               sample_time: float) -> KernelController:
    """The kernel's discrete linear law ``u = Cd xc + Dd y``, ``xc <- Ad xc + Bd y`` run every
    ``sample_time`` [s], from rest.

    Parameters
    ----------
    name : str
        the controller's name.
    Ad, Bd, Cd, Dd : ndarray
        the discrete law [state per state, state per measurement unit, command unit per
        state, command unit per measurement unit].
    measurements : tuple of str
        the model outputs it reads (``y``), in order.
    commands : tuple of str
        the actuator inputs it drives (``u``), in order.
    sample_time : float
        [s].
    """
    return KernelController(name, tuple(measurements), tuple(commands), float(sample_time),
                            LAW_LINEAR, pack_linear(Ad, Bd, Cd, Dd), np.zeros(Ad.shape[0]))
