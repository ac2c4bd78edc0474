"""Recursive coordinate bisection (RCB) of the plane into one box per rank, by particle count.

The rank set is halved recursively; each half gets the part of its parent box on one side
of a cut, along the longer side of the box (or always along x for slabs), placed so that
the particle counts are in the ratio of the ranks. Counts come from histograms that the
ranks add (`add_counts`), so every rank computes the same tree from integer sums: the
decomposition is deterministic and needs no particle to move to be computed. Boxes tile
the plane: open directions reach to infinity on the outside, periodic ones span the period.

No MPI here (domain_sync.py has it); the halo selection runs in numba (kernels/halo.py).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..kernels.halo import box_gap2, halo_selection
from .deep_halo import DeepHalo

HISTOGRAM_BINS = 1024  # per cut: the count balance is within 1/1024 of a box per level
METHODS = ("rcb", "slabs")
NO_ZONES = np.zeros((0, 8))


@dataclass(frozen=True)
class Decomposition:
    """The boxes of the ranks, (x0, x1, y0, y1) each, and the bisection tree that finds the
    box of a point: node k cuts `axis[k]` at `cut[k]`, below goes to `left[k]`; a leaf has
    axis -1 and names its rank."""

    boxes: np.ndarray  # (ranks, 4)
    periods: tuple[float, float]  # 0.0 where not periodic
    axis: np.ndarray
    cut: np.ndarray
    left: np.ndarray
    right: np.ndarray
    rank: np.ndarray

    @property
    def size(self) -> int:
        return self.boxes.shape[0]

    def owner_of(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The rank whose box holds each point (walks the tree one level at a time)."""
        node = np.zeros(x.shape[0], dtype=np.int64)
        coords = (x, y)
        while True:
            axis = self.axis[node]
            inner = np.flatnonzero(axis >= 0)
            if inner.size == 0:
                return self.rank[node].astype(np.int32)
            at = node[inner]
            coord = np.where(axis[inner] == 0, coords[0][inner], coords[1][inner])
            node[inner] = np.where(coord < self.cut[at], self.left[at], self.right[at])

    def gap2(self, r: int, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Squared distance from each point to box r (nearest periodic image; 0 inside)."""
        out = np.empty(np.shape(x))
        box_gap2(x, y, self.boxes[r], self.periods[0], self.periods[1], out)
        return out

    def halo_sends(
        self,
        r: int,
        peers: list[int],
        x: np.ndarray,
        y: np.ndarray,
        own: np.ndarray,
        reach: float,
        deep: DeepHalo | None = None,
    ) -> dict[int, np.ndarray]:
        """The indices of the own points (x, y) of box r that each peer needs as copies, in
        index order: those within `reach` of its box and, in the deep zones, those within
        the deep reach (kernels/halo.py)."""
        zones = deep.table() if deep is not None else NO_ZONES
        chosen, start = halo_selection(
            x, y, own, self.boxes[r], reach, deep.reach if deep is not None else reach, zones,
            self.boxes[peers].reshape(-1, 4), self.periods[0], self.periods[1],
        )  # fmt: skip
        return {p: chosen[start[k] : start[k + 1]] for k, p in enumerate(peers)}

    def peers(self, r: int, reach: float) -> list[int]:
        """The other ranks whose boxes come closer than `reach` to box r (halo partners)."""
        out = []
        a = self.boxes[r]
        for s in range(self.size):
            if s == r:
                continue
            b = self.boxes[s]
            gx = _interval_gap(a[0], a[1], b[0], b[1], self.periods[0])
            gy = _interval_gap(a[2], a[3], b[2], b[3], self.periods[1])
            if gx * gx + gy * gy < reach * reach:
                out.append(s)
        return out


def _interval_gap(a0: float, a1: float, b0: float, b1: float, period: float) -> float:
    """Distance between two intervals along one axis (nearest periodic image)."""
    shifts = (0.0,) if period == 0.0 else (-period, 0.0, period)
    return min(max(b0 + s - a1, a0 - b1 - s, 0.0) for s in shifts)


def bisect(
    x: np.ndarray,
    y: np.ndarray,
    ranks: int,
    bounds: tuple[tuple[float, float], tuple[float, float]],
    periods: tuple[float, float],
    add_counts: Callable[[np.ndarray], np.ndarray] = lambda counts: counts,
    method: str = "rcb",
    weights: np.ndarray | None = None,
) -> Decomposition:
    """Decompose into `ranks` boxes holding equal shares of the particles at (x, y), or of
    their integer `weights` (a cost per particle; None: 1 each).

    bounds: the extent of the particles per axis (the cuts are placed inside it; the outer
    boxes reach beyond it in open directions). Every rank calls this with its own particles
    and the same other arguments; `add_counts` sums an integer array over the ranks (the
    identity when one process holds all particles).
    """
    if method not in METHODS:
        raise ValueError(f"decomposition method {method!r}; allowed: {list(METHODS)}")
    nodes: list[list] = []  # axis, cut, left, right, rank
    boxes = np.zeros((ranks, 4))
    coords = (x, y)

    def outer(axis: int) -> tuple[float, float]:
        if periods[axis] > 0.0:
            return bounds[axis]
        return -np.inf, np.inf

    def build(first: int, count: int, box: list[float], member: np.ndarray) -> int:
        k = len(nodes)
        nodes.append([-1, 0.0, -1, -1, first])
        if count == 1:
            boxes[first] = box
            return k
        lo = [max(box[0], bounds[0][0]), max(box[2], bounds[1][0])]
        hi = [min(box[1], bounds[0][1]), min(box[3], bounds[1][1])]
        axis = 0 if method == "slabs" or hi[0] - lo[0] >= hi[1] - lo[1] else 1
        values = coords[axis][member]
        w = None if weights is None else weights[member]
        hist, edges = np.histogram(
            values, bins=HISTOGRAM_BINS, range=(lo[axis], hi[axis]), weights=w
        )
        # integers (weights too: float64 sums of integers are exact below 2^53), so that the
        # ranks' added histograms, and with them the cuts, are the same on every rank
        hist = add_counts(np.rint(hist).astype(np.int64))
        n_left = count // 2
        cut = _quantile_cut(hist, edges, n_left / count)
        nodes[k][:2] = [axis, cut]
        below = values < cut
        left_box, right_box = list(box), list(box)
        left_box[2 * axis + 1] = cut
        right_box[2 * axis] = cut
        nodes[k][2] = build(first, n_left, left_box, member[below])
        nodes[k][3] = build(first + n_left, count - n_left, right_box, member[~below])
        return k

    start = [*outer(0), *outer(1)]
    build(0, ranks, start, np.arange(x.shape[0]))
    table = np.array(nodes, dtype=np.float64).reshape(-1, 5)
    return Decomposition(
        boxes=boxes, periods=tuple(periods),
        axis=table[:, 0].astype(np.int64), cut=table[:, 1],
        left=table[:, 2].astype(np.int64), right=table[:, 3].astype(np.int64),
        rank=table[:, 4].astype(np.int64),
    )  # fmt: skip


def _quantile_cut(hist: np.ndarray, edges: np.ndarray, fraction: float) -> float:
    """The coordinate below which `fraction` of the histogram's count lies (linear within a
    bin); the middle of the range for an empty histogram."""
    total = int(hist.sum())
    if total == 0:
        return 0.5 * (edges[0] + edges[-1])
    target = fraction * total
    cumulative = np.cumsum(hist)
    b = int(np.searchsorted(cumulative, target))
    before = cumulative[b - 1] if b > 0 else 0
    inside = (target - before) / hist[b] if hist[b] > 0 else 0.0
    return float(edges[b] + inside * (edges[b + 1] - edges[b]))
