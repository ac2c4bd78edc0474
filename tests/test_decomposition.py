"""Recursive coordinate bisection: balance, ownership, halo distances and peers (no MPI)."""

import numpy as np
import pytest

from jetsph.parallel.decomposition import HISTOGRAM_BINS, bisect


def clustered_points(n: int, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Half the points in a dense blob (a jet-like load), half uniform in [0, 2] x [0, 1]."""
    rng = np.random.default_rng(seed)
    x = np.concatenate([rng.uniform(0, 2, n // 2), rng.normal(0.4, 0.05, n - n // 2) % 2.0])
    y = np.concatenate([rng.uniform(0, 1, n // 2), rng.normal(0.5, 0.05, n - n // 2) % 1.0])
    return x, y


BOUNDS = ((0.0, 2.0), (0.0, 1.0))


@pytest.mark.parametrize("ranks", [1, 2, 3, 5, 7, 16])
@pytest.mark.parametrize("method", ["rcb", "slabs"])
def test_boxes_hold_equal_counts_and_every_point_has_one_owner(ranks, method):
    x, y = clustered_points(40_000)
    d = bisect(x, y, ranks, BOUNDS, (2.0, 0.0), method=method)
    owner = d.owner_of(x, y)
    counts = np.bincount(owner, minlength=ranks)
    # The cut of a level is placed within one histogram bin's share of the box.
    spread = (counts.max() - counts.min()) / (x.size / ranks)
    print(f"{method} {ranks} ranks: counts {counts.min()}..{counts.max()}, spread {spread:.2e}")
    assert counts.sum() == x.size
    assert spread < 0.01 if ranks > 1 else spread == 0
    b = d.boxes[owner]
    inside = (b[:, 0] <= x) & (x <= b[:, 1]) & (b[:, 2] <= y) & (y <= b[:, 3])
    assert inside.all()
    if method == "slabs":
        assert np.all(np.isinf(d.boxes[:, 2:])), "slabs cut along x only"


def test_the_balance_is_as_fine_as_the_histogram():
    x, y = clustered_points(200_000, seed=5)
    d = bisect(x, y, 2, BOUNDS, (0.0, 0.0))
    counts = np.bincount(d.owner_of(x, y), minlength=2)
    # A linear split of one bin misplaces a fraction of that bin's count.
    bin_mean = x.size / HISTOGRAM_BINS
    print(f"imbalance {abs(counts[0] - counts[1]) / 2:.0f} particles, bin mean {bin_mean:.0f}")
    assert abs(counts[0] - counts[1]) / 2 < bin_mean


@pytest.mark.parametrize("ranks", [2, 3, 5])
def test_weighted_boxes_hold_equal_weights(ranks):
    """By cost (DomainSync's balance: cost) each particle weighs its rank's cost: the blob's
    particles weigh 3 here, the others 1, and the boxes share the weight, not the count."""
    x, y = clustered_points(40_000)
    weights = np.where(np.arange(x.size) >= x.size // 2, 3, 1).astype(np.int64)
    d = bisect(x, y, ranks, BOUNDS, (2.0, 0.0), weights=weights)
    owner = d.owner_of(x, y)
    share = np.bincount(owner, weights=weights, minlength=ranks)
    counts = np.bincount(owner, minlength=ranks)
    spread = (share.max() - share.min()) / (weights.sum() / ranks)
    print(f"{ranks} ranks: weights {share.min():.0f}..{share.max():.0f} (spread {spread:.2e}),"
          f" counts {counts.min()}..{counts.max()}")  # fmt: skip
    assert spread < 0.01
    assert counts.max() > 1.2 * counts.min()  # the counts are not what is balanced


def test_distance_to_a_box_takes_the_nearest_periodic_image():
    x, y = clustered_points(2_000)
    d = bisect(x, y, 4, BOUNDS, (2.0, 1.0))
    rng = np.random.default_rng(1)
    px, py = rng.uniform(0, 2, 300), rng.uniform(0, 1, 300)
    for r in range(4):
        x0, x1, y0, y1 = d.boxes[r]
        # Brute force: the distance to a dense sample of the box, over the 9 images.
        gx, gy = np.meshgrid(np.linspace(x0, x1, 61), np.linspace(y0, y1, 61))
        best = np.full(px.size, np.inf)
        for sx in (-2.0, 0.0, 2.0):
            for sy in (-1.0, 0.0, 1.0):
                dx = px[:, None] - (gx.ravel() + sx)
                dy = py[:, None] - (gy.ravel() + sy)
                best = np.minimum(best, (dx * dx + dy * dy).min(axis=1))
        sample = max(x1 - x0, y1 - y0) / 60
        err = np.abs(np.sqrt(d.gap2(r, px, py)) - np.sqrt(best)).max()
        assert err <= sample, f"box {r}: distance off by {err:.3g} (sample spacing {sample:.3g})"


def test_peers_include_every_rank_holding_a_neighbour():
    x, y = clustered_points(20_000)
    support = 0.06
    d = bisect(x, y, 7, BOUNDS, (2.0, 0.0))
    owner = d.owner_of(x, y)
    rng = np.random.default_rng(2)
    pick = rng.choice(x.size, 400, replace=False)
    for i in pick:
        dx = x - x[i]
        dx -= 2.0 * np.round(dx / 2.0)  # periodic in x only
        near = np.flatnonzero(dx * dx + (y - y[i]) ** 2 < support**2)
        needed = set(owner[near]) - {owner[i]}
        assert needed <= set(d.peers(int(owner[i]), support))
    for r in range(7):
        for s in d.peers(r, support):
            assert r in d.peers(s, support), "the peer relation is symmetric"


def test_an_unknown_method_is_named():
    with pytest.raises(ValueError, match="allowed: \\['rcb', 'slabs'\\]"):
        bisect(np.zeros(3), np.zeros(3), 2, BOUNDS, (0.0, 0.0), method="grid")


@pytest.mark.parametrize("side", [30, 150])
def test_halo_model_counts_the_copies_of_a_square_box_on_a_lattice(side):
    """H = 4 s sqrt(n) + pi s^2 against the lattice points within s of a box of side^2."""
    from jetsph.parallel.model import HaloModel

    s = 3.0
    grid = np.arange(-10, side + 10) + 0.5  # lattice points around the box [0, side]^2
    x, y = np.meshgrid(grid, grid)
    gx = np.maximum(np.maximum(-x, x - side), 0.0)
    gy = np.maximum(np.maximum(-y, y - side), 0.0)
    outside = (gx > 0) | (gy > 0)
    counted = np.count_nonzero(outside & (gx * gx + gy * gy < s * s))
    model = HaloModel(s, 1.0, 1.0, 8.0).halo_copies(side * side)
    print(f"box of {side}^2: {counted} lattice copies, model {model:.0f}")
    assert abs(model / counted - 1.0) < 0.03


def test_threads_per_rank_never_oversubscribe_the_node(monkeypatch, caplog):
    from jetsph.parallel import environment as env

    monkeypatch.delenv("JETSPH_THREADS", raising=False)
    monkeypatch.delenv("SLURM_CPUS_PER_TASK", raising=False)
    monkeypatch.setattr(env.os, "cpu_count", lambda: 16)
    monkeypatch.setattr(env.os, "sched_getaffinity", lambda pid: set(range(16)))
    monkeypatch.setenv("MPI_LOCALNRANKS", "4")
    assert env.threads_per_rank(8, 64) == 4  # 4 ranks x 4 threads = 16 cores
    assert "oversubscribe" in caplog.text
    assert env.threads_per_rank("auto", 64) == 4
    assert env.threads_per_rank(2, 64) == 2
    monkeypatch.setenv("JETSPH_THREADS", "3")
    assert env.threads_per_rank(1, 64) == 3  # the environment overrides the config
    monkeypatch.delenv("JETSPH_THREADS")
    monkeypatch.setenv("SLURM_CPUS_PER_TASK", "2")
    monkeypatch.setattr(env.os, "sched_getaffinity", lambda pid: {0, 1})  # srun bound it
    assert env.threads_per_rank("auto", 64) == 2
    monkeypatch.delenv("MPI_LOCALNRANKS")
    monkeypatch.delenv("SLURM_CPUS_PER_TASK")
    assert env.threads_per_rank(4, 2) == 2  # numba's pool caps a serial run too
