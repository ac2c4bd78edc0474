"""Probe sampling: kernel sums of the fluid around fixed points, over the cell grid.

For a probe at r_p, over the fluid particles b within the support (walls excluded):
  S_0 = sum_b V_b W(r_p - r_b),  S_c = sum_b V_b c_b W,  S_f = sum_b V_b f_b W,
with c_b = 1 on the signal phase. The fraction of the signal phase is S_c / S_0 and a field
value S_f / S_0 (the Shepard-normalised Eq. 4). The sums are returned, not the ratios, so
that ranks of a decomposed run can add theirs before dividing.
"""

from numba import njit, prange

from .capabilities import has_fluid_state
from .cells import CELL_REACH, wrap_delta
from .quintic import w_value


@njit(parallel=True, cache=True)
def probe_sums(
    px, py, x, y, vol, kind, phase, signal_phase, values, owner, rank, cell_start, origin_x,
    origin_y,
    inv_cell_x, inv_cell_y, nx, ny, period_x, period_y, inv_h, support, sums,
):  # fmt: skip
    """sums[p] = (S_0, S_c, S_f for each row of `values`) of probe p (see module doc).

    The store must be sorted by cell (cell_start from the last neighbour search). Under
    MPI only the rank's own particles count (owner[k] == rank); an empty owner array means
    all of them.
    """
    check_owner = owner.shape[0] > 0
    inv_h2 = inv_h * inv_h
    support2 = support * support
    nf = values.shape[0]
    for p in prange(px.shape[0]):
        for j in range(2 + nf):
            sums[p, j] = 0.0
        cx = int((px[p] - origin_x) * inv_cell_x)
        cy = int((py[p] - origin_y) * inv_cell_y)
        for oy in range(-CELL_REACH, CELL_REACH + 1):
            gy = cy + oy
            if period_y > 0.0:
                gy %= ny
            elif gy < 0 or gy >= ny:
                continue
            for ox in range(-CELL_REACH, CELL_REACH + 1):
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
                    w = vol[k] * w_value(r2**0.5 * inv_h, inv_h2)
                    sums[p, 0] += w
                    if phase[k] == signal_phase:
                        sums[p, 1] += w
                    for j in range(nf):
                        sums[p, 2 + j] += w * values[j, k]
