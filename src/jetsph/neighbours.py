"""Neighbour search: bin into cells, sort the store by cell, build fixed-stride lists."""

from __future__ import annotations

import logging

import numpy as np

from .domain import CellGrid, Domain
from .kernels.cells import bin_particles, build_neighbour_lists, counting_sort
from .kernels.quintic import SUPPORT_RADIUS
from .particles import ParticleStore

log = logging.getLogger(__name__)

# A particle in a regular lattice has 24 to 28 neighbours within 3h (h = dx, the ring at
# exactly 3h comes and goes with round-off); the stride starts
# with room for compression and grows when a particle has more.
INITIAL_CAPACITY = 40


class NeighbourSearch:
    """Owns the cell grid and the neighbour buffers; `update` runs once per step."""

    def __init__(self, domain: Domain, h: float, n: int, capacity: int = INITIAL_CAPACITY):
        self.domain = domain
        self.h = h
        self.support = SUPPORT_RADIUS * h
        self.grid = CellGrid.for_domain(domain, self.support)
        self.period_x = domain.period(0)
        self.period_y = domain.period(1)
        self.cell_of = np.empty(n, dtype=np.int32)
        self.order = np.empty(n, dtype=np.int64)
        self.cell_start = np.empty(self.grid.ncell + 1, dtype=np.int64)
        self._fill = np.empty(self.grid.ncell, dtype=np.int64)
        self.nbr = np.empty((n, capacity), dtype=np.int32)
        self.nbr_count = np.empty(n, dtype=np.int32)

    def update(self, store: ParticleStore) -> None:
        """Bin the particles, reorder the store's state fields by cell, rebuild the lists."""
        g = self.grid
        x, y = store["x"], store["y"]
        bin_particles(
            x, y, g.origin[0], g.origin[1],
            1.0 / g.cell[0], 1.0 / g.cell[1], g.shape[0], g.shape[1], self.cell_of,
        )  # fmt: skip
        counting_sort(self.cell_of, self.cell_start, self._fill, self.order)
        store.permute(self.order)
        while True:
            most = build_neighbour_lists(
                x, y, self.cell_of, self.cell_start, g.shape[0], g.shape[1],
                self.period_x, self.period_y, self.support, self.nbr, self.nbr_count,
            )  # fmt: skip
            # The last slot is the compaction's scratch: a full stride means "grow" too.
            if most < self.nbr.shape[1]:
                return
            capacity = int(most * 1.25) + 1
            log.info("neighbour stride grows from %d to %d", self.nbr.shape[1], capacity)
            self.nbr = np.empty((x.shape[0], capacity), dtype=np.int32)

    def nbytes(self) -> int:
        arrays = (self.cell_of, self.order, self.cell_start, self._fill, self.nbr, self.nbr_count)
        return sum(a.nbytes for a in arrays)
