"""Halo selection of a domain decomposition: which of a rank's particles each peer needs
as copies (parallel/domain_sync.py calls it at every build of the neighbour lists, twice:
to send the copies and, after the sort, to index them).

One pass over the rank's particles finds the band near the box's edges and each band
particle's reach (longer in the deep zones, parallel/deep_halo.py); a second tests the
band against each peer's box. In numba because the numpy version spent most of its time in
the fixed cost of its many small array operations: 0.24 ms a call on a rank of the case D
demo (4 600 particles, 7 zones), most of it the zone test.
"""

import numpy as np
from numba import njit

from .cells import wrap_delta


@njit(inline="always", cache=True)
def axis_gap(a: float, b0: float, b1: float, period: float) -> float:
    """Distance from coordinate a to the interval [b0, b1] along one axis (nearest periodic
    image; period 0 means not periodic; an open box side may be infinite)."""
    if period == 0.0:
        return max(b0 - a, a - b1, 0.0)
    if b0 <= a <= b1:
        return 0.0
    return min((b0 - a) % period, (a - b1) % period)


@njit(cache=True)
def box_gap2(x, y, box, period_x, period_y, out):
    """out[i]: squared distance from point i to the box (x0, x1, y0, y1); 0 inside."""
    for i in range(x.shape[0]):
        gx = axis_gap(x[i], box[0], box[1], period_x)
        gy = axis_gap(y[i], box[2], box[3], period_y)
        out[i] = gx * gx + gy * gy


@njit(inline="always", cache=True)
def in_zone(x, y, zones, period_x, period_y) -> bool:
    """Whether (x, y) lies in one of the zones, rows (ox, oy, nx, ny, a_lo, a_hi, b_lo,
    b_hi): a = (p - o) . n and b = (p - o) . t with the tangent t = (-n_y, n_x)."""
    for z in range(zones.shape[0]):
        dx = wrap_delta(x - zones[z, 0], period_x)
        dy = wrap_delta(y - zones[z, 1], period_y)
        a = dx * zones[z, 2] + dy * zones[z, 3]
        b = dy * zones[z, 2] - dx * zones[z, 3]
        if zones[z, 4] <= a <= zones[z, 5] and zones[z, 6] <= b <= zones[z, 7]:
            return True
    return False


@njit(cache=True)
def halo_selection(x, y, own, box, reach, deep_reach, zones, peer_boxes, period_x, period_y):
    """(indices, start): the own particles that peer p needs, in index order, are
    indices[start[p]:start[p + 1]]: those closer than `reach` to its box, and those in a
    zone closer than `deep_reach` (>= reach; no zones: reach alone)."""
    band_reach = max(reach, deep_reach) if zones.shape[0] > 0 else reach
    n = x.shape[0]
    band = np.empty(n, dtype=np.int64)
    limit = np.empty(n)
    m = 0
    for i in range(n):
        if not own[i]:
            continue
        xi, yi = x[i], y[i]
        if (
            xi - box[0] < band_reach
            or box[1] - xi < band_reach
            or yi - box[2] < band_reach
            or box[3] - yi < band_reach
        ):
            band[m] = i
            deep = zones.shape[0] > 0 and in_zone(xi, yi, zones, period_x, period_y)
            r = deep_reach if deep else reach
            limit[m] = r * r
            m += 1
    peers = peer_boxes.shape[0]
    chosen = np.empty(peers * m, dtype=np.int64)
    start = np.zeros(peers + 1, dtype=np.int64)
    k = 0
    for p in range(peers):
        for j in range(m):
            i = band[j]
            gx = axis_gap(x[i], peer_boxes[p, 0], peer_boxes[p, 1], period_x)
            gy = axis_gap(y[i], peer_boxes[p, 2], peer_boxes[p, 3], period_y)
            if gx * gx + gy * gy < limit[j]:
                chosen[k] = i
                k += 1
        start[p + 1] = k
    return chosen[:k], start
