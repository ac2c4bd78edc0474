"""The ring start of `droplet_in_stream` (verify/droplet_start.py): the rings fill the box
at the lattice's density, and the solver's own first density pass (Eq. 6, 9) gives rho0 in
the air, the Laplace density in the droplet and, with the Bernoulli masses, the potential
flow's pressure."""

import math

import numpy as np
import pytest

from jetsph.scenes import SCENES, simulation
from jetsph.scenes.base import lattice_volume
from jetsph.verify import droplet_start as ds
from jetsph.verify import gas_liquid as gl

BOX, DX = 1.0, 1.0 / 40


def test_rings_fill_the_box_at_the_lattice_density():
    x, y = ds.ring_positions((0.5, 0.5), BOX, DX)
    assert np.all((x > 0) & (x < BOX) & (y > 0) & (y < BOX))
    assert len(x) == pytest.approx((BOX / DX) ** 2, rel=0.01)
    # radius 5 dx: no point within 0.49 dx of the outline (rings at (k + 1/2) dx)
    r = np.hypot(x - 0.5, y - 0.5) / DX
    assert np.abs(r - 5.0).min() == pytest.approx(0.5, abs=1e-9)
    # sum W against the lattice's 1 / dx^2 (measured: rings within 0.6 % beyond 2 dx of
    # the centre, 3.1 % at its three-point ring; the seam to the lattice, in the far air,
    # 0.92-1.15); the masses rho0 / sum W make Eq. 6 exact on all of them (below)
    d = ds.number_density(x, y, BOX, DX) * DX * DX
    rings = r < 0.5 * BOX / DX - 4.0
    print(f"\nrings, 40 across: sum W dx^2 in [{d[rings].min():.3f}, {d[rings].max():.3f}],"
          f" seam [{d[~rings].min():.3f}, {d[~rings].max():.3f}]")  # fmt: skip
    assert np.abs(d[rings] - 1.0).max() < 0.04
    assert np.abs(d[rings & (r > 2.0)] - 1.0).max() < 0.01
    assert np.abs(d[~rings] - 1.0).max() < 0.2


def test_number_density_of_the_lattice_is_that_of_lattice_volume():
    g = (np.arange(40) + 0.5) * DX
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    d = ds.number_density(x, y, BOX, DX)
    np.testing.assert_allclose(d, 1.0 / lattice_volume(DX), rtol=1e-12)


@pytest.fixture
def started(tmp_path):
    """The droplet case's config at 40 across with the ring start and the Bernoulli air."""
    config = gl.droplet_config(40, tmp_path, "one_stiffness")
    config["time"]["max_steps"] = 1
    setup = SCENES["static_droplet"].build(config)
    ds.ring_start(setup, config)
    p, info = setup.particles, setup.info
    liquid = info["droplet_phase"]
    gas = p["phase"] != liquid
    (cx, cy), radius = info["centre"], info["radius"]
    u, v = gl.stream_start(p["x"] - cx, p["y"] - cy, radius, "potential")
    p["u"], p["v"] = np.where(gas, u, 0.0), np.where(gas, v, 0.0)
    return config, setup, gas, u * u + v * v


def test_ring_start_gives_rho0_and_the_laplace_density(started):
    config, setup, gas, _ = started
    sim = simulation(config, setup)
    sim.initialise()
    s = sim.store
    gas = s["phase"] != setup.info["droplet_phase"]  # the store's order, not the setup's
    liquid, air = config["phases"]
    pb = config["physics"]["background_pressure"]
    p_in = pb + setup.info["sigma"] / setup.info["radius"]
    drop = ~gas
    assert setup.info["droplet_particles"] == drop.sum()
    assert drop.sum() == pytest.approx(math.pi * 5.0**2, rel=0.05)
    err_air = np.abs(s["rho"][gas] / air["density"] - 1.0).max()
    err_in = np.abs(s["p"][drop] - p_in).max() / p_in
    print(f"\nring start, 40 across: air |rho/rho0 - 1| {err_air:.1e}, droplet p {err_in:.1e}")
    assert err_air < 1e-12
    assert err_in < 1e-9


def test_bernoulli_masses_give_the_potential_flows_pressure(started):
    config, setup, gas, speed2 = started
    p = setup.particles
    air = config["phases"][1]
    pb = config["physics"]["background_pressure"]
    p["m"][gas] = ds.bernoulli_masses(p["m"][gas], speed2[gas], gl.STREAM, air, pb)
    sim = simulation(config, setup)
    sim.initialise()
    s = sim.store
    gas = s["phase"] != setup.info["droplet_phase"]  # the store's order, not the setup's
    exact = pb + 0.5 * air["density"] * (gl.STREAM**2 - s["u"][gas] ** 2 - s["v"][gas] ** 2)
    err = np.abs(s["p"][gas] - exact).max() / (air["density"] * gl.STREAM**2)
    print(f"\nBernoulli start: max |p - p_Bernoulli| / (rho U^2) = {err:.1e}")
    assert err < 1e-9
