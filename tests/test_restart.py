"""A run that stops at a checkpoint and restarts ends bit-identical to one that did not."""

from pathlib import Path

import numpy as np
import pytest

from jetsph.io import latest_checkpoint, load_checkpoint, read_snapshot
from jetsph.scenes import simulation

CASES = {
    # periodic, with particle shifting (its gradients are recomputed, not checkpointed)
    "taylor_green": {"scene": {"particles_across": 20}, "time": {"end": 0.04}},
    # walls with a moving lid
    "couette": {"scene": {"particles_across": 10}, "time": {"end": 0.02}},
    # the continuity density (physics.density): rho and its rate are restart state
    "poiseuille": {
        "scene": {"particles_across": 10},
        "time": {"end": 0.02},
        "physics": {"density": "continuity"},
    },
    # two phases at density ratio 1000, surface tension, damped start (interface fields
    # are recomputed, not checkpointed)
    # open boundaries: particles created at the inflow and removed at the outflow while it
    # runs (the restart falls between creations), ids allocated past the scene's
    "open_channel": {"scene": {"particles_across": 10}, "time": {"end": 0.02}},
    "static_droplet": {
        "scene": {"particles_across": 16, "radius": 0.2},
        "time": {"end": 0.002},
        "physics": {"relaxation": {"duration": 0.001, "timescale": 0.01}},
    },
    # a lip of half a spacing between liquid and gas (walls with sides: body and side are
    # checkpointed, the pairs the lip hides are dropped again after the restart)
    # the smoke atomizer (inflow and outflow buffers, no-slip and slip walls, surface
    # tension, the slice corrections, probes) for 1 us, 59 steps, its gas inflows ramped
    # over 0.34 us (0.05 crossings): they create particles after the restart
    "atomizer": {"time": {"end": 1.0e-6}, "scene": {"inflow_ramp": 0.05}},
    # the wall whose density follows Eq. 6 (its fill n_w is set once and checkpointed) under
    # a gas layer at density ratio 1000, about 190 steps
    "stratified_layer": {
        "scene": {"particles_across": 10},
        "time": {"end": 0.008},
        "physics": {"wall_pressure": "summation", "artificial_viscosity": 0.0},
    },
    "separated_layers": {
        "scene": {"particles_across": 16, "separator_thickness": 0.5 / 16},
        "time": {"end": 0.004},
    },
}


def sim_dir(config):
    return Path(config["output"]["directory"])


@pytest.mark.parametrize("scene", sorted(CASES))
def test_restart_is_bit_identical(scene, make_config):
    over = CASES[scene]
    end = over["time"]["end"]
    output = {"checkpoint_interval": end / 2, "snapshot_interval": end / 4}
    whole = make_config(scene, "whole", **over, output=output)
    simulation(whole).run()

    first = make_config(scene, "split", **{**over, "time": {"end": end / 2}}, output=output)
    simulation(first).run()
    resumed_from = latest_checkpoint(first["output"]["directory"])
    second = make_config(scene, "split", **over, output=output)
    resumed = simulation(second)
    resumed.run(restart=True)

    # Closed scenes keep their neighbour lists across steps: a restart between two builds
    # must rebuild them at the saved reference positions to continue bit for bit.
    saved = load_checkpoint(resumed_from).arrays
    if "x_ref" in saved:
        moved = np.hypot(saved["x"] - saved["x_ref"], saved["y"] - saved["y_ref"]).max()
        print(f"{scene}: the restart is {moved:.3g} m from the last build's positions")
        assert moved > 0.0, "the restart fell on a build: the references were not tested"
    a = load_checkpoint(latest_checkpoint(whole["output"]["directory"]))
    b = load_checkpoint(latest_checkpoint(second["output"]["directory"]))
    assert a.step == b.step and a.time == b.time
    for name, values in a.arrays.items():
        assert values.tobytes() == b.arrays[name].tobytes(), name
    # the snapshot series of the restarted run is complete and ends on the same state
    steps = resumed.writer.steps
    assert len(steps) == 5
    fa, _ = read_snapshot(simulation(whole).writer.path_for(a.step))
    fb, _ = read_snapshot(resumed.writer.path_for(b.step))
    np.testing.assert_array_equal(fa["velocity"], fb["velocity"])
    if scene in ("open_channel", "atomizer"):
        created = a.scalars["open_created"] - load_checkpoint(resumed_from).scalars["open_created"]
        print(f"{scene}: {created:.0f} particles created after the restart")
        assert created > 0 and a.scalars == b.scalars
        # the mass balance of the restarted run continues the one of its first part (whose
        # shorter end gives it more rows) and ends on the same row
        balance = [
            (sim_dir(c) / "mass_balance.csv").read_text().splitlines() for c in (whole, second)
        ]
        rows = [int(line.split(",")[0]) for line in balance[1][1:]]
        assert rows == sorted(set(rows)) and balance[0][-1] == balance[1][-1]
    print(f"\n{scene}: {a.step} steps, restart at step {steps[2]} bit-identical")


def test_restart_refuses_a_changed_scene(make_config):
    from jetsph.config import ConfigError

    cfg = make_config("couette", scene={"particles_across": 10}, time={"end": 0.002})
    simulation(cfg).run()
    changed = make_config(
        "couette", scene={"particles_across": 10, "wall_velocity": 1.0e-5}, time={"end": 0.004}
    )
    with pytest.raises(ConfigError, match="scene: differs from the checkpoint"):
        simulation(changed).run(restart=True)


def test_thread_count_does_not_change_the_result(make_config):
    """Every neighbour sum is gathered by one thread in a fixed order, so 1 and 2 threads
    give the same bits."""
    results = []
    for threads in (1, 2):
        cfg = make_config(
            "taylor_green", f"t{threads}", scene={"particles_across": 20},
            time={"end": 0.02}, run={"threads": threads},
        )  # fmt: skip
        sim = simulation(cfg)
        sim.advance_to(0.02)
        results.append({k: sim.store[k].copy() for k in sim.store.state_fields})
    for name, values in results[0].items():
        assert values.tobytes() == results[1][name].tobytes(), name


def test_a_fresh_run_replaces_the_outputs_of_an_earlier_one(make_config):
    scene = {"particles_across": 10}
    output = {"snapshot_interval": 0.001, "checkpoint_interval": 0.002}
    first = make_config("couette", scene=scene, time={"end": 0.004}, output=output)
    simulation(first).run()
    output = {"snapshot_interval": 0.002}
    second = make_config("couette", scene=scene, time={"end": 0.002}, output=output)
    sim = simulation(second)
    sim.run()
    assert len(sim.writer.steps) == 2  # t = 0 and t = 0.002 of the second run only
    assert load_checkpoint(latest_checkpoint(sim.directory)).time == 0.002
