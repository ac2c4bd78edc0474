"""Walls with sides (models.SidedWalls): a lip of half a spacing between liquid (1000 kg/m^3,
above) and gas (1 kg/m^3, below) under gravity, each layer sliding along the lip.

No neighbour pair crosses the lip; each side's wall particles take their pressure, density
and no-slip velocity from that side's fluid only, equal to the bit to those of the same
wall beside one phase alone; and a short run of the two layers is, on each side, the run of
that layer alone, to the bit, with its pressure at the hydrostatic value of its own phase.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from jetsph.domain import Domain
from jetsph.driver import Simulation
from jetsph.kernels.visibility import crosses_body, seen_at
from jetsph.models import SidedWalls, WallBody
from jetsph.neighbours import NeighbourSearch, body_segments
from jetsph.particles import CORE_FIELDS, FLUID, ParticleStore
from jetsph.scenes import separated_layers

ACROSS = 20
DX = 1.0 / ACROSS
STEPS = 400


@pytest.fixture
def config(make_config):
    return make_config(
        "separated_layers",
        scene={"particles_across": ACROSS, "separator_thickness": 0.5 * DX},
        time={"end": 1.0, "dt": 2.0e-5},
        output={"snapshot_interval": 1.0, "checkpoint_interval": 1.0, "fields": ["position"]},
    )


def side_of(setup, y, body, side) -> np.ndarray:
    """+1 above the lip's mid-line, -1 below; a lip wall particle: the side it serves."""
    mid = 0.5 * sum(setup.info["separator"])
    geometric = np.where(y > mid, 1, -1)
    return np.where(body >= 0, side, geometric)


def crossing_pairs(search: NeighbourSearch, sides: np.ndarray) -> int:
    """Pairs in the neighbour lists whose two particles are on two sides of the lip."""
    count = 0
    for i in range(search.n):
        k = search.nbr[i, : search.nbr_count[i]]
        count += int(np.count_nonzero(sides[k] != sides[i]))
    return count


def without_sides(setup):
    """The scene with its lip made of two ordinary walls (no sides, no visibility rule)."""
    parts = {k: v for k, v in setup.particles.items() if k not in ("body", "side")}
    models = [m for m in setup.models if not isinstance(m, SidedWalls)]
    return dataclasses.replace(setup, particles=parts, models=models)


def alone(setup, phase: int):
    """The same scene with only the particles of one phase (its fluid, its thick wall and
    its side of the lip, which is then an ordinary wall): one phase beside its wall."""
    plain = without_sides(setup)
    keep = setup.particles["phase"] == phase
    return dataclasses.replace(plain, particles={k: v[keep] for k, v in plain.particles.items()})


def by_gid(sim: Simulation, keep: np.ndarray, names) -> dict[str, np.ndarray]:
    """Fields of the particles whose initial index is in `keep`, in that order."""
    s = sim.store
    order = np.argsort(s["gid"])
    return {n: s[n][order][keep] for n in names}


def test_crossing_test_respects_the_ends_and_vertices():
    """A pair through a polyline's shared vertex is hidden; one around its free end is not."""
    seg, _ = body_segments([WallBody(((0.0, 0.0), (1.0, 0.0), (2.0, 1.0)), 0.01)])
    assert crosses_body(0.5, 0.2, 0.5, -0.2, seg)  # through the first segment
    assert crosses_body(1.0, 0.3, 1.0, -0.3, seg)  # through the shared vertex (1, 0)
    assert not crosses_body(-0.1, 0.2, -0.1, -0.2, seg)  # around the free end (0, 0)
    assert not crosses_body(0.2, 0.1, 0.8, 0.1, seg)  # along one side
    # A wall particle is seen on the surface of the side it serves, wherever it lies.
    body, side = np.array([0, 0], dtype=np.int16), np.array([-1, 1], dtype=np.int8)
    x, y = np.array([0.5, 0.5]), np.array([0.2, -0.3])
    seen = [seen_at(i, x, y, body, side, seg, np.array([0, 2]), np.array([0.005])) for i in (0, 1)]
    assert seen == [(0.5, -0.005), (0.5, 0.005)]


def segment_crosses(p, q, a, b) -> np.ndarray:
    """numpy twin of crosses_body for one segment a-b and arrays of pairs p-q."""

    def orient(a, b, c):
        return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (
            c[..., 0] - a[..., 0]
        )

    return (orient(a, b, p) * orient(a, b, q) < 0) & (orient(p, q, a) * orient(p, q, b) <= 0)


