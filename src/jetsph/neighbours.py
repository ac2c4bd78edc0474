"""Neighbour search: bin into cells, sort the store by (cell, global id), build fixed-stride
lists. The sort key makes every neighbour sum's order independent of how the particles came
to be where they are (restarts, MPI ranks): the basis of the bitwise rank-count agreement.
In scenes with thin wall bodies (models.SidedWalls) the particles near a body then lose the
pairs that it hides (kernels/visibility.py); elsewhere, and in other scenes, nothing runs.

With a skin (Verlet lists) the sort and the build run only now and then, at the reference
positions (x_ref, y_ref: state fields, so that checkpoints and migrations carry them): the
candidates within support + skin. Every step filters them to the pairs within the support
now, in the build's order; a particle that moved less than half the skin since the build
has all its neighbours among its candidates. The build is due when one moved more (the
caller takes the decision over all ranks). Since the build is a function of the reference
positions and the global ids alone, a restart that rebuilds at the saved references gets
the same lists in the same order: bit-identical to the run that was not interrupted."""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence

import numpy as np

from .domain import CELL_SLACK, CellGrid, Domain
from .kernels.cells import (
    bin_particles,
    build_candidate_offsets,
    build_neighbour_lists,
    candidate_slots,
    counting_sort,
    filter_candidate_offsets,
    filter_neighbour_lists,
    largest_displacement2,
    order_cells_by_key,
)
from .kernels.quintic import SUPPORT_RADIUS
from .kernels.visibility import drop_hidden_pairs
from .models import WallBody
from .particles import FieldSpec, ParticleStore

log = logging.getLogger(__name__)

# A particle in a regular lattice has 24 to 28 neighbours within 3h (h = dx, the ring at
# exactly 3h comes and goes with round-off); the stride starts
# with room for compression and grows when a particle has more.
INITIAL_CAPACITY = 40
# A stride grows to GROWTH times the largest count (plus the compaction's slot) when a list
# fills it, and is cut back to that when it exceeds it by more than SHRINK: INITIAL_CAPACITY
# and its candidates' stride (55 with the default skin) are set before any count is known,
# and a lattice's 27 neighbours and 36 candidates leave 96 B per particle of them unused.
GROWTH = 1.25
SHRINK = 1.15
# Lists hold unsigned indices: numba then indexes x[k] without the test for a negative
# (wrap-around) index that a signed k costs at every gather of every neighbour pass. Measured
# side by side on the atomizer (case D demo, one thread, same state, results bitwise the
# same): force pass -17 %, velocity gradient -15 %, colour gradient -19 %, the rest within
# noise. 32 bits hold any rank's particle count.
NBR_DTYPE = np.uint32
# With run.neighbour_candidates 'offsets' the Verlet candidates are stored as offsets from
# their particle's slot (kernels/cells.build_candidate_offsets), in the narrowest of these
# that holds the largest (the default stores their slots, NBR_DTYPE: 5 % faster a step):
# a stencil spans about two rows of cells either way, so 16 bits hold it for a rank some
# 9 000 spacings wide, 2 B a candidate instead of 4. (Offsets into the stencil's own
# particles fit 8 bits, but decoding them cost the filter 56 -> 127 ns per particle.)
OFFSET_DTYPES = (np.int16, np.int32)

# The slots a build lists when it is not told: all of them.
EVERY = np.zeros(0, dtype=np.bool_)
# The positions of the last build, with a skin: what the lists were built from.
REFERENCE_FIELDS = (
    FieldSpec("x_ref", state=True, doc="x of the last neighbour-list build [m]"),
    FieldSpec("y_ref", state=True, doc="y of the last neighbour-list build [m]"),
)
REFERENCE_POSITIONS = ("x_ref", "y_ref")
# Half the skin is the displacement that makes a build due; this fraction of it guards the
# comparisons of the build and the filter (both against the squared radii) from round-off.
TRIGGER_SLACK = 1e-6


