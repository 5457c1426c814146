"""Time simulation: exact discretisation, a compiled fixed-step kernel, `SimResult`.

The names load their modules on first use (`ridelab._lazy`), so that numba and the compiled
kernels load only when a simulation runs.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports
from ._cache import refresh_kernel_cache

refresh_kernel_cache()  # before the kernels load their cache

if TYPE_CHECKING:
    from ..hook import KernelController
    from .batch import BatchResult, Variant, simulate_batch
    from .discrete import StepSizeWarning, discretize
    from .engine import simulate_inputs, time_grid
    from .grip import GripLoss, grip_lost_to_roughness
    from .result import SimResult
    from .run import simulate, vehicle_wheels

__getattr__, __dir__ = lazy_exports(__name__, {
    ".batch": ("BatchResult", "Variant", "simulate_batch"),
    ".grip": ("GripLoss", "grip_lost_to_roughness"),
    ".discrete": ("StepSizeWarning", "discretize"),
    ".engine": ("simulate_inputs", "time_grid"),
    "ridelab.hook": ("KernelController",),
    ".result": ("SimResult",),
    ".run": ("simulate", "vehicle_wheels"),
})

__all__ = [
    "BatchResult",
    "GripLoss",
    "KernelController",
    "SimResult",
    "StepSizeWarning",
    "Variant",
    "discretize",
    "grip_lost_to_roughness",
    "simulate",
    "simulate_batch",
    "simulate_inputs",
    "time_grid",
    "vehicle_wheels",
]
