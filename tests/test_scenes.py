"""Scenes ask for their models; only those models' fields are allocated and compiled."""

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest

from jetsph.models import Model
from jetsph.particles import FLUID, WALL_NO_SLIP
from jetsph.scenes import SCENES, preflight, simulation
from jetsph.step import STAGE_ORDER, Stepper

SIZES = {
    "taylor_green": {"particles_across": 12},
    "poiseuille": {"particles_across": 8},
    "couette": {"particles_across": 8},
    "hydrostatic": {"particles_across": 8},
}


@pytest.mark.parametrize("scene", sorted(SIZES))
def test_fields_follow_the_models(scene, make_config):
    sim = simulation(make_config(scene, scene=SIZES[scene]))
    walls = scene != "taylor_green"
    assert sim.options.has_walls is walls
    assert ("u_wall" in sim.store) is walls
    assert sim.options.viscous
    # Taylor-Green's config shifts; the default shifts the hydrostatic water (c dx / nu 400
    # at 8 across: regularisation.py), not the viscous channels' (0.6)
    assert sim.options.shifting is (scene in ("taylor_green", "hydrostatic"))
    # shifting gradients exist only where the scene shifts particles
    assert sim.stepper._shift_gradients.shape[0] == (sim.store.n if sim.options.shifting else 0)
    stages = [st.name for st in sim.stepper.stages]
    assert ("walls" in stages) is walls


def test_channel_geometry(make_config):
    """40 x 12 fluid particles, 3 wall layers above and below, walls at y = 0 and y = L."""
    sim = simulation(make_config("poiseuille", scene={"particles_across": 40}))
    s = sim.store
    fluid = s["kind"] == FLUID
    assert fluid.sum() == 40 * 12
    assert (s["kind"] == WALL_NO_SLIP).sum() == 2 * 3 * 12
    dx = sim.setup.dx
    assert np.isclose(s["y"][fluid].min(), dx / 2) and np.isclose(
        s["y"][fluid].max(), 1e-3 - dx / 2
    )


def test_couette_lid_moves(make_config):
    sim = simulation(make_config("couette", scene={"particles_across": 10}))
    s = sim.store
    top = (s["kind"] != FLUID) & (s["y"] > 1e-3)
    assert np.all(s["u_wall"][top] == 2.5e-5) and np.all(s["u_wall"][~top] == 0.0)


def test_taylor_green_initial_pressure_is_exact(make_config):
    """initial_pressure: exact sets the masses so Eq. 6 and 9 give the analytical field."""
    sim = simulation(make_config("taylor_green", scene={"particles_across": 32}))
    sim.initialise()
    s = sim.store
    x, y = s["x"], s["y"]
    exact = -0.25 * (np.cos(4 * np.pi * x) + np.cos(4 * np.pi * y))
    err = np.max(np.abs(s["p"] - exact)) / 0.5
    print(f"\ninitial pressure vs analytical: max error {err:.2e} of the amplitude")
    assert err < 1e-9  # masses use the lattice volume of Eq. 6, so only round-off is left


def test_free_slip_channel_accelerates_as_a_plug(make_config):
    """Free-slip walls exert no shear: under a body force F the channel flow is a plug,
    u = F t everywhere, v = 0 (exact solution)."""
    sim = simulation(
        make_config("poiseuille", scene={"particles_across": 10, "walls": "free-slip"})
    )
    sim.advance_to(0.05)
    f = sim.fluid
    u, v = sim.store["u"][f], sim.store["v"][f]
    exact = 2.0e-4 * 0.05
    err = np.max(np.abs(u - exact)) / exact
    vmax = np.abs(v).max()
    print(f"\nfree-slip plug flow: max relative deviation from F t {err:.2e}, max|v| {vmax:.1e}")
    assert err < 1e-6
    assert vmax < 1e-5 * exact  # round-off of the pressure sums (p ~ rho0 c^2 = 0.1 Pa)


@pytest.mark.parametrize(
    ("scene", "stages"),
    [
        # at 12 across Taylor-Green's c dx / nu is 83: the default's hyperviscosity
        ("taylor_green", ["neighbours", "density", "hyperviscosity", "forces"]),
        ("poiseuille", ["neighbours", "density", "walls", "forces"]),
    ],
)
def test_stages_are_those_the_models_name(scene, stages, make_config):
    """The stepper runs, in the method's order, only the stages the scene's models name."""
    sim = simulation(make_config(scene, scene=SIZES[scene]))
    assert [st.name for st in sim.stepper.stages] == stages
    asked = {name for m in sim.setup.models for name in m.stages}
    assert asked <= set(STAGE_ORDER) | {"update"}


def test_a_stage_nobody_registered_is_an_error(make_config):
    @dataclass(frozen=True)
    class Unregistered(Model):
        stages: ClassVar[tuple[str, ...]] = ("nope",)

    sim = simulation(make_config("taylor_green", scene=SIZES["taylor_green"]))
    with pytest.raises(ValueError, match="nope"):
        Stepper(
            sim.store, sim.setup.domain, sim.setup.dx, sim.phases,
            [*sim.setup.models, Unregistered()], 0.0,
        )  # fmt: skip


def test_force_pass_is_cached_on_disk(make_config):
    """The pass built for the scene's kernel options goes through numba's disk cache (a
    fresh process loads it instead of compiling it)."""
    sim = simulation(make_config("taylor_green", scene=SIZES["taylor_green"]))
    sim.initialise()
    cache = sim.stepper._force_pass._cache
    assert type(cache).__name__ == "FunctionCache"  # not numba's NullCache
    assert Path(cache._cache_file._index_path).is_file()


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_every_scene_passes_the_checks_of_run(scene, make_config):
    """Every built-in scene builds from its validated config and passes the checks `jetsph
    run` and `jetsph validate` make before compute (scene parameters read by attribute)."""
    config = make_config(scene)
    setup = preflight(config)
    assert setup.dx > 0 and len(setup.particles["x"]) > 0
    print(f"\n{scene}: {len(setup.particles['x'])} particles, dx = {setup.dx:.3g} m")
