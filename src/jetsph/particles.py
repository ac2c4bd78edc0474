"""Particle storage as a struct of arrays, with capability and phase tags.

Only the fields that the scene's models ask for are allocated (PySDM's builder idea): the
store is built from a set of FieldSpec. Every field is a buffer of `capacity` entries of which
the first `n` are the particles; `store[name]` is that view. The count changes as particles
are inserted (an inflow, particles arriving on an MPI rank, halo copies) and removed (an
outflow, particles leaving a rank): `insert` and `remove` are the public life cycle.

Every particle has a global id (`gid`), unique over the run and never reused: a scene's
particles get 0..N-1 and `GlobalIds` hands out the next ones, in an order that does not
depend on the number of ranks (see open_boundaries.py), so that outputs sorted by id and the
(cell, id) sort of the neighbour search are the same on any number of ranks.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

# Particle capabilities: the `kind` field is a set of bits saying what a particle does, and
# kernels test those (kernels/capabilities.py), never a particle's name. Fluid particles
# carry fluid state (density by Eq. 6, seen by walls, interfaces and probes), move and are
# accelerated by the force pass; wall particles are fixed and get their fields from the wall
# pass (Adami, Hu & Adams 2012); no-slip walls also exert viscous shear.
FLUID_STATE = 1  # density by summation (Eq. 6); a neighbour that walls and interfaces see
MOVES = 2  # position advanced with its velocity (drift)
ACCELERATES = 4  # velocity advanced with the force pass's acceleration (kick)
WALL = 8  # pressure, density and velocity from the wall pass
NO_SLIP = 16  # exerts viscous shear (with the wall's mirrored velocity)
BUFFER = 32  # belongs to an inflow or outflow buffer, which creates or removes it
FLUID = FLUID_STATE | MOVES | ACCELERATES
WALL_NO_SLIP = WALL | NO_SLIP
WALL_FREE_SLIP = WALL
KIND_NAMES = {FLUID: "fluid", WALL_NO_SLIP: "no-slip wall", WALL_FREE_SLIP: "free-slip wall"}


def kind_name(kind: int) -> str:
    """A readable name of a capability set (for diagnoses)."""
    if kind in KIND_NAMES:
        return KIND_NAMES[kind]
    bits = ("fluid state", "moves", "accelerates", "wall", "no-slip", "buffer")
    return "+".join(b for i, b in enumerate(bits) if kind & (1 << i)) or "inert"


def fluid_mask(kind: np.ndarray) -> np.ndarray:
    """Particles that carry fluid state (numpy mask)."""
    return (kind & FLUID_STATE) != 0


def buffer_mask(kind: np.ndarray) -> np.ndarray:
    """Particles of an inflow or outflow buffer (numpy mask)."""
    return (kind & BUFFER) != 0


def free_fluid_mask(kind: np.ndarray) -> np.ndarray:
    """Fluid particles that the force pass moves: fluid state, accelerated, not in a buffer."""
    return ((kind & (FLUID_STATE | ACCELERATES)) == (FLUID_STATE | ACCELERATES)) & (
        (kind & BUFFER) == 0
    )


class GlobalIds:
    """Allocator of global ids: ids are handed out in blocks, next_id advancing by the
    global count created, identically on every rank; next_id is saved in checkpoints."""

    def __init__(self, next_id: int):
        self.next_id = int(next_id)

    def allocate(self, count: int) -> np.ndarray:
        """Ids next_id, ..., next_id + count - 1 for `count` particles created in a
        deterministic order (the same on every rank)."""
        ids = np.arange(self.next_id, self.next_id + count, dtype=np.int64)
        self.next_id += int(count)
        return ids


@dataclass(frozen=True)
class FieldSpec:
    """One per-particle field: its name, dtype and whether it is part of the restart state."""

    name: str
    dtype: str = "float64"
    state: bool = False  # saved in checkpoints (the rest is recomputed each step)
    doc: str = ""
    fill: float = 0  # value of a new slot


# Fields every scene has: state of the integrator plus what the first passes compute.
CORE_FIELDS = (
    FieldSpec("x", state=True, doc="position x [m]"),
    FieldSpec("y", state=True, doc="position y [m]"),
    FieldSpec("u", state=True, doc="velocity x [m/s] (walls: velocity seen by viscosity)"),
    FieldSpec("v", state=True, doc="velocity y [m/s]"),
    FieldSpec("ax", state=True, doc="acceleration x [m/s^2] of the last force pass"),
    FieldSpec("ay", state=True, doc="acceleration y [m/s^2]"),
    FieldSpec("m", state=True, doc="mass per unit depth [kg/m]"),
    FieldSpec(
        "kind", "int8", state=True, doc="capability bits (FLUID, WALL_NO_SLIP, ...)", fill=FLUID
    ),
    FieldSpec("phase", "int8", state=True, doc="index into the phase table"),
    FieldSpec("gid", "int64", state=True, doc="global id: unique and never reused (GlobalIds)"),
    FieldSpec("rho", doc="density [kg/m^3] (Eq. 6; walls: from the wall pressure)"),
    FieldSpec("p", doc="pressure [Pa] (Eq. 9)"),
    FieldSpec("vol", doc="volume per unit depth [m^2] (Eq. 6)"),
)


class ParticleStore:
    """Struct of arrays: one buffer per declared field; the first `n` entries are in use."""

    def __init__(self, n: int, specs: Iterable[FieldSpec]):
        self.specs: dict[str, FieldSpec] = {}
        for spec in specs:
            if spec.name in self.specs:
                raise ValueError(f"field {spec.name!r} declared twice")
            self.specs[spec.name] = spec
        self.n = int(n)
        self._buffers: dict[str, np.ndarray] = {
            name: np.full(self.n, spec.fill, dtype=spec.dtype) for name, spec in self.specs.items()
        }
        # One reorder buffer per dtype, reused by every field (no allocation per step).
        self._scratch = {
            dt: np.empty(self.n, dtype=dt) for dt in {s.dtype for s in self.specs.values()}
        }

    @property
    def capacity(self) -> int:
        return next(iter(self._buffers.values())).shape[0]

    def __getitem__(self, name: str) -> np.ndarray:
        return self._buffers[name][: self.n]

    def get(self, name: str, default: np.ndarray | None = None) -> np.ndarray | None:
        return self[name] if name in self._buffers else default

    def __contains__(self, name: str) -> bool:
        return name in self._buffers

    @property
    def state_fields(self) -> list[str]:
        return [name for name, spec in self.specs.items() if spec.state]

    def resize(self, n: int) -> None:
        """Set the particle count to n, keeping the first min(n, old n) particles.

        Buffers grow by a quarter beyond what is asked, so that a rank whose count drifts
        up by migration reallocates rarely; they never shrink.
        """
        if n > self.capacity:
            capacity = max(n, self.capacity + self.capacity // 4)
            for name, old in self._buffers.items():
                new = np.full(capacity, self.specs[name].fill, dtype=old.dtype)
                new[: self.n] = old[: self.n]
                self._buffers[name] = new
            self._scratch = {dt: np.empty(capacity, dtype=dt) for dt in self._scratch}
        self.n = int(n)

    def insert(self, arrays: Mapping[str, np.ndarray]) -> slice:
        """Append particles given as field -> values (equal lengths); fields not given take
        their fill value. Returns the slots of the new particles."""
        count = len(next(iter(arrays.values()))) if arrays else 0
        n = self.n
        self.resize(n + count)
        for name, spec in self.specs.items():
            if name in arrays:
                values = arrays[name]
                if len(values) != count:
                    raise ValueError(f"field {name!r}: {len(values)} values, expected {count}")
                self[name][n:] = values
            else:
                self[name][n:] = spec.fill
        unknown = set(arrays) - set(self.specs)
        if unknown:
            raise KeyError(f"unknown particle fields {sorted(unknown)}")
        return slice(n, n + count)

    def remove(self, drop: np.ndarray) -> int:
        """Remove the particles where `drop` is true, keeping the others in their order.

        Only the state fields are compacted: the others are recomputed by the next step's
        passes (the life cycle runs before the neighbour stage). Returns the count removed.
        """
        keep = np.flatnonzero(~np.asarray(drop, dtype=bool))
        removed = self.n - keep.size
        if removed:
            for name in self.state_fields:
                arr = self[name]
                arr[: keep.size] = arr[keep]
            self.resize(keep.size)
        return removed

    def permute(self, order: np.ndarray, names: Iterable[str] | None = None) -> None:
        """Reorder fields in place so that slot k holds what particle order[k] held."""
        for name in self.state_fields if names is None else names:
            arr = self[name]
            buf = self._scratch[self.specs[name].dtype][: self.n]
            np.take(arr, order, out=buf)
            arr[:] = buf

    def load(self, arrays: Mapping[str, np.ndarray]) -> None:
        """Copy arrays (e.g. from a checkpoint or a scene) into the store, checking shapes."""
        for name, values in arrays.items():
            if name not in self._buffers:
                raise KeyError(f"unknown particle field {name!r}")
            if values.shape != (self.n,):
                raise ValueError(f"field {name!r}: shape {values.shape}, expected ({self.n},)")
            self[name][:] = values

    def nbytes(self) -> int:
        return sum(a.nbytes for a in self._buffers.values()) + sum(
            b.nbytes for b in self._scratch.values()
        )
