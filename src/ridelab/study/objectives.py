"""Objectives of a study: ``[statistic:]output[@weighting]``, all minimised.

The statistic is ``rms`` (default), ``peak`` or ``vdv`` (vibration dose value, ISO 2631-1,
[m/s^1.75]; time simulation only), or the objective is ``lift_off`` (the largest fraction of
the run any one wheel spends off the ground, its tyre carrying at most 1e-9 of its static
load; time simulation only). The output may hold ``*``
for one dotted part: the objective is then the largest value over every output it matches in
the case (``seat.*.a@Wk``: the worst occupied seat; ``tire.*.load``: the worst wheel).
"""

from __future__ import annotations

import fnmatch
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..catalogue import describe
from ..errors import InputError

if TYPE_CHECKING:
    from ..catalogue import Catalogue

__all__ = ["Objective", "parse_objective"]

STATISTICS = ("rms", "peak", "vdv")
LIFT_OFF = "lift_off"


@dataclass(frozen=True)
class Objective:
    """One objective column.

    Attributes
    ----------
    key : str
        the column name, as written.
    statistic : str
        ``rms``, ``peak``, ``vdv`` or ``lift_off``.
    pattern : str
        an output name, ``*`` matching one dotted part ("" for ``lift_off``).
    weighting : str
        an ISO 2631-1 weighting (``Wk``) or "".
    """

    key: str
    statistic: str
    pattern: str
    weighting: str

    def outputs(self, names: Sequence[str], catalogue: Catalogue | None = None) -> list[str]:
        """The outputs of a model this objective reads (for ``lift_off``, every wheel's
        dynamic ``tire[.<c>].load``, of which a simulation gives the ``total_load``).

        Parameters
        ----------
        names : sequence of str
            the model's output names.
        catalogue : Catalogue, optional
            the model's catalogue (`LinearModel.catalogue`), which says which outputs are tyre
            loads; without it the names are read (`ridelab.catalogue.describe`).
        """
        if self.statistic == LIFT_OFF:
            if catalogue is not None:
                loads = set(catalogue.names("tire.load", kind="output"))
                return [n for n in names if n in loads]
            return [n for n in names if describe(n).quantity == "tire.load"]
        # the pattern is the user's (one dotted part a wildcard), matched against the names
        if "*" not in self.pattern:
            return [self.pattern] if self.pattern in names else []
        parts = self.pattern.count(".")
        return [n for n in names if n.count(".") == parts and fnmatch.fnmatchcase(n, self.pattern)]

    def unit(self, units: dict[str, str], names: Sequence[str]) -> str:
        """The objective's unit.

        Parameters
        ----------
        units : dict of str to str
            the model's output units.
        names : sequence of str
            the model's output names.
        """
        if self.statistic == LIFT_OFF:
            return "-"
        if self.statistic == "vdv":
            return "m/s^1.75"
        matched = self.outputs(names)
        return units.get(matched[0], "") if matched else ""


def parse_objective(text: str, method: str) -> Objective:
    """An objective from text, checked against the evaluation method.

    Parameters
    ----------
    text : str
        ``[statistic:]OUTPUT[@weighting]``, e.g. ``seat.*.a@Wk``, ``peak:susp.*.travel``,
        ``lift_off``.
    method : str
        the study's method: ``covariance``, ``spectral`` or ``simulate``.

    Raises
    ------
    InputError
        an unknown statistic or weighting, or a statistic the method cannot give (peaks, VDV
        and lift-off need ``simulate``).
    """
    from ..metrics.weighting import weighting_parameters

    key = text.strip()
    where = f"objective {key!r}"
    if key == LIFT_OFF:
        if method != "simulate":
            raise InputError("lift-off needs method simulate", where=where)
        return Objective(key, LIFT_OFF, "", "")
    statistic, sep, rest = key.partition(":")
    if not sep:
        statistic, rest = "rms", key
    if statistic not in STATISTICS:
        raise InputError(f"unknown statistic {statistic!r} (rms, peak, vdv, or lift_off)",
                         where=where)
    if statistic != "rms" and method != "simulate":
        raise InputError(f"{statistic} needs method simulate ({method} analysis gives RMS)",
                         where=where)
    output, _, weighting = rest.partition("@")
    if not output or any(p == "" for p in output.split(".")):
        raise InputError("an output name is needed (e.g. body.a, seat.*.a@Wk)", where=where)
    if weighting:
        weighting_parameters(weighting)  # an unknown weighting is refused here
    return Objective(key, statistic, output, weighting)
