"""Liquid L1 in air at 58 m/s (issue 14, verify/gas_liquid.py): the exact two-layer channel
profile, the configs of droplet_in_stream and gas_over_liquid, and short runs of their
measures. The claimed rungs (`droplet_in_stream` at 96, `gas_over_liquid` at 40 across over
1e5 steps) are in the slow tier of test_verification.py."""

import math

import numpy as np
import pytest

from jetsph.exact_solutions import two_layer_channel
from jetsph.particles import fluid_mask
from jetsph.scenes import SCENES, simulation
from jetsph.verify import gas_liquid as gl
from jetsph.verify.cases import CASES

MU, RHO = (0.2, 1.8e-5), (1233.0, 1.2)
H, HI = 3.2e-3, 1.6e-3


@pytest.mark.parametrize(("force", "lid"), [(0.0, 58.0), (2000.0, 0.0), (500.0, 30.0)])
def test_two_layer_profile_solves_both_layers_and_the_interface(force, lid):
    """Walls, the momentum balance mu u'' = -rho F in each layer (second differences, exact
    for a parabola) and continuity of u and of mu u' at the interface."""
    u = lambda y: two_layer_channel(y, HI, H, MU, RHO, force, lid)  # noqa: E731
    assert u(0.0) == pytest.approx(0.0, abs=1e-12)
    assert u(H) == pytest.approx(lid, abs=1e-9 * max(lid, 1.0))
    d = 1e-5
    for y, i in ((0.5 * HI, 0), (HI + 0.5 * (H - HI), 1)):
        second = (u(y + d) - 2.0 * u(y) + u(y - d)) / d**2
        assert MU[i] * second == pytest.approx(-RHO[i] * force, rel=1e-5, abs=1e-6 * lid)
    e = 1e-9
    slope = max(abs(lid) / (H - HI), RHO[1] * force * H / MU[1])  # bounds |u'| in the air
    assert u(HI - e) == pytest.approx(u(HI + e), abs=4.0 * slope * e)
    # a difference over [a, a + e] is the exact slope of a parabola at a + e/2; carried to
    # the interface by (mu u')' = -rho F
    stress_low = MU[0] * (u(HI - e) - u(HI - 2 * e)) / e - RHO[0] * force * 1.5 * e
    stress_up = MU[1] * (u(HI + 2 * e) - u(HI + e)) / e + RHO[1] * force * 1.5 * e
    assert stress_low == pytest.approx(stress_up, rel=1e-3)


def test_two_layer_profile_of_one_fluid_is_couette_plus_poiseuille():
    y = np.linspace(0.0, H, 33)
    nu = MU[1] / RHO[1]
    u = two_layer_channel(y, HI, H, (MU[1], MU[1]), (RHO[1], RHO[1]), 1000.0, 10.0)
    exact = 10.0 * y / H + 1000.0 / (2.0 * nu) * y * (H - y)
    np.testing.assert_allclose(u, exact, rtol=1e-10, atol=1e-10)


def test_lid_driven_interface_moves_at_the_stress_balance():
    """Couette over a liquid: the interface moves at U (mu_g/h_g) / (mu_g/h_g + mu_l/h_l),
    9e-5 U for L1 under air in equal layers (the liquid nearly at rest)."""
    u_i = two_layer_channel(HI, HI, H, MU, RHO, 0.0, 58.0)
    assert u_i == pytest.approx(58.0 * MU[1] / (MU[1] + MU[0]), rel=1e-9)


def test_droplet_configs_set_the_sound_speed_rules(tmp_path):
    one = gl.droplet_config(96, tmp_path, "one_stiffness")
    own = gl.droplet_config(96, tmp_path, "own_range")
    for config in (one, own):
        liquid, air = config["phases"]
        assert (liquid["density"], liquid["viscosity"]) == (1233.0, 0.2)
        assert (air["density"], air["viscosity"]) == (1.2, 1.8e-5)
        assert config["physics"]["surface_tension"][0]["coefficient"] == gl.SIGMA
        assert config["scene"]["radius"] / (config["scene"]["length"] / 96) == pytest.approx(12)
    # one stiffness: rho c^2 equal in both phases; own range: c_l = 10 x the stream
    b = [ph["density"] * ph["sound_speed"] ** 2 for ph in one["phases"]]
    assert b[0] == pytest.approx(b[1], rel=1e-12)
    assert own["phases"][0]["sound_speed"] == pytest.approx(10.0 * gl.STREAM)


