"""Benchmark: particle-steps per second of the Taylor-Green scene (single phase), of the
square droplet (two phases, density ratio 1000, surface tension) and of the atomizer (case
ATOMIZER_CASE at the demo scale: every feature of the scene on), and memory per particle.

Each measurement runs in a fresh child process, so that its peak resident memory belongs to
it alone: memory per particle is the slope of peak memory between a small and the full run
(what the particles cost, without the interpreter and the compiled kernels). The atomizer's
small run is its smoke scale. Particle-steps count the fluid particles (not walls, buffers).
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
MEMORY_SLOPE_RATIO = 10  # the slope needs sizes this far apart (see _scene_rows)
BENCH_SCENES = ("taylor_green", "square_droplet")
DROPLET_SIZES = (6400, 40000)  # the square droplet sizes of the multiphase benchmark
# The atomizer case of the benchmark: Cross liquid L2 (Eq. 1) with surface tension, the
# slice corrections (Eq. 14-16), inflow and outflow buffers and the probes P0..P29 (both
# sides), the campaign's demo scale (32 726 particles at the start).
ATOMIZER_CASE = "D"
ATOMIZER_SCALES = ("smoke", "demo")  # the small run of the memory slope, the measured one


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


def atomizer_bench_config(scale: str, threads: int, directory: str) -> dict:
    """The validated run config of case ATOMIZER_CASE at `scale`, writing into `directory`,
    on `threads` threads (its outputs as in the campaign: probes, snapshots)."""
    from .atomizer.cases import run_config  # the case table: only the atomizer needs it

    config = run_config(ATOMIZER_CASE, scale)
    config["output"]["directory"] = directory
    config["run"] = {"threads": threads, "progress_interval": 0.0}
    return validate_config(config, scene_schemas())


def measure(
    scene: str,
    side: int | str,
    steps: int,
    threads: int,
    edit: Callable[[dict], dict] | None = None,
) -> dict:
    """Time `steps` steps of a scene with side x side particles (the atomizer: at the scale
    `side` of ATOMIZER_SCALES) on `threads` threads, after WARMUP_STEPS untimed ones; `edit`
    changes the config (see bench_config; not for the atomizer)."""
    with tempfile.TemporaryDirectory() as tmp:
        if scene == "atomizer":
            config = atomizer_bench_config(str(side), threads, tmp)
        else:
            config = bench_config(scene, int(side), threads, tmp, edit)
        sim = simulation(config)
        sim.advance_to(math.inf, max_steps=WARMUP_STEPS)
        profile0 = sim.profile()
        t0 = time.perf_counter()
        sim.advance_to(math.inf, max_steps=steps)
        wall = time.perf_counter() - t0
        profile = {k: v - profile0[k] for k, v in sim.profile().items()}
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


def child_measurement(scene: str, side: int | str, steps: int, threads: int) -> dict:
    """`measure` in a fresh process (no compilation or caches of earlier runs in its time)."""
    cmd = [sys.executable, "-m", "jetsph.bench", scene, str(side), str(steps), str(threads)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def run_benchmarks(
    particles: int, threads: list[int], steps: int, scenes: tuple[str, ...] = BENCH_SCENES
) -> list[dict]:
    """Taylor-Green at `particles`, the square droplet at DROPLET_SIZES, the atomizer at its
    demo scale, each thread count."""
    rows = []
    for scene in scenes:
        if scene == "atomizer":
            rows.extend(_scene_rows(scene, ATOMIZER_SCALES, threads, steps))
            continue
        for n in (particles,) if scene == "taylor_green" else DROPLET_SIZES:
            side = max(SMALL_SIDE + 1, round(math.sqrt(n)))
            rows.extend(_scene_rows(scene, (SMALL_SIDE, side), threads, steps))
    return rows


def _scene_rows(
    scene: str, sizes: tuple[int | str, int | str], threads: list[int], steps: int
) -> list[dict]:
    """Rows of one scene at sizes[1] per thread count (sizes[0]: the memory slope's small
    run); logs each with its profile by pass."""
    small = child_measurement(scene, sizes[0], 2, 1)
    rows = []
    for n_threads in threads:
        r = child_measurement(scene, sizes[1], steps, n_threads)
        # The slope is only read where the sizes differ tenfold: below that, the peak's
        # compiler and import share (hundreds of MB, varying from run to run) swamps it
        # (the atomizer's smoke and demo, 13 000 and 30 000 particles, gave -4 700 B).
        slope = (
            (r["peak_rss_bytes"] - small["peak_rss_bytes"]) / (r["particles"] - small["particles"])
            if r["particles"] >= MEMORY_SLOPE_RATIO * small["particles"]
            else None
        )
        # Nor where it is below the arrays the run holds: the small run's peak then held more
        # than its particles, work the large run did not do (measured: the droplet at 6 400
        # beside 400 gave -6 100 B).
        too_low = slope is not None and slope < r["field_bytes_per_particle"]
        r["bytes_per_particle"] = None if too_low else slope
        rows.append(r)
        per_step = 1e9 / (r["particles"] * r["steps"])  # seconds -> ns per particle-step
        shares = ", ".join(
            f"{k} {v * per_step:.0f} ns ({100 * v / r['wall_s']:.0f}%)"
            for k, v in r["profile_s"].items()
        )
        log.info(
            "%s %d particles, %d thread(s): %.3f M particle-steps/s "
            "(%.2f us per particle-step), peak memory %s B/particle (arrays %.0f B); %s",
            scene, r["particles"], n_threads, r["particle_steps_per_s"] / 1e6,
            1e6 / r["particle_steps_per_s"],
            "n/a" if r["bytes_per_particle"] is None else f"{r['bytes_per_particle']:.0f}",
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
    size_ = sys.argv[2]
    steps_, threads_ = (int(a) for a in sys.argv[3:5])
    result = measure(sys.argv[1], int(size_) if size_.isdigit() else size_, steps_, threads_)
    sys.stdout.write(json.dumps(result) + "\n")
