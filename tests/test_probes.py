"""Probes as a solver feature: the kernel sums against brute force, the probe file of a run,
its restart, and bad probe configs."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from jetsph.config import ConfigError
from jetsph.kernels.quintic import w_value
from jetsph.particles import FLUID
from jetsph.scenes import simulation

PROBES = {
    "interval": 0.01, "phase": "upper", "fields": ["u", "v", "p"],
    # deep in the band (upper), deep outside it, and a row across the lower interface
    "points": [[0.5, 1.0], [0.5, 0.1]],
    "lines": [{"start": [0.05, 0.5], "step": [0.1, 0.0], "count": 4}],
}  # fmt: skip
SCENE = {"particles_across": 16, "velocity_difference": 0.0, "amplitude": 0.0,
         "displacement": 0.02, "mean_velocity": 1.0}  # fmt: skip


def _config(make_config, subdir="run", end=0.06, **probes):
    return make_config(
        "shear_layer", subdir, scene=SCENE, time={"end": end},
        physics={"surface_tension": []}, probes={**PROBES, **probes},
        output={"checkpoint_interval": 0.03},  # the same events (and steps) in every run
    )  # fmt: skip


def test_probe_sums_match_brute_force(make_config):
    """Kernel sums over the cell grid = the same sums over every fluid particle."""
    sim = simulation(_config(make_config))
    sim.initialise()
    s, ns = sim.store, sim.stepper.search
    sim.probes.sample(0.0)
    got = sim.probes._sums.copy()
    fluid = s["kind"] == FLUID
    inv_h = 1.0 / ns.h
    for p, (px, py) in enumerate(sim.probes.position):
        dx = (px - s["x"] + 0.5 * ns.period_x) % ns.period_x - 0.5 * ns.period_x
        dy = (py - s["y"] + 0.5 * ns.period_y) % ns.period_y - 0.5 * ns.period_y
        r = np.hypot(dx, dy)
        near = fluid & (r < ns.support)
        w = s["vol"][near] * np.array([w_value(q * inv_h, inv_h * inv_h) for q in r[near]])
        assert got[p, 0] == pytest.approx(w.sum(), rel=1e-12)
        assert got[p, 1] == pytest.approx(w[s["phase"][near] == 0].sum(), rel=1e-12, abs=1e-15)
        assert got[p, 2] == pytest.approx(np.sum(w * s["u"][near]), rel=1e-12)


def test_a_run_writes_its_probe_signals(make_config):
    config = _config(make_config)
    sim = simulation(config)
    sim.run()
    with h5py.File(sim.directory / "probes.h5") as f:
        g = f["probes"]
        t, liquid, frac = g["time"][...], g["liquid"][...], g["liquid_fraction"][...]
        assert list(g.attrs["names"]) == [f"P{k}" for k in range(6)]
        assert g.attrs["phase"] == "upper" and g.attrs["sample_interval"] == 0.01
        np.testing.assert_allclose(t, np.arange(7) * 0.01, rtol=0, atol=1e-15)
        assert liquid.shape == frac.shape == (7, 6) and g["fields/u"].shape == (7, 6)
        # the sampled u is the advection velocity, up to the start's acoustic ripple (0.4 %)
        np.testing.assert_allclose(g["fields/u"][...][:, :2], 1.0, atol=1e-2)
    np.testing.assert_array_equal(liquid[:, 0], 1.0)  # in the band
    np.testing.assert_array_equal(liquid[:, 1], 0.0)  # outside
    assert np.all((liquid == 0) | (liquid == 1)) and np.all((frac >= 0) & (frac <= 1))


def test_probe_signals_survive_a_restart(make_config):
    """Stopped at a checkpoint and restarted, the probe file equals an uninterrupted one."""
    whole = _config(make_config, "whole", end=0.06)
    simulation(whole).run()
    simulation(_config(make_config, "split", end=0.03)).run()
    simulation(_config(make_config, "split", end=0.06)).run(restart=True)
    with (
        h5py.File(f"{whole['output']['directory']}/probes.h5") as a,
        h5py.File(f"{whole['output']['directory'].replace('whole', 'split')}/probes.h5") as b,
    ):
        for name in ("time", "liquid", "liquid_fraction", "fields/v"):
            assert a["probes"][name][...].tobytes() == b["probes"][name][...].tobytes(), name


@pytest.mark.parametrize(
    ("probes", "message"),
    [
        ({"phase": "air"}, "probes.phase: 'air' is not a defined phase"),
        ({"names": ["A", "B"]}, "probes.names: 2 names for 6 probes"),
        ({"points": [[0.5, 3.0]], "lines": []}, None),  # periodic in y: wrapped, allowed
        ({"points": [], "lines": []}, "no probe"),
    ],
)
def test_bad_probe_config_names_the_field(make_config, probes, message):
    if message is None:
        simulation(_config(make_config, **probes))
        return
    with pytest.raises(ConfigError, match=message):
        simulation(_config(make_config, **probes))


def test_probe_outside_the_fluid_region_is_refused(make_config):
    config = make_config(
        "couette", scene={"particles_across": 10},
        probes={"interval": 0.01, "phase": "water", "points": [[0.0, 2.0]]},
    )  # fmt: skip
    with pytest.raises(ConfigError, match="outside the fluid region"):
        simulation(config)


def test_a_probe_set_without_fields_resumes_and_writes(tmp_path):
    """Liquid presence only (the atomizer's probes): the samples read back at a restart have
    the (0, P) shape of those recorded, so the file is written again (before: a ragged array)."""
    from jetsph.io.probe_file import ProbeRecorder

    def recorder():
        return ProbeRecorder(tmp_path, ["a", "b"], np.zeros((2, 2)), "liquid", [], 0.1)

    first = recorder()
    for t in (0.0, 0.1):
        first.record(t, np.array([0.0, 1.0]), np.zeros((0, 2)))
    first.write()
    resumed = recorder()
    resumed.resume(0.1)
    resumed.record(0.2, np.array([1.0, 1.0]), np.zeros((0, 2)))
    with h5py.File(resumed.write()) as f:
        np.testing.assert_array_equal(f["probes"]["time"][...], [0.0, 0.1, 0.2])
        np.testing.assert_array_equal(f["probes"]["liquid"][...], [[0, 1], [0, 1], [1, 1]])
