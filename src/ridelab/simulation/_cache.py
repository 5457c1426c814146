"""Keep numba's on-disk cache of the kernels honest.

numba invalidates a cached function when its own source file changes, not when a function it
calls in another module does (the kernel calls the control laws; the batch and linear kernels
call the kernel's functions, the batch the signals' statistics). A digest of the sources is
kept beside the cache; when it changes, the cached kernels are removed so that they compile
afresh.
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path

__all__ = ["kernel_cache_folder", "kernel_digest", "refresh_kernel_cache"]

_SOURCES = ("kernel.py", "laws.py", "../law_kinds.py", "batch.py", "linear_kernel.py",
            "signals.py", "packing.py", "../roads/_sampling.py")


def kernel_cache_folder() -> Path:
    """The folder of numba's cache of the kernels: beside their sources, or the folder
    ``NUMBA_CACHE_DIR`` names."""
    where = os.environ.get("NUMBA_CACHE_DIR")
    return Path(where) if where else Path(__file__).parent / "__pycache__"


@functools.cache
def kernel_digest() -> str:
    """Digest of the kernels' sources."""
    here = Path(__file__).parent
    return hashlib.sha256(b"".join((here / f).read_bytes() for f in _SOURCES)).hexdigest()


def refresh_kernel_cache() -> None:
    """Remove stale cached kernels (a no-op when the sources are unchanged)."""
    digest = kernel_digest()
    cache = kernel_cache_folder()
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
