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
wherever it lies.

Beyond the end of a body (a particle whose nearest point of the polyline is one of its two
ends, e.g. round a nozzle's lip) that rule would show both sides' ghost layers, which lie
on the other side's fluid: its summation density (Eq. 6) would count that space twice
(+21 % at the end of a lip of half a spacing). There a particle on side s of the end
segment's line sees a wall particle w of the body only if w serves side s and stands for
space that no fluid particle it sees fills: the lip itself (w less than thickness / 2
beyond the mid-line) or the shadow of the body (the segment from the particle to w's own
position crosses the mid-line, where it hides the other side's fluid). On the line itself
nothing is in its shadow: it sees the lip, as side +1's layers there.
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


@njit(inline="always", cache=True)
def end_side(px, py, b, seg, seg_start):
    """For a point beyond an end of body b (its nearest point of the polyline is the
    polyline's first or last point): +1 left of that end segment's line, -1 right, 2 on it;
    0 for every other point."""
    best = np.inf
    near = seg_start[b]
    t_near = 0.5
    for s in range(seg_start[b], seg_start[b + 1]):
        ax, ay = seg[s, 0], seg[s, 1]
        tx, ty = seg[s, 2] - ax, seg[s, 3] - ay
        t = ((px - ax) * tx + (py - ay) * ty) / (tx * tx + ty * ty)
        tc = min(max(t, 0.0), 1.0)
        d2 = (px - ax - tc * tx) ** 2 + (py - ay - tc * ty) ** 2
        if d2 < best:
            best = d2
            near = s
            t_near = t
    if not ((near == seg_start[b] and t_near < 0.0) or (near == seg_start[b + 1] - 1
                                                          and t_near > 1.0)):  # fmt: skip
        return 0
    o = orientation(seg[near, 0], seg[near, 1], seg[near, 2], seg[near, 3], px, py)
    return 1 if o > 0.0 else (-1 if o < 0.0 else 2)


@njit(inline="always", cache=True)
def hidden_beyond_end(px, py, s_p, w, qx, qy, body, side, seg, seg_start, half_thickness):
    """Whether a particle at p beyond an end of body[w] (on side s_p, end_side) does not see
    the body's wall particle w at q (w's own position, minimum image; module doc)."""
    if side[w] != (1 if s_p == 2 else s_p):
        return True  # the other side's (on the line: side -1's, whose lip layer is side +1's)
    b = body[w]
    best = np.inf
    depth = 0.0
    for s in range(seg_start[b], seg_start[b + 1]):
        ax, ay = seg[s, 0], seg[s, 1]
        tx, ty = seg[s, 2] - ax, seg[s, 3] - ay
        length2 = tx * tx + ty * ty
        t = min(max(((qx - ax) * tx + (qy - ay) * ty) / length2, 0.0), 1.0)
        d2 = (qx - ax - t * tx) ** 2 + (qy - ay - t * ty) ** 2
        if d2 < best:
            best = d2
            # depth of w beyond the mid-line, away from the side it serves
            depth = -side[w] * orientation(ax, ay, seg[s, 2], seg[s, 3], qx, qy) / length2**0.5
    if depth <= half_thickness[b] * (1.0 + 1e-9):
        return False  # inside the lip, its faces included (a lip of half a spacing has its
        # first layer on the far face)
    return not crosses_body(px, py, qx, qy, seg[seg_start[b] : seg_start[b + 1]])


@njit(inline="always", cache=True)
def pair_hidden(i, k, x, y, body, side, seg, seg_start, half_thickness, period_x, period_y):
    """Whether a body hides the pair (i, k); the same for (k, i) (module doc)."""
    kx = x[i] - wrap_delta(x[i] - x[k], period_x)
    ky = y[i] - wrap_delta(y[i] - y[k], period_y)
    beyond = False
    hidden = False
    if body[k] >= 0 and body[i] != body[k]:
        s_i = end_side(x[i], y[i], body[k], seg, seg_start)
        if s_i != 0:
            beyond = True
            hidden = hidden_beyond_end(x[i], y[i], s_i, k, kx, ky, body, side, seg, seg_start,
                                       half_thickness)  # fmt: skip
    if body[i] >= 0 and body[k] != body[i]:
        s_k = end_side(kx, ky, body[i], seg, seg_start)
        if s_k != 0:
            beyond = True
            hidden = hidden or hidden_beyond_end(
                kx, ky, s_k, i, x[i], y[i], body, side, seg, seg_start, half_thickness
            )
    if beyond:
        return hidden
    px, py = seen_at(i, x, y, body, side, seg, seg_start, half_thickness)
    qx, qy = seen_at(k, x, y, body, side, seg, seg_start, half_thickness)
    qx = px - wrap_delta(px - qx, period_x)
    qy = py - wrap_delta(py - qy, period_y)
    return crosses_body(px, py, qx, qy, seg)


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
        kept = 0
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            if not pair_hidden(
                i, k, x, y, body, side, seg, seg_start, half_thickness, period_x, period_y
            ):
                nbr[i, kept] = k
                kept += 1
        nbr_count[i] = kept
