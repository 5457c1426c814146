"""`closed_loop`: the exact linear interconnection of a model and a controller; `hinf_norm`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ComputationError, InputError
from ..hook import measured_state
from ..linear import LinearModel, unknown_name
from .base import Controller, LinearController

__all__ = [
    "STABILITY_MARGIN",
    "MeasurementRows",
    "closed_loop",
    "hinf_norm",
    "measurement_rows",
]

#: a closed-loop eigenvalue with real part at or above ``-STABILITY_MARGIN`` is unstable [1/s]
STABILITY_MARGIN = 1e-9


@dataclass(frozen=True)
class MeasurementRows:
    """The measurements as linear rows of the model: ``y_m = x_rows x + input_rows u_model``."""

    x_rows: np.ndarray
    input_rows: np.ndarray


def measurement_rows(model: LinearModel, names: tuple[str, ...], *,
                     where: str) -> MeasurementRows:
    """Rows over the model's states and inputs for each measurement name.

    A name ``state:<state>`` reads that state; any other name is a model output.

    Raises
    ------
    InputError
        a name is neither a model output nor ``state:`` followed by a model state.
    """
    nx, nu = len(model.states), len(model.inputs)
    x_rows, input_rows = np.zeros((len(names), nx)), np.zeros((len(names), nu))
    for row, name in enumerate(names):
        state = measured_state(name)
        if state is not None:
            if state not in model.states:
                error = unknown_name("state", state, model.states)
                raise InputError(str(error), where=where)
            x_rows[row, model.states.index(state)] = 1.0
        elif name in model.outputs:
            index = model.outputs.index(name)
            x_rows[row], input_rows[row] = model.C[index], model.D[index]
        else:
            raise InputError(str(unknown_name("measurement", name, model.outputs)), where=where)
    return MeasurementRows(x_rows, input_rows)


def _command_indices(model: LinearModel, controller: LinearController) -> list[int]:
    where = f"controller {controller.name}"
    actuators = model.inputs_of_kind("actuator")
    if not actuators:
        raise InputError(f"an active controller on a vehicle without an actuator "
                         f"({model.name or 'model'} has inputs {', '.join(model.inputs)}); "
                         "set suspension.actuator = \"force\" or \"velocity\"", where=where)
    for command in controller.commands:
        if command not in actuators:
            raise InputError(str(unknown_name("actuator command", command, actuators)),
                             where=where)
    return [model.inputs.index(command) for command in controller.commands]


def _check_stable(A: np.ndarray, controller: LinearController, model: LinearModel) -> None:
    eigenvalues = np.linalg.eigvals(A)
    worst = eigenvalues[np.argmax(eigenvalues.real)]
    if worst.real >= -STABILITY_MARGIN:
        raise ComputationError(
            f"the closed loop of {model.name or 'the model'} with controller "
            f"{controller.name!r} is unstable: eigenvalue {worst:.6g} [1/s] has real part "
            f">= -{STABILITY_MARGIN:g}")


def closed_loop(model: LinearModel, controller: Controller) -> LinearModel:
    """The closed loop of a model and a linear controller, as a new `LinearModel`.

    The plant ``x' = A x + B u``, ``y = C x + D u`` has its inputs split into the commanded
    actuators ``u_c`` and the rest ``w`` (roads, loads, actuators the controller leaves idle).
    With the measurements ``y_m = M_x x + M_w w + M_c u_c`` and the controller
    ``xc' = A_k xc + B_k y_m``, ``u_c = C_k xc + D_k y_m``, the algebraic loop through a
    feedthrough measurement (an accelerometer sees the actuator force at once) is solved
    exactly: ``u_c = (I - D_k M_c)^-1 (D_k M_x x + C_k xc + D_k M_w w)``.

    Parameters
    ----------
    model : LinearModel
        the open-loop vehicle model.
    controller : Controller
        a `LinearController`; its measurements and commands are names of the model.

    Returns
    -------
    LinearModel
        states ``model.states + ctrl.<name>.x<i>``, inputs ``w`` (the plant's remaining
        inputs, in the plant's order), and every plant output under its own name (the
        actuator outputs ``act.*.force`` now carry the commands). A passive controller
        returns `model` itself.

    Raises
    ------
    InputError
        the controller is not linear (it has no state-space form: simulate it), a measurement
        or command is not a signal of the model, or the controller commands an actuator on a
        model without one.
    ComputationError
        a closed-loop eigenvalue has real part >= -1e-9 (the message names it and the
        controller), or the algebraic loop is singular.
    """
    if not isinstance(controller, LinearController):
        raise InputError(f"controller {controller.name!r} is not linear (a "
                         f"{type(controller).__name__}): it has no state-space closed loop; "
                         "simulate it instead", where=f"controller {controller.name}")
    if controller.is_passive:
        return model
    where = f"controller {controller.name}"
    commanded = _command_indices(model, controller)
    rows = measurement_rows(model, controller.measurements, where=where)
    kept = [i for i in range(len(model.inputs)) if i not in commanded]
    Bu, Bw = model.B[:, commanded], model.B[:, kept]
    Du, Dw = model.D[:, commanded], model.D[:, kept]
    Mx, Mu, Mw = rows.x_rows, rows.input_rows[:, commanded], rows.input_rows[:, kept]
    loop = np.eye(len(commanded)) - controller.D @ Mu
    if np.linalg.cond(loop) > 1e12:
        raise ComputationError(f"controller {controller.name!r}: the algebraic loop through "
                               "the measurements' feedthrough is singular")
    # u_c = Ux x + Uc xc + Uw w
    Ux, Uc, Uw = (np.linalg.solve(loop, m) for m in
                  (controller.D @ Mx, controller.C, controller.D @ Mw))
    Bk = controller.B
    A = np.block([[model.A + Bu @ Ux, Bu @ Uc],
                  [Bk @ (Mx + Mu @ Ux), controller.A + Bk @ Mu @ Uc]])
    B = np.vstack([Bw + Bu @ Uw, Bk @ (Mw + Mu @ Uw)])
    C = np.hstack([model.C + Du @ Ux, Du @ Uc])
    D = Dw + Du @ Uw
    _check_stable(A, controller, model)
    inputs = tuple(model.inputs[i] for i in kept)
    return LinearModel(A, B, C, D, model.states + controller.state_names(), inputs,
                       model.outputs, model.units,
                       f"{model.name} + {controller.name}".strip(" +"), model.assembly,
                       model.static, model.catalogue.restricted(inputs=inputs))


# -- H-infinity norm ---------------------------------------------------------------------------
def _sigma_max(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, w: float) -> float:
    G = C @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, B) + D
    return float(np.linalg.norm(G, 2))


#: largest eigenvector condition number for which `_Response` evaluates G(jw) in modal form
_MODAL_COND = 1e8


class _Response:
    """``σ_max(G(jw))`` at many frequencies: in modal coordinates when A is diagonalisable.

    With ``A = V Λ V^-1`` well conditioned, ``G(jw) = (C V) diag(1/(jw - λ)) (V^-1 B) + D`` costs
    a product per frequency instead of a complex solve of A's size (the H∞ verification of a
    full-car design evaluates some 250 frequencies of a 124-state loop). Otherwise (defective
    or ill-conditioned eigenvectors) each frequency is a solve.
    """

    def __init__(self, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray) -> None:
        self.A, self.B, self.C, self.D = A, B, C, D
        self.poles, V = np.linalg.eig(A)
        self.modal = bool(np.linalg.cond(V) < _MODAL_COND)
        if self.modal:
            self.CV, self.VB = C @ V, np.linalg.solve(V, B)

    def sigma_max(self, w: np.ndarray) -> np.ndarray:
        """Largest singular value of G(jw) at each frequency ``w`` [rad/s]."""
        w = np.asarray(w, dtype=float)
        if w.size == 0:
            return np.zeros(0)
        if not self.modal:
            return np.array([_sigma_max(self.A, self.B, self.C, self.D, x) for x in w])
        G = np.einsum("zi,fi,iw->fzw", self.CV, 1.0 / (1j * w[:, None] - self.poles),
                      self.VB, optimize=True) + self.D
        return np.linalg.svd(G, compute_uv=False)[:, 0]


def _norm_hamiltonian(A, B, C, D, gamma: float) -> np.ndarray:
    R = D.T @ D - gamma**2 * np.eye(D.shape[1])
    S = D @ D.T - gamma**2 * np.eye(D.shape[0])
    RiDt, RiBt = np.linalg.solve(R, D.T), np.linalg.solve(R, B.T)
    return np.block([[A - B @ RiDt @ C, -gamma * B @ RiBt],
                     [gamma * C.T @ np.linalg.solve(S, C), -A.T + C.T @ D @ RiBt]])


def hinf_norm(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, *,
              rtol: float = 1e-7) -> float:
    """H∞ norm of a continuous system, ``sup_w σ_max(C (jwI - A)^-1 B + D)``.

    The level-set iteration of Boyd-Balakrishnan and Bruinsma-Steinbuch: a level γ is below
    the norm exactly when the Hamiltonian H(γ) has imaginary eigenvalues; their midpoints give
    a better lower bound, so the iteration converges quadratically.

    Parameters
    ----------
    A, B, C, D : ndarray
        the system [SI: each entry in its row's unit per unit of its column].
    rtol : float
        relative accuracy of the result [-].

    Returns
    -------
    float
        the norm (``inf`` if A has an eigenvalue with real part >= 0).
    """
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (A, B, C, D))
    if A.shape[0] == 0:
        return float(np.linalg.norm(D, 2))
    response = _Response(A, B, C, D)
    poles = response.poles
    if np.max(poles.real) >= 0.0:
        return float("inf")
    trial = np.concatenate([[0.0], np.abs(poles.imag), np.abs(poles)])
    lower = max(float(np.linalg.norm(D, 2)), float(np.max(response.sigma_max(trial))))
    for _ in range(60):
        gamma = (1.0 + 2.0 * rtol) * lower
        eigenvalues = np.linalg.eigvals(_norm_hamiltonian(A, B, C, D, gamma))
        scale = 1.0 + np.abs(eigenvalues)
        crossings = np.sort(eigenvalues.imag[(np.abs(eigenvalues.real) < 1e-9 * scale)
                                             & (eigenvalues.imag >= 0.0)])
        if crossings.size == 0:
            return float(lower * (1.0 + rtol))
        midpoints = 0.5 * (crossings[:-1] + crossings[1:]) if crossings.size > 1 else crossings
        lower = max(lower, float(np.max(response.sigma_max(midpoints))))
    raise ComputationError("the H-infinity norm iteration did not converge")
