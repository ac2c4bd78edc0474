"""physics.density: continuity (kernels/continuity.py): the rate of the continuity equation
and of its density diffusion on a lattice against the exact divergence and Laplacian, what a
run allocates with it and without it (the default, Eq. 6, unchanged), and the config checks."""

from __future__ import annotations

import numpy as np
import pytest

from jetsph.config import ConfigError
from jetsph.domain import Domain
from jetsph.kernels.continuity import continuity_rate
from jetsph.models import ContinuityDensity
from jetsph.neighbours import NeighbourSearch
from jetsph.particles import CORE_FIELDS, ParticleStore
from jetsph.scenes import simulation
from jetsph.scenes.base import lattice_volume
from jetsph.verify.air import air_config

EVERY = np.zeros(0, dtype=np.bool_)  # the passes' `active`: every particle

RHO0, C = 1.2, 580.0


def _lattice(n: int = 24):
    """An n x n lattice of fluid in a closed box without walls, masses for rho0 (Eq. 6), and
    the particles at least a support (3 h) inside its edges, whose sums are complete."""
    dx = 1.0 / n
    xs = (np.arange(n) + 0.5) * dx
    X, Y = np.meshgrid(xs, xs)
    store = ParticleStore(X.size, CORE_FIELDS)
    store.load({"x": X.ravel(), "y": Y.ravel(), "m": np.full(X.size, RHO0 * lattice_volume(dx))})
    search = NeighbourSearch(Domain((0.0, 0.0), (1.0, 1.0), (False, False)), dx, store.n)
    search.update(store)
    s = store
    inside = np.minimum.reduce([s["x"], s["y"], 1.0 - s["x"], 1.0 - s["y"]]) > 3.0 * dx
    return store, search, dx, inside


def _rate(store, search, dx, diffusion: float) -> np.ndarray:
    s = store
    drho = np.zeros(s.n)
    continuity_rate(
        s["kind"], s["phase"], s["m"], s["x"], s["y"], s["u"], s["v"], s["rho"], np.zeros(0),
        np.zeros(0), search.nbr, search.nbr_count, 1.0 / dx, 0.0, 0.0, diffusion,
        np.array([C]), drho, EVERY,
    )  # fmt: skip
    return drho


def test_uniform_expansion_compresses_at_minus_two_a_rho():
    """u = a x (2D): div u = 2 a, so d rho/dt = -2 a rho away from the edges."""
    store, search, dx, inside = _lattice()
    a = 250.0  # 1/s
    store["u"][:] = a * store["x"]
    store["v"][:] = a * store["y"]
    store["rho"][:] = RHO0
    drho = _rate(store, search, dx, diffusion=0.1)  # uniform rho: the diffusion adds nothing
    error = np.abs(drho[inside] / (-2.0 * a * RHO0) - 1.0).max()
    print(f"\nuniform expansion: d rho/dt relative error {error:.2e} ({inside.sum()} particles)")
    # measured 7.3e-4: the lattice sum of the kernel gradient's second moment at h = dx (the
    # Laplacian of y^2 is as close, docs/numerics.md "Momentum"), the same at every particle
    assert error < 1e-3


def test_density_diffusion_is_delta_h_c_times_the_laplacian():
    """At rest, rho = rho0 (1 + e (x^2 + y^2)): lap rho = 4 e rho0, the diffusion term is
    delta h c lap rho (Brookshaw's Laplacian; V_b = m_b / rho_b varies by e: a small error)."""
    store, search, dx, inside = _lattice()
    e, delta = 1e-3, 0.1
    store["rho"][:] = RHO0 * (1.0 + e * (store["x"] ** 2 + store["y"] ** 2))
    drho = _rate(store, search, dx, diffusion=delta)
    exact = delta * dx * C * 4.0 * e * RHO0
    error = np.abs(drho[inside] / exact - 1.0).max()
    print(f"\ndensity diffusion: relative error {error:.2e} against delta h c lap rho")
    assert error < 5e-3
    assert np.all(_rate(store, search, dx, diffusion=0.0) == 0.0)  # no velocity: no rate


def _air(physics: dict, tmp_path, scene: str = "couette"):
    return simulation(air_config(scene, 8, tmp_path / scene, physics, end=2e-6))


def test_default_is_eq6_and_continuity_makes_rho_state(tmp_path):
    default = _air({}, tmp_path)
    assert not any(isinstance(m, ContinuityDensity) for m in default.setup.models)
    assert "rho" not in default.store.state_fields and "drho" not in default.store
    sim = _air({"density": "continuity", "background_pressure": 2000.0}, tmp_path)
    assert {"rho", "drho"} <= set(sim.store.state_fields)
    sim.advance_to(2e-6)
    f = sim.fluid
    deviation = np.abs(sim.store["rho"][f] / RHO0 - 1.0).max()
    print(f"\ncontinuity, air Couette 8 across, {sim.step} steps: max drho/rho0 {deviation:.1e}")
    assert sim.step > 10 and deviation < 1e-3


def test_continuity_refuses_two_phases_and_open_boundaries(make_config):
    two = make_config("static_droplet", "two", physics={"density": "continuity"})
    with pytest.raises(ConfigError, match="physics.density"):
        simulation(two)
    opened = make_config("open_channel", "open", physics={"density": "continuity"})
    with pytest.raises(ConfigError, match="physics.density"):
        simulation(opened)
