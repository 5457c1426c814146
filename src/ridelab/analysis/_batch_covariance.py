"""`covariance_rms` for many designs of one structure at once, in mixed coordinates.

A sweep asks the same question of hundreds of vehicles that differ only in their matrices:
same states, inputs, outputs, wheels, road and weightings. The road and the weighting blocks
of the covariance stack (`ridelab.analysis.covariance`) are then shared, and only the vehicle
block changes. The shared blocks are taken to their complex Schur forms once, A = U T Uᴴ (T
upper triangular, U unitary: backward stable however non-normal the Padé cascades are); the
vehicles to their eigenvectors, A = V Λ V⁻¹, by one batched `numpy.linalg.eig` of all designs.
In these coordinates, X_kj = Ũ_k⁻¹ P_kj Ũ_j⁻ᴴ (Ũ = U or V), each block of the steady covariance
solves

    T_k X_kj + X_kj T_jᴴ + F̃_kj = 0,

F̃_kj gathering the couplings K̃_kl = Ũ_k⁻¹ K_kl Ũ_l of the blocks before (the recursion of
`covariance._block_covariance`; the noise drives the road block only). Within the vehicle
block it is elementwise, X = −F̃ / (λ_i + conj λ_m); against a Schur block it is one
back-substitution along that block's triangle, each step vectorised over every design and
mode. The road enters the vehicle through its few input columns (two per wheel), so every
product with the road block goes through that rank. With the output rows c̃_k = C_k Ũ_k,
var(y) = Σ_kj c̃_k X_kj c̃_jᴴ (real to round-off). No Schur form or Sylvester solve per
design, no loop over designs in Python.

The eigenvectors of a defective or nearly defective vehicle matrix are ill-conditioned: a
design whose eigenvector matrix has κ_F(V) = ‖V‖_F ‖V⁻¹‖_F above `CONDITION_LIMIT`, or a matrix
entry that is not finite, is left to `covariance_rms` (the Schur method). A design with an
eigenvalue whose real part is not below −1e-9 1/s is left to it too: it refuses the design
(no stationary response) with its own message. Tests: the same variances as `covariance_rms`
design by design, and as scipy's Lyapunov solver on the stacked system.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import schur

from ._random_case import _STABILITY_MARGIN, _Case
from .covariance import _pade_order, _road_block, _road_key, _weighting_block

__all__: list[str] = []

_BATCH = 16  # designs per batched step: its arrays stay in the cache (16 x 46 x 58 complex)

#: largest κ_F(V) = ‖V‖_F ‖V⁻¹‖_F of a vehicle's eigenvectors for the mixed method; its
#: transformations then lose at most about κ · 1e-16 ≤ 1e-10 of the largest covariance term
#: (a defective matrix has κ = ∞ and goes to the Schur method)
CONDITION_LIMIT: float = 1e6


def _h(X: np.ndarray) -> np.ndarray:
    """Conjugate transpose of the last two axes."""
    return np.conj(np.swapaxes(X, -1, -2))


def _modal(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues, eigenvectors, their inverse and κ_F of a stack of square matrices (κ = ∞
    for a singular eigenvector matrix)."""
    lam, V = np.linalg.eig(A)
    try:
        W = np.linalg.inv(V)
    except np.linalg.LinAlgError:  # one singular V fails the stack: each on its own
        W = np.stack([_inverse(v) for v in V])
    with np.errstate(invalid="ignore", over="ignore"):
        kappa = np.linalg.norm(V, axis=(1, 2)) * np.linalg.norm(W, axis=(1, 2))
    return lam, V, W, np.where(np.isfinite(kappa), kappa, np.inf)


def _inverse(V: np.ndarray) -> np.ndarray:
    try:
        return np.linalg.inv(V)
    except np.linalg.LinAlgError:
        return np.full_like(V, np.inf)


@dataclass(frozen=True, eq=False)
class _Schur:
    """A shared block in complex Schur form A = U T Uᴴ."""

    T: np.ndarray
    U: np.ndarray

    @classmethod
    def of(cls, A: np.ndarray) -> _Schur:
        T, U = schur(A.astype(complex), output="complex")
        return cls(T, U)

    def shifted_inverses(self, shifts: np.ndarray) -> np.ndarray:
        """(T + s I)⁻¹ for each shift s, shape (shifts, n, n)."""
        eye = np.eye(self.T.shape[0])
        return np.stack([np.linalg.inv(self.T + s * eye) for s in shifts])


@dataclass(frozen=True, eq=False)
class _Weighting:
    """The weighting filters in their Schur coordinates, as the recursion needs them."""

    T: np.ndarray  # upper triangular (n_w, n_w)
    w_in: np.ndarray  # Uᴴ times the filters' input columns (n_w, weighted)
    c_w: np.ndarray  # output rows over the weighting coordinates (rows, n_w)
    after_road: np.ndarray  # (T + conj T_R[m, m] I)⁻¹ for each road coordinate m
    after_self: np.ndarray  # (T + conj T[m, m] I)⁻¹ for each weighting coordinate m


