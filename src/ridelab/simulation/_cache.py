"""Keep numba's on-disk cache of the kernels honest.

numba invalidates a cached function when its own source file changes, not when a function it
calls in another module does (the kernel calls the control laws; the batch and linear kernels
call the kernel's functions, the batch the signals' statistics). A digest of the sources is
kept beside the cache; when it changes, the cached kernels are removed so that they compile
afresh.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

__all__ = ["refresh_kernel_cache"]

_SOURCES = ("kernel.py", "laws.py", "batch.py", "linear_kernel.py", "signals.py")


def refresh_kernel_cache() -> None:
    """Remove stale cached kernels (a no-op when the sources are unchanged)."""
    here = Path(__file__).parent
    digest = hashlib.sha256(b"".join((here / f).read_bytes() for f in _SOURCES)).hexdigest()
    cache = here / "__pycache__"
    stamp = cache / "ridelab-kernels.sha256"
    try:
        if stamp.read_text(encoding="ascii") == digest:
            return
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        for f in cache.iterdir():
            if f.suffix in (".nbi", ".nbc") and f.name.split(".")[0] in (
                    Path(n).stem for n in _SOURCES):
                f.unlink()
        stamp.write_text(digest, encoding="ascii")
    except OSError:  # a read-only install: numba then compiles in memory
        pass
