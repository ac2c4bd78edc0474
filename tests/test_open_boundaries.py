"""The particle life cycle (store insert/remove, global ids) and the open boundaries
(inflow profiles and rates, creation, conversion, removal, the buffer pass)."""

import csv
import json
from dataclasses import replace

import numpy as np
import pytest

from jetsph.config import ConfigError
from jetsph.kernels.open_boundaries import life_cycle_candidates
from jetsph.models import BUFFER_FIELD, InflowBuffer, OutflowBuffer, ramp_factor, ramp_integral
from jetsph.open_boundaries import (
    BUFFER_KIND,
    MASS_BALANCE_FILE,
    OpenBoundaries,
    initial_buffer,
    profile_shape,
    row_speeds,
)
from jetsph.parallel import SerialSync
from jetsph.particles import CORE_FIELDS, FLUID, WALL_NO_SLIP, GlobalIds, ParticleStore
from jetsph.scenes import simulation

EVERY = np.zeros(0, dtype=np.bool_)  # the passes' `active`: every particle


def make_store(n: int) -> ParticleStore:
    store = ParticleStore(n, [*CORE_FIELDS, BUFFER_FIELD])
    store["x"][:] = np.arange(n, dtype=float)
    store["gid"][:] = np.arange(n)
    return store


def test_insert_appends_with_fill_values_and_remove_keeps_the_order():
    store = make_store(5)
    new = store.insert({"x": np.array([10.0, 11.0]), "gid": np.array([5, 6])})
    assert new == slice(5, 7) and store.n == 7
    assert store["kind"][5] == FLUID and store["buffer"][6] == -1  # the fields' fill values
    removed = store.remove(store["x"] % 2 == 1)
    assert removed == 3
    assert store["x"].tolist() == [0.0, 2.0, 4.0, 10.0]
    assert store["gid"].tolist() == [0, 2, 4, 5]
    with pytest.raises(KeyError, match="nope"):
        store.insert({"x": np.zeros(1), "nope": np.zeros(1)})
    with pytest.raises(ValueError, match="'gid': 2 values, expected 1"):
        store.insert({"x": np.zeros(1), "gid": np.zeros(2)})


def test_global_ids_are_handed_out_once_in_blocks():
    ids = GlobalIds(100)
    assert ids.allocate(3).tolist() == [100, 101, 102]
    assert ids.allocate(0).tolist() == []
    assert ids.allocate(2).tolist() == [103, 104] and ids.next_id == 105


@pytest.mark.parametrize("profile", ["parabolic", "power_law", "uniform"])
def test_profiles_have_unit_mean_and_the_rows_carry_the_prescribed_mass_rate(profile):
    eta = (np.arange(200000) + 0.5) / 200000
    mean = profile_shape(profile, eta).mean()
    print(f"{profile}: mean of u/U over the width {mean:.6f}")
    assert mean == pytest.approx(1.0, abs=2e-4)
    model = InflowBuffer(width=1e-3, depth=3e-4, spacing=1e-4, profile=profile,
                         mass_rate=0.02, mass=1e-5)  # fmt: skip
    speeds = row_speeds(model)
    assert model.mass * speeds.sum() / model.spacing == pytest.approx(0.02, rel=1e-14)
    assert speeds.size == 10 and (speeds > 0).all()


def test_power_law_is_the_one_seventh_law():
    """u / u_centre = (distance from the wall / half-width)^(1/7), mean 7/8 of u_centre."""
    eta = np.array([0.05, 0.25, 0.5])
    centre = profile_shape("power_law", np.array([0.5]))[0]
    assert centre == pytest.approx(8 / 7)
    np.testing.assert_allclose(profile_shape("power_law", eta) / centre, (2 * eta) ** (1 / 7))


def inflow_outflow(dx=0.1):
    inlet = InflowBuffer(index=0, origin=(0.0, 0.0), normal=(1.0, 0.0), width=1.0, depth=3 * dx,
                         spacing=dx, profile="uniform", mass_rate=1.0, mass=dx * dx)  # fmt: skip
    outlet = OutflowBuffer(index=1, origin=(2.0, 1.0), normal=(-1.0, 0.0), width=1.0,
                           depth=3 * dx, spacing=dx)  # fmt: skip
    return inlet, outlet