def fitting_skin(domain: Domain, support: float, skin: float) -> float:
    """The largest skin up to `skin` whose list radius fits the periodic lengths (three radii,
    as the cell grid needs: kernels/cells.py); 0 where not even a support's would."""
    for axis in range(2):
        if domain.periodic[axis]:
            length = domain.hi[axis] - domain.lo[axis]
            skin = min(skin, length / (3.0 * (1.0 + 3.0 * CELL_SLACK)) - support)
    return max(skin, 0.0)


class NeighbourSearch:
    """Owns the cell grid and the neighbour buffers. Without a skin `update` runs every step;
    with one, `build_due` says when, and `refresh` runs in the steps between."""

    def __init__(
        self,
        domain: Domain,
        h: float,
        n: int,
        capacity: int = INITIAL_CAPACITY,
        bodies: Sequence[WallBody] = (),
        skin: float = 0.0,
        offsets: bool = False,
    ):
        self.domain = domain
        self.h = h
        self.support = SUPPORT_RADIUS * h
        self.skin = float(skin)  # [m]; 0: the lists are built every step
        self._built = False
        self.active = EVERY  # the slots the last build listed (empty: all)
        self._saved_reference = False  # the next build is at the references of a checkpoint
        self.builds = 0
        # The sort's share of the neighbour stage: under MPI it runs over the halo copies
        # too, the lists do not (the halo model's copy cost, bench_mpi.py).
        self.sort_seconds = 0.0
        # Cells of (support + skin) / CELL_REACH: the build's stencil reaches its radius, and
        # a particle within a support of a point now was, at the build, within support +
        # half the skin of it, so a scan of CELL_REACH cells of the sorted store finds it
        # (the probes, kernels/probe_sums.py).
        self.grid = CellGrid.for_domain(domain, self.support + self.skin)
        self.period_x = domain.period(0)
        self.period_y = domain.period(1)
        self.cell_start = np.empty(self.grid.ncell + 1, dtype=np.int64)
        self._fill = np.empty(self.grid.ncell, dtype=np.int64)
        self._capacity = capacity
        # the candidates as slots, or as offsets of the narrowest type that holds them
        self.offsets = offsets
        self._cand = np.empty((0, 0), dtype=OFFSET_DTYPES[0] if offsets else NBR_DTYPE)
        # the candidates' stride: the lists' scaled by the area of the larger circle
        self._cand_capacity = math.ceil(capacity * (1.0 + self.skin / self.support) ** 2)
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
        between a wall particle and where it is seen; and half the skin, by which a particle
        may have left the cell it was binned in at the build."""
        return 2.0 * self.support + max(0.5 * b.thickness for b in self.bodies) + 0.5 * self.skin

    def _allocate(self, n: int) -> None:
        self._cell_of = np.empty(n, dtype=np.int32)
        self._order = np.empty(n, dtype=np.int64)
        self._nbr = np.empty((n, self._capacity), dtype=NBR_DTYPE)
        self._nbr_count = np.empty(n, dtype=np.int32)
        # the candidates within support + skin (the lists themselves without a skin), as
        # offsets of the type the last build chose
        offsets = self._cand.dtype
        self._cand, self._cand_count = self._nbr, self._nbr_count
        if self.skin > 0.0:
            self._cand = np.empty((n, self._cand_capacity), dtype=offsets)
            self._cand_count = np.empty_like(self._nbr_count)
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

    @property
    def candidates(self) -> np.ndarray:
        """The slots of the last build's candidates, within support + skin (the lists
        themselves without a skin); decoded from their offsets, for checks, not for steps."""
        if self.skin <= 0.0:
            return self.nbr
        if not self.offsets:
            return self._cand[: self.n]
        out = np.zeros(self._cand[: self.n].shape, dtype=NBR_DTYPE)
        candidate_slots(self._cand[: self.n], self.candidate_count, out)
        return out

    @property
    def candidate_count(self) -> np.ndarray:
        return self._cand_count[: self.n]

    @property
    def positions(self) -> tuple[str, str]:
        """The fields the lists are built from (and MPI ranks are cut by)."""
        return REFERENCE_POSITIONS if self.skin > 0.0 else ("x", "y")

    def resume(self) -> None:
        """Forget the lists (a restart): the next build is at the store's references, the
        positions of the build that the checkpoint's run made last."""
        self._built = False
        self._saved_reference = True

    def build_due(self, store: ParticleStore) -> bool:
        """Whether this rank needs a build: always without a skin; with one, before the
        first and once a particle moved more than half the skin from its reference."""
        if self.skin <= 0.0 or not self._built or store.n != self.n:
            return True
        most = largest_displacement2(
            store["x"], store["y"], store["x_ref"], store["y_ref"], self.period_x, self.period_y
        )
        return bool(most > (0.5 * self.skin * (1.0 - TRIGGER_SLACK)) ** 2)

    def set_reference(self, store: ParticleStore) -> None:
        """The build about to run is at the present positions (every build but the first
        after a restart, whose references are the checkpoint's)."""
        if self.skin > 0.0 and not self._saved_reference:
            store["x_ref"][:] = store["x"]
            store["y_ref"][:] = store["y"]
        self._saved_reference = False

    def update(self, store: ParticleStore) -> None:
        """Bin the particles, reorder the store's state fields by cell, rebuild the lists
        (with a skin: at the reference positions, then filtered to the present ones)."""
        self.sort(store)
        self.build(store)

    def sort(self, store: ParticleStore) -> None:
        """Bin the particles and reorder the store's state fields by (cell, global id), at
        the positions the lists are built from."""
        t0 = time.perf_counter()
        if store.n > self._cell_of.shape[0]:
            self._allocate(store.capacity)
        self.n = store.n
        g = self.grid
        x, y = (store[name] for name in self.positions)
        order = self._order[: self.n]
        bin_particles(
            x, y, g.origin[0], g.origin[1],
            1.0 / g.cell[0], 1.0 / g.cell[1], g.shape[0], g.shape[1], self.cell_of,
        )  # fmt: skip
        counting_sort(self.cell_of, self.cell_start, self._fill, order)
        order_cells_by_key(order, self.cell_start, store["gid"])
        store.permute(order)
        self.sort_seconds += time.perf_counter() - t0

    def build(self, store: ParticleStore, active: np.ndarray = EVERY) -> None:
        """The lists of the sorted store (after `sort`) for the slots `active` marks (empty:
        all; the others get empty lists), kept for the refreshes until the next build."""
        g = self.grid
        x, y = (store[name] for name in self.positions)
        self.active = active
        if self.skin > 0.0:
            self._build_candidates(x, y, active)
            self._built = True
            self.builds += 1
            self.refresh(store)
            return
        while True:
            most, _ = build_neighbour_lists(
                x, y, self.cell_of, self.cell_start, g.shape[0], g.shape[1],
                self.period_x, self.period_y, self.support, self.nbr, self.nbr_count, active,
            )  # fmt: skip
            if self.fits(most):
                break
        self._built = True
        self.builds += 1
        if self.bodies:
            self._drop_hidden(store)

    def _build_candidates(self, x: np.ndarray, y: np.ndarray, active: np.ndarray) -> None:
        """The candidates within support + skin of the sorted slots `active` marks, as slots
        or as offsets in the narrowest type that holds them (offset_dtype), in a stride
        fitted to their counts (fit_lists); built again where either did not fit."""
        g = self.grid
        build = build_candidate_offsets if self.offsets else build_neighbour_lists
        while True:
            most, widest = build(
                x, y, self.cell_of, self.cell_start, g.shape[0], g.shape[1],
                self.period_x, self.period_y, self.support + self.skin, self._cand[: self.n],
                self.candidate_count, active,
            )  # fmt: skip
            dtype = offset_dtype(widest, self._cand.dtype) if self.offsets else NBR_DTYPE
            if dtype != self._cand.dtype:
                log.info("neighbour candidates' offsets %s -> %s", self._cand.dtype, dtype)
                if dtype.itemsize > self._cand.dtype.itemsize:  # offsets were cut: again
                    self._cand = np.empty(self._cand.shape, dtype=dtype)
                    continue
                self._cand = self._cand.astype(dtype)
            self._cand, self._cand_capacity, room = fit_lists(
                self._cand, self._cand_capacity, most, self.n
            )
            if room:
                return

    def refresh(self, store: ParticleStore) -> None:
        """The lists at the present positions from the candidates of the last build (for the
        slots it listed)."""
        g = self.grid
        filter_lists = filter_candidate_offsets if self.offsets else filter_neighbour_lists
        while not self.fits(
            filter_lists(
                store["x"], store["y"], self.cell_of, g.shape[0], g.shape[1], self.period_x,
                self.period_y, self.support, self._cand[: self.n],
                self.candidate_count, self.nbr, self.nbr_count, self.active,
            )
        ):  # fmt: skip
            pass
        if self.bodies:
            self._drop_hidden(store)

    def fits(self, most: int) -> bool:
        """Whether a filter whose largest count was `most` had room (the last slot is the
        compaction's scratch); if not, the stride grows and the filter must run again. A
        stride far above the need is cut back (fit_lists)."""
        self._nbr, self._capacity, room = fit_lists(self._nbr, self._capacity, most, self.n)
        return room

    def _drop_hidden(self, store: ParticleStore) -> None:
        """Remove the pairs a thin wall body hides (near_cell marks the cells, of the build,
        whose particles can have such pairs)."""
        drop_hidden_pairs(
            store["x"], store["y"], store["body"], store["side"], self.cell_of, self.near_cell,
            self.segments, self._seg_start, self._half_thickness,
            self.period_x, self.period_y, self.nbr, self.nbr_count,
        )  # fmt: skip

    def nbytes(self) -> int:
        arrays = (self._cell_of, self._order, self._nbr, self._nbr_count)
        if self.skin > 0.0:
            arrays += (self._cand, self._cand_count)
        return sum(a.nbytes for a in (*arrays, self.cell_start, self._fill))


