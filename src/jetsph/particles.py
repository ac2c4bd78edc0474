"""Particle storage as a struct of arrays, with kind and phase tags.

Only the fields that the scene's models ask for are allocated (PySDM's builder idea): the
store is built from a set of FieldSpec, and every array has one entry per particle.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

# Particle kinds: fluid particles move; wall particles are fixed and get their fields
# from the wall pass (Adami, Hu & Adams 2012).
FLUID = 0
WALL_NO_SLIP = 1
WALL_FREE_SLIP = 2
KIND_NAMES = {FLUID: "fluid", WALL_NO_SLIP: "no-slip wall", WALL_FREE_SLIP: "free-slip wall"}


@dataclass(frozen=True)
class FieldSpec:
    """One per-particle field: its name, dtype and whether it is part of the restart state."""

    name: str
    dtype: str = "float64"
    state: bool = False  # saved in checkpoints (the rest is recomputed each step)
    doc: str = ""


# Fields every scene has: state of the integrator plus what the first passes compute.
CORE_FIELDS = (
    FieldSpec("x", state=True, doc="position x [m]"),
    FieldSpec("y", state=True, doc="position y [m]"),
    FieldSpec("u", state=True, doc="velocity x [m/s] (walls: velocity seen by viscosity)"),
    FieldSpec("v", state=True, doc="velocity y [m/s]"),
    FieldSpec("ax", state=True, doc="acceleration x [m/s^2] of the last force pass"),
    FieldSpec("ay", state=True, doc="acceleration y [m/s^2]"),
    FieldSpec("m", state=True, doc="mass per unit depth [kg/m]"),
    FieldSpec("kind", "int8", state=True, doc="FLUID, WALL_NO_SLIP or WALL_FREE_SLIP"),
    FieldSpec("phase", "int8", state=True, doc="index into the phase table"),
    FieldSpec("rho", doc="density [kg/m^3] (Eq. 6; walls: from the wall pressure)"),
    FieldSpec("p", doc="pressure [Pa] (Eq. 9)"),
    FieldSpec("vol", doc="volume per unit depth [m^2] (Eq. 6)"),
)


class ParticleStore:
    """Struct of arrays: one numpy array per declared field, all of the same length."""

    def __init__(self, n: int, specs: Iterable[FieldSpec]):
        self.specs: dict[str, FieldSpec] = {}
        for spec in specs:
            if spec.name in self.specs:
                raise ValueError(f"field {spec.name!r} declared twice")
            self.specs[spec.name] = spec
        self.n = int(n)
        self.arrays: dict[str, np.ndarray] = {
            name: np.zeros(self.n, dtype=spec.dtype) for name, spec in self.specs.items()
        }
        # One reorder buffer per dtype, reused by every field (no allocation per step).
        self._scratch = {
            dt: np.empty(self.n, dtype=dt) for dt in {s.dtype for s in self.specs.values()}
        }

    def __getitem__(self, name: str) -> np.ndarray:
        return self.arrays[name]

    def get(self, name: str, default: np.ndarray | None = None) -> np.ndarray | None:
        return self.arrays.get(name, default)

    def __contains__(self, name: str) -> bool:
        return name in self.arrays

    @property
    def state_fields(self) -> list[str]:
        return [name for name, spec in self.specs.items() if spec.state]

    def permute(self, order: np.ndarray, names: Iterable[str] | None = None) -> None:
        """Reorder fields in place so that slot k holds what particle order[k] held."""
        for name in self.state_fields if names is None else names:
            arr = self.arrays[name]
            buf = self._scratch[self.specs[name].dtype]
            np.take(arr, order, out=buf)
            arr[:] = buf

    def load(self, arrays: Mapping[str, np.ndarray]) -> None:
        """Copy arrays (e.g. from a checkpoint or a scene) into the store, checking shapes."""
        for name, values in arrays.items():
            if name not in self.arrays:
                raise KeyError(f"unknown particle field {name!r}")
            if values.shape != (self.n,):
                raise ValueError(f"field {name!r}: shape {values.shape}, expected ({self.n},)")
            self.arrays[name][:] = values

    def nbytes(self) -> int:
        return sum(a.nbytes for a in self.arrays.values()) + sum(
            b.nbytes for b in self._scratch.values()
        )
