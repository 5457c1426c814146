"""Per design (a grid point with a controller): the worst case and percentiles of each
objective over its cases, and the robust Pareto front.

A design with a failed case has NaN statistics (a case that cannot be evaluated is worse than
any value), so it is never on the front; ``failed`` counts such cases. Percentiles are NumPy's
``linear`` method. The robust front is `ridelab.sweep.pareto_front` on one statistic of every
objective (``robust``: ``worst`` or ``p<q>``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..pareto import pareto_front
from .plan import StudyPlan

__all__ = ["robust_columns", "summarise"]


def _label(q: float) -> str:
    return f"p{q:g}"


def robust_columns(plan: StudyPlan) -> list[str]:
    """The summary columns the robust front is computed on, one per objective."""
    return [f"{o.key}.{plan.spec.robust}" for o in plan.objectives]


def summarise(plan: StudyPlan, table: Any):
    """One row per design and controller, in the order of the case table.

    Columns: ``design``, the parameters, ``controller``, ``cases``, ``failed``, then per
    objective ``<objective>.worst``, ``<objective>.worst_case`` (its case number, -1 when
    a case failed), ``<objective>.p<q>`` for each percentile; last ``pareto``.
    """
    import pandas as pd

    spec = plan.spec
    objectives = [o.key for o in plan.objectives]
    n_groups = len(plan.designs) * len(plan.controllers)
    values = {k: table[k].to_numpy(dtype=np.float64).reshape(n_groups, plan.per_design)
              for k in objectives}
    cases = table["case"].to_numpy().reshape(n_groups, plan.per_design)
    errors = (table["error"].to_numpy() != "").reshape(n_groups, plan.per_design)
    groups = np.arange(n_groups)
    design, controller = np.divmod(groups, len(plan.controllers))
    columns: dict[str, Any] = {"design": design}
    for key in spec.parameters:
        columns[key] = [plan.designs[d][key] for d in design]
    columns["controller"] = [plan.controllers[c].name for c in controller]
    columns["cases"] = np.full(n_groups, plan.per_design)
    columns["failed"] = errors.sum(axis=1)
    # every group at once (one row a design: 60,000 percentile calls took 6 s for 10,000
    # designs); NumPy reduces each row by the same arithmetic as one row alone
    for k in objectives:
        v = values[k]
        bad = np.isnan(v).any(axis=1)
        columns[f"{k}.worst"] = np.where(bad, np.nan, v.max(axis=1, initial=-np.inf))
        worst = cases[groups, np.argmax(np.where(np.isnan(v), -np.inf, v), axis=1)]
        columns[f"{k}.worst_case"] = np.where(bad, -1, worst)
        for q in spec.percentiles:
            p = np.percentile(v, q, axis=1, method="linear")
            columns[f"{k}.{_label(q)}"] = np.where(bad, np.nan, p)
    frame = pd.DataFrame(columns)
    front = pareto_front(frame[robust_columns(plan)].to_numpy(dtype=np.float64))
    frame["pareto"] = front
    return frame