def offset_dtype(widest: int, current: np.dtype) -> np.dtype:
    """The type of the candidates' offsets for a largest offset `widest`: the current one
    while it holds it and no narrower one holds GROWTH times as much (no switching to and
    fro at a type's edge); otherwise the narrowest that does."""
    current = np.dtype(current)
    roomy = next(
        (np.dtype(t) for t in OFFSET_DTYPES if GROWTH * widest <= np.iinfo(t).max),
        np.dtype(OFFSET_DTYPES[-1]),
    )
    if widest <= np.iinfo(current).max and roomy.itemsize >= current.itemsize:
        return current
    return roomy


def fit_lists(lists: np.ndarray, stride: int, most: int, n: int) -> tuple[np.ndarray, int, bool]:
    """(lists, stride, room) after a build or filter of the first n rows of `lists` whose
    largest count was `most` (the last slot is the compaction's scratch): room says whether
    the rows fitted. The stride becomes GROWTH times `most` (plus that slot) where the rows
    filled it (a new array, to be built again) or where it is more than SHRINK above that
    (the rows copied into a narrower array); otherwise the lists stay as they are."""
    room = most < stride
    target = int(most * GROWTH) + 1
    if room and stride <= SHRINK * target:
        return lists, stride, room
    log.info("neighbour lists' stride %d -> %d", stride, target)
    out = np.empty((lists.shape[0], target), dtype=lists.dtype)
    if room:
        out[:n] = lists[:n, :target]
    return out, target, room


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
