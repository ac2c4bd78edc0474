"""Cell-linked list kernels: cell binning, stable counting sort, fixed-stride neighbour lists.

Particles are binned into square cells no smaller than support / CELL_REACH and sorted by
cell (x fastest), so the 2 CELL_REACH + 1 cells of one row of the stencil are contiguous in
memory and a row is scanned as one index range. Half-support cells (CELL_REACH = 2) test 31 %
fewer candidates than support-wide ones. Periodic directions use the minimum image
convention; the grid then has at least 2 CELL_REACH + 1 cells in that direction, so no
neighbour is found twice.
"""

import numpy as np
from numba import njit, prange

from . import FASTMATH

CELL_REACH = 2  # cells per kernel support: the stencil is (2 CELL_REACH + 1)^2 cells


@njit(inline="always", cache=True)
def wrap_delta(d: float, period: float) -> float:
    """Minimum image of a coordinate difference (period 0 means not periodic)."""
    if period > 0.0:
        half = 0.5 * period
        if d > half:
            d -= period
        elif d < -half:
            d += period
    return d


@njit(inline="always", cache=True)
def wrap_coordinate(x: float, origin: float, period: float) -> float:
    """Map a coordinate into [origin, origin + period) (period 0 means not periodic)."""
    if period > 0.0:
        x -= period * np.floor((x - origin) / period)
    return x


@njit(cache=True)
def bin_particles(x, y, origin_x, origin_y, inv_cell_x, inv_cell_y, nx, ny, cell_of):
    """Cell index of every particle (clipped to the grid; leaving it is a health failure)."""
    for i in range(x.shape[0]):
        cx = int(np.floor((x[i] - origin_x) * inv_cell_x))
        cy = int(np.floor((y[i] - origin_y) * inv_cell_y))
        cx = min(max(cx, 0), nx - 1)
        cy = min(max(cy, 0), ny - 1)
        cell_of[i] = cy * nx + cx


@njit(cache=True)
def counting_sort(cell_of, cell_start, fill, order):
    """Stable counting sort by cell: order[k] is the particle that goes to slot k.

    cell_start (length ncell + 1) receives the first slot of each cell; fill (length ncell)
    is scratch. On return cell_of holds the cell of each sorted slot. Stability keeps the
    result a function of the input order only, which makes restarts bit-identical.
    """
    ncell = cell_start.shape[0] - 1
    cell_start[:] = 0
    for i in range(cell_of.shape[0]):
        cell_start[cell_of[i] + 1] += 1
    for c in range(ncell):
        cell_start[c + 1] += cell_start[c]
    fill[:] = cell_start[:-1]
    for i in range(cell_of.shape[0]):
        c = cell_of[i]
        order[fill[c]] = i
        fill[c] += 1
    # cell_of now describes the sorted slots.
    for c in range(ncell):
        cell_of[cell_start[c] : cell_start[c + 1]] = c


@njit(parallel=True, cache=True)
def order_cells_by_key(order, cell_start, key):
    """Within each cell, put the slots of `order` in increasing key[order[k]] (insertion sort).

    With key = the global particle id this makes the sorted order, and so the order of every
    neighbour sum, a function of the positions alone: the same whatever the history of the
    store or the number of MPI ranks that hold it. A cell has a few particles, mostly already
    in order from the last step, so the sort costs little more than one pass.
    """
    for c in prange(cell_start.shape[0] - 1):
        lo = cell_start[c]
        for k in range(lo + 1, cell_start[c + 1]):
            item = order[k]
            item_key = key[item]
            j = k - 1
            while j >= lo and key[order[j]] > item_key:
                order[j + 1] = order[j]
                j -= 1
            order[j + 1] = item


