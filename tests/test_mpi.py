"""The same run on 1, 2 and 3 MPI ranks, launched with the mpiexec of the environment (the
PyPI `mpich` wheel puts it next to the interpreter: `pip install -e .[mpi]`).

The agreement asked for is bitwise, not "to round-off": every neighbour sum adds the same
terms in the same order on any number of ranks (the store is sorted by cell and global id,
and a halo copy carries its owner's numbers exactly), and the only reductions that feed the
physics are maxima, which do not depend on the order. A tolerance would hide a halo that is
one field short; equality does not.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from jetsph.config import overlay
from jetsph.io.snapshots import read_snapshot

MPIEXEC = Path(sys.executable).parent / "mpiexec"
if not MPIEXEC.exists():
    if os.environ.get("JETSPH_REQUIRE_MPI") == "1":
        raise RuntimeError(f"no mpiexec at {MPIEXEC}: install the mpi extra (pip install .[mpi])")
    pytest.skip(
        f"no mpiexec next to {sys.executable} (pip install .[mpi])", allow_module_level=True
    )

STEPS = 500
# The smoke atomizer (13 000 particles) in 60 steps, its gas inflows ramped over 0.05 of
# an acoustic crossing (21 steps): their fastest rows create particles from step 51 on,
# the rebalance at step 50 re-cuts the boxes.
STEPS_OF = {"atomizer": 60}
SCENE_OF = {"atomizer": {"inflow_ramp": 0.05}}
OPEN = ("open_channel", "atomizer")  # scenes with open boundaries
# Probes added to the vortex (the atomizer has its own P0..P29 on both interfaces).
PROBES = {"taylor_green": {"interval": 0.001, "phase": "fluid",
                           "points": [[0.25, 0.25], [0.5, 0.7]],
                           "lines": [{"start": [0.05, 0.5], "step": [0.1, 0.0], "count": 10}],
                           "fields": ["u", "v", "p"]}}  # fmt: skip
TIMEOUT = 300


def write_config(directory: Path, name: str, across: int | None, steps: int, **blocks) -> Path:
    """The built-in config of scene `name`, small (`across` particles across, where the scene
    has that knob), `steps` steps, outputs at the end only."""
    out = subprocess.run(
        [sys.executable, "-m", "jetsph.cli", "validate", name],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    config = yaml.safe_load(out.stdout)
    if across is not None:
        config["scene"]["particles_across"] = across
    config["time"]["max_steps"] = steps
    config["output"] = {"directory": str(directory / "out"), "checkpoint_interval": 1.0e3}
    # Re-cut often (checked every 5 builds of the neighbour lists, at 1 % imbalance) so that
    # rebalancing is exercised too.
    config = overlay(
        config,
        {"run": {"progress_interval": 0}},
        {"run": {"decomposition": {"rebalance_interval": 5, "imbalance": 0.01}}},
        blocks,
    )
    path = directory / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    return path


def blocks_of(scene: str) -> dict:
    """The blocks a scene's runs add: its probes (none where PROBES has no entry) and its
    scene block's changes (SCENE_OF)."""
    blocks = {"probes": PROBES[scene]} if scene in PROBES else {}
    return {**blocks, "scene": SCENE_OF[scene]} if scene in SCENE_OF else blocks


def launch(ranks: int, *args: str) -> list[str]:
    command = [sys.executable, "-m", "jetsph.cli", "-q", *args]
    return command if ranks == 1 else [str(MPIEXEC), "-n", str(ranks), *command]


def run(ranks: int, *args: str, expect: int = 0) -> subprocess.CompletedProcess:
    done = subprocess.run(launch(ranks, *args), capture_output=True, text=True, timeout=TIMEOUT)
    assert done.returncode == expect, done.stderr[-3000:]
    return done


def last_snapshot(directory: Path) -> dict[str, np.ndarray]:
    fields, _ = read_snapshot(sorted(directory.glob("snapshot_*.h5"))[-1])
    return fields


def assert_bitwise(reference: dict, other: dict, label: str) -> None:
    for name, values in reference.items():
        diff = np.abs(values.astype(float) - other[name].astype(float)).max()
        print(f"{label}: {name} max difference {diff:.3g}")
        assert np.array_equal(values, other[name]), f"{label}: {name} differs by up to {diff}"


