"""Probe sampling: kernel sums of the fluid around fixed points, over the cell grid.

For a probe at r_p, over the fluid particles b within the support (walls excluded):
  S_0 = sum_b V_b W(r_p - r_b),  S_c = sum_b V_b c_b W,  S_f = sum_b V_b f_b W,
with c_b = 1 on the signal phase. The fraction of the signal phase is S_c / S_0 and a field
value S_f / S_0 (the Shepard-normalised Eq. 4). A thin wall body hides the particles behind
it, as in the neighbour lists (kernels/visibility.py): a probe beside a lip samples its own
side only.

The sums are made in two steps so that they do not depend on the rank count: each rank lists
the terms of its own particles (`probe_terms`: probe, the rank of the particle's cell in the
scan around the probe, global id, V_b W, c_b, f_b), and the root adds all terms in one
canonical order, (probe, cell rank, global id) (`ordered_probe_sums`). The cell rank is that
of the cell the particle is in now, so the order is a function of the positions alone: on
one rank it is the order of the scan itself when the store was sorted this step, and it is
the same on several, because every rank uses the same cell grid. With Verlet lists the
store was sorted at the last build, and a particle may have left its cell since by less
than half the skin; the cells are then wider by the skin (neighbours.py), so the scan of
CELL_REACH cells still finds it.
"""

import numpy as np
from numba import njit

from .capabilities import has_fluid_state
from .cells import CELL_REACH, wrap_delta
from .quintic import w_value
from .visibility import crosses_body


@njit(cache=True)
def probe_terms(
    px, py, x, y, vol, kind, phase, signal_phase, values, owner, rank, gid, cell_start,
    origin_x, origin_y, inv_cell_x, inv_cell_y, nx, ny, period_x, period_y, inv_h, support,
    segments,
):  # fmt: skip
    """The terms of the probe sums from this rank's particles (owner[k] == rank; an empty
    owner array means all), as (probe, cell rank, gid, weight V_b W, signal c_b, values
    (F, n) f_b). The store must be sorted by cell (cell_start from the last search);
    `segments` are the thin wall bodies' mid-lines (none: an empty array)."""
    grid = (origin_x, origin_y, inv_cell_x, inv_cell_y, nx, ny, period_x, period_y)
    store = (x, y, vol, kind, phase, signal_phase, values, owner, rank, gid, cell_start)
    terms = _empty_terms(0, values.shape[0])
    n = _scan(px, py, store, grid, inv_h, support, segments, terms, False)
    terms = _empty_terms(n, values.shape[0])
    _scan(px, py, store, grid, inv_h, support, segments, terms, True)
    return terms


@njit(cache=True)
def _empty_terms(n, nf):
    return (
        np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64),
        np.empty(n), np.empty(n, dtype=np.bool_), np.empty((nf, n)),
    )  # fmt: skip


@njit(cache=True)
def _scan(px, py, store, grid, inv_h, support, segments, terms, fill):
    """Count the terms (fill false) or write them into `terms` (fill true)."""
    x, y, vol, kind, phase, signal_phase, values, owner, rank, gid, cell_start = store
    origin_x, origin_y, inv_cell_x, inv_cell_y, nx, ny, period_x, period_y = grid
    t_probe, t_slot, t_gid, t_weight, t_signal, t_values = terms
    check_owner = owner.shape[0] > 0
    hidden = segments.shape[0] > 0
    inv_h2 = inv_h * inv_h
    support2 = support * support
    width = 2 * CELL_REACH + 1
    n = 0
    for p in range(px.shape[0]):
        cx = int((px[p] - origin_x) * inv_cell_x)
        cy = int((py[p] - origin_y) * inv_cell_y)
        for oy in range(-CELL_REACH, CELL_REACH + 1):
            for ox in range(-CELL_REACH, CELL_REACH + 1):
                gy = cy + oy
                if period_y > 0.0:
                    gy %= ny
                elif gy < 0 or gy >= ny:
                    continue
                gx = cx + ox
                if period_x > 0.0:
                    gx %= nx
                elif gx < 0 or gx >= nx:
                    continue
                cell = gy * nx + gx
                for k in range(cell_start[cell], cell_start[cell + 1]):
                    if not has_fluid_state(kind[k]) or (check_owner and owner[k] != rank):
                        continue
                    dx = wrap_delta(px[p] - x[k], period_x)
                    dy = wrap_delta(py[p] - y[k], period_y)
                    r2 = dx * dx + dy * dy
                    if r2 >= support2:
                        continue
                    if hidden and crosses_body(px[p], py[p], px[p] - dx, py[p] - dy, segments):
                        continue
                    # the rank of the particle's present cell in the scan of CELL_REACH
                    # (within the support it is at most CELL_REACH cells from the probe's)
                    kx = _cell_offset(x[k], origin_x, inv_cell_x, nx, cx, period_x)
                    ky = _cell_offset(y[k], origin_y, inv_cell_y, ny, cy, period_y)
                    slot = (ky + CELL_REACH) * width + kx + CELL_REACH
                    if fill:
                        t_probe[n] = p
                        t_slot[n] = slot
                        t_gid[n] = gid[k]
                        t_weight[n] = vol[k] * w_value(r2**0.5 * inv_h, inv_h2)
                        t_signal[n] = phase[k] == signal_phase
                        for j in range(values.shape[0]):
                            t_values[j, n] = values[j, k]
                    n += 1
    return n


@njit(inline="always", cache=True)
def _cell_offset(x, origin, inv_cell, n, probe_cell, period):
    """Cells from the probe's cell to that of coordinate x (binned as bin_particles does),
    the nearest image where periodic."""
    c = min(max(int(np.floor((x - origin) * inv_cell)), 0), n - 1) - probe_cell
    if period > 0.0:
        c %= n
        if c > n // 2:
            c -= n
    return c


@njit(cache=True)
def ordered_probe_sums(order, probe, weight, signal, values, sums):
    """sums[p] = (S_0, S_c, S_f for each row of `values`) of probe p, adding the terms in
    the given order (see the module doc), one after the other."""
    nf = values.shape[0]
    sums[:] = 0.0
    for i in order:
        p = probe[i]
        w = weight[i]
        sums[p, 0] += w
        if signal[i]:
            sums[p, 1] += w
        for j in range(nf):
            sums[p, 2 + j] += w * values[j, i]