@njit(inline="always", cache=True)
def slot_offset(k, i, n, wraps):
    """k - i, taken the short way round n slots where the particle's stencil `wraps`
    (stencil_wraps): a periodic y puts the top rows' stencil at the bottom of the sorted
    store, n slots away the long way, a few rows the short way."""
    d = np.int64(k) - np.int64(i)
    if wraps:
        if d > n // 2:
            d -= n
        elif d < -(n // 2):
            d += n
    return d


@njit(inline="always", cache=True)
def offset_slot(d, i, n, wraps):
    """The slot at offset d (slot_offset) from slot i, as an unsigned index; taken the way
    round n slots only where the caller says it `wraps` (a particle whose stencil crosses a
    periodic y), so that elsewhere it costs one addition (the filter 85 -> 65 ns per
    particle on the square droplet; 58 with slots stored whole)."""
    k = np.int64(i) + np.int64(d)
    if wraps:
        k += n * np.int64(k < 0) - n * np.int64(k >= n)
    return np.uint32(k)


@njit(inline="always", cache=True)
def stencil_wraps(cj, ny, period_y):
    """Whether the stencil of a particle in cell row cj crosses a periodic y (its offsets
    may then be the short way round the store)."""
    return period_y > 0.0 and (cj < CELL_REACH or cj >= ny - CELL_REACH)


def make_list_build(offsets: bool):
    """The build of fixed-stride lists: lists[i, :counts[i]] are the particles within
    `radius` of particle i, for the particles `active` marks (empty: all; the others get
    empty lists: under MPI the halo copies, whose lists no pass reads). Each is stored as its
    slot or, with `offsets` (the Verlet candidates), as its offset from i's own slot
    (slot_offset): the stencil spans a few rows of cells of the sorted store, so the
    offsets fit 16 bits where slots need 32 (issue 17's memory: 46 candidates of 4 B were
    184 B of a vortex particle's 464 B). `offsets` is a closure constant: the slots' build
    compiles without the offsets' arithmetic.

    Must run after the particles were sorted by cell. Self is excluded. The last slot of the
    stride is scratch of the branch-free compaction, so the lists are complete only while
    every count is below the stride; counts always receives the true count, so the caller
    grows the stride and calls again otherwise. Returns the largest count and the largest
    |offset| (0 for slots); an offset that does not fit the lists' type is cut, and the
    caller builds again wider."""

    @njit(parallel=True, cache=True, fastmath=set(FASTMATH))
    def build(x, y, cell_of, cell_start, nx, ny, period_x, period_y, radius, lists, counts,
              active):  # fmt: skip
        n = x.shape[0]
        last = lists.shape[1] - 1
        radius2 = radius * radius
        widest = 0
        for i in prange(n):
            if active.shape[0] > 0 and not active[i]:
                counts[i] = 0
                continue
            xi = x[i]
            yi = y[i]
            ci = cell_of[i] % nx
            cj = cell_of[i] // nx
            wraps = stencil_wraps(cj, ny, period_y)
            count = 0
            for dj in range(-CELL_REACH, CELL_REACH + 1):
                cj2 = cj + dj
                if cj2 < 0 or cj2 >= ny:
                    if period_y == 0.0:
                        continue
                    cj2 = cj2 % ny
                row = cj2 * nx
                # Core range: the (clipped) cells ci-R..ci+R of this row are contiguous.
                lo0 = cell_start[row + max(ci - CELL_REACH, 0)]
                hi0 = cell_start[row + min(ci + CELL_REACH, nx - 1) + 1]
                # Periodic x: the cells beyond the row's ends, wrapped, are one more range.
                lo1 = 0
                hi1 = 0
                if period_x > 0.0:
                    if ci - CELL_REACH < 0:
                        lo1 = cell_start[row + nx + ci - CELL_REACH]
                        hi1 = cell_start[row + nx]
                    elif ci + CELL_REACH > nx - 1:
                        lo1 = cell_start[row]
                        hi1 = cell_start[row + ci + CELL_REACH - nx + 1]
                for seg in range(2):
                    # Unsigned bounds make k unsigned: x[k] needs no negative-index test
                    # (measured: the build 15-20 % faster, the same lists).
                    lo = np.uint32(lo0 if seg == 0 else lo1)
                    hi = np.uint32(hi0 if seg == 0 else hi1)
                    for k in range(lo, hi):
                        dx = wrap_delta(xi - x[k], period_x)
                        dy = wrap_delta(yi - y[k], period_y)
                        # Branch-free compaction: write k, keep it only if it is a neighbour.
                        if offsets:
                            off = slot_offset(k, i, n, wraps)
                            lists[i, min(count, last)] = off
                            widest = max(widest, abs(off))
                        else:
                            lists[i, min(count, last)] = k
                        count += (dx * dx + dy * dy < radius2) & (k != i)
            counts[i] = count
        return counts.max(), widest

    return build


build_neighbour_lists = make_list_build(offsets=False)
build_candidate_offsets = make_list_build(offsets=True)


def make_filter(offsets: bool):
    """The filter of the Verlet candidates: nbr[i, :nbr_count[i]] are the candidates of
    particle i (a list built at a larger radius by make_list_build, as slots or, with
    `offsets`, as offsets: then at the cells of the build, cell_of unchanged since) that lie
    within support now, in the candidates' order; for the particles `active` marks (empty:
    all), as the build.

    The order of a Verlet list is that of the build (cell, then global id, at the reference
    positions), so every neighbour sum keeps one order between builds. The last slot of nbr's
    stride is scratch, as in the build: the caller grows it when the largest count, returned,
    fills it."""

    @njit(parallel=True, cache=True, fastmath=set(FASTMATH))
    def filter_lists(x, y, cell_of, nx, ny, period_x, period_y, support, cand, cand_count,
                     nbr, nbr_count, active):  # fmt: skip
        n = x.shape[0]
        last = nbr.shape[1] - 1
        support2 = support * support
        for i in prange(n):
            if active.shape[0] > 0 and not active[i]:
                nbr_count[i] = 0
                continue
            xi = x[i]
            yi = y[i]
            count = 0
            # Offsets: the particles whose stencil wraps decode in a loop of their own; one
            # loop testing `wraps` per candidate was not unswitched (77 against 67 ns).
            if offsets and stencil_wraps(cell_of[i] // nx, ny, period_y):
                for m in range(cand_count[i]):
                    k = offset_slot(cand[i, m], i, n, True)
                    dx = wrap_delta(xi - x[k], period_x)
                    dy = wrap_delta(yi - y[k], period_y)
                    nbr[i, min(count, last)] = k  # branch-free compaction, as in the build
                    count += dx * dx + dy * dy < support2
            else:
                for m in range(cand_count[i]):
                    k = offset_slot(cand[i, m], i, n, False) if offsets else cand[i, m]
                    dx = wrap_delta(xi - x[k], period_x)
                    dy = wrap_delta(yi - y[k], period_y)
                    nbr[i, min(count, last)] = k
                    count += dx * dx + dy * dy < support2
            nbr_count[i] = count
        return nbr_count.max()

    return filter_lists


filter_neighbour_lists = make_filter(offsets=False)
filter_candidate_offsets = make_filter(offsets=True)


@njit(parallel=True, cache=True)
def candidate_slots(cand, cand_count, out):
    """out[i, :cand_count[i]]: the slots of the candidates that build_candidate_offsets
    stored as offsets (a view for checks, not for the steps; the way round n slots is
    right for every particle, since |offset| < n)."""
    n = cand.shape[0]
    for i in prange(n):
        for m in range(cand_count[i]):
            out[i, m] = offset_slot(cand[i, m], i, n, True)


@njit(parallel=True, cache=True)
def largest_displacement2(x, y, x_ref, y_ref, period_x, period_y):
    """The largest squared distance of a particle from its reference position."""
    most = 0.0
    for i in prange(x.shape[0]):
        dx = wrap_delta(x[i] - x_ref[i], period_x)
        dy = wrap_delta(y[i] - y_ref[i], period_y)
        most = max(most, dx * dx + dy * dy)
    return most