def _solve_dd(F: np.ndarray, lam_k: np.ndarray, lam_j: np.ndarray) -> np.ndarray:
    """X with Λ_k X + X Λ_jᴴ + F = 0: elementwise (batched over the first axis)."""
    return -F / (lam_k[:, :, None] + np.conj(lam_j)[:, None, :])


def _solve_dt(F: np.ndarray, lam_k: np.ndarray, T_j: np.ndarray) -> np.ndarray:
    """X with Λ_k X + X T_jᴴ + F = 0, T_j upper triangular: columns from the last one
    (column m: X_m (λ + conj T_mm) = −F_m − Σ_{l>m} conj(T_ml) X_l), each column of every
    design one row of a contiguous (columns, designs · rows) array."""
    N, r, n = F.shape
    Fc = np.moveaxis(F, 2, 0).reshape(n, N * r)
    X = np.empty((n, N * r), dtype=complex)
    lam = lam_k.reshape(-1)
    Tc = np.conj(T_j)
    for m in range(n - 1, -1, -1):
        X[m] = (-Fc[m] - Tc[m, m + 1:] @ X[m + 1:]) / (lam + Tc[m, m])
    return np.moveaxis(X.reshape(n, N, r), 0, 2)


def _solve_td(F: np.ndarray, T_k: np.ndarray, lam_j: np.ndarray) -> np.ndarray:
    """X with T_k X + X Λ_jᴴ + F = 0, T_k upper triangular: rows from the last one."""
    N, n, c = F.shape
    Fr = np.moveaxis(F, 1, 0).reshape(n, N * c)
    X = np.empty((n, N * c), dtype=complex)
    lam = np.conj(lam_j).reshape(-1)
    for r in range(n - 1, -1, -1):
        X[r] = (-Fr[r] - T_k[r, r + 1:] @ X[r + 1:]) / (T_k[r, r] + lam)
    return np.moveaxis(X.reshape(n, N, c), 0, 1)


def _solve_tt(F: np.ndarray, inverses: np.ndarray, T_j: np.ndarray) -> np.ndarray:
    """X with T_k X + X T_jᴴ + F = 0, both upper triangular: columns from the last one,
    ``inverses[m]`` = (T_k + conj(T_j[m, m]) I)⁻¹."""
    N, r, n = F.shape
    Fc = np.moveaxis(F, 2, 0)  # (n, N, r)
    X = np.empty((n, N, r), dtype=complex)
    Tc = np.conj(T_j)
    for m in range(n - 1, -1, -1):
        rhs = -Fc[m] - (Tc[m, m + 1:] @ X[m + 1:].reshape(n - m - 1, N * r)).reshape(N, r)
        X[m] = rhs @ inverses[m].T
    return np.moveaxis(X, 0, 2)