def test_potential_start_does_not_run_into_the_droplet():
    """The potential-flow start: no normal velocity on the droplet's outline, 2U at its
    sides, U far away; the impulsive start is U everywhere."""
    theta = np.linspace(0.0, 2.0 * math.pi, 17)
    R = 1.0
    u, v = gl.stream_start(R * np.cos(theta), R * np.sin(theta), R, "potential")
    np.testing.assert_allclose(u * np.cos(theta) + v * np.sin(theta), 0.0, atol=1e-12)
    u, v = gl.stream_start(np.array([0.0]), np.array([R]), R, "potential")
    assert (u[0], v[0]) == pytest.approx((2.0 * gl.STREAM, 0.0))
    u, _ = gl.stream_start(np.array([1e4]), np.array([0.0]), R, "potential")
    assert u[0] == pytest.approx(gl.STREAM, rel=1e-7)
    u, v = gl.stream_start(np.array([0.1]), np.array([0.2]), R, "impulsive")
    assert (u[0], v[0]) == (gl.STREAM, 0.0)


def test_gas_over_liquid_config_and_rungs(tmp_path):
    config = gl.gas_over_liquid_config(20, tmp_path)
    assert config["scene"]["height"] == pytest.approx(2.0 * gl.GAP)
    assert [ph["name"] for ph in config["phases"]] == ["L1", "air"]
    assert config["physics"]["body_force"] == [0.0, 0.0]
    assert config["physics"]["artificial_viscosity"] == 0.0
    assert gl.gas_over_liquid_steps(gl.CLAIMED_ACROSS) == 100_000
    assert gl.gas_over_liquid_steps(16) == gl.SCREEN_STEPS
    case = CASES["gas_over_liquid"]
    assert case.claimed_from == 40 and 40 in case.ladder and case.quick == (16,)
    assert dict(case.also)["crossing_dx"] == 1.0


def test_gas_over_liquid_measure_starts_on_the_exact_profile(tmp_path):
    """A short run from the steady profile: the air stays on it (the lid moves, the profile
    was set), nothing crosses the interface, the liquid is far below its Mach number."""
    out = gl.gas_over_liquid(steps=100)(12, tmp_path)
    print(f"\ngas_over_liquid 12 across, 100 steps: {out}")
    assert "failure" not in out
    assert out["l2_air"] < 0.02
    assert out["crossing_dx"] == 0.0
    assert out["mach"] < 0.01
    assert out["error"] == max(out["l2_liquid"], out["l2_air"])


def test_air_next_to_the_liquid_stays_on_the_two_layer_profile(tmp_path):
    """20 across, 1000 steps from the steady profile under the default (the air's
    hyperviscosity on): the first row of air over the interface stays on its exact speed.
    With the one-sided Laplacian, which read the air's shear at the interface as particle
    noise, that row ran 12.7 % fast by step 1000 and 27 % by 4000 (the liquid under it
    dragged 1.8 % fast), measured before the fix."""
    config = gl.gas_over_liquid_config(20, tmp_path)
    setup = SCENES["stratified_layer"].build(config)
    p, info = setup.particles, setup.info
    fluid = fluid_mask(p["kind"])
    p["u"] = np.where(fluid, gl.two_layer_profile(p["y"], info, config), 0.0)
    p["u_wall"] = np.where(p["y"] > info["height"], gl.LID, p["u_wall"])
    config["time"]["max_steps"] = 1000
    sim = simulation(config, setup)
    sim.advance_to(math.inf, max_steps=1000)
    s = sim.store
    f = fluid_mask(s["kind"])
    row = f & (s["y"] > info["interface"]) & (s["y"] < info["interface"] + setup.dx)
    exact = gl.two_layer_profile(s["y"][row], info, config)
    error = s["u"][row].mean() / exact.mean() - 1.0
    print(f"\nfirst air row after 1000 steps: {s['u'][row].mean():.4f} against {exact.mean():.4f}"
          f" m/s ({error:+.2%})")  # fmt: skip
    assert abs(error) < 0.02


