"""Visibility through thin walls: neighbour pairs that a wall body hides are dropped.

A thin wall body (models.WallBody: a mid-line polyline and a thickness) is thinner than the
two kernel supports that would keep its two sides apart, so the cell search finds pairs
across it. After the lists are built, the particles in cells within reach of a body have
every pair whose segment crosses a body's mid-line removed from their lists; every later
pass then runs unchanged on lists in which the two sides do not see each other.

A fluid (or ordinary wall) particle is seen at its position; a wall particle of a body, which
may lie on the far side of the mid-line (a ghost layer of a lip thinner than its support),
is seen at the point of the body's surface on the side it serves nearest to it:
  P_w = foot of w on the nearest segment + side_w (thickness / 2) n,
n the segment's left normal. So a wall particle serves, and is seen by, its side only,
wherever it lies, and a fluid particle beyond the end of a body sees both sides' walls.
"""

import numpy as np
from numba import njit, prange

from .cells import wrap_delta


@njit(inline="always", cache=True)
def orientation(ax, ay, bx, by, px, py):
    """Twice the signed area of (a, b, p): > 0 when p lies left of a -> b."""
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)


@njit(inline="always", cache=True)
def crosses_body(px, py, qx, qy, seg):
    """Whether the segment p-q crosses a body segment: p and q strictly on two sides of its
    line, and its ends not strictly on one side of p-q (a pair through the vertex shared by
    two segments of a polyline is caught by both)."""
    for s in range(seg.shape[0]):
        ax, ay, bx, by = seg[s, 0], seg[s, 1], seg[s, 2], seg[s, 3]
        if orientation(ax, ay, bx, by, px, py) * orientation(ax, ay, bx, by, qx, qy) >= 0.0:
            continue
        if orientation(px, py, qx, qy, ax, ay) * orientation(px, py, qx, qy, bx, by) <= 0.0:
            return True
    return False


@njit(inline="always", cache=True)
def seen_at(i, x, y, body, side, seg, seg_start, half_thickness):
    """Where particle i is seen by the crossing test: its position, or for a wall particle
    of a body the nearest point of the body's surface on the side it serves."""
    b = body[i]
    if b < 0:
        return x[i], y[i]
    best = np.inf
    fx = fy = nx = ny = 0.0
    for s in range(seg_start[b], seg_start[b + 1]):
        ax, ay = seg[s, 0], seg[s, 1]
        tx, ty = seg[s, 2] - ax, seg[s, 3] - ay
        length2 = tx * tx + ty * ty
        t = min(max(((x[i] - ax) * tx + (y[i] - ay) * ty) / length2, 0.0), 1.0)
        cx, cy = ax + t * tx, ay + t * ty
        d2 = (x[i] - cx) ** 2 + (y[i] - cy) ** 2
        if d2 < best:
            best = d2
            inv = 1.0 / length2**0.5
            fx, fy, nx, ny = cx, cy, -ty * inv, tx * inv
    offset = side[i] * half_thickness[b]
    return fx + offset * nx, fy + offset * ny


@njit(parallel=True, cache=True)
def drop_hidden_pairs(
    x, y, body, side, cell_of, near_cell, seg, seg_start, half_thickness,
    period_x, period_y, nbr, nbr_count,
):  # fmt: skip
    """Remove from the lists of the particles in cells marked near_cell every neighbour
    that a body hides (the pair's segment, minimum image, crosses a body's mid-line),
    keeping the order of the rest. Symmetric: the test of (a, b) and (b, a) is the same
    (under periodicity, for bodies that extend beyond a periodic side they meet by twice
    the support, as their two tests may use images one period apart)."""
    for i in prange(x.shape[0]):
        if not near_cell[cell_of[i]]:
            continue
        px, py = seen_at(i, x, y, body, side, seg, seg_start, half_thickness)
        kept = 0
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            qx, qy = seen_at(k, x, y, body, side, seg, seg_start, half_thickness)
            qx = px - wrap_delta(px - qx, period_x)
            qy = py - wrap_delta(py - qy, period_y)
            if not crosses_body(px, py, qx, qy, seg):
                nbr[i, kept] = k
                kept += 1
        nbr_count[i] = kept
