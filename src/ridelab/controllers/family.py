"""What a controller family is: its name, its ``key=value`` options and its builder.

Every family of the controller-spec grammar (`ridelab.controllers.spec`) is a `Family`, declared
in its own module as ``FAMILY = {name: Family(...)}`` (the linear ones in `spec`, the others in
``attitude``, ``preview``, ``semiactive``, ``pid``, ``sliding``, ``fuzzy``); the registry
`ridelab.controllers.spec.FAMILIES` collects them. What a family builds is a
`ridelab.hook.Controller`. `Option` declares one key with its parser; `typed_option`
derives the parser from the default's type. `Family.from_spec` builds a controller from text or
typed values, as the parser does.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..errors import InputError
from ..hook import Controller

if TYPE_CHECKING:
    from ..linear import LinearModel

__all__ = [
    "BOOLEANS",
    "Family",
    "Option",
    "fraction",
    "positive",
    "quarter_outputs",
    "typed_option",
    "weight",
]


@dataclass(frozen=True)
class Option:
    """One ``key=value`` option of a controller family.

    Attributes
    ----------
    default : object
        the value when the key is absent (already parsed).
    parse : callable
        text -> value; raises ValueError for a bad value.
    help : str
        what the option means, with its unit.
    choices : tuple of str, optional
        the accepted words, listed in error messages.
    """

    default: Any
    parse: Callable[[str], Any]
    help: str
    choices: tuple[str, ...] | None = None


@dataclass(frozen=True)
class Family:
    """A controller family of the spec grammar.

    Attributes
    ----------
    name : str
        the word before the colon: ``lqr``.
    build : callable
        ``build(model, options)`` -> `Controller`; options hold every declared key (parsed,
        with defaults filled in) and the accepted extra keys.
    options : mapping
        declared keys -> `Option`.
    summary : str
        one line for listings (``ridelab presets``).
    extra_keys : callable, optional
        ``extra_keys(model)`` -> further accepted keys (the lqr weights: model output names),
        parsed with `extra_parse`.
    extra_parse : callable, optional
        text -> value for the extra keys.
    wants_vehicle : bool
        ``build`` takes the `Vehicle` itself (its file values, e.g. damping bounds), not only
        its linear model.
    drives : tuple of str, optional
        the actuator kinds (``force``, ``velocity``, ``semi-active``) whose commands the
        family's controller is made for: a force [N], a velocity [m/s], a damping coefficient
        [N s/m]. Given a `Vehicle`, the parser refuses a vehicle without such an actuator
        before the design, and a controller that commands a corner of another kind after it.
        None: the family checks the kinds itself (the nonlinear families).
    """

    name: str
    build: Callable[[Any, Mapping[str, Any]], Controller]  # a LinearModel or a Vehicle
    options: Mapping[str, Option] = field(default_factory=dict)
    summary: str = ""
    extra_keys: Callable[[LinearModel], tuple[str, ...]] | None = None
    extra_parse: Callable[[str], Any] = float
    wants_vehicle: bool = False
    drives: tuple[str, ...] | None = None

    @property
    def defaults(self) -> dict[str, Any]:
        """Key -> default value of the declared options."""
        return {key: option.default for key, option in self.options.items()}

    def values(self, given: Mapping[str, Any], model: LinearModel, where: str
               ) -> dict[str, Any]:
        """Every option's value: the defaults, replaced by the given ones (text is parsed,
        typed values are checked against the choices only).

        Parameters
        ----------
        given : mapping
            key -> text or value.
        model : LinearModel
            the model the extra keys are drawn from.
        where : str
            for messages: ``controller 'lqr:force=1'``.

        Raises
        ------
        InputError
            an unknown key (listing the valid ones) or a bad value.
        """
        extra = self.extra_keys(model) if self.extra_keys else ()
        values = self.defaults
        for key, value in given.items():
            if key in self.options:
                option = self.options[key]
                values[key] = _parse_value(key, value, option.parse, option.choices, where)
            elif key in extra:
                values[key] = _parse_value(key, value, self.extra_parse, None, where)
            else:
                valid = ", ".join(self.options) or "none"
                more = " or a model output name" if extra else ""
                raise InputError(f"unknown key {key!r} for {self.name} (valid keys: "
                                 f"{valid}{more})", where=where)
        return values

    def from_spec(self, target: Any, **given: Any) -> Controller:
        """The family's controller for a vehicle or model, from text or typed option values
        (what ``parse_controller(f"{name}:key=value", target)`` builds, without the
        actuator-kind checks).

        Parameters
        ----------
        target : Vehicle or LinearModel
        **given
            option values (text is parsed as on the command line).
        """
        model = target.linear_model() if hasattr(target, "linear_model") else target
        return self.build(target, self.values(given, model, f"controller {self.name}"))


def _parse_value(key: str, value: Any, parse: Callable[[str], Any],
                 choices: tuple[str, ...] | None, where: str) -> Any:
    if choices is not None and value not in choices:
        raise InputError(f"{key}={value!r} is not one of {', '.join(choices)}", where=where)
    if not isinstance(value, str):
        return value
    try:
        return parse(value)
    except (ValueError, TypeError) as exc:
        raise InputError(f"bad value {key}={value!r}: {exc}", where=where) from None


# -- value parsers ---------------------------------------------------------------------------
def positive(text: str) -> float:
    """A number > 0 (ValueError otherwise)."""
    value = float(text)
    if not value > 0.0:
        raise ValueError("must be > 0")
    return value


def fraction(text: str) -> float:
    """A number in (0, 1) (ValueError otherwise)."""
    value = float(text)
    if not 0.0 < value < 1.0:
        raise ValueError("must lie in (0, 1)")
    return value


def weight(text: str) -> float:
    """A weight >= 0 (ValueError otherwise)."""
    value = float(text)
    if not value >= 0.0:
        raise ValueError("a weight must be >= 0")
    return value


#: the words of a boolean option
BOOLEANS = {"true": True, "yes": True, "1": True, "false": False, "no": False, "0": False}
_TRUE, _FALSE = ("true", "yes", "on", "1"), ("false", "no", "off", "0")


def _boolean(text: str) -> bool:
    if text.strip().lower() not in _TRUE + _FALSE:
        raise ValueError("not a boolean (true/false)")
    return text.strip().lower() in _TRUE


def _finite(text: str) -> float:
    number = float(text.strip())
    if not math.isfinite(number):
        raise ValueError("must be finite")
    return number


def _optional_finite(text: str) -> float | None:
    return None if text.strip().lower() == "none" else _finite(text)


def typed_option(default: Any, help: str, choices: tuple[str, ...] | None = None,
                 optional: bool = False) -> Option:
    """An `Option` whose text is parsed by the type of its default.

    Parameters
    ----------
    default : object
        bool (true/yes/on/1, false/no/off/0), int, float (finite), str (taken as is, checked
        against ``choices``), or None (an optional finite float).
    help : str
        what the key means, with its unit.
    choices : tuple of str, optional
        the accepted words of a text key.
    optional : bool
        the text ``none`` gives None (always so when the default is None).
    """
    parse: Callable[[str], Any]
    if isinstance(default, str):
        parse = str
    elif isinstance(default, bool):
        parse = _boolean
    elif isinstance(default, int):
        parse = int
    elif default is None or optional:
        parse = _optional_finite
    else:
        parse = _finite
    return Option(default, parse, help, choices)


@functools.lru_cache(maxsize=1)
def quarter_outputs() -> tuple[str, ...]:
    """The outputs of a quarter car: what the weights of ``layout=corners`` name."""
    from ..vehicle import preset

    return preset("mathworks-quarter").linear_model().outputs
