"""The transport-velocity formulation (Adami, Hu & Adams 2013; models.TransportVelocity):
its transport acceleration a~ = -2 p_tv / rho_a sum_b V_b grad W_ab, the drift with
u + dt/2 a~, the extra stress term and the option's validation; and Balsara's switch on the
artificial viscosity (models.BalsaraSwitch). Both are options tried for air at 60 m/s
(docs/numerics.md)."""

from __future__ import annotations

import numpy as np
import pytest

from jetsph.config import ConfigError, validate_config
from jetsph.scenes import scene_schemas, simulation
from jetsph.scenes.base import transport_pressure
from test_conservation import momentum_imbalance, perturb

ON = {"enabled": True}


def channel(make_config, **transport):
    config = make_config(
        "poiseuille",
        scene={"particles_across": 12},
        physics={"transport_velocity": {**ON, **transport}},
        time={"end": 1e-3},
    )
    return simulation(config)


def box(tmp_path, viscosity: float = 0.0):
    raw = {
        "scene": {"type": "taylor_green", "particles_across": 16},
        "phases": [{"name": "fluid", "density": 1.0, "viscosity": viscosity, "sound_speed": 10.0}],
        "physics": {"transport_velocity": ON},
        "time": {"end": 0.01},
        "output": {"directory": str(tmp_path)},
        "run": {"progress_interval": 0},
    }
    return simulation(validate_config(raw, scene_schemas()))


def test_uniform_lattice_has_no_transport_acceleration(make_config):
    """On the start lattice (walls continue it) sum_b V_b grad W_ab vanishes by symmetry:
    a~ is round-off against one neighbour's term, 2 p_tv / (rho h); a jittered lattice
    gets an a~ of the order of that term."""
    sim = channel(make_config)
    assert sim.options.transport_velocity
    sim.initialise()
    s, f = sim.store, sim.fluid
    scale = 2.0 * sim.stepper.p_tv / (s["rho"][f].mean() * sim.setup.dx)
    lattice = float(np.max(np.hypot(s["tax"][f], s["tay"][f]))) / scale
    rng = np.random.default_rng(3)
    s["x"][f] += 0.1 * sim.setup.dx * rng.uniform(-1, 1, f.sum())
    sim.stepper.evaluate(sim.t)
    f = sim.fluid
    jittered = float(np.max(np.hypot(s["tax"][f], s["tay"][f]))) / scale
    print(f"\n|a~| / (2 p_tv / (rho h)): lattice {lattice:.1e}, jittered 0.1 dx {jittered:.2e}")
    assert lattice < 1e-10
    assert jittered > 1e-3


def test_default_background_pressure_is_the_tait_stiffness(make_config):
    config = make_config("poiseuille", physics={"transport_velocity": ON})
    ph = config["phases"][0]
    assert transport_pressure(config) == ph["density"] * ph["sound_speed"] ** 2 / ph["gamma"]
    config["physics"]["transport_velocity"]["background_pressure"] = 123.0
    assert transport_pressure(config) == 123.0


def test_particles_drift_with_the_transport_velocity(tmp_path):
    """One step: x^{n+1} = x^n + dt (u^{n+1/2} + dt/2 a~^n), and u~ - u is kept for the
    next force pass."""
    sim = box(tmp_path)
    perturb(sim, seed=5, position=0.2, velocity=0.1)
    sim.initialise()
    s = sim.store
    x0, u0, ax0, tax0 = s["x"].copy(), s["u"].copy(), s["ax"].copy(), s["tax"].copy()
    assert np.abs(tax0).max() > 0.0
    dt = 1e-4
    sim.stepper.advance(sim.t, dt)
    expected = x0 + dt * (u0 + 0.5 * dt * ax0 + 0.5 * dt * tax0)
    length = sim.setup.domain.hi[0] - sim.setup.domain.lo[0]
    moved = np.mod(s["x"] - expected + 0.5 * length, length) - 0.5 * length
    assert np.abs(moved).max() < 1e-12 * length
    assert np.array_equal(s["tu"], 0.5 * dt * tax0)


def test_extra_stress_conserves_momentum(tmp_path):
    """The extra stress V_b (A_a + A_b) . grad W_ab is antisymmetric in a and b: with the
    pressure set to zero and an inviscid fluid it is the whole force, and sum_a m_a a_a is
    round-off (1e-12 of sum |m a|), with random velocities and random u~ - u."""
    sim = box(tmp_path)
    perturb(sim, seed=7, position=0.25, velocity=1.0)
    sim.initialise()
    s = sim.store
    rng = np.random.default_rng(8)
    s["tu"][:] = 0.1 * rng.standard_normal(s.n)
    s["tv"][:] = 0.1 * rng.standard_normal(s.n)
    s["p"][:] = 0.0
    next(st for st in sim.stepper.stages if st.name == "forces").run(sim.t)
    imbalance, scale = momentum_imbalance(sim)
    print(f"\nextra stress alone: |sum m a| / sum |m a| = {imbalance:.2e} (sum {scale:.3g})")
    assert scale > 0.0
    assert imbalance < 1e-12


@pytest.mark.parametrize("value", [0.0, -1.0])
def test_background_pressure_must_be_positive(make_config, value):
    with pytest.raises(ConfigError, match="physics.transport_velocity.background_pressure"):
        make_config(
            "poiseuille", physics={"transport_velocity": {**ON, "background_pressure": value}}
        )


def test_balsara_switch_is_off_in_shear_and_on_in_compression():
    """f = |div u| / (|div u| + |curl u| + 1e-4 c / h) (Balsara 1995): 0 for a shear flow,
    close to 1 for a compression, the same whichever the sign."""
    from jetsph.kernels.forces import balsara_factor

    c, inv_h = 580.0, 1e4
    assert balsara_factor(0.0, 2e5, 0.0, 0.0, c, inv_h) == 0.0
    # pure compression: 1 but for the floor 1e-4 c / h (0.3 % of this div u)
    div = 2e5
    expected = div / (div + 1e-4 * c * inv_h)
    assert balsara_factor(-1e5, 0.0, 0.0, -1e5, c, inv_h) == pytest.approx(expected, rel=1e-12)
    assert expected > 0.99
    assert balsara_factor(1e5, 3e4, 0.0, 1e5, c, inv_h) == balsara_factor(
        -1e5, -3e4, 0.0, -1e5, c, inv_h
    )


def test_switch_without_artificial_viscosity_is_a_config_error(make_config):
    config = make_config("poiseuille", physics={"artificial_viscosity_switch": "balsara"})
    with pytest.raises(ConfigError, match="physics.artificial_viscosity_switch"):
        simulation(config)
