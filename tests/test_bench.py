"""The benchmarks run and report what they claim to (timings are printed, never asserted)."""

import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
from cost_curve import run_cost_curve  # noqa: E402 (benchmarks/ is not a package)


def test_cost_curve_writes_one_row_per_size_with_the_profile_by_pass(tmp_path):
    rows = run_cost_curve(("taylor_green",), (400, 1600), tmp_path)
    for row in rows:
        print(f"{row['particles']} particles: {row['us_per_particle_step']:.3f} us")
    assert [r["particles"] for r in rows] == [400, 1600]
    for row in rows:
        shares = [v for k, v in row.items() if k.startswith("share_")]
        assert {"share_neighbours", "share_density", "share_forces"} <= set(row)
        assert abs(sum(shares) - 1.0) < 1e-12 and row["us_per_particle_step"] > 0
    with (tmp_path / "cost_curve.csv").open() as f:
        assert len(list(csv.DictReader(f))) == 2
    assert (tmp_path / "cost_curve.png").stat().st_size > 0
    assert (tmp_path / "cost_curve.pdf").stat().st_size > 0
