"""Natural modes of a model or a vehicle (`ridelab.network.modes` computes them).

The undamped modes of the structure say which eigenvalues of the state matrix are its modes;
each column comes from one eigenvalue (the method, the overdamped modes and the labels are
described in `ridelab.network.modes`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..network.modes import Mode, ModeTable, network_modes
from ._model import as_linear_model

if TYPE_CHECKING:
    from ..linear import LinearModel
    from ..vehicle import Vehicle

__all__ = ["Mode", "ModeTable", "modes"]


def modes(model: LinearModel | Vehicle) -> ModeTable:
    """Natural modes of a model, sorted by natural frequency.

    Parameters
    ----------
    model : LinearModel or Vehicle
        a model built by the network assembler, or the vehicle whose linear model is meant.

    Returns
    -------
    ModeTable
        a list of `Mode` (``to_pandas()`` gives a DataFrame): ``undamped_hz`` = ``|λ|`` / 2π,
        ``damped_hz`` = Im λ / 2π and ``damping_ratio`` = −Re λ / ``|λ|``
        of one eigenvalue λ each (`ridelab.network.modes`).
    """
    return network_modes(as_linear_model(model))