def _rowwise(left: np.ndarray, X: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Real part of diag(left X rightᴴ), batched: one value per row of `left`."""
    return np.einsum("...ri,...ri->...r", left @ X, np.conj(right)).real


@dataclass(frozen=True, eq=False)
class CovariancePlan:
    """The design-independent part of one sweep's covariance analysis.

    `of` builds it from one design's `_Case`; `variances` takes the matrices of many designs
    of the same structure (states, inputs, outputs, wheels) and returns their variances in
    the order of the case's rows, with the designs it leaves to `covariance_rms`.
    """

    case: _Case
    pade_order: int
    road: _Schur
    x_rr: np.ndarray  # road covariance in its Schur coordinates (n_r, n_r)
    road_rows: np.ndarray  # each wheel's road displacement, then velocity (zero without a
    # velocity input), over the road coordinates (inputs, n_r)
    road_rows_x: np.ndarray  # road_rows @ x_rr (inputs, n_r)
    weighting: _Weighting | None  # the weighting filters (None without weightings)
    gain: np.ndarray  # each row's weighting feedthrough (1 for an unweighted row)

    @classmethod
    def of(cls, case: _Case, pade_order: int | str = "auto") -> CovariancePlan:
        """The plan for designs like `case`'s model (its road, wheels, outputs, weightings).

        Parameters
        ----------
        case : _Case
            one design's validated problem (`ridelab.analysis._random_case._case`).
        pade_order : int or "auto"
            as `covariance_rms` takes it.
        """
        order = _pade_order(pade_order, case)
        block = _road_block(_road_key(case, order))
        road = _Schur.of(block.block.A)
        assert block.block.P is not None  # the road block carries its covariance
        x_rr = _h(road.U) @ block.block.P @ road.U
        has_v = np.array([w.v_input is not None for w in case.wheels])
        rows = len(case.rows)
        gain = np.ones(rows)
        weighting = None
        if case.weighted:
            filters_block, filters = _weighting_block(tuple(w for _, w in case.weighted))
            form = _Schur.of(filters_block.A)
            n_w = filters_block.A.shape[0]
            b_w = np.zeros((n_w, len(filters)))
            c_rows = np.zeros((rows, n_w))
            first, start = len(case.outputs), 0
            for i, f in enumerate(filters):
                size = f.A.shape[0]
                b_w[start:start + size, i] = f.B
                c_rows[first + i, start:start + size] = f.C[0]
                gain[first + i] = f.D[0]
                start += size
            weighting = _Weighting(form.T, _h(form.U) @ b_w, c_rows @ form.U,
                                   form.shifted_inverses(np.conj(np.diag(road.T))),
                                   form.shifted_inverses(np.conj(np.diag(form.T))))
        road_rows = np.concatenate([block.z @ road.U, (block.v @ road.U) * has_v[:, None]])
        return cls(case, order, road, x_rr, road_rows, road_rows @ x_rr, weighting, gain)

    @property
    def rows(self) -> list[int]:
        """The model's output rows the variances need (C and D)."""
        return list(self.case.rows)

    @property
    def inputs(self) -> list[int]:
        """The model's input columns the variances need (B and D): each wheel's road
        displacement, then its road velocity (its displacement again when it has none: the
        velocity rows are zero there)."""
        wheels = self.case.wheels
        return [w.z_input for w in wheels] + [
            w.v_input if w.v_input is not None else w.z_input for w in wheels]

    def variances(self, A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
        """Variances of the case's rows for a stack of designs.

        Parameters
        ----------
        A, B, C, D : ndarray, shapes (N, n, n), (N, n, i), (N, r, n), (N, r, i)
            the designs' state-space matrices, in the case's model's order of states, with
            only the output rows `rows` and the input columns `inputs`.

        Returns
        -------
        variances : ndarray, shape (N, rows)
            [output unit squared]; NaN where not computed.
        done : ndarray of bool, shape (N,)
            computed here; the others (not stable: an eigenvalue with real part ≥ −1e-9 1/s;
            ill-conditioned eigenvectors; an entry not finite) are for `covariance_rms`,
            which gives their result or their error.
        """
        N = A.shape[0]
        out = np.full((N, len(self.case.rows)), np.nan)
        done = np.zeros(N, dtype=bool)
        finite = np.isfinite(A).all(axis=(1, 2)) & np.isfinite(B).all(axis=(1, 2)) & \
            np.isfinite(C).all(axis=(1, 2)) & np.isfinite(D).all(axis=(1, 2))
        for start in range(0, N, _BATCH):
            pick = start + np.flatnonzero(finite[start:start + _BATCH])
            if pick.size == 0:
                continue
            lam, V, W, kappa = _modal(A[pick])
            good = (kappa <= CONDITION_LIMIT) & (np.max(lam.real, axis=1) < -_STABILITY_MARGIN)
            pick, lam, V, W = pick[good], lam[good], V[good], W[good]
            if pick.size:
                out[pick] = self._stack(lam, V, W, B[pick], C[pick], D[pick])
                done[pick] = True
        return out, done

    def _stack(self, lam: np.ndarray, V: np.ndarray, W: np.ndarray, B: np.ndarray,
               C: np.ndarray, D: np.ndarray) -> np.ndarray:
        """The recursion road → vehicle → weightings (module docstring)."""
        case = self.case
        rows_r, rows_rx = self.road_rows, self.road_rows_x
        T_r, x_rr = self.road.T, self.x_rr
        # road -> vehicle: K̃_AR = V⁻¹ B_road R (R: the inputs' rows over the road coordinates),
        # rank = the road inputs: every product goes through that rank
        k_in = W @ B
        x_ar = _solve_dt(k_in @ rows_rx, lam, T_r)
        f = k_in @ (rows_r @ _h(x_ar))
        x_aa = _solve_dd(f + _h(f), lam, lam)
        # output rows over the road and vehicle coordinates (before a weighting's gain)
        c_r = D @ rows_r
        c_a = C @ V
        w = self.weighting
        if w is None:
            return (_rowwise(c_r, x_rr, c_r) + _rowwise(c_a, x_aa, c_a)
                    + 2.0 * _rowwise(c_a, x_ar, c_r))
        first = len(case.outputs)
        k_wr, k_wa = w.w_in @ c_r[:, first:], w.w_in @ c_a[:, first:]
        x_wr = _solve_tt(w.w_in @ (D[:, first:] @ rows_rx) + k_wa @ x_ar, w.after_road, T_r)
        x_wa = _solve_td(k_wr @ _h(x_ar) + k_wa @ x_aa + (x_wr @ _h(rows_r)) @ _h(k_in),
                         w.T, lam)
        f = k_wr @ _h(x_wr) + k_wa @ _h(x_wa)
        x_ww = _solve_tt(f + _h(f), w.after_self, w.T)
        g = self.gain[None, :, None]
        c_r, c_a = g * c_r, g * c_a
        c_w = np.broadcast_to(w.c_w, (lam.shape[0], *w.c_w.shape))
        return (_rowwise(c_r, x_rr, c_r) + _rowwise(c_a, x_aa, c_a)
                + _rowwise(c_w, x_ww, c_w)
                + 2.0 * (_rowwise(c_a, x_ar, c_r) + _rowwise(c_w, x_wr, c_r)
                         + _rowwise(c_w, x_wa, c_a)))
