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


def test_the_profile_by_pass_has_the_stages_and_the_loops_own_work():
    from jetsph.bench import measure
    from jetsph.driver import LOOP_WORK

    r = measure("taylor_green", 20, 3, 1)
    profile = r["profile_s"]
    print({k: f"{1e6 * v / (r['particles'] * r['steps']):.3f} us" for k, v in profile.items()})
    assert {"neighbours", "density", "forces", "update", *LOOP_WORK} <= set(profile)
    assert profile["health"] > 0.0  # checked every step by default
    # disjoint intervals of the timed steps: together no more than their wall time
    assert 0.0 < sum(profile.values()) <= r["wall_s"]


def test_the_atomizer_benchmark_has_every_feature_of_the_scene_on(tmp_path):
    from jetsph.bench import ATOMIZER_SCALES, atomizer_bench_config

    config = atomizer_bench_config(ATOMIZER_SCALES[1], 1, str(tmp_path))
    assert config["scene"]["type"] == "atomizer" and config["run"]["threads"] == 1
    liquid = next(p for p in config["phases"] if p["name"] == "liquid")
    assert liquid["viscosity_model"] == "cross"
    physics = config["physics"]
    assert physics["surface_tension"][0]["coefficient"] > 0
    assert all(physics["slice_corrections"][k]["enabled"] for k in
               ("curvature", "cylindrical_viscosity", "radial_velocity"))  # fmt: skip
    assert len(config["probes"]["names"]) == 60
    assert config["output"]["directory"] == str(tmp_path)
