"""The scripting example of docs/api.md runs and measures what it says (a steady channel
started from its exact profile stays on it)."""

import importlib.util
from pathlib import Path

EXAMPLE = Path(__file__).parents[1] / "docs" / "examples" / "steady_poiseuille.py"


def test_steady_poiseuille_example_keeps_its_exact_profile(tmp_path):
    spec = importlib.util.spec_from_file_location("steady_poiseuille", EXAMPLE)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    out = example.run(across=12, end=0.05, directory=str(tmp_path))
    print(f"\nsteady Poiseuille from Python at 12 across, t = 0.05 s: {out}")
    # From rest the centreline would still be at ~20 % of its steady value (L^2/nu = 1 s):
    # staying within 2 % shows the changed initial field was run.
    assert out["profile_l2"] < 0.02
    assert out["displacement_l2"] < 0.02  # each particle, found by gid, moved with u(y)
    assert out["max_lateral_drift_dx"] < 1e-6
