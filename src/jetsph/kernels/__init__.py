"""Numba kernels: plain @njit functions over arrays (no MPI, no I/O, no config objects).

The kernels are cached on disk (`cache=True`). Numba keys a cached kernel on its own source
file only, so a change to a function it inlines from another module (quintic, eos, cells),
to the particle kinds or to FASTMATH would leave it stale. The cache therefore lives in a
directory named after a digest of all the sources the kernels are built from (and the numba
version): any change to them starts a fresh cache. Where that directory cannot be written
(no or a read-only home), a directory under the system's temporary directory takes its
place, with one warning; numba would otherwise refuse every cached kernel ("cannot cache
function") and so every command, even `jetsph --help`.
"""

import getpass
import hashlib
import logging
import os
import tempfile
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


def _writable(directory: Path) -> bool:
    """Whether `directory` exists or can be made, and a file can be created in it (the
    test numba's own cache locator makes)."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=directory).close()
    except OSError:
        return False
    return True


def cache_dir(digest: str) -> Path:
    """The kernel cache: under _cache_base() if it can be written, else under the temporary
    directory (per user, so that users of one machine do not share it), with a warning."""
    try:
        preferred = _cache_base() / digest
    except (KeyError, RuntimeError):  # no HOME and no passwd entry: no home directory
        preferred = Path("~/.cache/jetsph/numba")
    if preferred.is_absolute() and _writable(preferred):
        return preferred
    fallback = Path(tempfile.gettempdir()) / f"jetsph-numba-{_user()}" / digest
    logging.getLogger(__name__).warning(
        "cannot write the numba cache %s (set NUMBA_CACHE_DIR or XDG_CACHE_HOME): using %s",
        preferred, fallback,
    )  # fmt: skip
    return fallback


def _user() -> str:
    try:
        return getpass.getuser()
    except (KeyError, OSError):  # a uid without a passwd entry (containers)
        return str(os.getuid())


# Set before any kernel module is compiled (they all import this package first).
numba.config.CACHE_DIR = str(cache_dir(sources_digest()))
