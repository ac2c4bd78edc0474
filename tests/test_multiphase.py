"""The liquid/gas layer at density ratio 1000: at rest it stays at rest, and the
instability that the artificial viscosity removes is caught by the health check; the set-up
and the measured mode of the Kelvin-Helmholtz case at ratio 1000."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jetsph.health import SimulationError
from jetsph.regularisation import PAPERS_METHOD
from jetsph.scenes import SCENES, simulation
from jetsph.scenes.base import wall_pressure
from jetsph.verify import multiphase as mp
from jetsph.verify.cases import CASES, case_config
from jetsph.verify.multiphase import (
    KH_FIT_EFOLDS,
    KH_RATIO1000_AMPLITUDE,
    _mode_amplitude,
    shear_layer_config,
    stratified_layer,
)


def test_layer_at_rest_stays_at_rest(tmp_path):
    """20 000 steps under gravity at 20 particles over the height (the verification suite
    runs 40): no particle crosses the interface; after the hydrostatic start's transient the
    kinetic energy falls below that of the random start."""
    row = stratified_layer(20000, case_config)(20, tmp_path)
    print(f"\nlayer at rest, 20 across, 20 000 steps: {row}")
    assert row["error"] == 0.0
    assert row["kinetic_energy_growth"] < 1.0


def test_gas_layer_instability_without_artificial_viscosity_is_caught(make_config):
    """With the paper's method and without the artificial viscosity the gas between the top
    wall and the liquid goes unstable from a 1 mm/s disturbance (docs/numerics.md); the run
    stops with a diagnosis naming the gas, before any NaN."""
    config = make_config(
        "stratified_layer", scene={"particles_across": 20},
        physics={"artificial_viscosity": 0.0, **PAPERS_METHOD},
    )  # fmt: skip
    sim = simulation(config)
    with pytest.raises(SimulationError) as failure:
        sim.advance_to(np.inf, max_steps=12000)
    print(f"\ndetected: {failure.value}")
    assert "phase 'gas'" in str(failure.value)
    assert np.isfinite(sim.store["u"]).all()


def _ratio1000_layer(tmp_path):
    config = shear_layer_config(1000, 32, tmp_path, KH_RATIO1000_AMPLITUDE, case_config)
    cutoff = SCENES["shear_layer"].build(config).info["sigma_cutoff"]
    config["physics"]["surface_tension"][0]["coefficient"] = 0.5 * cutoff
    return simulation(config)


def test_kelvin_helmholtz_ratio1000_numbers(tmp_path):
    """The ratio-1000 shear layer is what docs/numerics.md says: sigma = sigma_c / 2 near
    water's 0.072 N/m, s = 4211 1/s, one Tait stiffness, c_gas >= 10 x the gas speed,
    p_back = rho_g dU^2 / 2 and no artificial viscosity, the
    zero-momentum frame (the wave stands still, the liquid nearly at rest), and a viscous
    shear layer k sqrt(nu t) <= 0.05 and a displacement k eta <= 0.1 at the end of the fit."""
    sim = _ratio1000_layer(tmp_path)
    info, s, phases = sim.setup.info, sim.store, sim.phases
    print(f"\nsigma {info['sigma']:.5f} N/m, s {info['growth_rate']:.1f} 1/s")
    assert info["sigma"] == pytest.approx(0.0716, abs=1e-4)
    assert info["growth_rate"] == pytest.approx(4211.0, abs=1.0)
    liquid, gas = info["layer_phase"], info["ambient_phase"]
    assert phases.rho0[liquid] / phases.rho0[gas] == 1000.0
    stiffness = phases.rho0 * phases.sound_speed**2
    assert stiffness[liquid] == pytest.approx(stiffness[gas], rel=1e-12)
    speed = np.hypot(s["u"], s["v"])
    assert phases.sound_speed[gas] >= 10.0 * speed[s["phase"] == gas].max() * (1 - 1e-3)
    assert abs(info["wave_velocity"]) < 1e-12
    assert abs(np.sum(s["m"] * s["u"])) < 1e-12 * np.sum(s["m"] * speed)
    assert np.abs(s["u"][s["phase"] == liquid]).max() < 0.1  # m/s: at rest but the mode
    du = info["velocity_difference"]
    assert sim.config.physics.background_pressure == 0.5 * phases.rho0[gas] * du * du
    assert sim.config.physics.artificial_viscosity == 0.0
    k, t_fit = info["wavenumber"], KH_FIT_EFOLDS / info["growth_rate"]
    nu = phases.mu / phases.rho0
    assert k * np.sqrt(nu.max() * t_fit) <= 0.05
    eta = KH_RATIO1000_AMPLITUDE * du / info["growth_rate"] * math.sinh(KH_FIT_EFOLDS)
    assert k * eta <= 0.1


def test_kelvin_helmholtz_mode_is_mass_weighted(tmp_path):
    """Given the linear vortex-sheet flow at time t (interface velocity of side i
    A (s cosh(s t) + i k (U_i - U_w) sinh(s t)), decaying as e^{-k |y - y_i|}), the measured
    mode grows as cosh(s t) at ratio 1000, which the fit assumes; a volume weighting would
    see the gas side's k dU sinh(s t), 30 times larger than the growth it measures."""
    sim = _ratio1000_layer(tmp_path)
    sim.initialise()  # the volumes of Eq. 6
    info, s = sim.setup.info, sim.store
    k, rate, w = info["wavenumber"], info["growth_rate"], info["wave_velocity"]
    base = np.where(s["phase"] == info["layer_phase"], 0.5, -0.5) * info["velocity_difference"]
    base += info["mean_velocity"]

    def set_linear_flow(t):
        s["v"][:] = 0.0
        for yi in info["interfaces"]:
            side = rate * math.cosh(rate * t) + 1j * k * (base - w) * math.sinh(rate * t)
            s["v"][:] += np.real(side * np.exp(1j * k * s["x"])) * np.exp(-k * np.abs(s["y"] - yi))

    def by_volume():  # the lower interface's mode, weighted by volume alone
        m = np.abs(s["y"] - info["interfaces"][0]) < math.pi / k
        return abs(np.sum(s["vol"][m] * s["v"][m] * np.exp(-1j * k * s["x"][m])))

    set_linear_flow(0.0)
    start, start_volume = _mode_amplitude(sim), by_volume()
    set_linear_flow(1.0 / rate)
    ratio, ratio_volume = _mode_amplitude(sim) / start, by_volume() / start_volume
    print(f"\nmode growth over 1 / s: {ratio:.5f} (cosh 1 = {math.cosh(1.0):.5f}),"
          f" by volume {ratio_volume:.1f}")  # fmt: skip
    assert ratio == pytest.approx(math.cosh(1.0), rel=0.01)
    assert ratio_volume > 10.0 * math.cosh(1.0)