def test_the_boundaries_stage_converts_creates_and_removes():
    inlet, outlet = inflow_outflow()
    parts = initial_buffer(inlet)
    store = ParticleStore(len(parts["x"]), [*CORE_FIELDS, BUFFER_FIELD])
    store.load({**parts, "gid": np.arange(len(parts["x"]))})
    # a fluid particle about to leave through the outlet, one near its buffer's end
    store.insert({"x": np.array([1.99, 2.25]), "y": np.array([0.5, 0.5]), "u": np.ones(2),
                  "kind": np.array([FLUID, BUFFER_KIND]), "buffer": np.array([-1, 1]),
                  "m": np.full(2, 0.01), "gid": np.array([30, 31])})  # fmt: skip
    ids = GlobalIds(32)
    ob = OpenBoundaries([inlet, outlet], store, SerialSync(), ids)
    ob.update(0.0)
    assert store.n == 32, "a consistent start changes nothing"
    dt = 0.031  # speed 1 m/s (uniform, rate 1 with m = dx^2): 0.31 spacings per step
    for step in range(5):
        store["x"][:] += dt * store["u"]  # the drift of every moving particle
        ob.drift(dt)
        ob.update(dt * (step + 1))
    # two layers crossed into the fluid; the last layer had moved 1.5 spacings from the
    # upstream end after 4 steps: one new layer, half a spacing from it, then one drift
    assert int(ob.ledger["created"]) == 10 and ids.next_id == 42
    assert np.count_nonzero(store["kind"] == FLUID) == 20
    new = store["gid"] >= 32
    np.testing.assert_allclose(store["x"][new], -0.25 + 4 * dt - 0.1 + dt)
    assert (store["kind"][new] == BUFFER_KIND).all()
    np.testing.assert_allclose(store["u"][new], 1.0, rtol=1e-14)
    # the fluid particle became an outflow particle; the one past the buffer's end is gone
    assert 31 not in store["gid"] and int(ob.ledger["removed"]) == 1
    assert store["kind"][store["gid"] == 30][0] == BUFFER_KIND
    assert ob.crossed[0] == pytest.approx(20 * inlet.mass)
    # idempotent: the same time again changes nothing
    before = {k: store[k].copy() for k in store.state_fields}
    ob.update(0.1)
    assert all(np.array_equal(before[k], store[k]) for k in before)


def test_a_ramped_inflow_starts_at_rest_and_delivers_the_integral_of_its_ramp():
    """Over a ramp T the rows move at U ramp_factor(t): the mass through the line is
    mass_rate (t - T/2) once t > T (ramp_integral), the rows' recorded last positions stay
    those of their particles (so creation stays on the lattice), and a restart at t gives
    the rows their velocity at t."""
    inlet, _ = inflow_outflow()
    inlet = replace(inlet, ramp=0.5)
    parts = initial_buffer(inlet)
    assert not parts["u"].any(), "at rest at t = 0"
    store = ParticleStore(len(parts["x"]), [*CORE_FIELDS, BUFFER_FIELD])
    store.load({**parts, "gid": np.arange(len(parts["x"]))})
    ob = OpenBoundaries([inlet], store, SerialSync(), GlobalIds(store.n))
    dt, t = 0.01, 0.0
    ob.update(t)
    for _ in range(100):
        store["x"][:] += dt * store["u"]
        ob.drift(dt)
        t += dt
        ob.update(t)
        fluid = store["kind"] == FLUID
        store.remove(fluid & (store["x"] > 0.6))  # keep the store small: fluid only counts
    buf = store["kind"] == BUFFER_KIND
    np.testing.assert_allclose(store["u"][buf], ramp_factor(t, 0.5) * 1.0, rtol=1e-14)
    expected = inlet.mass_rate * ramp_integral(t, 0.5)
    error = ob.crossed[0] / expected - 1.0
    print(
        f"mass through the line after the ramp: {ob.crossed[0]:.6g} against {expected:.6g},"
        f" {error:+.3%} (one layer of particles is {inlet.mass * 10 / expected:.2%})"
    )
    assert abs(ob.crossed[0] - expected) <= 10 * inlet.mass  # within the layer in transit
    upstream = np.argsort(store["x"][buf])[:10]  # the deepest layer: each row's last one
    np.testing.assert_array_equal(np.sort(store["y"][buf][upstream]), np.sort(ob.inflows[0].last_y))
    np.testing.assert_array_equal(store["x"][buf][upstream], ob.inflows[0].last_x)
    again = OpenBoundaries([inlet], store, SerialSync(), GlobalIds(store.n))
    scalars, arrays = ob.state()
    again.restore(scalars, arrays, 0.25)
    np.testing.assert_allclose(again.inflows[0].u, ramp_factor(0.25, 0.5), rtol=1e-14)
    assert ramp_factor(0.25, 0.5) == pytest.approx(0.5)