def test_a_lip_with_an_end_hides_exactly_the_pairs_through_it():
    """A lattice of fluid with a lip along half its width (no walls, not periodic): the
    search drops exactly the pairs whose segment crosses the lip, those round its free end
    are kept, and the cells it filters hold every particle of a hidden pair."""
    n, dx = 30, 1.0 / 30
    X, Y = np.meshgrid((np.arange(n) + 0.5) * dx, (np.arange(n) + 0.5) * dx)
    lip = WallBody(((-0.1, 0.5), (0.5 + 0.3 * dx, 0.5)), 0.5 * dx)
    domain = Domain((0.0, 0.0), (1.0, 1.0), (False, False))
    specs = list(CORE_FIELDS) + list(SidedWalls((lip,)).fields())
    results = {}
    for bodies in ((), (lip,)):
        store = ParticleStore(X.size, specs)
        store.load({"x": X.ravel(), "y": Y.ravel(), "m": np.arange(X.size, dtype=float)})
        search = NeighbourSearch(domain, dx, store.n, bodies=bodies)
        search.update(store)
        pairs = {(int(store["m"][i]), int(store["m"][k]))
                 for i in range(store.n) for k in search.nbr[i, : search.nbr_count[i]]}  # fmt: skip
        results[bool(bodies)] = pairs, search
    (plain, _), (kept, search) = results[False], results[True]
    xy = np.column_stack([X.ravel(), Y.ravel()])
    pairs = np.array(sorted(plain))
    through = segment_crosses(xy[pairs[:, 0]], xy[pairs[:, 1]], *np.array(lip.points))
    hidden = {tuple(p) for p in pairs[through]}
    round_end = [p for p in kept if max(xy[p[0], 0], xy[p[1], 0]) > 0.5 and
                 (xy[p[0], 1] - 0.5) * (xy[p[1], 1] - 0.5) < 0]  # fmt: skip
    print(f"pairs {len(plain)}, through the lip {len(hidden)}, kept across its line beyond"
          f" the end {len(round_end)}")  # fmt: skip
    assert kept == plain - hidden and len(hidden) > 0 and len(round_end) > 0
    assert search.near_cell.sum() < search.near_cell.size


def test_no_pair_across_the_lip(config):
    setup = separated_layers.build(config)
    sim = Simulation(config, setup)
    s, search = sim.store, sim.stepper.search
    search.update(s)
    sides = side_of(setup, s["y"], s["body"], s["side"])
    hidden = crossing_pairs(search, sides)
    # The same particles without the visibility rule: the lip hides that many pairs.
    # (with the same skin: the same cells, so its sort leaves the store as it was)
    plain = NeighbourSearch(setup.domain, setup.dx, s.n, skin=search.skin)
    plain.update(s)
    seen = crossing_pairs(plain, sides)
    near = search.near_cell
    print(
        f"pairs across the lip: {hidden} (without the rule {seen} of "
        f"{int(plain.nbr_count.sum())}); cells filtered {int(near.sum())} of {near.size}"
    )
    assert hidden == 0
    assert seen > 1000
    # Only pairs across the lip are dropped: every other pair is kept.
    assert search.nbr_count.sum() == plain.nbr_count.sum() - seen


def test_each_side_served_by_its_own_fluid(config):
    """Lip wall p, rho, V and u from the side's own fluid: equal to the bit to the same wall
    beside that phase alone, at the hydrostatic pressure of that phase, mirroring its
    sliding velocity; without sides, the gas side's wall would see the liquid."""
    setup = separated_layers.build(config)
    full = Simulation(config, setup)
    full.initialise()
    mixed = Simulation(config, without_sides(setup))
    mixed.initialise()
    lip = setup.particles["body"] >= 0
    sc, g, p_back = config["scene"], setup.info["g"], config["physics"]["background_pressure"]
    ys, top = setup.info["separator"]
    names = ("p", "rho", "vol", "u", "v", "y")
    for phase, velocity, y_top, surface in (
        (setup.info["upper_phase"], sc["upper_velocity"], setup.info["height"], top),
        (setup.info["lower_phase"], sc["lower_velocity"], ys, ys),
    ):
        keep = setup.particles["phase"] == phase
        one = Simulation(config, alone(setup, phase))
        one.initialise()
        got = by_gid(full, keep, names)
        ref = by_gid(one, np.ones(int(keep.sum()), dtype=bool), names)
        bad = by_gid(mixed, keep, names)
        wall = lip[keep]
        for n in names:
            np.testing.assert_array_equal(got[n], ref[n], err_msg=n)  # walls and fluid
        # The two layers nearest the fluid see whole rows of it (the third is at 3h).
        seen = wall & (np.abs(got["y"] - surface) < 2.0 * DX)
        rho0 = config["phases"][phase]["density"]
        exact = p_back + rho0 * g * (y_top - got["y"][seen])
        p_err = np.max(np.abs(got["p"][seen] - exact)) / (rho0 * g * DX)
        u_err = np.max(np.abs(got["u"][seen] + velocity)) / abs(velocity)
        mix = np.max(np.abs(bad["p"][seen] - got["p"][seen]))
        print(
            f"{config['phases'][phase]['name']} side: wall p {got['p'][seen].min():.4f}.."
            f"{got['p'][seen].max():.4f} Pa, error {p_err:.2e} rho g dx; no-slip u error"
            f" {u_err:.1e} of {velocity} m/s; without sides p off by {mix:.3g} Pa"
        )
        assert p_err < 1e-2
        assert u_err < 1e-12
        assert mix > 0.1 * rho0 * g * DX


