"""Natural modes of an assembled network: frequencies and damping from the eigenvalues of the
state matrix.

They are the network's (its coordinates, mass and stiffness matrices) and sit here, below
`ridelab.linear`, so that a model's summary can show them; `ridelab.analysis.modes` is the
public entry (it takes a `Vehicle` too).

The undamped modes solve ``K phi = w^2 M phi`` (series actuators held rigid, as in the static
solution); they only say which eigenvalues of A are the structure's modes: each is paired with
the eigenvalue pair of A whose eigenvector has the same shape (largest modal assurance
criterion, one eigenvalue per mode). Every column then comes from that one eigenvalue
λ = −ζ ω_n ± j ω_d: the natural frequency ω_n = ``|λ|``, the damping ratio
ζ = −Re λ / ``|λ|`` and the damped frequency ω_d = Im λ = ω_n √(1 − ζ²). A mode damped
beyond critical pairs with two real
eigenvalues λ₁ λ₂: ω_n = √(λ₁ λ₂), ζ = −(λ₁ + λ₂) / (2 ω_n) > 1, ω_d = 0. (With non-
proportional damping ω_n differs from the M-K frequency; the M-K one is the undamped
structure's, not this mode's.)

The dominant coordinate holds the largest share of the damped mode shape's kinetic energy.
Near-degenerate modes (the four passengers' seats) mix their coordinates, so two of them can
have the same largest share: the modes whose largest share collides are labelled jointly, by
the assignment of distinct coordinates that maximises the sum of their shares (the coordinates
of the other modes' labels excluded), so every mode has its own label.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg

from ..errors import ComputationError

if TYPE_CHECKING:
    import pandas as pd

    from ..linear import LinearModel

__all__ = ["Mode", "ModeTable", "network_modes"]


@dataclass(frozen=True)
class Mode:
    """One natural mode.

    Attributes
    ----------
    undamped_hz : float
        natural frequency ω_n / 2π = ``|λ|`` / 2π of the mode's eigenvalue λ [Hz].
    damped_hz : float
        damped natural frequency Im λ / 2π = undamped_hz √(1 − ζ²) [Hz] (0 when overdamped).
    damping_ratio : float
        [-] (> 1 when overdamped).
    dominant : str
        the coordinate with the largest kinetic-energy share.
    energy_share : float
        that share [-].
    shape : str
        the coordinates holding at least half the dominant one's share, dominant first, each
        signed by its phase relative to the dominant one (``+`` within ±90°), e.g.
        ``+pass.fl.m3.z +pass.fr.m3.z -pass.rl.m3.z``: a mode of near-degenerate seats in words.
    """

    undamped_hz: float
    damped_hz: float
    damping_ratio: float
    dominant: str
    energy_share: float
    shape: str = ""

    def to_dict(self) -> dict[str, float | str]:
        """JSON-ready dict (`conventions.md` keys plus ``energy_share``)."""
        return asdict(self)


class ModeTable(list["Mode"]):
    """The modes of a model: a list of `Mode`, with a table view."""

    def to_pandas(self) -> pd.DataFrame:
        """One row per mode, one column per `Mode` field (``undamped_hz``, ``damped_hz``,
        ``damping_ratio``, ``dominant``, ...)."""
        from dataclasses import fields

        import pandas as pd

        return pd.DataFrame([m.to_dict() for m in self],
                            columns=[f.name for f in fields(Mode)])

    def _repr_html_(self) -> str:
        from .._html import html_table

        return html_table([m.to_dict() for m in self], caption=f"{len(self)} modes")


def _undamped(model: LinearModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    asm = model.assembly
    if asm is None:
        raise ComputationError("modes need a model built by the network assembler")
    rows = asm._builder
    S = rows.static_map()  # series points rigid
    n = len(asm.coordinates)
    K_eff = asm.K - rows._Qx[:, 2 * n:] @ S[2 * n:]
    K_eff = 0.5 * (K_eff + K_eff.T)
    w2, phi = scipy.linalg.eigh(K_eff, asm.M)
    if np.any(w2 <= 0.0):
        raise ComputationError("the structure has a rigid-body or unstable mode (K not "
                               "positive definite)")
    return np.sqrt(w2), phi, asm.M


def _candidates(model: LinearModel, n: int) -> tuple[np.ndarray, np.ndarray]:
    lam, vec = np.linalg.eig(model.A)
    keep = lam.imag >= -1e-12  # one of each conjugate pair, and the real ones
    return lam[keep], vec[:n, keep]


def _mac(a: np.ndarray, b: np.ndarray, M: np.ndarray) -> float:
    num = abs(np.vdot(a, M @ b)) ** 2
    return float(num / (abs(np.vdot(a, M @ a)) * abs(np.vdot(b, M @ b)) + 1e-300))


def _energy_shares(shape: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Share of each coordinate in a (complex) mode shape's kinetic energy [-], summing to 1."""
    energy = np.abs(np.real(np.conj(shape) * (M @ shape)))
    return np.asarray(energy / energy.sum(), dtype=float)