def test_an_outflow_with_the_flow_coming_in_refills_its_buffer_from_its_end():
    """Gas drawn in through an outlet (its buffer particles moving inward at 1 m/s): they
    become fluid at the line, and the buffer, refilled at its outer end, keeps its layers a
    spacing apart in every bin of a spacing; created mass = the mass that came in plus the
    buffer's change. An
    outflow without a refill mass (mass 0) empties instead."""
    _, outlet = inflow_outflow()  # x = 2 for 0 <= y <= 1, the buffer 2 < x < 2.3
    dx = outlet.spacing
    for mass in (dx * dx, 0.0):
        model = replace(outlet, mass=mass, index=0)
        parts = initial_buffer(model)
        n = len(parts["x"])
        parts["x"] = 2.0 + (np.arange(n) // 10 + 0.5) * dx  # the buffer_lattice's layers
        parts.update(m=np.full(n, dx * dx), u=np.full(n, -1.0))
        store = ParticleStore(n, [*CORE_FIELDS, BUFFER_FIELD])
        store.load({**parts, "gid": np.arange(n)})
        ob = OpenBoundaries([model], store, SerialSync(), GlobalIds(n))
        dt = 0.013
        for step in range(40):  # 0.52: five layers in
            store["x"][:] += dt * store["u"]
            store["u"][store["kind"] == BUFFER_KIND] = -1.0  # the buffer pass's inflow
            ob.update(dt * (step + 1))
        buf = store["kind"] == BUFFER_KIND
        bins = np.bincount(np.floor(store["y"][buf] / dx).astype(int), minlength=10)
        came_in = -ob.crossed[0]
        print(f"refill mass {mass:g}: {int(ob.ledger['created'])} created, {came_in:.4g} kg/m"
              f" came in, buffer particles per bin {bins.tolist()}")  # fmt: skip
        if not mass:
            assert buf.sum() == 0
            continue
        # a spacing apart from the end inward: 3 per bin, or 2 while the next is due
        assert set(bins.tolist()) <= {2, 3}
        deepest = np.full(10, -np.inf)
        np.maximum.at(deepest, np.floor(store["y"][buf] / dx).astype(int), store["x"][buf] - 2.0)
        # a site of the outer layer (depth - dx/2) is refilled once no particle is within a
        # spacing of it: the deepest of a bin is never more than 1.5 spacings (+ a step) in
        assert np.all(deepest >= 3 * dx - 1.5 * dx - dt)
        if mass:
            held = (buf.sum() - n) * mass  # change of the buffer's own mass
            assert ob.ledger["mass_created"] - came_in == pytest.approx(held, abs=1e-12)
            assert came_in == pytest.approx(5 * 10 * mass, rel=1e-12)
            assert store["x"][buf].max() < 2.0 + 3 * dx  # created inside the buffer


def test_the_life_cycle_runs_on_buffers_and_the_fluid_near_a_line_only():
    inlet, outlet = inflow_outflow()  # outlet: x = 2 for 0 <= y <= 1, outside x > 2
    ob = OpenBoundaries([inlet, outlet], make_store(1), SerialSync(), GlobalIds(1))
    x = np.array([1.99, 1.0, 2.1, 2.1, 2.1, 5.0, -0.1])
    y = np.array([0.5, 0.5, 1.5, 1.2, 0.5, 5.0, 0.5])
    kind = np.array([FLUID, FLUID, FLUID, FLUID, WALL_NO_SLIP, BUFFER_KIND, FLUID], np.int8)
    got = life_cycle_candidates(
        kind, x, y, ob.line_x, ob.line_y, ob.normal_x, ob.normal_y, ob.tangent_x,
        ob.tangent_y, ob.width, ob.depth,
    )  # fmt: skip
    # inside but within a depth of the outlet; outside the outlet, 0.2 beyond its end (within
    # a depth of it); a buffer particle anywhere; fluid that flowed back out of the inlet.
    # Not: fluid far from both lines, 0.5 beyond the outlet's end, a wall.
    assert got.tolist() == [0, 3, 5, 6]


def test_open_channel_conserves_mass_and_writes_the_balance(make_config):
    config = make_config("open_channel", scene={"particles_across": 8}, time={"end": 0.05})
    sim = simulation(config)
    sim.run()
    ledger = sim.open.ledger
    print(f"\nopen channel at 8: created {ledger['created']:.0f}, removed {ledger['removed']:.0f}")
    assert ledger["created"] > 0 and ledger["removed"] > 0
    gid = sim.store["gid"]
    assert np.unique(gid).size == gid.size and gid.max() < sim.ids.next_id
    assert sim.n_total == sim.store.n
    rows = list(csv.DictReader((sim.directory / MASS_BALANCE_FILE).open()))
    assert len(rows) > 10 and float(rows[-1]["time"]) == 0.05
    worst = max(abs(float(r["imbalance"])) for r in rows)
    print(f"largest mass imbalance over the run: {worst:.2e} of the mass created")
    assert worst < 1e-12
    profile = json.loads((sim.directory / "run_profile.json").read_text())
    assert profile["mass_balance"]["mass_created"] == ledger["mass_created"]
    assert profile["particles"] == sim.store.n


@pytest.mark.parametrize("profile", ["power_law", "uniform"])
def test_open_channel_runs_with_the_other_profiles(make_config, profile):
    inflow = {"profile": profile, "mean_velocity": 1.0e-2}
    config = make_config("open_channel", scene={"particles_across": 8, "inflow": inflow},
                         time={"end": 0.02})  # fmt: skip
    sim = simulation(config)
    sim.run()
    # Each row creates and passes on whole particles: within one of u_j t / dx per row.
    inlet = sim.setup.models[-2]
    expected = sim.setup.info["mass_rate"] * 0.02
    for name, mass in (("created", sim.open.ledger["mass_created"]),
                       ("crossed", sim.open.crossed[0])):  # fmt: skip
        print(f"\n{profile}: mass {name} {mass:.4g}, prescribed {expected:.4g} kg/m")
        assert abs(mass - expected) <= 8 * inlet.mass and mass > 0


def test_open_channel_rejects_a_channel_shorter_than_four_supports(make_config):
    config = make_config("open_channel", scene={"particles_across": 10, "length": 1.0e-3})
    with pytest.raises(ConfigError, match=r"scene.length: .* allowed: at least 12 spacings"):
        simulation(config)


def test_a_sound_speed_too_low_for_the_inflow_is_refused(make_config):
    config = make_config("open_channel")
    config["phases"][0]["sound_speed"] = 0.1  # the centreline moves at 1.5 U = 0.015 m/s
    with pytest.raises(ConfigError, match=r"phases\[0\].sound_speed: 0.1 m/s .* >= 0.15 m/s"):
        simulation(config)


@pytest.mark.parametrize(
    ("inflow", "message"),
    [
        ({"profile": "turbulent", "mean_velocity": 0.01},
         "scene.inflow.profile: 'turbulent' is not an allowed value; allowed: parabolic,"),
        ({"mean_velocity": 0.0}, "scene.inflow.mean_velocity: 0.0 is out of range"),
        ({"mean_velocity": 0.01, "exponent": 0.5}, "scene.inflow.exponent"),
    ],
)  # fmt: skip
def test_bad_inflow_settings_name_the_field(make_config, inflow, message):
    with pytest.raises(ConfigError, match=message):
        make_config("open_channel", scene={"inflow": inflow})


def test_the_health_scan_does_not_fail_a_buffer_particle_outside_the_fluid_region():
    from jetsph.kernels.integration import HEALTHY, LEFT_DOMAIN, health_scan

    def scan(kind):
        one = np.ones(1)
        return health_scan(np.array([kind], dtype=np.int8), np.zeros(1, dtype=np.int8),
                           np.array([1.2]), 0.5 * one, one, 0 * one, 0 * one, 0 * one,
                           1000 * one, np.array([1000.0]), np.array([20.0]), 0.2, np.array([0.3]),
                           0.0, 0.0, 1.0, 1.0)  # fmt: skip

    assert scan(BUFFER_KIND) == (HEALTHY, -1)
    assert scan(FLUID) == (LEFT_DOMAIN, 0)


def _outlet_beside_lattice(slope: float, shepard: bool, backflow: bool = True, sign: float = 1.0):
    """Fluid on a lattice (dx 0.1) over 0 < x < 2, 0 < y < 1 with p = 100 + 10 x and
    u = sign (1 + 0.5 y) (sign -1: flowing in through the outlet); an outflow at x = 2
    (normal -x, p_out 50) with one buffer particle at depth 0.15 by the lower edge
    (y = 0.05) and one mid-height. Returns their (p, u)."""
    from jetsph.domain import Domain
    from jetsph.neighbours import NeighbourSearch
    from jetsph.phases import PhaseTable

    dx = 0.1
    gx, gy = np.meshgrid((np.arange(20) + 0.5) * dx, (np.arange(10) + 0.5) * dx)
    x = np.concatenate([gx.ravel(), [2.15, 2.15]])
    y = np.concatenate([gy.ravel(), [0.05, 0.55]])
    n = x.size
    outlet = OutflowBuffer(index=0, origin=(2.0, 1.0), normal=(-1.0, 0.0), width=1.0,
                           depth=3 * dx, spacing=dx, pressure=50.0, pressure_slope=slope,
                           shepard_velocity=shepard, backflow=backflow)  # fmt: skip
    store = ParticleStore(n, [*CORE_FIELDS, BUFFER_FIELD])
    kind = np.full(n, FLUID, dtype=np.int8)
    kind[-2:] = BUFFER_KIND
    buffer = np.full(n, -1, dtype=np.int8)
    buffer[-2:] = 0
    store.load({"x": x, "y": y, "u": sign * (1.0 + 0.5 * y), "m": np.full(n, dx**2), "kind": kind,
                "buffer": buffer, "gid": np.arange(n)})  # fmt: skip
    search = NeighbourSearch(Domain((0.0, 0.0), (2.3, 1.0), (False, False), margin=0.3), dx, n)
    search.update(store)  # sorts the state by cell; the derived fields follow
    store["p"][:] = 100.0 + 10.0 * store["x"]
    store["vol"][:] = dx**2
    phases = PhaseTable.from_config(
        [{"name": "gas", "density": 1.0, "sound_speed": 10.0, "gamma": 1.0, "viscosity": 0.0}]
    )
    ob = OpenBoundaries([outlet], store, SerialSync(), GlobalIds(n))
    ob.buffers(search, phases, 0.0, EVERY)
    buf = store["kind"] == BUFFER_KIND
    order = np.argsort(store["y"][buf])
    return store["p"][buf][order], store["u"][buf][order]


def test_the_outflow_pressure_slope_and_the_shepard_velocity():
    """p_b = p_out - slope d n.grad p (here n.grad p = -10, d = 0.15): 51.5 with slope 1,
    50 with slope 0. The linear fit's velocity is exact for the linear u (1.775 at the
    ghost point's y, mirrored about x = 2: the same y); beside the lower edge the Shepard
    mean, over fluid above only, is biased upward but stays within the fluid's range."""
    p, u = _outlet_beside_lattice(1.0, False)
    np.testing.assert_allclose(p, 51.5, rtol=1e-9)
    np.testing.assert_allclose(u, [1.025, 1.275], rtol=1e-9)
    p, u = _outlet_beside_lattice(0.0, True)
    np.testing.assert_allclose(p, 50.0, rtol=1e-12)
    print(f"Shepard velocity by the edge {u[0]:.4f} (linear fit 1.025), mid-height {u[1]:.4f}")
    assert 1.025 < u[0] < 1.0 + 0.5 * 0.35 and u[1] == pytest.approx(1.275, rel=1e-6)


def test_an_outflow_without_backflow_holds_its_buffer_where_the_fluid_flows_in():
    """Fluid flowing in through the outlet (u = -(1 + 0.5 y), against its outward -n): an
    outflow open both ways moves its buffer inward with it (the linear fit, -1.025 and
    -1.275), one without backflow holds it at rest; flowing out, both follow the fluid."""
    _, u = _outlet_beside_lattice(1.0, False, backflow=True, sign=-1.0)
    np.testing.assert_allclose(u, [-1.025, -1.275], rtol=1e-9)
    _, u = _outlet_beside_lattice(1.0, False, backflow=False, sign=-1.0)
    assert np.all(u == 0.0)
    _, u = _outlet_beside_lattice(1.0, False, backflow=False)
    np.testing.assert_allclose(u, [1.025, 1.275], rtol=1e-9)