@pytest.fixture(
    scope="module", params=["taylor_green", "square_droplet", "open_channel", "atomizer"]
)
def runs(request, tmp_path_factory):
    """The scene run for STEPS steps (STEPS_OF) on 1, 2 and 3 ranks (TGV: periodic with
    shifting; the droplet: liquid and gas at density ratio 1000 with surface tension; the
    open channel: particles created at the inflow and removed at the outflow, which every
    rank must agree on, ids included; the smoke atomizer: inflow and outflow buffers, no-slip
    and slip walls, surface tension, the slice corrections and the probes at once)."""
    scene = request.param
    across = {"taylor_green": 24, "square_droplet": 20, "open_channel": 10}.get(scene)
    # Two steps first, so that every run below loads the kernels from the disk cache: a
    # force pass compiled in the process differs from the cached one in the last bits
    # (measured on square_droplet: 3e-13 m/s after 500 steps; docs/numerics.md, "The
    # step's structure"), and on a cold cache the 1-rank run would be the only one to
    # compile it.
    warm = tmp_path_factory.mktemp(f"{scene}-warm")
    run(1, "run", str(write_config(warm, scene, across, 2, **blocks_of(scene))))
    out = {}
    for ranks in (1, 2, 3):
        directory = tmp_path_factory.mktemp(f"{scene}-{ranks}")
        steps = STEPS_OF.get(scene, STEPS)
        run(ranks, "run", str(write_config(directory, scene, across, steps, **blocks_of(scene))))
        out[ranks] = directory / "out"
    return scene, across, out


def test_one_two_and_three_ranks_agree_bitwise(runs):
    scene, _, out = runs
    reference = last_snapshot(out[1])
    for ranks in (2, 3):
        assert_bitwise(reference, last_snapshot(out[ranks]), f"{scene} {ranks} ranks")


def test_particle_count_and_mass_are_conserved_across_migrations(runs):
    scene, _, out = runs
    for ranks in (2, 3):
        profile = json.loads((out[ranks] / "run_profile.json").read_text())
        stats = profile["parallel"]
        migrated = sum(r["migrated"] for r in stats)
        owned = [r["owned"] for r in stats]
        print(f"{scene} {ranks} ranks: {migrated} migrations, owned {owned}, halo", end=" ")
        print([round(r["halo_mean"]) for r in stats])
        rebalances = stats[0]["rebalances"]
        print(f"{scene} {ranks} ranks: {rebalances} rebalances")
        if scene == "taylor_green":  # the droplet's particles hardly move in 500 steps
            assert migrated > 0, "the particles crossed no rank boundary: nothing was tested"
            assert rebalances > 0, "the vortex never unbalanced the counts: no re-cut tested"
        assert sum(owned) == profile["particles"]
        if scene in OPEN:
            balance = profile["mass_balance"]
            print(f"{scene} {ranks} ranks: mass balance {balance}")
            assert balance["mass_created"] > 0
            # the atomizer's cavity starts at rest: nothing reaches its outlet in 60 steps
            assert balance["mass_removed"] > 0 or scene == "atomizer"
            # relative to the mass created: exact but for the rounding of the domain's mass
            # sum (a lost or doubled particle is its mass over the created, 1e-2 or more)
            rounding = 1e3 * np.finfo(float).eps * balance["mass_domain"]
            assert abs(balance["imbalance"]) < rounding / balance["mass_created"]
    # Each global id once (a closed scene: its ids of the start, 0..N-1), with its mass
    # unchanged to the bit (the run checks the count at every health check too).
    from jetsph.io import load_checkpoint

    for ranks in (1, 2, 3):
        checkpoint = load_checkpoint(sorted(out[ranks].glob("checkpoint_*.h5"))[-1])
        arrays = checkpoint.arrays
        gid = arrays["gid"]
        assert np.all(np.diff(gid) > 0) and gid.max() < checkpoint.scalars["next_gid"]
        if scene not in OPEN:
            assert np.array_equal(gid, np.arange(gid.size))
        if ranks == 1:
            mass, ids = arrays["m"], gid
        assert np.array_equal(arrays["m"], mass) and np.array_equal(gid, ids)


