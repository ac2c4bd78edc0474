"""Numba kernels: plain @njit functions over arrays (no MPI, no I/O, no config objects)."""

# LLVM fast-math flags for the neighbour passes: reassociation and contraction let the
# neighbour loops vectorise (2x on the force pass, measured). No-NaN and no-Inf are left
# out so that a NaN still propagates to the health check, which is compiled without them.
# The code is still deterministic: one binary, one summation order per particle.
FASTMATH = frozenset({"nsz", "arcp", "contract", "afn", "reassoc"})
