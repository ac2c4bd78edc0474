"""The simulation box: the fluid region, which directions are periodic, and the cell grid."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .kernels.cells import CELL_REACH


@dataclass(frozen=True)
class Domain:
    """Fluid region [lo, hi]; in non-periodic directions walls lie outside it, `margin` deep."""

    lo: tuple[float, float]
    hi: tuple[float, float]
    periodic: tuple[bool, bool]
    margin: float = 0.0

    def period(self, axis: int) -> float:
        """Period length along axis, 0.0 where the axis is not periodic (kernel convention)."""
        return self.hi[axis] - self.lo[axis] if self.periodic[axis] else 0.0


CELL_SLACK = 1e-12


@dataclass(frozen=True)
class CellGrid:
    """Square-ish cells of support / CELL_REACH covering the domain and its walls."""

    origin: tuple[float, float]
    cell: tuple[float, float]
    shape: tuple[int, int]

    @property
    def ncell(self) -> int:
        return self.shape[0] * self.shape[1]

    @classmethod
    def for_domain(cls, domain: Domain, support: float) -> CellGrid:
        """Cells of support / CELL_REACH, a hair wider so that binning round-off cannot put
        two particles closer than the support more than CELL_REACH cells apart. A periodic
        length of exactly three supports is accepted: its cells are then support/CELL_REACH
        to round-off, and a pair missed at r = 3h (1 - 1e-12) has W ~ 1e-60 of W(0)."""
        origin, cell, shape = [], [], []
        target = support / CELL_REACH * (1.0 + CELL_SLACK)
        for axis in range(2):
            length = domain.hi[axis] - domain.lo[axis]
            if domain.periodic[axis]:
                n = int(length / target * (1.0 + 2 * CELL_SLACK))
                if n < 3 * CELL_REACH:
                    raise ValueError(
                        f"periodic length {length:g} m along {'xy'[axis]} must be at least three"
                        f" kernel supports ({3 * support:g} m)"
                    )
                origin.append(domain.lo[axis])
                cell.append(length / n)
            else:
                extent = length + 2.0 * domain.margin
                n = max(1, math.ceil(extent / target))
                # Centre the grid on the box so that walls and fluid lie well inside it.
                origin.append(domain.lo[axis] - domain.margin - 0.5 * (n * target - extent))
                cell.append(target)
            shape.append(n)
        return cls(tuple(origin), tuple(cell), tuple(shape))