def test_a_restart_on_another_rank_count_continues_bitwise(runs, tmp_path):
    scene, across, out = runs
    steps = STEPS_OF.get(scene, STEPS) // 2  # the probes as in the runs: the same sample times
    config = write_config(tmp_path, scene, across, steps, **blocks_of(scene))
    run(2, "run", str(config))
    run(3, "run", str(config), "--restart")
    assert_bitwise(last_snapshot(out[1]), last_snapshot(tmp_path / "out"), f"{scene} 2 -> 3")


def test_walls_cross_viscosity_and_slice_corrections_agree_bitwise_on_three_ranks(tmp_path):
    """The passes the two scenes above do not have: wall particles (Adami), the velocity
    gradient and Cross viscosity of a shear-thinning liquid, Eq. 15 and Eq. 16."""
    from jetsph.models import L2_CROSS

    liquid = {"name": "l2", "density": 1000.0, "sound_speed": 20.0, "gamma": 7.0,
              "viscosity_model": "cross", "cross": dict(L2_CROSS)}  # fmt: skip
    corrections = {"cylindrical_viscosity": {"enabled": True}, "radial_velocity": {"enabled": True}}
    out = {}
    for ranks in (1, 3):
        directory = tmp_path / str(ranks)
        directory.mkdir()
        config = write_config(
            directory, "poiseuille", 16, 300, scene={"centred": True},
            physics={"body_force": [250.0, 0.0], "slice_corrections": corrections},
        )  # fmt: skip
        data = yaml.safe_load(config.read_text())
        data["phases"] = [liquid]
        config.write_text(yaml.safe_dump(data))
        run(ranks, "run", str(config))
        out[ranks] = last_snapshot(directory / "out")
    assert_bitwise(out[1], out[3], "Cross channel in the slice, 3 ranks")


def test_hyperviscosity_agrees_bitwise_on_three_ranks(tmp_path):
    """The hyperviscosity's two Laplacian passes, their sync points and the walls' mirror
    between them (models.HyperViscosity): the air channel, 16 across, 300 steps."""
    out = {}
    for ranks in (1, 3):
        directory = tmp_path / str(ranks)
        directory.mkdir()
        config = write_config(
            directory, "poiseuille", 16, 300,
            physics={"body_force": [29000.0, 0.0], "background_pressure": 2000.0,
                     "hyperviscosity": 4.0},
        )  # fmt: skip
        data = yaml.safe_load(config.read_text())
        air = {"name": "air", "density": 1.2, "viscosity": 1.8e-5, "sound_speed": 580.0}
        data["phases"] = [air]
        data["scene"]["width"] = 1.6e-3
        config.write_text(yaml.safe_dump(data))
        run(ranks, "run", str(config))
        out[ranks] = last_snapshot(directory / "out")
    assert_bitwise(out[1], out[3], "air channel with the hyperviscosity, 3 ranks")


# Walls that carry state of their own, 300 steps on 1 and 3 ranks:
# - a lip of half a spacing between liquid and gas (models.SidedWalls): its wall particles'
#   body and side travel with them, and the pairs it hides are dropped on every rank alike,
#   halo copies included;
# - the wall whose density follows Eq. 6 (physics.wall_pressure: summation) under a gas
#   layer at density ratio 1000: its fill n_w, set at the first wall pass, travels with it.
WALLS_WITH_STATE = {
    "separated_layers": (16, {"scene": {"separator_thickness": 0.5 / 16}}),
    "stratified_layer": (
        10,
        {"physics": {"wall_pressure": "summation", "artificial_viscosity": 0.0}},
    ),
}


@pytest.mark.parametrize("scene", sorted(WALLS_WITH_STATE))
def test_walls_with_state_of_their_own_agree_bitwise_on_three_ranks(tmp_path, scene):
    across, blocks = WALLS_WITH_STATE[scene]
    out = {}
    for ranks in (1, 3):
        directory = tmp_path / str(ranks)
        directory.mkdir()
        config = write_config(directory, scene, across, 300, **blocks)
        run(ranks, "run", str(config))
        out[ranks] = last_snapshot(directory / "out")
    assert_bitwise(out[1], out[3], f"{scene}, 3 ranks")