def test_droplet_measure_reports_the_liquid_in_its_own_phase(tmp_path):
    """A few steps of the droplet (40 across, R = 5 dx) at one stiffness: the liquid starts
    at rest with its Laplace pressure on the ring start, so its density error and Mach
    number start small; the error is the density error of its fastest tenth, beside the
    error over all of it and over its interior."""
    out = gl.droplet_in_stream("one_stiffness", steps=10)(40, tmp_path)
    print(f"\ndroplet_in_stream 40 across, 10 steps: {out}")
    assert out["radius_over_dx"] == pytest.approx(5.0)
    assert "failure" not in out and out["steps"] == 10
    assert out["error"] == out["density_error_fast"] <= out["density_error"] < 0.05
    assert out["density_error_interior"] <= out["density_error"]
    assert out["mach"] == pytest.approx(out["speed"] / gl.ONE_STIFFNESS)


def test_harmonic_pair_viscosity_is_the_series_flux():
    """Equal viscosities give that viscosity; an inviscid phase passes no stress; L1 on air
    gives about twice air's (Eq. 10 would give 12 x)."""
    from jetsph.kernels.forces import harmonic_viscosity, pair_viscosity

    assert harmonic_viscosity(0.2, 0.2) == pytest.approx(0.2, rel=1e-14)
    assert harmonic_viscosity(0.2, 0.0) == 0.0
    assert harmonic_viscosity(0.0, 0.0) == 0.0
    mu_l, mu_g = MU
    assert harmonic_viscosity(mu_l, mu_g) == pytest.approx(2.0 * mu_g, rel=1e-3)
    eq10 = pair_viscosity(RHO[0], RHO[1], mu_l, mu_g, 1.0 / sum(RHO))
    print(f"\nL1/air pair viscosity: Eq. 10 {eq10 / mu_g:.1f} x air's, harmonic 2.0 x")
    assert eq10 / mu_g > 10.0


@pytest.mark.parametrize(
    ("physics", "bound"),
    [
        # measured: 0.17 % in the liquid, 1.8 % in the air
        ({}, 0.01),
        # measured 2.7 %; before the shift's velocity gradient kept to its own phase, 1840 %
        ({"shifting": {"enabled": True}}, 0.05),
    ],
)
def test_two_layer_channel_holds_its_steady_profile(tmp_path, physics, bound):
    """gas_over_liquid at 20 across, 4000 steps (0.25 ms): the liquid's profile (0 to
    5.2 mm/s, set by the interface stress) against the exact one. The shear stress crosses
    the interface through the harmonic pair viscosity; Eq. 10 is kept selectable and its
    over-coupled interface drives the liquid's top rows 27 % fast (measured 16 % L2)."""
    out = gl.gas_over_liquid(steps=4000, physics=physics)(20, tmp_path / "h")
    paper = gl.gas_over_liquid(steps=4000, physics={**physics, "interface_viscosity": "eq10"})(
        20, tmp_path / "p"
    )
    print(f"\n{physics}: liquid L2 {out['l2_liquid']:.4f} (Eq. 10: {paper['l2_liquid']:.4f}),"
          f" air {out['l2_air']:.4f}")  # fmt: skip
    assert "failure" not in out
    assert out["l2_liquid"] < bound
    assert out["l2_air"] < 0.03
    assert paper["l2_liquid"] > 0.1


def test_interface_viscosity_compiles_only_where_two_phases_meet(tmp_path, make_config):
    """The harmonic pair viscosity is the default between phases; 'eq10' keeps Eq. 10; a
    scene of one phase has no pair of two phases and compiles neither (the bad value's
    error is in test_config.py)."""
    from jetsph.scenes import SCENES, simulation

    def options(physics):
        config = gl.gas_over_liquid_config(12, tmp_path, physics)
        config["time"]["max_steps"] = 1
        return simulation(config, SCENES["stratified_layer"].build(config)).options

    assert options({}).harmonic_interface
    assert not options({"interface_viscosity": "eq10"}).harmonic_interface
    one = simulation(make_config("couette", scene={"particles_across": 8}))
    assert one.options.viscous and not one.options.harmonic_interface
