"""LQR and LQG designed at the controller's sample time: the sampled-data optimum.

A continuous design run at a sample time Ts is emulated (`ridelab.hook`: the
ramp-invariant equivalent), which is exact only as Ts -> 0: a Kalman filter whose poles are
fast against 1/Ts loses what the emulation cannot follow (the sedan's default LQG at 1 kHz:
seat a_w 3.4 % above the same design at 0.1 ms). Designed at Ts instead, on the plant the
kernel actually runs — the command held over the sample (zero-order hold), the measurement
taken at the sample — the regulator and the filter are optimal for that loop:

- **Regulator** (MATLAB ``lqrd``; Franklin, Powell & Workman, *Digital Control of Dynamic
  Systems*, 3rd ed., 1998, sec. 9.4.3): the zero-order-hold plant ``Phi = e^(A Ts)``,
  ``Gamma = ∫_0^Ts e^(A t) dt B`` and the continuous cost integrated over the sample,
  ``[Qd Nd; Nd' Rd] = ∫_0^Ts F(t)' [Q N; N' R] F(t) dt`` with ``F(t) = [e^(At), ∫_0^t e^(As)ds B;
  0, I]``, both from one matrix exponential each (Van Loan, IEEE TAC 23(3), 1978); K from the
  discrete Riccati equation. It minimises the same continuous cost J over piecewise-constant
  commands.
- **Estimator** (MATLAB ``kalmd``): process noise over the sample
  ``Qd = ∫_0^Ts e^(At) G W G' e^(A't) dt`` (Van Loan), measurement noise ``Rd = V / Ts`` (white
  noise of intensity V seen by an averaging sampler), their cross term left out as ``kalmd``
  does (a cross term ``∫_0^Ts e^(At) dt S / Ts``, the road velocity the accelerometers see
  driving the states over the same sample, was tried: on the sedan's LQG it raised the seat's
  a_w by 0.7 % at 1 ms and 4.5 % at 5 ms, as the road's velocity is not white over a sample);
  the current-estimator form (Franklin, Powell & Workman sec. 8.2.2)
  ``x̂[k] = x̄[k] + M (y[k] - C x̄[k] - D u[k])``, ``u[k] = -K x̂[k]``,
  ``x̄[k+1] = Phi x̂[k] + Gamma u[k]``, so a command answers the sample taken at its instant
  (the sensors' feedthrough D of the command is solved with it).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg

from ..errors import ComputationError
from .base import SampledController

__all__ = ["sampled_estimator", "sampled_lqg", "sampled_regulator", "zoh"]


def zoh(A: np.ndarray, B: np.ndarray, Ts: float) -> tuple[np.ndarray, np.ndarray]:
    """The zero-order-hold plant ``Phi = e^(A Ts)``, ``Gamma = ∫_0^Ts e^(A t) dt B``.

    Parameters
    ----------
    A, B : ndarray
        continuous state equation [1/s; state derivative per command unit].
    Ts : float
        sample time [s].
    """
    n, m = B.shape
    F = np.zeros((n + m, n + m))
    F[:n, :n], F[:n, n:] = A, B
    E = scipy.linalg.expm(F * Ts)
    return E[:n, :n], E[:n, n:]


def _van_loan(F: np.ndarray, Qc: np.ndarray, Ts: float) -> np.ndarray:
    """``∫_0^Ts e^(F' t) Qc e^(F t) dt``: Van Loan's matrix exponential (1978) over a short
    step ``h = Ts / 2^k`` with ``||F|| h <= 1/2``, then doubled k times,
    ``W(2h) = W(h) + e^(F'h) W(h) e^(Fh)``. (In one step over Ts, ``e^(-F' Ts)`` of a fast
    stable mode grows as ``e^(|λ| Ts)``: the sedan's wheel and passenger modes at 20 ms gave an
    integral with eigenvalues of -5e13 where it must be >= 0.)"""
    n = F.shape[0]
    norm = float(np.linalg.norm(F, 1)) * Ts
    k = max(0, int(np.ceil(np.log2(norm / 0.5)))) if norm > 0.5 else 0
    h = Ts / 2**k
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n], M[:n, n:], M[n:, n:] = -F.T, Qc, F
    E = scipy.linalg.expm(M * h)
    step = E[n:, n:]
    out = step.T @ E[:n, n:]
    for _ in range(k):
        out = out + step.T @ out @ step
        step = step @ step
    return 0.5 * (out + out.T)


#: the largest eigenvalue magnitude a designed sampled loop may have [-]: a stabilising Riccati
#: solution gives |z| < 1; one beyond it is the solver's round-off, not a design
_STABLE = 1.0 - 1e-9


def _check_stable(z: np.ndarray, what: str) -> None:
    """Refuse a Riccati solution that does not stabilise (an ill-conditioned solve)."""
    radius = float(np.max(np.abs(z), initial=0.0))
    if not radius < _STABLE:
        raise ComputationError(f"{what} failed: the discrete Riccati solution does not "
                               f"stabilise the sampled loop (|z| = {radius:.4g} >= 1: the "
                               "solve is ill-conditioned at this sample time); use a shorter "
                               "sample time or design=continuous")


def _dare(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray, s: np.ndarray | None,
          what: str) -> np.ndarray:
    """The discrete Riccati equation's stabilising solution, or a `ComputationError` naming
    the design (``scipy.linalg.solve_discrete_are``)."""
    try:
        return scipy.linalg.solve_discrete_are(a, b, q, r, s=s)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ComputationError(f"{what} failed: the discrete Riccati equation has no "
                               f"stabilising solution ({exc}; are the modes observable and "
                               "controllable?)") from exc


def sampled_regulator(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray,
                      N: np.ndarray, Ts: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The sampled-data LQR: gain K of ``u[k] = -K x[k]`` (held over the sample) minimising
    ``J = ∫ x'Q x + 2 x'N u + u'R u dt``, the discrete Riccati solution P and the discrete
    closed-loop eigenvalues ``eig(Phi - Gamma K)``.

    Parameters
    ----------
    A, B : ndarray
        continuous state equation.
    Q, R, N : ndarray
        the continuous cost (python-control's `lqr` convention).
    Ts : float
        sample time [s].

    Raises
    ------
    ComputationError
        the discrete Riccati equation has no stabilising solution.
    """
    n, m = B.shape
    F = np.zeros((n + m, n + m))
    F[:n, :n], F[:n, n:] = A, B
    Qc = np.block([[Q, N], [N.T, R]])
    W = _van_loan(F, Qc, Ts)
    Qd, Nd, Rd = W[:n, :n], W[:n, n:], W[n:, n:]
    Phi, Gamma = zoh(A, B, Ts)
    what = f"sampled LQR design at Ts = {Ts:g} s"
    P = _dare(Phi, Gamma, Qd, Rd, Nd, what)
    K = np.linalg.solve(Rd + Gamma.T @ P @ Gamma, Gamma.T @ P @ Phi + Nd.T)
    z = np.linalg.eigvals(Phi - Gamma @ K)
    _check_stable(z, what)
    return K, 0.5 * (P + P.T), z


