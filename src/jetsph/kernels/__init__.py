"""Numba kernels: plain @njit functions over arrays (no MPI, no I/O, no config objects).

The kernels are cached on disk (`cache=True`). Numba keys a cached kernel on its own source
file only, so a change to a function it inlines from another module (quintic, eos, cells),
to the particle kinds or to FASTMATH would leave it stale. The cache therefore lives in a
directory named after a digest of all the sources the kernels are built from (and the numba
version): any change to them starts a fresh cache.
"""

import hashlib
import os
from pathlib import Path

import numba

# LLVM fast-math flags for the neighbour passes: reassociation and contraction let the
# neighbour loops vectorise (2x on the force pass, measured). No-NaN and no-Inf are left
# out so that a NaN still propagates to the health check, which is compiled without them.
# The code is still deterministic: one binary, one summation order per particle.
FASTMATH = frozenset({"nsz", "arcp", "contract", "afn", "reassoc"})

KERNEL_DIR = Path(__file__).parent


def sources_digest(kernel_dir: Path = KERNEL_DIR) -> str:
    """Digest of the kernel sources, the particle kinds they test and the numba version."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in [*sorted(kernel_dir.glob("*.py")), kernel_dir.parent / "particles.py"]:
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


def _cache_base() -> Path:
    """NUMBA_CACHE_DIR if set, else the user cache ($XDG_CACHE_HOME or ~/.cache)/jetsph."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "jetsph" / "numba"


# Set before any kernel module is compiled (they all import this package first). Where the
# directory cannot be created, numba falls back to __pycache__ next to the sources.
numba.config.CACHE_DIR = str(_cache_base() / sources_digest())
