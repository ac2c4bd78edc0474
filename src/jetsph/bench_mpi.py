"""Benchmark of the domain decomposition: the same run on 1, 2, 3... ranks (each launched
with the environment's mpiexec), the share of each step spent in migration, halo building
and field exchanges, the halo fraction, and from those the halo model (parallel/model.py)
for the paper's 20 um case.

The time of the sync points is split into their local work (selecting, packing, unpacking,
locating copies: it grows with the halo) and the time inside MPI calls (transfer and the
wait for the slowest peer). This machine has two vCPUs that give about one core of
throughput, so wall-clock speed-up cannot be shown here, and the MPI time is mostly waiting
(ranks share cores): the model takes compute and local work per copy from the two-rank run
and a network's latency and bandwidth for the transfer.
"""

from __future__ import annotations

import json
import logging
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

from .bench import atomizer_bench_config
from .config import load_config
from .driver import PROFILE_FILE
from .parallel.model import HaloModel
from .scenes import builtin_config, scene_schemas

log = logging.getLogger(__name__)

PAPER_PARTICLES = 5.83e6  # the 20 um case of the paper (Table 2)
PAPER_RANKS = (64, 256, 2560)
SYNC_PARTS = ("migration_s", "halo_s", "exchange_s")
COPY_STAGES = ("update",)  # the stages that run over the halo copies too, besides the sort


def run_on_ranks(scene: str, side: int, steps: int, ranks: int, directory: Path) -> dict:
    """run_profile.json of `steps` steps of `scene` (side x side; the atomizer: case
    ATOMIZER_CASE at the demo scale, as `jetsph bench` times it) on `ranks` ranks."""
    if scene == "atomizer":
        config = atomizer_bench_config("demo", 1, str(directory))
    else:
        config = load_config(builtin_config(scene), scene_schemas())
        config["scene"]["particles_across"] = side
    config["time"]["max_steps"] = steps
    config["output"] = {"directory": str(directory), "checkpoint_interval": 1.0e9}
    config["run"]["progress_interval"] = 0.0
    path = directory.with_suffix(".yaml")
    path.write_text(yaml.safe_dump(config))
    command = [sys.executable, "-m", "jetsph.cli", "-q", "run", str(path)]
    if ranks > 1:
        command = [str(Path(sys.executable).parent / "mpiexec"), "-n", str(ranks), *command]
    subprocess.run(command, check=True)
    return json.loads((directory / PROFILE_FILE).read_text())


def summarise(profile: dict) -> dict:
    """Mean over the ranks of the sync seconds per step, their share of the wall time, the
    halo fraction, and the fitted per-particle and per-copy costs."""
    steps, wall = profile["steps"], profile["wall_s"]
    ranks = profile["parallel"] or []
    out = {"ranks": profile["ranks"], "particles": profile["particles"], "wall_s": wall,
           "particle_steps_per_s": profile["particle_steps_per_s"],
           "halo_spacings": profile["halo_spacings"]}  # fmt: skip
    if not ranks:
        out["compute_s"] = wall / (steps * profile["particles"])
        return out
    for part in (*SYNC_PARTS, "wait_s"):
        out[part.replace("_s", "_share")] = sum(r[part] for r in ranks) / len(ranks) / wall
    local = sum(sum(r[p] for p in SYNC_PARTS) for r in ranks) / len(ranks)
    wait = sum(r["wait_s"] for r in ranks) / len(ranks)
    copies = sum(r["halo_mean"] for r in ranks) / len(ranks)
    owned = profile["particles"] / len(ranks)
    out["halo_fraction"] = copies / owned
    # The passes and the neighbour lists run over owned particles only; the sort of the
    # neighbour stage and the kick and drift run over the copies too: that share of the
    # compute is what a copy costs.
    stages = profile["stages_s"]
    copied = sum(stages.get(k, 0.0) for k in COPY_STAGES) + profile["neighbour_sort_s"]
    shared = copied / max(sum(stages.values()), 1e-300)
    out["copy_compute_fraction"] = shared
    out["compute_s"] = (wall - local - wait) / (steps * (owned + shared * copies))
    out["copy_s"] = local / (steps * copies)
    out["messages_per_step"] = sum(r["sync_points"] for r in ranks) / len(ranks) / steps
    sent = sum(r["sent_values"] for r in ranks) / len(ranks)
    out["bytes_per_copy"] = 8.0 * sent / (steps * copies)
    return out


def run_mpi_benchmark(scene: str, side: int, steps: int, ranks: list[int]) -> list[dict]:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for p in ranks:
            row = summarise(run_on_ranks(scene, side, steps, p, Path(tmp) / f"r{p}"))
            rows.append(row)
            parts = [k for k in row if k.endswith("_share") or k == "halo_fraction"]
            shares = ", ".join(f"{k} {100 * row[k]:.1f}%" for k in parts)
            log.info(
                "%s, %d particles, %d rank(s): %.3f M particle-steps/s in all; %s",
                scene, row["particles"], p, row["particle_steps_per_s"] / 1e6, shares or "serial",
            )  # fmt: skip
    fit = next((r for r in rows if r["ranks"] == 2), None)
    if fit is not None:
        # Rounds of messages per step and bytes per copy and step: as the fitted run sent them
        # (the state at builds, then every refresh of the scene's own stages).
        model = HaloModel(
            support_spacings=fit["halo_spacings"], compute_s=fit["compute_s"],
            copy_s=fit["copy_s"], bytes_per_copy=fit["bytes_per_copy"],
            copy_compute_fraction=fit["copy_compute_fraction"], messages=fit["messages_per_step"],
        )  # fmt: skip
        log.info(
            "halo model fitted to 2 ranks (c_p = %.3g us, c_h = %.3g us per particle-step, a "
            "copy computes %.2f of a particle, halo %.2f spacings deep, %.2f rounds of messages "
            "and %.0f B per copy a step; 2 us latency, 10 GB/s): for %.3g M particles",
            1e6 * fit["compute_s"], 1e6 * fit["copy_s"], fit["copy_compute_fraction"],
            fit["halo_spacings"], fit["messages_per_step"], fit["bytes_per_copy"],
            PAPER_PARTICLES / 1e6,
        )  # fmt: skip
        for p in PAPER_RANKS:
            m = model.step(PAPER_PARTICLES, p)
            rows.append({"model": True, **m})
            log.info(
                "  %5d ranks: %7.0f particles/rank, halo %5.0f copies (%.1f%%), halo share of "
                "a step %.1f%%", p, m["particles_per_rank"], m["halo_copies"],
                100 * m["halo_fraction"], 100 * m["halo_share"],
            )  # fmt: skip
    return rows