def _shape_text(shape: np.ndarray, share: np.ndarray, dominant: int,
                coords: tuple[str, ...] | list[str]) -> str:
    """The coordinates with at least half the dominant share, signed by relative phase."""
    ref = shape[dominant]
    strong = [k for k in np.argsort(-share, kind="stable") if share[k] >= 0.5 * share[dominant]]
    strong = [dominant] + [k for k in strong if k != dominant]
    return " ".join(("+" if np.real(shape[k] * np.conj(ref)) >= 0.0 else "-") + coords[k]
                    for k in strong)


def _labels(shares: np.ndarray) -> np.ndarray:
    """A distinct dominant coordinate per mode (rows of `shares`): the largest share, and for
    the modes whose largest shares collide the assignment maximising their sum."""
    best = np.argmax(shares, axis=1)
    counts = np.bincount(best, minlength=shares.shape[1])
    clash = np.flatnonzero(counts[best] > 1)
    if clash.size == 0:
        return np.asarray(best)
    from scipy.optimize import linear_sum_assignment

    free = np.setdiff1d(np.arange(shares.shape[1]), np.delete(best, clash))
    rows, cols = linear_sum_assignment(-shares[np.ix_(clash, free)])
    out = best.copy()
    out[clash[rows]] = free[cols]
    return np.asarray(out)


def network_modes(model: LinearModel) -> ModeTable:
    """Natural modes of a model built by the network assembler, sorted by natural frequency.

    Parameters
    ----------
    model : LinearModel
        a model built by the network assembler (with its ``assembly``).

    Returns
    -------
    ModeTable
        a list of `Mode` (``to_pandas()`` gives a DataFrame): ``undamped_hz`` = ``|λ|`` / 2π,
        ``damped_hz`` = Im λ / 2π and ``damping_ratio`` = −Re λ / ``|λ|``
        of one eigenvalue λ each (module docstring).
    """
    w, phi, M = _undamped(model)
    n = len(w)
    lam, vec = _candidates(model, n)
    cost = np.array([[1.0 - _mac(phi[:, i], vec[:, j], M) for j in range(lam.size)]
                     for i in range(n)])
    is_real = np.abs(lam.imag) <= 1e-9 * np.maximum(1.0, np.abs(lam))
    from scipy.optimize import linear_sum_assignment

    rows, cols = linear_sum_assignment(cost)
    used = set(cols.tolist())
    assert model.assembly is not None  # _undamped refused a model without one
    coords = model.assembly.coordinates
    values, shares, shapes = [], [], []
    for i, j in zip(rows, cols, strict=True):
        if is_real[j]:
            partner = _real_partner(int(j), lam, vec, phi[:, i], M, is_real, used)
            used.add(partner)
            l1, l2 = lam[j].real, lam[partner].real
            natural = float(np.sqrt(l1 * l2))
            zeta = float(-(l1 + l2) / (2.0 * natural))
            damped = 0.0
        else:
            natural = float(abs(lam[j]))
            zeta = float(-lam[j].real / natural)
            damped = float(lam[j].imag)
        values.append((natural, damped, zeta))
        shares.append(_energy_shares(vec[:, j], M))
        shapes.append(vec[:, j])
    share = np.array(shares)
    labels = _labels(share)
    out = [Mode(natural / (2 * np.pi), damped / (2 * np.pi), zeta, coords[k],
                float(share[m, k]), _shape_text(shapes[m], share[m], k, coords))
           for m, ((natural, damped, zeta), k) in enumerate(zip(values, labels, strict=True))]
    return ModeTable(sorted(out, key=lambda m: m.undamped_hz))


def _real_partner(j: int, lam: np.ndarray, vec: np.ndarray, shape: np.ndarray, M: np.ndarray,
                  is_real: np.ndarray, used: set[int]) -> int:
    """The other real eigenvalue of an overdamped mode: best shape match among unused ones."""
    best, best_mac = -1, -1.0
    for k in np.flatnonzero(is_real):
        if k == j or k in used or lam[k].real >= 0.0:
            continue
        mac = _mac(shape, vec[:, k], M)
        if mac > best_mac:
            best, best_mac = int(k), mac
    if best < 0:
        raise ComputationError("could not pair an overdamped mode with two real eigenvalues")
    return best
