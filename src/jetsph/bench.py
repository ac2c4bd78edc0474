"""Benchmark: particle-steps per second of the Taylor-Green scene (single phase) and of the
square droplet (two phases, density ratio 1000, surface tension) and memory per particle.

Each measurement runs in a fresh child process, so that its peak resident memory belongs to
it alone: memory per particle is the slope of peak memory between a small and the full run
(what the particles cost, without the interpreter and the compiled kernels).
"""

from __future__ import annotations

import json
import logging
import math
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable

from .config import load_config, validate_config
from .scenes import builtin_config, scene_schemas, simulation

log = logging.getLogger(__name__)

WARMUP_STEPS = 5  # compiles the kernels and fills the buffers before timing
SMALL_SIDE = 20  # the small run of the memory slope
BENCH_SCENES = ("taylor_green", "square_droplet")
DROPLET_SIZES = (6400, 40000)  # the square droplet sizes of the multiphase benchmark


def bench_config(
    scene: str,
    side: int,
    threads: int,
    directory: str,
    edit: Callable[[dict], dict] | None = None,
) -> dict:
    """The validated built-in config of `scene` at side x side particles, writing into
    `directory`, on `threads` threads; `edit` may change the loaded config first."""
    config = load_config(builtin_config(scene), scene_schemas())
    config["scene"]["particles_across"] = side
    config["output"] = {"directory": directory}
    config["run"].update(threads=threads, progress_interval=0.0)
    if edit is not None:
        config = edit(config)
    return validate_config(config, scene_schemas())


def measure(
    scene: str,
    side: int,
    steps: int,
    threads: int,
    edit: Callable[[dict], dict] | None = None,
) -> dict:
    """Time `steps` steps of a scene with side x side particles on `threads` threads (after
    WARMUP_STEPS untimed ones); `edit` changes the config (see bench_config)."""
    with tempfile.TemporaryDirectory() as tmp:
        sim = simulation(bench_config(scene, side, threads, tmp, edit))
        sim.advance_to(math.inf, max_steps=WARMUP_STEPS)
        profile0 = sim.stepper.profile()
        t0 = time.perf_counter()
        sim.advance_to(math.inf, max_steps=steps)
        wall = time.perf_counter() - t0
        profile = {k: v - profile0[k] for k, v in sim.stepper.profile().items()}
        return {
            "scene": scene,
            "particles": sim.n_fluid,
            "steps": steps,
            "threads": threads,
            "wall_s": wall,
            "particle_steps_per_s": sim.n_fluid * steps / wall,
            "profile_s": profile,
            "field_bytes_per_particle": (sim.store.nbytes() + sim.stepper.search.nbytes())
            / sim.store.n,
            "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
        }


def child_measurement(scene: str, side: int, steps: int, threads: int) -> dict:
    """`measure` in a fresh process (no compilation or caches of earlier runs in its time)."""
    cmd = [sys.executable, "-m", "jetsph.bench", scene, str(side), str(steps), str(threads)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def run_benchmarks(
    particles: int, threads: list[int], steps: int, scenes: tuple[str, ...] = BENCH_SCENES
) -> list[dict]:
    """Taylor-Green at `particles`, the square droplet at DROPLET_SIZES, each thread count."""
    rows = []
    for scene in scenes:
        sizes = (particles,) if scene == "taylor_green" else DROPLET_SIZES
        for n in sizes:
            rows.extend(_scene_rows(scene, n, threads, steps))
    return rows


def _scene_rows(scene: str, particles: int, threads: list[int], steps: int) -> list[dict]:
    side = max(SMALL_SIDE + 1, round(math.sqrt(particles)))
    small = child_measurement(scene, SMALL_SIDE, 2, 1)
    rows = []
    for n_threads in threads:
        r = child_measurement(scene, side, steps, n_threads)
        r["bytes_per_particle"] = (r["peak_rss_bytes"] - small["peak_rss_bytes"]) / (
            r["particles"] - small["particles"]
        )
        rows.append(r)
        shares = ", ".join(f"{k} {100 * v / r['wall_s']:.0f}%" for k, v in r["profile_s"].items())
        log.info(
            "%s %d particles, %d thread(s): %.3f M particle-steps/s "
            "(%.2f us per particle-step), peak memory %.0f B/particle (arrays %.0f B); %s",
            scene, r["particles"], n_threads, r["particle_steps_per_s"] / 1e6,
            1e6 / r["particle_steps_per_s"], r["bytes_per_particle"],
            r["field_bytes_per_particle"], shares,
        )  # fmt: skip
    if len(rows) > 1:
        log.info(
            "speed-up %d -> %d threads: %.2fx",
            rows[0]["threads"], rows[-1]["threads"],
            rows[-1]["particle_steps_per_s"] / rows[0]["particle_steps_per_s"],
        )  # fmt: skip
    return rows


if __name__ == "__main__":
    side_, steps_, threads_ = (int(a) for a in sys.argv[2:5])
    sys.stdout.write(json.dumps(measure(sys.argv[1], side_, steps_, threads_)) + "\n")
