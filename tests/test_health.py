"""A run that goes unstable stops with a diagnosis, writes the failing state and keeps its
last good checkpoint."""

import numpy as np
import pytest

from jetsph.errors import ConfigError
from jetsph.health import SimulationError
from jetsph.io import latest_checkpoint, load_checkpoint, read_snapshot
from jetsph.scenes import simulation


def test_too_large_time_step_is_caught_and_last_good_checkpoint_kept(make_config):
    cfg = make_config(
        "taylor_green",
        scene={"particles_across": 20},
        time={"end": 0.5, "dt": 0.01},  # 20 x the acoustic limit 0.25 dx / (c + U)
        output={"checkpoint_interval": 0.02},
    )
    sim = simulation(cfg)
    with pytest.raises(SimulationError) as info:
        sim.run()
    message = str(info.value)
    print("\n" + message)
    assert "particle" in message and f"step {info.value.step}" in message
    assert "density" in message or "non-finite" in message
    directory = sim.directory
    assert (directory / "failure.txt").read_text().strip() == message
    fields, attrs = read_snapshot(directory / f"failure_{info.value.step:08d}.h5")
    assert attrs["step"] == info.value.step and "density" in fields
    good = load_checkpoint(latest_checkpoint(directory))
    assert good.step < info.value.step
    assert all(np.isfinite(v).all() for v in good.arrays.values())


def test_nan_is_diagnosed(make_config):
    sim = simulation(make_config("couette", scene={"particles_across": 10}, time={"end": 1.0}))
    sim.initialise()
    sim.store["u"][np.flatnonzero(sim.fluid)[3]] = np.nan
    with pytest.raises(SimulationError, match="non-finite state"):
        sim.advance_to(1.0, max_steps=1)


@pytest.mark.parametrize(("mass_factor", "cause"), [(1.5, "Compression"), (0.5, "Rarefaction")])
def test_density_runaway_names_compression_or_rarefaction(make_config, mass_factor, cause):
    """rho = m / V (Eq. 6): a particle of half or 1.5 times its mass is 50 % off rho0 after
    one step, and the diagnosis names which of the two it is."""
    sim = simulation(make_config("couette", scene={"particles_across": 10}, time={"end": 1.0}))
    sim.initialise()
    sim.store["m"][np.flatnonzero(sim.fluid)[40]] *= mass_factor
    with pytest.raises(SimulationError, match=f"{cause} beyond the weakly-compressible") as info:
        sim.advance_to(1.0, max_steps=1)
    print(f"\n{info.value}")


def test_particle_through_a_wall_is_diagnosed(make_config):
    # A fixed time step: the adaptive one would shorten to keep the particle within 0.25 h.
    cfg = make_config("couette", scene={"particles_across": 10}, time={"end": 1.0, "dt": 1e-3})
    sim = simulation(cfg)
    sim.initialise()
    i = np.flatnonzero(sim.fluid)[0]
    sim.store["v"][i] = -1.0  # one step of 1 ms carries it 10 dx, through the lower wall
    with pytest.raises(SimulationError, match="left the fluid region"):
        sim.advance_to(1.0, max_steps=1)


def test_a_run_without_checkpoint_interval_still_keeps_a_good_state(make_config):
    """Checkpoints default to ten per run, so a failure keeps a recent healthy state."""
    cfg = make_config("taylor_green", scene={"particles_across": 20}, time={"end": 0.5, "dt": 0.01})
    del cfg["output"]["checkpoint_interval"]  # the built-in config sets one
    sim = simulation(cfg)
    with pytest.raises(SimulationError) as info:
        sim.run()
    good = load_checkpoint(latest_checkpoint(sim.directory))
    print(f"\nfailed at step {info.value.step}; last good checkpoint at step {good.step}")
    assert 0 < good.step < info.value.step


@pytest.mark.parametrize(("max_mach", "stops"), [(0.3, True), ({"liquid": 1.0}, False)])
def test_the_mach_limit_is_per_phase(make_config, max_mach, stops):
    """A liquid particle at Mach 0.5 of its own phase (c_l = 18.7 m/s) stops a run at the
    default limit and passes one that gives the liquid a limit of 1 (the gas keeps 0.3)."""
    cfg = make_config("stratified_layer", scene={"particles_across": 10}, time={"end": 1.0},
                      run={"max_mach": max_mach})  # fmt: skip
    sim = simulation(cfg)
    sim.initialise()
    liquid = np.flatnonzero(sim.fluid & (sim.store["phase"] == 0))
    sim.store["u"][liquid[len(liquid) // 2]] = 0.5 * sim.phases.sound_speed[0]
    if stops:
        with pytest.raises(SimulationError, match=r"phase 'liquid'.*run.max_mach = 0.3") as info:
            sim.advance_to(1.0, max_steps=1)
        print(f"\n{info.value}")
    else:
        sim.advance_to(1.0, max_steps=1)
        assert sim.step == 1


def test_a_mach_limit_of_an_undefined_phase_is_refused(make_config):
    match = r"run.max_mach.oil: not a defined phase; allowed: gas, liquid"
    with pytest.raises(ConfigError, match=match):
        make_config(
            "stratified_layer", scene={"particles_across": 10}, run={"max_mach": {"oil": 1}}
        )


def test_the_parallel_count_fails_exactly_where_the_scan_does():
    """count_unhealthy (the parallel fast path) is 0 exactly when health_scan finds no
    failure: random particles, each test's failure injected alone and all together."""
    from jetsph.kernels.integration import HEALTHY, count_unhealthy, health_scan
    from jetsph.particles import BUFFER, FLUID, WALL_NO_SLIP

    rng = np.random.default_rng(7)
    n = 500
    base = {
        "kind": rng.choice([FLUID, WALL_NO_SLIP, FLUID | BUFFER], n).astype(np.int8),
        "phase": rng.integers(0, 2, n).astype(np.int8),
        "x": rng.uniform(0, 1, n), "y": rng.uniform(0, 1, n),
        "u": rng.normal(0, 0.1, n), "v": rng.normal(0, 0.1, n),
        "ax": rng.normal(0, 1, n), "ay": rng.normal(0, 1, n),
        "rho": rng.uniform(990, 1010, n),
    }  # fmt: skip
    fluid = int(np.flatnonzero(base["kind"] == FLUID)[17])
    faults = {
        "none": {},
        "nan": {"ay": np.nan},
        "outside": {"x": 1.5},
        "density": {"rho": 1300.0},
        "mach": {"u": 5.0},
        "all": {"ay": np.nan, "x": 1.5, "rho": 1300.0, "u": 5.0},
    }
    for name, fault in faults.items():
        f = {k: v.copy() for k, v in base.items()}
        for k, value in fault.items():
            f[k][fluid] = value
        args = (
            f["kind"], f["phase"], f["x"], f["y"], f["u"], f["v"], f["ax"], f["ay"], f["rho"],
            np.array([1000.0, 1000.0]), np.array([10.0, 10.0]), 0.1, np.array([0.3, 0.3]),
            0.0, 0.0, 1.0, 1.0,
        )  # fmt: skip
        count = count_unhealthy(*args)
        code, _ = health_scan(*args)
        print(f"{name}: count {count}, scan code {code}")
        assert (count == 0) == (code == HEALTHY)
        assert (code == HEALTHY) == (name == "none")