def test_wall_gas_layer_config_and_rungs(tmp_path):
    """Issue 14's wall gas layer is the layer at rest (ratio 1000, gravity, walls, the
    random start) without artificial viscosity (the scene's default since the walls follow
    Eq. 6; the case pins it), on the staggered start, for 1e5 steps, claimed at 40 across."""
    config = mp.layer_config(
        case_config, 40, tmp_path, mp.WALL_GAS_STEPS, mp.WALL_GAS_PHYSICS, mp.WALL_GAS_SCENE
    )
    at_rest = mp.layer_config(case_config, 40, tmp_path, mp.LAYER_STEPS)
    physics = config["physics"]
    assert physics["artificial_viscosity"] == 0.0
    assert physics == at_rest["physics"]
    assert physics["body_force"][1] < 0.0
    assert physics["wall_pressure"] == "auto"  # the default of physics: summation here
    assert wall_pressure(config) == "summation"
    assert (config["scene"]["lattice"], at_rest["scene"]["lattice"]) == ("staggered", "square")
    liquid, gas = config["phases"]
    assert liquid["density"] / gas["density"] == 1000.0
    assert config["scene"]["perturbation"] > 0.0
    assert config["time"]["max_steps"] == mp.WALL_GAS_STEPS == 100_000
    case = CASES["wall_gas_layer"]
    assert case.tolerance == 1.0 and case.claimed_from == 40
    assert 40 in case.ladder and case.quick == ()


def test_wall_gas_layer_measure_records_the_papers_failure(tmp_path):
    """Under the paper's method (no artificial viscosity, no regularisation) the gas leaves
    through the top wall at 20 across after a few thousand steps: the measure records the
    stop, keeps the kinetic energy measured before it (far above that of the start) and
    makes the error inf."""
    physics = {**mp.WALL_GAS_PHYSICS, **PAPERS_METHOD}
    out = stratified_layer(5000, case_config, physics, "energy", samples=5)(20, tmp_path)
    print(f"\nwall gas layer, 20 across, the paper's method: {out}")
    assert out["failed_at_step"] < 5000 and "phase 'gas'" in out["failure"]
    assert out["error"] == np.inf
    assert out["kinetic_energy_max_ratio"] > 1.0


@pytest.mark.parametrize(("scene", "across"), [("stratified_layer", 20), ("shear_layer", 16)])
def test_staggered_start_is_the_same_state_on_another_lattice(scene, across, make_config):
    """A scene on the staggered lattice (every other row, walls included, moved along by
    dx / 2; the masses from its own Eq. 6 volume) starts at the densities of the square one:
    the layer's hydrostatic state, the shear layer's uniform one. Both boxes are 1 m wide
    and periodic in x."""
    states = {}
    for lattice in ("square", "staggered"):
        sim = simulation(make_config(scene, scene={"particles_across": across, "lattice": lattice}))
        sim.initialise()
        order = np.argsort(sim.store["gid"])
        states[lattice] = {k: sim.store[k][order].copy() for k in ("x", "y", "rho")}
    a, b = states["square"], states["staggered"]
    dx = 1.0 / across
    shift = np.mod(b["x"] - a["x"], 1.0)
    row = np.round(a["y"] / dx - 0.5).astype(int) % 2
    assert np.array_equal(a["y"], b["y"])
    np.testing.assert_allclose(shift[row == 1], 0.5 * dx, rtol=1e-9)
    np.testing.assert_allclose(np.minimum(shift, 1.0 - shift)[row == 0], 0.0, atol=1e-12)
    worst = np.max(np.abs(b["rho"] / a["rho"] - 1.0))
    print(f"\n{scene}: largest relative density difference, staggered against square: {worst:.1e}")
    # round-off of the kernel sums in another order; a row's hydrostatic step is 1e-3 of
    # the stiffness in the layer's liquid (rho_l g dx / B)
    assert worst < 1e-10
