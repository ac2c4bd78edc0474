"""Verification cases at the small sizes of the test suite: each compares with an exact
solution and prints the error it measured (pytest -s shows them). The full resolution
ladders run with `jetsph verify`."""

import pytest

from jetsph.scenes import simulation
from jetsph.verify.cases import CASES
from jetsph.verify.runner import run_case

QUICK = [(name, n) for name, case in CASES.items() for n in case.quick]
# The claimed rungs that the quick sizes leave out (minutes each: `make verify-claimed`, the
# `slow` tier that `pytest` deselects by default; README "Verification").
CLAIMED = [
    (name, case.claimed_from)
    for name, case in CASES.items()
    if case.claimed_from in case.ladder and case.claimed_from not in case.quick
]


@pytest.mark.parametrize(("name", "resolution"), QUICK, ids=[f"{c}-{n}" for c, n in QUICK])
def test_case_within_tolerance(name, resolution, tmp_path):
    row = run_case(name, resolution, tmp_path)
    extras = {k: v for k, v in row.items() if k not in ("case", "metric", "passed")}
    print(f"\n{name} at {resolution}: {row['metric']}: error {row['error']:.4g}; {extras}")
    if resolution >= CASES[name].claimed_from:
        assert row["passed"] is True
    assert row["error"] <= CASES[name].tolerance


@pytest.mark.slow
@pytest.mark.parametrize(("name", "resolution"), CLAIMED, ids=[f"{c}-{n}" for c, n in CLAIMED])
def test_claimed_rung_within_tolerance(name, resolution, tmp_path):
    row = run_case(name, resolution, tmp_path)
    print(f"\n{name} at {resolution}: {row['metric']}: error {row['error']:.4g}")
    assert row["passed"] is True, f"error {row['error']:.4g} > {CASES[name].tolerance}"


def test_paper_viscous_operator_misses_poiseuille(make_config):
    """The paper's Eq. 8b (K = 8) on the square lattice of a channel flow: a known lattice
    error at h = dx (docs/numerics.md), measured here so that a change to it is noticed."""
    from jetsph.exact_solutions import relative_l2

    config = make_config(
        "poiseuille", scene={"particles_across": 20}, physics={"viscous_operator": "monaghan"}
    )
    sim = simulation(config)
    sim.advance_to(1.0)
    f = sim.fluid
    s = sim.store
    err = relative_l2(s["u"][f], sim.setup.exact(s["x"][f], s["y"][f], 1.0))
    print(f"\nEq. 8b Poiseuille steady state at 20 across: relative L2 error {err:.4f}")
    assert 0.1 < err < 0.3


def test_taylor_green_without_shifting_loses_the_vortex(make_config):
    """The paper's scheme alone (no particle shifting) in the Taylor-Green vortex: the
    lattice breaks down at the stagnation points and the vortex amplitude collapses well
    before t = 1 (docs/numerics.md). Measured here so that a change to it is noticed."""
    import math

    import numpy as np

    cfg = make_config(
        "taylor_green",
        scene={"particles_across": 25},
        physics={"shifting": {"enabled": False, "coefficient": 5.0, "max_shift": 0.1}},
        time={"end": 0.5},
        run={"max_density_deviation": 1.0},
    )
    sim = simulation(cfg)
    sim.advance_to(0.5)
    s = sim.store
    ue, ve = sim.setup.exact(s["x"], s["y"], 0.0)
    amp = np.sum(s["u"] * ue + s["v"] * ve) / np.sum(ue**2 + ve**2)
    ratio = amp / math.exp(sim.setup.info["decay_rate"] * 0.5)
    print(f"\nTaylor-Green without shifting at 25: amplitude / exact at t = 0.5: {ratio:.3f}")
    assert ratio < 0.5


def test_verify_command_writes_the_csv(tmp_path):
    """`jetsph verify` on one rung: a CSV row with error, cost (wall, particle-steps, CPU)
    and verdict."""
    import csv

    from jetsph.cli import main

    path = tmp_path / "v.csv"
    assert main(["-q", "verify", "--cases", "couette", "--ladder", "40", "--csv", str(path)]) == 0
    (row,) = list(csv.DictReader(path.open()))
    assert row["case"] == "couette" and row["resolution"] == "40" and row["passed"] == "True"
    assert float(row["error"]) < 0.02 and float(row["wall_time_s"]) > 0
    # The deterministic cost axis, and CPU time (which covers at least the timed loop's work).
    assert int(row["particle_steps"]) == int(row["particles"]) * int(row["steps"])
    assert float(row["cpu_time_s"]) > 0
