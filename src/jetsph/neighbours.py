"""Neighbour search: bin into cells, sort the store by (cell, global id), build fixed-stride
lists. The sort key makes every neighbour sum's order independent of how the particles came
to be where they are (restarts, MPI ranks): the basis of the bitwise rank-count agreement.
In scenes with thin wall bodies (models.SidedWalls) the particles near a body then lose the
pairs that it hides (kernels/visibility.py); elsewhere, and in other scenes, nothing runs."""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np

from .domain import CellGrid, Domain
from .kernels.cells import (
    bin_particles,
    build_neighbour_lists,
    counting_sort,
    order_cells_by_key,
)
from .kernels.quintic import SUPPORT_RADIUS
from .kernels.visibility import drop_hidden_pairs
from .models import WallBody
from .particles import ParticleStore

log = logging.getLogger(__name__)

# A particle in a regular lattice has 24 to 28 neighbours within 3h (h = dx, the ring at
# exactly 3h comes and goes with round-off); the stride starts
# with room for compression and grows when a particle has more.
INITIAL_CAPACITY = 40
# Lists hold unsigned indices: numba then indexes x[k] without the test for a negative
# (wrap-around) index that a signed k costs at every gather of every neighbour pass. Measured
# side by side on the atomizer (case D demo, one thread, same state, results bitwise the
# same): force pass -17 %, velocity gradient -15 %, colour gradient -19 %, the rest within
# noise. 32 bits hold any rank's particle count.
NBR_DTYPE = np.uint32


class NeighbourSearch:
    """Owns the cell grid and the neighbour buffers; `update` runs once per step."""

    def __init__(
        self,
        domain: Domain,
        h: float,
        n: int,
        capacity: int = INITIAL_CAPACITY,
        bodies: Sequence[WallBody] = (),
    ):
        self.domain = domain
        self.h = h
        self.support = SUPPORT_RADIUS * h
        self.grid = CellGrid.for_domain(domain, self.support)
        self.period_x = domain.period(0)
        self.period_y = domain.period(1)
        self.cell_start = np.empty(self.grid.ncell + 1, dtype=np.int64)
        self._fill = np.empty(self.grid.ncell, dtype=np.int64)
        self._capacity = capacity
        self._allocate(n)
        self.bodies = tuple(bodies)
        # The bodies' mid-line segments (also read by the probes); none without bodies.
        self.segments = np.zeros((0, 4))
        if self.bodies:
            self.segments, self._seg_start = body_segments(self.bodies)
            self._half_thickness = np.array([0.5 * b.thickness for b in self.bodies])
            self.near_cell = near_cells(self.grid, domain, self.segments, self.reach)

    @property
    def reach(self) -> float:
        """How far from a body a hidden pair's particle can be: a support from the crossing
        point, plus the depth of the body's wall layers (a support) and half its thickness
        between a wall particle and where it is seen."""
        return 2.0 * self.support + max(0.5 * b.thickness for b in self.bodies)

    def _allocate(self, n: int) -> None:
        self._cell_of = np.empty(n, dtype=np.int32)
        self._order = np.empty(n, dtype=np.int64)
        self._nbr = np.empty((n, self._capacity), dtype=NBR_DTYPE)
        self._nbr_count = np.empty(n, dtype=np.int32)
        self.n = 0

    # Views of the first n particles (the store's count at the last update).
    @property
    def cell_of(self) -> np.ndarray:
        return self._cell_of[: self.n]

    @property
    def order(self) -> np.ndarray:
        """The last sort's permutation: slot k received what particle order[k] held."""
        return self._order[: self.n]

    @property
    def nbr(self) -> np.ndarray:
        return self._nbr[: self.n]

    @property
    def nbr_count(self) -> np.ndarray:
        return self._nbr_count[: self.n]

    def update(self, store: ParticleStore) -> None:
        """Bin the particles, reorder the store's state fields by cell, rebuild the lists."""
        if store.n > self._cell_of.shape[0]:
            self._allocate(store.capacity)
        self.n = store.n
        g = self.grid
        x, y = store["x"], store["y"]
        order = self._order[: self.n]
        bin_particles(
            x, y, g.origin[0], g.origin[1],
            1.0 / g.cell[0], 1.0 / g.cell[1], g.shape[0], g.shape[1], self.cell_of,
        )  # fmt: skip
        counting_sort(self.cell_of, self.cell_start, self._fill, order)
        order_cells_by_key(order, self.cell_start, store["gid"])
        store.permute(order)
        while True:
            most = build_neighbour_lists(
                x, y, self.cell_of, self.cell_start, g.shape[0], g.shape[1],
                self.period_x, self.period_y, self.support, self.nbr, self.nbr_count,
            )  # fmt: skip
            # The last slot is the compaction's scratch: a full stride means "grow" too.
            if most < self._capacity:
                break
            self._capacity = int(most * 1.25) + 1
            log.info("neighbour stride grows to %d", self._capacity)
            self._nbr = np.empty((self._cell_of.shape[0], self._capacity), dtype=NBR_DTYPE)
        if self.bodies:
            drop_hidden_pairs(
                x, y, store["body"], store["side"], self.cell_of, self.near_cell,
                self.segments, self._seg_start, self._half_thickness,
                self.period_x, self.period_y, self.nbr, self.nbr_count,
            )  # fmt: skip

    def nbytes(self) -> int:
        arrays = (self._cell_of, self._order, self._nbr, self._nbr_count)
        return sum(a.nbytes for a in (*arrays, self.cell_start, self._fill))


def body_segments(bodies: Sequence[WallBody]) -> tuple[np.ndarray, np.ndarray]:
    """The bodies' mid-line segments as rows (ax, ay, bx, by), body b's in the rows
    seg_start[b] to seg_start[b + 1]."""
    rows, start = [], [0]
    for body in bodies:
        pts = np.asarray(body.points, dtype=float)
        rows.append(np.hstack([pts[:-1], pts[1:]]))
        start.append(start[-1] + len(pts) - 1)
    return np.vstack(rows), np.array(start, dtype=np.int64)


def near_cells(grid: CellGrid, domain: Domain, segments: np.ndarray, reach: float) -> np.ndarray:
    """1 for the cells with a point within `reach` of a segment (periodic images included),
    tested on the cell centres with half a cell diagonal of slack."""
    ix, iy = np.meshgrid(np.arange(grid.shape[0]), np.arange(grid.shape[1]))
    centres = np.column_stack(
        [grid.origin[0] + (ix.ravel() + 0.5) * grid.cell[0],
         grid.origin[1] + (iy.ravel() + 0.5) * grid.cell[1]]
    )  # fmt: skip
    images = [[-p, 0.0, p] if p > 0.0 else [0.0] for p in (domain.period(0), domain.period(1))]
    dist = np.full(len(centres), np.inf)
    for a, b in zip(segments[:, :2], segments[:, 2:], strict=True):
        t = b - a
        for sx in images[0]:
            for sy in images[1]:
                r = centres + (sx, sy) - a
                s = np.clip(r @ t / (t @ t), 0.0, 1.0)
                dist = np.minimum(dist, np.hypot(*(r - s[:, None] * t).T))
    return (dist < reach + 0.5 * np.hypot(*grid.cell)).astype(np.uint8)
