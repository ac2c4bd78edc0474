"""Numba kernels: plain @njit functions over arrays (no MPI, no I/O, no config objects)."""
