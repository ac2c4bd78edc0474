"""Verification cases at the small sizes of the test suite: each compares with an exact
solution and prints the error it measured (pytest -s shows them). The full resolution
ladders run with `jetsph verify`."""

import pytest

from jetsph.verify.cases import CASES
from jetsph.verify.runner import run_case

QUICK = [(name, n) for name, case in CASES.items() for n in case.quick]


@pytest.mark.parametrize(("name", "resolution"), QUICK, ids=[f"{c}-{n}" for c, n in QUICK])
def test_case_within_tolerance(name, resolution, tmp_path):
    row = run_case(name, resolution, tmp_path)
    extras = {k: v for k, v in row.items() if k not in ("case", "metric", "passed")}
    print(f"\n{name} at {resolution}: {row['metric']}: error {row['error']:.4g}; {extras}")
    if resolution >= CASES[name].claimed_from:
        assert row["passed"] is True
    assert row["error"] <= CASES[name].tolerance


def test_paper_viscous_operator_misses_poiseuille(make_config):
    """The paper's Eq. 8b (K = 8) on the square lattice of a channel flow: a known lattice
    error at h = dx (docs/numerics.md), measured here so that a change to it is noticed."""
    from jetsph.driver import Simulation
    from jetsph.verify.exact import relative_l2

    config = make_config(
        "poiseuille", scene={"particles_across": 20}, physics={"viscous_operator": "monaghan"}
    )
    sim = Simulation(config)
    sim.advance_to(1.0)
    f = sim.fluid
    s = sim.store
    err = relative_l2(s["u"][f], sim.setup.exact(s["x"][f], s["y"][f], 1.0))
    print(f"\nEq. 8b Poiseuille steady state at 20 across: relative L2 error {err:.4f}")
    assert 0.1 < err < 0.3
