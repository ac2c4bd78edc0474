"""Scripting jetsph from Python (docs/api.md): build a scene, change its initial fields, run
to a time, read fields by global id.

A plane Poiseuille channel is started from its steady profile u(y) = F y (H - y) / (2 nu)
instead of from rest, so it must stay there: the script prints the relative L2 error of u(y)
at the end and how far each particle moved along x against u(y) t (it follows its row).

    python docs/examples/steady_poiseuille.py [--across 20] [--end 0.1]
"""

from __future__ import annotations

import argparse
import logging
import math
import tempfile

import numpy as np

from jetsph.config import load_config, validate_config
from jetsph.exact_solutions import relative_l2
from jetsph.particles import fluid_mask
from jetsph.scenes import SCENES, builtin_config, scene_schemas, simulation


def run(across: int = 20, end: float = 0.1, directory: str | None = None) -> dict[str, float]:
    """The steady channel run to `end`; returns the measured errors."""
    # 1. A config: a built-in scene's defaults, edited, then validated (defaults filled).
    config = load_config(builtin_config("poiseuille"), scene_schemas())
    config["scene"]["particles_across"] = across
    config["time"]["end"] = end
    config["output"]["directory"] = directory or tempfile.mkdtemp(prefix="steady-poiseuille-")
    config = validate_config(config, scene_schemas())

    # 2. The scene's initial particles, with the velocity changed before the run is built.
    setup = SCENES["poiseuille"].build(config)
    p = setup.particles
    fluid = fluid_mask(p["kind"])
    u = p.setdefault("u", np.zeros_like(p["x"]))  # fields a scene leaves out start at 0
    u[fluid] = setup.exact(p["x"][fluid], p["y"][fluid], math.inf)

    # 3. The run: advance to a time (progress is logged), then read fields by global id.
    sim = simulation(config, setup)
    start = sim.fields(["position", "kind"])
    sim.advance_to(end)
    now = sim.fields(["position", "velocity"])
    assert np.array_equal(start["gid"], now["gid"])  # a closed channel: the same particles

    f = fluid_mask(start["kind"])
    x0, y0 = start["position"][f].T
    x1, y1 = now["position"][f].T
    u1 = now["velocity"][f, 0]
    steady = setup.exact(x1, y1, math.inf)
    period = setup.domain.period(0)
    moved = np.mod(x1 - x0, period)  # periodic in x: the distance along the row
    expected = setup.exact(x0, y0, math.inf) * end
    return {
        "profile_l2": relative_l2(u1, steady),
        "displacement_l2": relative_l2(moved, expected),
        "max_lateral_drift_dx": float(np.max(np.abs(y1 - y0)) / setup.dx),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--across", type=int, default=20, help="particles across the channel")
    parser.add_argument("--end", type=float, default=0.1, help="simulated time [s]")
    args = parser.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s")
    for name, value in run(args.across, args.end).items():
        logging.info("%s: %.3g", name, value)


if __name__ == "__main__":
    main()
