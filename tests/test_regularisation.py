"""The default's particle regularisation (regularisation.py): which phases get the
hyperviscosity and shifting, that the rule costs no time step, that the terms act on the
chosen phases only, and the config's values."""

from __future__ import annotations

import numpy as np
import pytest

from jetsph.config import ConfigError
from jetsph.kernels.integration import shift_particles
from jetsph.models import HyperViscosity, ParticleShifting
from jetsph.particles import FLUID
from jetsph.phases import PhaseTable
from jetsph.regularisation import (
    AUTO_HYPERVISCOSITY,
    PAPERS_METHOD,
    REYNOLDS_ON,
    regularisation_threshold,
    regularised_phases,
)
from jetsph.scenes import preflight, simulation
from jetsph.time_step import LATTICE_LAPLACIAN_RADIUS, TimeStepControl, hyperviscous_nu
from jetsph.verify import air

TIME = {"cfl": 0.25, "viscous_factor": 0.125}


def models_of(setup, model_type):
    return [m for m in setup.models if isinstance(m, model_type)]


def test_threshold_is_where_the_hyperviscous_limit_meets_the_acoustic_one():
    """At c h / nu on the line the hyperviscous limit equals the acoustic one (at rest);
    just above it the step is the acoustic one, as without the hyperviscosity."""
    line = regularisation_threshold(**TIME)
    print(f"\nthreshold c h / nu = {line:.3f}")
    assert line == pytest.approx(2.0 * (1.0 + 2.0 * LATTICE_LAPLACIAN_RADIUS**2), rel=1e-12)
    h, c = 1e-4, 100.0
    for above in (1.0, 1.01, 3.0):
        nu = c * h / (line * above)
        plain = TimeStepControl(h=h, c_max=c, nu_max=nu)
        hyper = TimeStepControl(
            h=h, c_max=c, nu_max=nu, hyper_nu=hyperviscous_nu([nu], [AUTO_HYPERVISCOSITY])
        )
        limits = hyper.limits(0.0, 0.0)
        assert limits["viscous"] >= limits["acoustic"] * (1.0 - 1e-12)
        assert hyper.dt(0.0, 0.0) == pytest.approx(plain.dt(0.0, 0.0), rel=1e-12)
    # below the line the hyperviscosity would shorten the step
    nu = c * h / (0.9 * line)
    assert hyperviscous_nu([nu], [AUTO_HYPERVISCOSITY]) > 0
    hyper = TimeStepControl(
        h=h, c_max=c, nu_max=nu, hyper_nu=hyperviscous_nu([nu], [AUTO_HYPERVISCOSITY])
    )
    assert hyper.dt(0.0, 0.0) < TimeStepControl(h=h, c_max=c, nu_max=nu).dt(0.0, 0.0)


def test_each_phase_is_judged_by_its_own_sound_speed():
    """L1 (1233, 0.2 Pa s) under air with one Tait stiffness: its sound speed is 18 m/s, so
    at 50 um it is viscous at the particle scale (c h / nu 5.6) and only the air (1611) is
    regularised, though the air's 580 m/s would put L1 over the line (180)."""
    phases = PhaseTable.from_config(
        [
            {"name": "L1", "density": 1233.0, "viscosity": 0.2, "sound_speed": 18.1, "gamma": 7},
            {**air.AIR, "gamma": 7},
        ]
    )
    assert regularised_phases(phases, 5e-5, TIME).tolist() == [False, True]


def test_air_channel_gets_hyperviscosity_and_shifting_by_default(tmp_path):
    """The air Poiseuille channel at 32 across (c h / nu = 1933) gets C = 2 and shifting
    from scene and phases alone; the same channel of the Morris water (0.25) gets neither."""
    setup = preflight(air.air_config("poiseuille", 32, tmp_path))
    (hyper,) = models_of(setup, HyperViscosity)
    (shift,) = models_of(setup, ParticleShifting)
    assert hyper.coefficients == (AUTO_HYPERVISCOSITY,) and shift.phases == (True,)


def test_viscous_channel_and_the_papers_method_get_neither(make_config):
    water = preflight(make_config("poiseuille", scene={"particles_across": 8}))
    assert not models_of(water, HyperViscosity) and not models_of(water, ParticleShifting)
    paper = preflight(
        make_config(
            "square_droplet",
            scene={"particles_across": 16},
            physics={"hyperviscosity": 0, "shifting": {"enabled": False}},
        )
    )
    assert not models_of(paper, HyperViscosity) and not models_of(paper, ParticleShifting)


