"""The liquid/gas layer at density ratio 1000: at rest it stays at rest, and the
instability that the artificial viscosity removes is caught by the health check."""

from __future__ import annotations

import numpy as np
import pytest

from jetsph.health import SimulationError
from jetsph.scenes import simulation
from jetsph.verify import multiphase as mp
from jetsph.verify.cases import CASES, case_config
from jetsph.verify.multiphase import stratified_layer


def test_layer_at_rest_stays_at_rest(tmp_path):
    """20 000 steps under gravity at 20 particles over the height (the verification suite
    runs 40): no particle crosses the interface; after the hydrostatic start's transient the
    kinetic energy falls below that of the random start."""
    row = stratified_layer(20000, case_config)(20, tmp_path)
    print(f"\nlayer at rest, 20 across, 20 000 steps: {row}")
    assert row["error"] == 0.0
    assert row["kinetic_energy_growth"] < 1.0


def test_gas_layer_instability_without_artificial_viscosity_is_caught(make_config):
    """Without the artificial viscosity the gas between the top wall and the liquid goes
    unstable from a 1 mm/s disturbance (docs/numerics.md); the run stops with a diagnosis
    naming the gas, before any NaN."""
    config = make_config(
        "stratified_layer", scene={"particles_across": 20}, physics={"artificial_viscosity": 0.0}
    )
    sim = simulation(config)
    with pytest.raises(SimulationError) as failure:
        sim.advance_to(np.inf, max_steps=12000)
    print(f"\ndetected: {failure.value}")
    assert "phase 'gas'" in str(failure.value)
    assert np.isfinite(sim.store["u"]).all()


def test_wall_gas_layer_config_and_rungs(tmp_path):
    """Issue 14's wall gas layer is the layer at rest (ratio 1000, gravity, walls, the
    random start) without artificial viscosity, for 1e5 steps, claimed at 40 across."""
    config = mp.layer_config(case_config, 40, tmp_path, mp.WALL_GAS_STEPS, mp.WALL_GAS_PHYSICS)
    at_rest = mp.layer_config(case_config, 40, tmp_path, mp.LAYER_STEPS)
    physics = config["physics"]
    assert physics["artificial_viscosity"] == 0.0 < at_rest["physics"]["artificial_viscosity"]
    assert {k: v for k, v in physics.items() if k != "artificial_viscosity"} == {
        k: v for k, v in at_rest["physics"].items() if k != "artificial_viscosity"
    }
    assert physics["body_force"][1] < 0.0
    assert physics["wall_pressure"] == "extrapolated"  # the default of physics
    liquid, gas = config["phases"]
    assert liquid["density"] / gas["density"] == 1000.0
    assert config["scene"]["perturbation"] > 0.0
    assert config["time"]["max_steps"] == mp.WALL_GAS_STEPS == 100_000
    case = CASES["wall_gas_layer"]
    assert case.tolerance == 1.0 and case.claimed_from == 40
    assert 40 in case.ladder and case.quick == ()


def test_wall_gas_layer_measure_records_the_default_failure(tmp_path):
    """Under today's default (no artificial viscosity) the gas leaves through the top wall
    at 20 across after a few thousand steps: the measure records the stop, keeps the kinetic
    energy measured before it (far above that of the start) and makes the error inf."""
    out = stratified_layer(5000, case_config, mp.WALL_GAS_PHYSICS, "energy", samples=5)(
        20, tmp_path
    )
    print(f"\nwall gas layer, 20 across, default physics: {out}")
    assert out["failed_at_step"] < 5000 and "phase 'gas'" in out["failure"]
    assert out["error"] == np.inf
    assert out["kinetic_energy_max_ratio"] > 1.0
