"""Verification of the cell-linked neighbour search against brute force.

NeighbourSearch.update sorts the store by cell, so every comparison is made on the sorted
positions; the field m carries each particle's original index through the permutation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from jetsph.bench import bench_config
from jetsph.domain import CellGrid, Domain
from jetsph.kernels.cells import CELL_REACH
from jetsph.kernels.quintic import SUPPORT_RADIUS
from jetsph.neighbours import INITIAL_CAPACITY, REFERENCE_FIELDS, NeighbourSearch
from jetsph.particles import CORE_FIELDS, ParticleStore
from jetsph.scenes import simulation

H = 0.031  # support 0.093: cells of 0.0933 (periodic x, L = 1.4), 0.1 (L = 0.8), 0.093


def make_store(x: np.ndarray, y: np.ndarray) -> ParticleStore:
    store = ParticleStore(len(x), CORE_FIELDS)
    store.load({"x": x, "y": y, "m": np.arange(len(x), dtype=float), "u": np.sin(x + 2 * y)})
    return store


def wrap(d: np.ndarray, period: float) -> np.ndarray:
    """Minimum image, the same floating-point operations as kernels.cells.wrap_delta."""
    if period <= 0.0:
        return d
    half = 0.5 * period
    return np.where(d > half, d - period, np.where(d < -half, d + period, d))


def brute_force(x, y, period_x, period_y, support) -> list[np.ndarray]:
    """Sorted neighbour indices of every particle, O(N^2), self excluded."""
    support2 = support * support
    out = []
    for i in range(len(x)):
        dx = wrap(x[i] - x, period_x)
        dy = wrap(y[i] - y, period_y)
        hit = dx * dx + dy * dy < support2
        hit[i] = False
        out.append(np.flatnonzero(hit))
    return out


def domains() -> dict[str, Domain]:
    return {
        "periodic": Domain((0.0, 0.0), (1.4, 0.8), (True, True)),
        "periodic-x": Domain((-0.3, 0.1), (1.1, 0.7), (True, False), margin=3 * H),
        "closed": Domain((-0.5, 0.2), (0.4, 0.9), (False, False), margin=3 * H),
    }


def particle_set(domain: Domain, grid: CellGrid, seed: int, cluster: bool) -> tuple:
    """Random particles in the grid's region plus particles exactly on cell boundaries and
    corners and, in periodic directions, at the seams (lo, one ulp inside hi, and hi itself,
    which kick_drift's wrap can return for a coordinate of -1e-20)."""
    rng = np.random.default_rng(seed)
    lo = [domain.lo[a] if domain.periodic[a] else grid.origin[a] for a in range(2)]
    hi = [
        domain.hi[a] if domain.periodic[a] else grid.origin[a] + grid.shape[a] * grid.cell[a]
        for a in range(2)
    ]
    n = 500
    x = rng.uniform(lo[0], hi[0], n)
    y = rng.uniform(lo[1], hi[1], n)
    # Cell boundaries and corners (the last boundary of a periodic axis is its seam).
    bx = grid.origin[0] + np.arange(grid.shape[0] + 1) * grid.cell[0]
    by = grid.origin[1] + np.arange(grid.shape[1] + 1) * grid.cell[1]
    bx = bx[bx < hi[0]] if domain.periodic[0] else bx[:-1]
    by = by[by < hi[1]] if domain.periodic[1] else by[:-1]
    X, Y = np.meshgrid(bx, by)
    x = np.concatenate([x, X.ravel(), bx, rng.uniform(lo[0], hi[0], len(by))])
    y = np.concatenate([y, Y.ravel(), rng.uniform(lo[1], hi[1], len(bx)), by])
    # Seams: pairs straddling them must be found through the periodic image.
    for axis in (0, 1):
        if not domain.periodic[axis]:
            continue
        seam = [lo[axis], np.nextafter(hi[axis], lo[axis]), hi[axis], lo[axis] + 1e-9 * H]
        seam += list(hi[axis] - rng.uniform(0.0, 0.5 * H, 6))
        seam += list(lo[axis] + rng.uniform(0.0, 0.5 * H, 6))
        other = rng.uniform(lo[1 - axis], hi[1 - axis], len(seam))
        sx, sy = (seam, other) if axis == 0 else (other, seam)
        x = np.concatenate([x, sx])
        y = np.concatenate([y, sy])
    if cluster:
        # 150 particles within 0.3 support of one point: each has >= 149 neighbours, far
        # above the initial stride of 40, so the stride must grow.
        c = (lo[0] + 0.5 * (hi[0] - lo[0]), lo[1] + 0.5 * (hi[1] - lo[1]))
        rad = 0.3 * SUPPORT_RADIUS * H * np.sqrt(rng.uniform(0.0, 1.0, 150))
        ang = rng.uniform(0.0, 2.0 * np.pi, 150)
        x = np.concatenate([x, c[0] + rad * np.cos(ang)])
        y = np.concatenate([y, c[1] + rad * np.sin(ang)])
    # Shuffle so that the sort has real work to do.
    perm = rng.permutation(len(x))
    return x[perm], y[perm]


CASES = [(name, seed, cluster) for name in domains() for seed, cluster in ((1, False), (2, True))]


@pytest.mark.parametrize(("name", "seed", "cluster"), CASES)
def test_lists_equal_brute_force(name, seed, cluster):
    domain = domains()[name]
    search = NeighbourSearch(domain, H, 0)  # sized below, once the set is known
    x0, y0 = particle_set(domain, search.grid, seed, cluster)
    n = len(x0)
    search = NeighbourSearch(domain, H, n)
    assert search.nbr.shape[1] == INITIAL_CAPACITY
    store = make_store(x0, y0)
    search.update(store)
    x, y = store["x"], store["y"]
    # The store was permuted consistently: slot k holds particle m[k] of the input.
    ids = store["m"].astype(np.int64)
    assert np.array_equal(np.sort(ids), np.arange(n))
    assert np.array_equal(x, x0[ids]) and np.array_equal(y, y0[ids])
    assert np.array_equal(store["u"], np.sin(x0 + 2 * y0)[ids])

    expected = brute_force(x, y, search.period_x, search.period_y, search.support)
    mismatched = []
    for i in range(n):
        got = np.sort(search.nbr[i, : search.nbr_count[i]])  # duplicates would show here
        if not np.array_equal(got, expected[i]):
            mismatched.append(i)
    counts = np.array([len(e) for e in expected])
    print(
        f"{name}, seed {seed}: {n} particles, neighbours {counts.min()}..{counts.max()}, "
        f"stride {search.nbr.shape[1]}, {len(mismatched)} lists differ from brute force"
    )
    assert not mismatched, f"particles {mismatched[:10]} differ from brute force"
    assert np.array_equal(search.nbr_count, counts)
    if cluster:
        assert counts.max() >= 149
        assert search.nbr.shape[1] >= counts.max() > INITIAL_CAPACITY
    # Symmetry of the relation, a consequence of the above but cheap to state.
    pairs = {(i, int(k)) for i in range(n) for k in search.nbr[i, : search.nbr_count[i]]}
    assert all((k, i) in pairs for i, k in pairs)


@pytest.mark.parametrize("name", list(domains()))
def test_sort_is_stable_and_idempotent(name):
    domain = domains()[name]
    grid = CellGrid.for_domain(domain, SUPPORT_RADIUS * H)
    x0, y0 = particle_set(domain, grid, 7, False)
    n = len(x0)
    search = NeighbourSearch(domain, H, n)
    store = make_store(x0, y0)
    search.update(store)
    cell = search.cell_of.copy()
    ids = store["m"].astype(np.int64)
    # Cells are non-decreasing over the slots, and cell_start delimits them.
    assert np.all(np.diff(cell) >= 0)
    starts = search.cell_start
    assert starts[0] == 0 and starts[-1] == n
    for c in np.unique(cell):
        assert np.all(cell[starts[c] : starts[c + 1]] == c)
    # Each slot's cell is where its (sorted) position falls, clipped to the grid.
    cx = np.clip(np.floor((store["x"] - grid.origin[0]) / grid.cell[0]), 0, grid.shape[0] - 1)
    cy = np.clip(np.floor((store["y"] - grid.origin[1]) / grid.cell[1]), 0, grid.shape[1] - 1)
    # floor((x - o) / c) here and the kernel's floor((x - o) * (1 / c)) may differ by one
    # cell for a particle on a cell boundary, which lies on the closure of both cells.
    off_x = np.abs(cx - cell % grid.shape[0])
    off_y = np.abs(cy - cell // grid.shape[0])
    on_boundary = np.count_nonzero(off_x + off_y)
    print(f"{name}: {n} particles, {len(np.unique(cell))} cells, {on_boundary} binned across")
    assert np.all(off_x <= 1) and np.all(off_y <= 1)
    for off, coord, a in ((off_x, store["x"], 0), (off_y, store["y"], 1)):
        t = (coord[off > 0] - grid.origin[a]) / grid.cell[a]
        assert np.all(np.abs(t - np.round(t)) < 1e-9)  # only particles on a boundary
    # Stability: inside each cell the original order is kept.
    same_cell = cell[1:] == cell[:-1]
    assert np.all(ids[1:][same_cell] > ids[:-1][same_cell])
    # A second update is the identity permutation and leaves everything unchanged.
    before = {k: store[k].copy() for k in store.state_fields}
    nbr, count = search.nbr.copy(), search.nbr_count.copy()
    search.update(store)
    assert np.array_equal(search.order, np.arange(n))
    assert np.array_equal(search.cell_of, cell)
    for k, arr in before.items():
        assert np.array_equal(store[k], arr), k
    assert np.array_equal(search.nbr_count, count)
    for i in range(n):
        assert np.array_equal(search.nbr[i, : count[i]], nbr[i, : count[i]])


@pytest.mark.parametrize("axis", [0, 1])
def test_short_periodic_length_is_refused(axis):
    support = SUPPORT_RADIUS * H
    hi = [1.0, 1.0]
    hi[axis] = 2.9 * support
    domain = Domain((0.0, 0.0), tuple(hi), (True, True))
    with pytest.raises(ValueError, match=f"along {'xy'[axis]}"):
        CellGrid.for_domain(domain, support)
    with pytest.raises(ValueError, match=f"along {'xy'[axis]}"):
        NeighbourSearch(domain, H, 10)
    # The other axis, and a non-periodic short axis, are fine.
    CellGrid.for_domain(Domain((0.0, 0.0), tuple(hi), (axis == 1, axis == 0)), support)
    CellGrid.for_domain(Domain((0.0, 0.0), (3.01 * support, 3.01 * support), (True, True)), support)


def test_exactly_three_supports_is_accepted():
    """Taylor-Green with particles_across = 9 (the schema minimum) and length 0.3 has a
    period of exactly three supports (9 dx = 3 * 3 dx), which the grid should accept."""
    length, n = 0.3, 9
    dx = length / n
    domain = Domain((0.0, 0.0), (length, length), (True, True))
    grid = CellGrid.for_domain(domain, SUPPORT_RADIUS * dx)
    assert grid.shape == (3 * CELL_REACH, 3 * CELL_REACH)


def test_pair_just_inside_support_on_cell_boundaries():
    """Regression: with cells exactly one support wide, a on a cell boundary binned below
    it and b one support further on binned above the next boundary were two cells apart,
    though (x_a - x_b)^2 < support^2. Non-periodic cells are now a hair wider."""
    h = 0.01
    domain = Domain((-0.5, 0.2), (0.4, 0.9), (False, False), margin=3 * h)
    x = np.array([-0.23000000000000007, -0.2000000000000001])
    y = np.array([0.5, 0.5])
    search = NeighbourSearch(domain, h, 2)
    store = make_store(x, y)
    search.update(store)
    d = store["x"][0] - store["x"][1]
    assert d * d < search.support**2  # within the support, by the kernel's own test
    print(f"distance {abs(d)!r}, support {search.support!r}, cells {search.cell_of}")
    assert list(search.nbr_count) == [1, 1]


@pytest.mark.parametrize("extra", [0, 1, 2])
def test_a_particle_with_exactly_a_full_stride(extra):
    """Regression: a particle with exactly `capacity` neighbours, scanned before further
    candidates that are not neighbours, used to keep a list whose last entry had been
    overwritten by the compaction's scratch write. A full stride must grow as well."""
    rng = np.random.default_rng(extra)
    capacity = 12
    support = SUPPORT_RADIUS * H
    # particle 0 at the centre, capacity - 1 + extra neighbours on a ring at 0.95 support
    # (each ring particle sees only a few others, so particle 0 has the largest count), and
    # candidates outside the support all around it (rejected: the scratch writes)
    n_in = capacity - 1 + extra
    ang = np.linspace(0.0, 2 * np.pi, n_in, endpoint=False) + 0.1
    ang_out = np.linspace(0.0, 2 * np.pi, 8, endpoint=False) + rng.uniform(0, 0.5)
    rad_out = support * rng.uniform(1.02, 1.1, 8)
    x = np.concatenate([[0.5], 0.5 + 0.95 * support * np.cos(ang), 0.5 + rad_out * np.cos(ang_out)])
    y = np.concatenate([[0.5], 0.5 + 0.95 * support * np.sin(ang), 0.5 + rad_out * np.sin(ang_out)])
    domain = Domain((0.0, 0.0), (1.0, 1.0), (False, False), margin=3 * H)
    search = NeighbourSearch(domain, H, len(x), capacity=capacity)
    store = make_store(x, y)
    search.update(store)
    expected = brute_force(store["x"], store["y"], 0.0, 0.0, SUPPORT_RADIUS * H)
    for i, want in enumerate(expected):
        got = np.sort(search.nbr[i, : search.nbr_count[i]])
        np.testing.assert_array_equal(got, want)
    assert search.nbr.shape[1] > search.nbr_count.max()


SKIN = 0.5 * H  # the default's skin in particle spacings (h = dx) times h


def reference_store(x: np.ndarray, y: np.ndarray) -> ParticleStore:
    store = ParticleStore(len(x), (*CORE_FIELDS, *REFERENCE_FIELDS))
    store.load({"x": x, "y": y, "x_ref": x, "y_ref": y, "gid": np.arange(len(x))})
    return store


@pytest.mark.parametrize(("name", "seed", "cluster"), CASES)
@pytest.mark.parametrize("offsets", [False, True])
def test_lists_kept_across_steps_equal_brute_force(name, seed, cluster, offsets):
    """With a skin: after moves of up to half of it the lists, filtered from the last
    build's candidates, are the pairs within the support now, in the candidates' order;
    a larger move makes a build due."""
    domain = domains()[name]
    grid = CellGrid.for_domain(domain, SUPPORT_RADIUS * H)
    x0, y0 = particle_set(domain, grid, seed, cluster)
    n = len(x0)
    search = NeighbourSearch(domain, H, n, skin=SKIN, offsets=offsets)
    store = reference_store(x0, y0)
    assert search.build_due(store)  # nothing built yet
    search.update(store)
    rng = np.random.default_rng(seed + 10)
    lo = np.array(grid.origin)
    hi = lo + np.array(grid.shape) * np.array(grid.cell)
    for move in range(3):
        # every particle moves by up to half the skin (kept in the grid; periodic: wrapped)
        r = 0.5 * SKIN * (1.0 - 1e-3) * np.sqrt(rng.uniform(0.0, 1.0, n))
        a = rng.uniform(0.0, 2.0 * np.pi, n)
        x = store["x_ref"] + r * np.cos(a)
        y = store["y_ref"] + r * np.sin(a)
        for axis, c in ((0, x), (1, y)):
            if domain.periodic[axis]:
                c[:] = domain.lo[axis] + np.mod(c - domain.lo[axis], domain.period(axis))
            else:
                c[:] = np.clip(c, lo[axis], np.nextafter(hi[axis], lo[axis]))
        store["x"][:], store["y"][:] = x, y
        assert not search.build_due(store), "a build is due after moves of under half the skin"
        search.refresh(store)
        expected = brute_force(x, y, search.period_x, search.period_y, search.support)
        wrong = 0
        for i in range(n):
            got = search.nbr[i, : search.nbr_count[i]]
            cand = list(search.candidates[i, : search.candidate_count[i]])
            in_order = np.all(np.diff([cand.index(k) for k in got]) > 0)
            wrong += not (np.array_equal(np.sort(got), expected[i]) and in_order)
        print(f"{name}, seed {seed}, move {move}: {wrong} of {n} lists wrong")
        assert wrong == 0
    store["x"][0] = store["x_ref"][0] + 0.51 * SKIN  # one particle past half the skin
    assert search.build_due(store)


@pytest.mark.parametrize(("scene", "steps"), [("square_droplet", 300), ("taylor_green", 100)])
def test_lists_kept_across_steps_change_a_run_by_round_off_only(scene, steps, tmp_path):
    """The same run with lists built every step and with the default skin: the same pairs
    in another order, so the states differ by round-off alone (the droplet at rest builds
    once; the vortex rebuilds every few steps, and is compared before its particle noise
    amplifies round-off: by e every ~4 steps after step ~100 at 60 across)."""
    states, builds = [], []
    for skin in (0.0, 0.5):

        def edit(config, skin=skin):
            config["run"]["neighbour_skin"] = skin
            return config

        sim = simulation(bench_config(scene, 20, 1, str(tmp_path / f"s{skin}"), edit))
        sim.advance_to(math.inf, max_steps=steps)
        order = np.argsort(sim.store["gid"])
        states.append({k: sim.store[k][order].copy() for k in ("x", "y", "u", "v", "p")})
        builds.append(sim.stepper.search.builds)
        stiffness = float(np.max(sim.phases.rho0 * sim.phases.sound_speed**2))
    a, b = states
    speed = np.hypot(a["u"], a["v"]).max()
    scale = {"x": np.abs(a["x"]).max(), "y": np.abs(a["y"]).max(), "u": speed, "v": speed}
    scale["p"] = stiffness  # rho0 c^2: the pressure of a unit density error
    worst = {k: np.abs(b[k] - a[k]).max() / scale[k] for k in a}
    print(f"{scene}: builds {builds[0]} and {builds[1]} in {steps} steps; differences", worst)
    assert builds[1] < builds[0]
    assert max(worst.values()) < 1e-9


@pytest.mark.parametrize(("scene", "steps"), [("square_droplet", 100), ("taylor_green", 100)])
def test_candidates_as_offsets_change_a_run_not_at_all(scene, steps, tmp_path):
    """run.neighbour_candidates 'offsets' stores the same candidates in the same order as
    'slots', 2 B instead of 4 each: the run is bitwise the same, in less memory."""
    states, sizes = [], []
    for how in ("slots", "offsets"):

        def edit(config, how=how):
            config["run"]["neighbour_candidates"] = how
            return config

        sim = simulation(bench_config(scene, 20, 1, str(tmp_path / how), edit))
        sim.advance_to(math.inf, max_steps=steps)
        order = np.argsort(sim.store["gid"])
        states.append({k: sim.store[k][order].copy() for k in ("x", "y", "u", "v", "p")})
        sizes.append(sim.stepper.search.nbytes() / sim.store.n)
    print(f"{scene}: neighbour arrays {sizes[0]:.0f} B (slots), {sizes[1]:.0f} B (offsets)")
    for k in states[0]:
        np.testing.assert_array_equal(states[0][k], states[1][k], err_msg=k)
    assert sizes[1] < sizes[0]


@pytest.mark.parametrize("skin", [0.0, SKIN])
def test_strides_follow_the_counts_and_the_lists_stay_exact(skin):
    """The strides are fitted to the counts at each build (and filter): cut back from the
    initial 40 on a lattice, grown for a cluster, cut back when it disperses; the lists
    equal brute force at every stage and every stride stays within its bounds."""
    from jetsph.neighbours import GROWTH, SHRINK

    domain = domains()["periodic"]
    # a lattice that fits the periods (45 x 26, spacings within 1 % of H)
    gx, gy = np.meshgrid(np.arange(45) * (1.4 / 45), np.arange(26) * (0.8 / 26))
    lattice = (gx.ravel(), gy.ravel())
    rng = np.random.default_rng(5)
    c = rng.uniform(0.2, 0.6, size=(60, 2)) * 0.3 * SUPPORT_RADIUS * H
    clustered = (lattice[0].copy(), lattice[1].copy())
    clustered[0][:60], clustered[1][:60] = 0.7 + c[:, 0], 0.4 + c[:, 1]
    search = NeighbourSearch(domain, H, lattice[0].size, skin=skin)
    specs = CORE_FIELDS + (REFERENCE_FIELDS if skin > 0.0 else ())
    strides = []
    for x0, y0 in (lattice, clustered, lattice):
        store = ParticleStore(x0.size, specs)
        store.load({"x": x0, "y": y0})
        search.set_reference(store)
        search.update(store)
        x, y = store["x"], store["y"]
        expected = brute_force(x, y, search.period_x, search.period_y, search.support)
        wrong = sum(
            not np.array_equal(np.sort(search.nbr[i, : search.nbr_count[i]]), e)
            for i, e in enumerate(expected)
        )
        most = int(search.nbr_count.max())
        strides.append((most, search.nbr.shape[1], search.candidates.shape[1]))
        assert wrong == 0
        cand = int(search.candidate_count.max())
        for count, stride in ((most, search.nbr.shape[1]), (cand, search.candidates.shape[1])):
            assert count < stride <= SHRINK * (int(count * GROWTH) + 1)
    print(f"skin {skin / H:.1f} h: (largest count, stride, candidates' stride) {strides}")
    assert strides[0][1] < INITIAL_CAPACITY < strides[1][1]
    assert strides[2][1] < strides[1][1]


def test_candidate_offsets_widen_for_a_wide_store_and_narrow_after():
    """The Verlet candidates are stored as offsets from their particle's slot, 16 bits wide
    while every offset fits: a lattice 10 000 spacings wide puts two rows of cells 35 000
    slots apart, so the build widens them to 32 bits (and builds again); a narrow lattice
    after it narrows them back. The candidates' slots and the filtered lists equal those
    of a k-d tree at each stage."""
    from scipy.spatial import cKDTree

    width, rows = 10_000, 8
    domain = Domain((0.0, 0.0), (width * H, rows * H), (False, False), margin=3 * H)
    rng = np.random.default_rng(11)

    def lattice(columns: int) -> tuple[np.ndarray, np.ndarray]:
        gx, gy = np.meshgrid((np.arange(columns) + 0.5) * H, (np.arange(rows) + 0.5) * H)
        jitter = rng.uniform(-0.1 * H, 0.1 * H, size=(2, gx.size))  # no pair at a radius
        return gx.ravel() + jitter[0], gy.ravel() + jitter[1]

    skin = 0.5 * H
    search = NeighbourSearch(domain, H, width * rows, skin=skin, offsets=True)
    types = []
    for x0, y0 in (lattice(200), lattice(width), lattice(200)):
        store = reference_store(x0, y0)
        search.set_reference(store)
        search.update(store)
        xy = np.column_stack([store["x"], store["y"]])
        tree = cKDTree(xy)
        wrong = 0
        for radius, lists, counts in (
            (search.support + skin, search.candidates, search.candidate_count),
            (search.support, search.nbr, search.nbr_count),
        ):
            expected = [np.array(sorted(set(e) - {i})) for i, e in
                        enumerate(tree.query_ball_point(xy, radius))]  # fmt: skip
            wrong += sum(
                not np.array_equal(np.sort(lists[i, : counts[i]]), e)
                for i, e in enumerate(expected)
            )
        types.append(search._cand.dtype.name)
        assert wrong == 0
    print(f"candidates' offsets: {types}")
    assert types == ["int16", "int32", "int16"]
