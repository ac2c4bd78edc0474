"""Cost per particle-step against the particle count (10^4 to 10^6), one thread, with the
profile by pass: `python benchmarks/cost_curve.py [--scene S] [--out DIR]` (or
`make bench-curve`) writes DIR/cost_curve.csv and a figure (README "Performance")."""

from __future__ import annotations

import argparse
import logging
import math
import sys
from pathlib import Path

from jetsph.bench import BENCH_SCENES, child_measurement
from jetsph.io import atomic_write_text
from jetsph.plotting.cost import cost_curve_figure

log = logging.getLogger(__name__)

CURVE_SIZES = (10_000, 31_623, 100_000, 316_228, 1_000_000)
CURVE_PARTICLE_STEPS = 4_000_000  # per measurement: about 3 s at 1.5 M particle-steps/s


def run_cost_curve(scenes: tuple[str, ...], sizes: tuple[int, ...], out_dir: Path) -> list[dict]:
    """Cost per particle-step against the particle count, one thread, with each size's
    profile by pass; written to out_dir/cost_curve.csv and a figure."""
    rows = []
    for scene in scenes:
        for n in sizes:
            side = round(math.sqrt(n))
            steps = min(400, max(10, CURVE_PARTICLE_STEPS // n))
            r = child_measurement(scene, side, steps, 1)
            row = {"scene": scene, "particles": r["particles"], "steps": steps,
                   "us_per_particle_step": 1e6 / r["particle_steps_per_s"],
                   "particle_steps_per_s": r["particle_steps_per_s"]}  # fmt: skip
            total = sum(r["profile_s"].values())
            row.update({f"share_{k}": v / total for k, v in r["profile_s"].items()})
            rows.append(row)
            passes = ", ".join(
                f"{k[6:]} {100 * v:.0f}%" for k, v in row.items() if k.startswith("share_")
            )
            log.info(
                "%s %8d particles, %4d steps: %.3f us per particle-step (%.2f M/s); %s",
                scene, row["particles"], steps, row["us_per_particle_step"],
                row["particle_steps_per_s"] / 1e6, passes,
            )  # fmt: skip
    out_dir.mkdir(parents=True, exist_ok=True)
    columns = list(dict.fromkeys(k for row in rows for k in row))
    lines = [",".join(columns)] + [",".join(str(row.get(c, "")) for c in columns) for row in rows]
    atomic_write_text(out_dir / "cost_curve.csv", "\n".join(lines) + "\n")
    cost_curve_figure(rows, out_dir / "cost_curve")
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", action="append", choices=BENCH_SCENES, help="repeatable")
    parser.add_argument("--out", default="results/bench", help="output directory")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s")
    run_cost_curve(tuple(args.scene or BENCH_SCENES), CURVE_SIZES, Path(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
