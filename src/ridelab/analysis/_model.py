"""The linear model an analysis works on: a `LinearModel` as given, a `Vehicle`'s own.

By its attributes, not its class: a model is anything with the matrices and names of a
`LinearModel`, a vehicle anything with a ``linear_model()``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, cast

from ..errors import InputError

if TYPE_CHECKING:
    from ..linear import LinearModel

_MODEL_FIELDS = ("A", "B", "C", "D", "states", "inputs", "outputs")


def as_linear_model(model: object, *, where: str = "model") -> LinearModel:
    """A `LinearModel` as it is, a `Vehicle`'s linear model; anything else refused.

    Parameters
    ----------
    model : LinearModel or Vehicle
        the model, or the vehicle whose model is analysed.
    where : str
        the argument's name, for the message.

    Raises
    ------
    InputError
        ``model`` is neither (a preset name, a file name, None).
    """
    if all(hasattr(model, name) for name in _MODEL_FIELDS):
        return cast("LinearModel", model)
    make = getattr(model, "linear_model", None)
    if callable(make) and not isinstance(model, type):
        return cast("LinearModel", make())
    raise InputError(f"{model!r} is of type {type(model).__name__}, not a Vehicle or a "
                     "LinearModel: give ridelab.preset(NAME) or ridelab.load_vehicle(FILE)",
                     where=where)
