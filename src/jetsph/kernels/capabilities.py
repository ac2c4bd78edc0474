"""What a particle does, tested by the kernels on its capability bits (particles.py).

Kernels ask these questions rather than compare a particle's kind with a name, so that a
new kind of particle (an inflow buffer, a wall with sides) is a new set of bits, not an edit
of every kernel.
"""

from numba import njit

from ..particles import ACCELERATES, BUFFER, FLUID_STATE, MOVES, NO_SLIP, WALL


@njit(inline="always", cache=True)
def has_fluid_state(kind):
    """Density by summation (Eq. 6); seen by walls, interfaces, probes and gradients."""
    return (kind & FLUID_STATE) != 0


@njit(inline="always", cache=True)
def moves(kind):
    """Position advanced with its velocity."""
    return (kind & MOVES) != 0


@njit(inline="always", cache=True)
def accelerates(kind):
    """Velocity advanced with the force pass's acceleration (the force pass computes it)."""
    return (kind & ACCELERATES) != 0


@njit(inline="always", cache=True)
def is_wall(kind):
    """Pressure, density and velocity set by the wall pass (Adami, Hu & Adams 2012)."""
    return (kind & WALL) != 0


@njit(inline="always", cache=True)
def exerts_shear(kind):
    """Takes part in viscous terms: fluid, or a no-slip wall with its mirrored velocity."""
    return (kind & (FLUID_STATE | NO_SLIP)) != 0


@njit(inline="always", cache=True)
def is_no_slip(kind):
    """A no-slip wall: its viscous velocity mirrors the fluid's about the wall velocity."""
    return (kind & NO_SLIP) != 0


@njit(inline="always", cache=True)
def is_buffer(kind):
    """In an inflow or outflow buffer: its fields come from the buffer pass, its position is
    managed by the buffer (created upstream, removed past the end), not by the domain."""
    return (kind & BUFFER) != 0
