"""Conservation of linear momentum, mass and particle count by the force pass and the
kick-drift-kick loop, on periodic Taylor-Green boxes.

m_a du_a/dt = V_a (f_p + f_v) is a sum of pair terms antisymmetric in a and b (Eq. 8a, 8b,
Morris), so sum_a m_a a_a vanishes to round-off. The Morris form is not angular-momentum
conserving (its pair force is along u_ab, not r_ab), so only linear momentum is checked.
"""

from __future__ import annotations

import numpy as np
import pytest

from jetsph.config import validate_config
from jetsph.driver import Simulation
from jetsph.regularisation import PAPERS_METHOD
from jetsph.scenes import scene_schemas, simulation

N_ACROSS = 24


def taylor_green(directory, viscosity: float, operator: str = "morris", end: float = 0.01):
    raw = {
        "scene": {"type": "taylor_green", "particles_across": N_ACROSS},
        "phases": [{"name": "fluid", "density": 1.0, "viscosity": viscosity, "sound_speed": 10.0}],
        # the paper's scheme: the default's shift of an inviscid phase (regularisation.py)
        # moves particles without conserving momentum
        "physics": {"background_pressure": 1.0, "viscous_operator": operator} | PAPERS_METHOD,
        "time": {"end": end},
        "output": {"directory": str(directory)},
        "run": {"progress_interval": 0},
    }
    return simulation(validate_config(raw, scene_schemas()))


def perturb(sim: Simulation, seed: int, position: float, velocity: float) -> None:
    """Random position jitter (in units of dx, wrapped into the box) and random velocities."""
    rng = np.random.default_rng(seed)
    s, d, dx = sim.store, sim.setup.domain, sim.setup.dx
    n = s.n
    for name, axis in (("x", 0), ("y", 1)):
        lo, length = d.lo[axis], d.hi[axis] - d.lo[axis]
        s[name][:] = lo + np.mod(s[name] + position * dx * rng.uniform(-1, 1, n) - lo, length)
    s["u"][:] += velocity * rng.standard_normal(n)
    s["v"][:] += velocity * rng.standard_normal(n)


def momentum_imbalance(sim: Simulation) -> tuple[float, float]:
    """(|sum m a| / sum |m a|, sum |m a|) over the store (all fluid in Taylor-Green)."""
    s = sim.store
    fx, fy = s["m"] * s["ax"], s["m"] * s["ay"]
    scale = float(np.sum(np.hypot(fx, fy)))
    return float(np.hypot(fx.sum(), fy.sum())) / scale, scale


@pytest.mark.parametrize("operator", ["morris", "monaghan"])
def test_force_pass_conserves_momentum(operator, tmp_path):
    """Perturbed positions (+-0.25 dx: densities vary by a few %, so the pressure term is
    far from cancelling particle by particle) and random velocities (O(1) m/s). The
    imbalance is round-off, ~1e-16 times sqrt(pair count): the bound is 1e-12. The viscous
    term alone is checked too, by re-running the force stage with p = 0 (the pressure term
    would otherwise dominate: O(100) against O(10) m/s^2)."""
    sim = taylor_green(tmp_path, viscosity=0.05, operator=operator)
    assert sim.options.viscous and sim.options.viscous_operator == operator
    perturb(sim, seed=11, position=0.25, velocity=1.0)
    sim.initialise()
    s = sim.store
    assert np.ptp(s["rho"]) > 1e-2  # the perturbation is doing something
    total, scale = momentum_imbalance(sim)
    forces = next(st for st in sim.stepper.stages if st.name == "forces")
    s["p"][:] = 0.0
    forces.run(sim.t)
    viscous, vscale = momentum_imbalance(sim)
    print(
        f"{operator}: |sum m a| / sum |m a| = {total:.2e} (sum |m a| = {scale:.3g}); "
        f"viscous term alone {viscous:.2e} (sum |m a| = {vscale:.3g})"
    )
    assert vscale > 0.01 * scale  # the viscous term is not negligible in the total
    assert total < 1e-12
    assert viscous < 1e-12


RUNS = {"inviscid": (0.0, "morris"), "morris": (0.01, "morris"), "monaghan": (0.01, "monaghan")}
STEPS = 200


@pytest.fixture(scope="module", params=list(RUNS))
def run_200_steps(request, tmp_path_factory):
    """A Taylor-Green box with a uniform drift and velocity noise, 200 steps."""
    viscosity, operator = RUNS[request.param]
    sim = taylor_green(tmp_path_factory.mktemp(request.param), viscosity, operator, end=10.0)
    s = sim.store
    s["u"][:] += 0.3
    s["v"][:] -= 0.2
    perturb(sim, seed=5, position=0.0, velocity=0.05)
    sim.initialise()
    before = {k: s[k].copy() for k in ("m", "u", "v", "kind", "phase")}
    # Stop on the step count (an adaptive dt would make a small end time land after 200 or
    # 201 steps depending on round-off); time.end = 10 s is far beyond 200 steps of ~1e-3 s.
    sim.advance_to(10.0, max_steps=STEPS)
    return request.param, sim, before


def test_run_conserves_momentum(run_200_steps):
    """Each half kick changes sum m u by dt/2 sum m a (round-off, above) and the update
    itself rounds each u (eps |u| per particle, random signs): after 200 steps the drift of
    the total is ~1e-14 of sum |m u|; the bound is 1e-12."""
    name, sim, before = run_200_steps
    s = sim.store
    assert sim.step == STEPS and sim.t < 10.0
    m0 = before["m"]
    p0 = np.array([np.sum(m0 * before["u"]), np.sum(m0 * before["v"])])
    p1 = np.array([np.sum(s["m"] * s["u"]), np.sum(s["m"] * s["v"])])
    scale = np.sum(m0 * np.hypot(before["u"], before["v"]))
    rel = np.max(np.abs(p1 - p0)) / scale
    print(
        f"{name}: {sim.step} steps to t = {sim.t:.4g} s, momentum {p0} -> {p1}, "
        f"|dP| / sum |m u| = {rel:.2e}"
    )
    assert np.all(np.abs(p0) > 0.1 * scale)  # there is a momentum to conserve
    assert rel < 1e-12


def test_run_conserves_mass_and_count(run_200_steps):
    """The masses are permuted by the sort, never changed: the multiset is bit-identical."""
    name, sim, before = run_200_steps
    s = sim.store
    assert s.n == len(before["m"]) == N_ACROSS**2
    assert sim.n_fluid == N_ACROSS**2
    for k in ("m", "kind", "phase"):
        assert np.array_equal(np.sort(s[k]), np.sort(before[k])), k
    dm = abs(np.sum(s["m"]) - np.sum(before["m"])) / np.sum(before["m"])
    print(f"{name}: {s.n} particles, relative change of total mass {dm:.1e}")
    assert dm < 1e-14  # only the summation order differs
