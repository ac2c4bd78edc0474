"""The liquid/gas layer at density ratio 1000: at rest it stays at rest, and the
instability that the artificial viscosity removes is caught by the health check."""

from __future__ import annotations

import numpy as np
import pytest

from jetsph.health import SimulationError
from jetsph.scenes import simulation
from jetsph.verify.cases import case_config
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