def sampled_estimator(A: np.ndarray, C: np.ndarray, process: np.ndarray,
                      measurement: np.ndarray, Ts: float
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The sampled Kalman filter: current-estimator gain M, predictor gain ``L = Phi M`` and
    the a-priori covariance P (module docstring).

    Parameters
    ----------
    A, C : ndarray
        the filter model's dynamics and sensor rows.
    process : ndarray
        continuous process-noise intensity ``G W G'`` [state unit^2 / s].
    measurement : ndarray
        continuous measurement-noise intensity V [sensor unit^2 s].
    Ts : float
        sample time [s].

    Raises
    ------
    ComputationError
        the discrete Riccati equation has no stabilising solution.
    """
    Qd = _van_loan(A.T, process, Ts)  # ∫ e^(At) G W G' e^(A't) dt
    Rd = measurement / Ts
    Phi = scipy.linalg.expm(A * Ts)
    what = f"sampled Kalman filter design at Ts = {Ts:g} s"
    P = _dare(Phi.T, C.T, Qd, Rd, None, what)
    M = np.linalg.solve(C @ P @ C.T + Rd, C @ P).T
    _check_stable(np.linalg.eigvals(Phi - Phi @ M @ C), what)
    return M, Phi @ M, 0.5 * (P + P.T)


def sampled_lqg(name: str, K: np.ndarray, A: np.ndarray, B: np.ndarray, C: np.ndarray,
                D: np.ndarray, M: np.ndarray, L: np.ndarray, sensors: tuple[str, ...],
                commands: tuple[str, ...], Ts: float,
                info: dict[str, Any]) -> SampledController:
    """The current-estimator LQG as the kernel's discrete law (module docstring).

    With ``Ka = [K, 0]`` on the filter's states and the sensors' command feedthrough D,
    ``u = -Ka (x̄ + M (y - C x̄ - D u))`` is solved for u: ``u = Cd x̄ + Dd y`` with
    ``Z = (I - Ka M D)^-1``, ``Cd = -Z Ka (I - M C)``, ``Dd = -Z Ka M``; then
    ``x̄' = (Phi - L C) x̄ + L y + (Gamma - L D) u`` with the predictor gain L.

    Parameters
    ----------
    name : str
        controller name.
    K : ndarray
        the sampled regulator's gain on the model's states.
    A, B, C, D : ndarray
        the filter model (`ridelab.controllers.lqr.KalmanFilter`).
    M, L : ndarray
        the current-estimator and predictor gains (`sampled_estimator`).
    sensors, commands : tuple of str
        what it reads and drives.
    Ts : float
        sample time [s].
    info : dict
        design data.
    """
    nf = A.shape[0]
    Ka = np.hstack([K, np.zeros((K.shape[0], nf - K.shape[1]))])
    Phi, Gamma = zoh(A, B, Ts)
    Z = np.linalg.inv(np.eye(K.shape[0]) - Ka @ M @ D)
    Cd = -Z @ Ka @ (np.eye(nf) - M @ C)
    Dd = -Z @ Ka @ M
    Gu = Gamma - L @ D
    Ad = Phi - L @ C + Gu @ Cd
    Bd = L + Gu @ Dd
    return SampledController(name, Ad, Bd, Cd, Dd, sensors, commands, Ts, info)