@pytest.mark.parametrize("speed", [0.01, 3.0])
def test_square_droplet_regularises_its_gas_only_when_it_is_fast(make_config, speed):
    """The square droplet's liquid (10 Pa s, c 1.67 m/s: c h / nu 4.2 at 40 across) is
    never selected, its gas (c h / nu 132) is; with random velocities of `speed` the gas's
    particle Reynolds number u_rms h / nu is 0.035 (below REYNOLDS_ON: its accelerations are
    those of the paper's method, bit for bit) or 10.6 (the hyperviscosity acts on it). The
    liquid's are the paper's in both."""
    auto = simulation(make_config("square_droplet", "auto", scene={"particles_across": 40}))
    plain = simulation(
        make_config(
            "square_droplet", "plain", scene={"particles_across": 40}, physics=PAPERS_METHOD
        )
    )
    (hyper,) = models_of(auto.setup, HyperViscosity)
    (shift,) = models_of(auto.setup, ParticleShifting)
    assert hyper.coefficients == (0.0, AUTO_HYPERVISCOSITY) and shift.phases == (False, True)
    assert hyper.reynolds_switch and shift.reynolds_switch
    for sim in (auto, plain):
        s = sim.store
        rng = np.random.default_rng(3)
        fluid = s["kind"] == FLUID
        s["u"][fluid] = speed * rng.standard_normal(fluid.sum())
        s["v"][fluid] = speed * rng.standard_normal(fluid.sum())
        sim.initialise()
    a, b = auto.store, plain.store
    liquid = (a["kind"] == FLUID) & (a["phase"] == 0)
    gas = (a["kind"] == FLUID) & (a["phase"] == 1)
    u_rms = np.sqrt(np.mean(a["u"][gas] ** 2 + a["v"][gas] ** 2))
    reynolds = u_rms * auto.setup.dx / 0.01
    assert np.array_equal(a["ax"][liquid], b["ax"][liquid])
    assert np.array_equal(a["ay"][liquid], b["ay"][liquid])
    changed = np.abs(a["ax"][gas] - b["ax"][gas]).max() / np.abs(b["ax"][gas]).max()
    print(f"\ngas at Re_p {reynolds:.2f}: largest change of a_x / largest a_x = {changed:.3g}")
    if reynolds < REYNOLDS_ON:
        assert changed == 0.0
    else:
        assert changed > 1e-3


def test_shift_moves_only_the_chosen_phases():
    n = 6
    kind = np.full(n, FLUID, dtype=np.int8)
    phase = np.array([0, 1, 0, 1, 0, 1], dtype=np.int8)
    x, y = np.arange(n, dtype=float), np.zeros(n)
    u, v = np.zeros(n), np.zeros(n)
    gc = np.zeros((n, 6))
    gc[:, 0] = 1.0  # grad C along x: each shifted particle moves by -coeff
    coeff = np.array([0.0, 0.01])  # D per phase: phase 0 is not shifted
    shift_particles(kind, phase, coeff, x, y, u, v, gc, 1.0, 0.0, 0.0, 0.0, 0.0)
    assert np.array_equal(x[phase == 0], [0.0, 2.0, 4.0])
    assert np.allclose(x[phase == 1], np.array([1.0, 3.0, 5.0]) - 0.01)


@pytest.mark.parametrize(
    ("physics", "field"),
    [
        ({"hyperviscosity": "often"}, "physics.hyperviscosity"),
        ({"shifting": {"enabled": "sometimes"}}, "physics.shifting.enabled"),
    ],
)
def test_bad_settings_name_the_field_and_the_choices(make_config, physics, field):
    with pytest.raises(ConfigError, match=field) as err:
        make_config("poiseuille", physics=physics)
    print(f"\n{err.value}")
    assert "auto" in str(err.value)


def test_each_phase_is_shifted_at_its_own_speed(make_config):
    """Two layers apart, at 20 across both regularised (the liquid's c dx / nu is 94): the
    liquid is shifted with D from its own speed, not the gas's ten times faster one (so
    that each side runs as alone: tests/test_thin_wall.py)."""
    sim = simulation(make_config("separated_layers", scene={"particles_across": 20}))
    (shift,) = models_of(sim.setup, ParticleShifting)
    assert shift.phases == (True, True)
    sim.advance_to(1.0, max_steps=1)
    print(f"\nlargest speed per phase: {sim._phase_speed}")
    liquid, gas = sim._phase_speed
    assert liquid == pytest.approx(0.01, rel=1e-3) and gas == pytest.approx(0.1, rel=1e-3)