def test_probes_h5_is_the_same_to_the_bit_on_one_two_and_three_ranks(runs):
    """The root adds every rank's probe terms in one canonical order (kernels/probe_sums.py).
    Before: the ranks' partial sums were added, and 27 of 48 pressure samples differed in
    the last bit on 2 ranks (already at t = 0)."""
    import h5py

    scene, _, out = runs
    if not (out[1] / "probes.h5").exists():
        pytest.skip(f"{scene} has no probes")
    data = {}
    for ranks in (1, 2, 3):
        with h5py.File(out[ranks] / "probes.h5") as f:
            data[ranks] = {name: f[name][...] for name in _datasets(f)}
    print(f"{scene}: {data[1]['probes/time'].size} probe samples")
    if scene in PROBES:  # the atomizer's 60 steps are about one sample interval
        assert "probes/fields/p" in data[1] and data[1]["probes/time"].size > 10
    for ranks in (2, 3):
        assert_bitwise(data[1], data[ranks], f"{scene} probes.h5 {ranks} ranks")


def _datasets(f) -> list[str]:
    names = []
    f.visititems(lambda name, obj: names.append(name) if hasattr(obj, "shape") else None)
    return names


def test_a_failure_on_one_rank_stops_every_rank_with_its_diagnosis(tmp_path):
    """A time step far too large: the health check fails on the ranks that see it; the
    others learn of it at the same check, and all exit with the 'unstable' code."""
    config = write_config(tmp_path, "taylor_green", 24, 200, time={"dt": 0.05})
    done = run(3, "run", str(config), expect=3)
    assert "simulation stopped" in done.stderr
    assert (tmp_path / "out" / "failure.txt").exists()


def test_an_output_error_on_the_root_does_not_leave_the_others_waiting(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    config = write_config(tmp_path, "taylor_green", 24, 10)
    done = run(2, "run", str(config), "--output", str(blocker / "out"), expect=2)
    assert f"output.directory: {str(blocker / 'out')!r} lies inside the file" in done.stderr


def start_long_run(tmp_path: Path, **run_block) -> tuple[subprocess.Popen, int, Path]:
    """A 2-rank run that would take hours, once it is in the time loop: its first checkpoint
    is written (the run's own signal, no sleep). Returns it, the pid of rank 0 (from the lock
    file of the output directory) and its stderr file."""
    config = write_config(
        tmp_path, "taylor_green", 24, 10**5, time={"end": 50.0},
        output={"checkpoint_interval": 1.0e-3}, run=run_block,
    )  # fmt: skip
    log = tmp_path / "stderr"
    proc = subprocess.Popen(launch(2, "run", str(config)), stderr=log.open("w"))
    out = tmp_path / "out"
    deadline = time.monotonic() + 120
    while not any(out.glob("checkpoint_*.h5")):
        assert proc.poll() is None, "the run ended before it could be interrupted"
        assert time.monotonic() < deadline, "the run wrote no checkpoint in 120 s"
        time.sleep(0.05)
    return proc, json.loads((out / ".jetsph.lock").read_text())["pid"], log


def test_a_rank_that_dies_ends_the_run_instead_of_hanging(tmp_path):
    proc, root, _ = start_long_run(tmp_path)
    try:
        os.kill(root, signal.SIGKILL)
        code = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            pytest.fail("the run hung after a rank died")
    print(f"mpiexec exited with {code} after a rank was killed")
    assert code != 0


def test_a_stopped_rank_is_named_by_the_watchdog_and_the_job_ends(tmp_path):
    """SIGSTOP of one of 2 ranks: before, the other waited at its next sync point forever
    (busy, the log silent). Now it waits run.collective_timeout, asks the others, names the
    one that does not answer and aborts the job."""
    proc, root, log = start_long_run(tmp_path, collective_timeout=2.0)
    os.kill(root, signal.SIGSTOP)
    try:
        code = proc.wait(timeout=120)
    except subprocess.TimeoutExpired:
        code = None
    finally:
        os.kill(root, signal.SIGCONT) if proc.poll() is None else None
        proc.kill()
        proc.wait()
    text = log.read_text()
    print(text[-1500:])
    assert code is not None, "the job hung with a stopped rank"
    assert code != 0
    assert "rank 1 waited 2 s" in text and "for rank 0, which did not answer" in text


def test_verification_refuses_several_ranks_on_every_rank():
    """Its cases measure the error on the particles of one process: on two ranks each would
    see half of them. Every rank says so and leaves with the bad-input code."""
    done = run(2, "verify", "--cases", "poiseuille", "--ladder", "10", expect=2)
    assert "allowed: 1 rank" in done.stderr