def test_short_run_each_side_as_alone(config):
    """400 steps (8 ms: ten sound crossings of the gas layer, a third of the liquid's): each
    layer's particles end where, and as, the layer alone beside its wall puts them, to the
    bit; no particle crosses the lip; the pressure next to the lip stays at its own phase's
    hydrostatic value, to 1 % of the pressure jump across the lip (the gas's own hydrostatic
    range, 0.5 Pa, is below its acoustic noise of a few 0.01 Pa)."""
    setup = separated_layers.build(config)
    full = Simulation(config, setup)
    full.advance_to(1.0, max_steps=STEPS)
    g, p_back = setup.info["g"], config["physics"]["background_pressure"]
    ys, top = setup.info["separator"]
    # Across the lip: the liquid's weight on its upper face, p_back below it (the gas's top).
    rho_upper = config["phases"][setup.info["upper_phase"]]["density"]
    jump = rho_upper * g * (setup.info["height"] - top)
    names = ("x", "y", "u", "v", "p", "rho")
    for phase, y_top, surface, sign in (
        (setup.info["upper_phase"], setup.info["height"], top, 1.0),
        (setup.info["lower_phase"], ys, ys, -1.0),
    ):
        keep = setup.particles["phase"] == phase
        one = Simulation(config, alone(setup, phase))
        one.advance_to(1.0, max_steps=STEPS)
        got = by_gid(full, keep, names)
        ref = by_gid(one, np.ones(int(keep.sum()), dtype=bool), names)
        for n in names:
            np.testing.assert_array_equal(got[n], ref[n], err_msg=n)
        fluid = setup.particles["kind"][keep] == FLUID
        assert np.all(sign * (got["y"][fluid] - surface) > 0.0)  # on its side of the lip
        # The fluid rows within a support of the lip, against hydrostatics of its phase.
        near = fluid & (np.abs(got["y"] - surface) < 3.0 * DX)
        rho0 = config["phases"][phase]["density"]
        exact = p_back + rho0 * g * (y_top - got["y"][near])
        err = np.max(np.abs(got["p"][near] - exact)) / jump
        speed = np.max(np.abs(got["v"][fluid]))
        print(
            f"{config['phases'][phase]['name']}: after {STEPS} steps p next to the lip"
            f" {got['p'][near].mean():.4f} Pa (hydrostatic {exact.mean():.4f}), largest"
            f" error {err:.2e} of the jump across the lip; largest |v| {speed:.2e} m/s"
        )
        assert err < 0.01


def test_a_probe_beside_the_lip_samples_its_own_side(make_config):
    """Probes half a spacing below and above the lip: the liquid fraction is 0 in the gas
    and 1 in the liquid, the pressure that side's; without sides the gas probe sees liquid."""
    ys = 0.5
    points = [[0.5, ys - 0.5 * DX], [0.5, ys + 1.0 * DX]]
    config = make_config(
        "separated_layers",
        scene={"particles_across": ACROSS, "separator_thickness": 0.5 * DX},
        probes={"interval": 1.0, "phase": "liquid", "points": points, "fields": ["p"]},
    )
    setup = separated_layers.build(config)
    assert setup.info["separator"][0] == ys
    out = {}
    for label, scene in (("sides", setup), ("no sides", without_sides(setup))):
        sim = Simulation(config, scene)
        sim.initialise()
        sim.probes.sample(0.0)
        out[label] = sim.probes.recorder.fraction[-1], sim.probes.recorder.values[-1][0]
    (fraction, p), (mixed, _) = out["sides"], out["no sides"]
    print(f"liquid fraction below/above the lip {fraction}, p {p} Pa; without sides {mixed}")
    assert np.array_equal(fraction, [0.0, 1.0])
    # The gas's own hydrostatic range is 0.5 Pa; the liquid's Shepard average next to the
    # wall lies within a spacing of weight of the probe's height.
    exact = 100.0 + 1000.0 * 1.0 * (setup.info["height"] - points[1][1])
    assert abs(p[0] - 100.0) < 1.0 and abs(p[1] - exact) < 1000.0 * 1.0 * DX
    assert mixed[0] > 0.01
