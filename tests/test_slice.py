"""The 2D-slice corrections of a round jet (paper Eq. 14, 15, 16), axis y = 0: the damping
functions, what a scene compiles and allocates for them, the config checks, and that the
radial-flux check of Eq. 16 fails without it (the verification cases themselves run in
test_verification.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jetsph.config import ConfigError, validate_config
from jetsph.kernels.forces import eps_x, eps_y_over_y, slice_curvature_term
from jetsph.models import SliceCurvature
from jetsph.scenes import scene_schemas, simulation
from jetsph.verify.slice import radial_flux


def test_damping_functions_of_eq14():
    h = 1e-3
    inv_h = 1.0 / h
    for y in (0.3 * h, 1.0 * h, -2.0 * h, 5.0 * h):
        e = 1.0 - math.exp(-(y * y) / (h * h))
        ey, ey2 = eps_y_over_y(y, inv_h)
        assert ey == pytest.approx(e / y, rel=1e-12)
        assert ey2 == pytest.approx(e / y**2, rel=1e-12)
    assert eps_y_over_y(0.0, inv_h) == (0.0, inv_h * inv_h)  # the limits on the axis
    L = 0.01
    assert eps_x(-1.0, 1 / L) == 1.0
    assert eps_x(0.5 * L, 1 / L) == pytest.approx(0.5**0.2)
    assert eps_x(1.5 * L, 1 / L) == 0.0
    assert eps_x(123.0, 0.0) == 1.0  # no potential core given: eps_x = 1
    # the jet's side (outward normal away from the axis) gets +1/|y|, the gas -1/|y|
    y = 10 * h
    assert slice_curvature_term(0.0, y, 1.0, inv_h, 0.0) == pytest.approx(1.0 / y)
    assert slice_curvature_term(0.0, -y, -1.0, inv_h, 0.0) == pytest.approx(1.0 / y)
    assert slice_curvature_term(0.0, y, -1.0, inv_h, 0.0) == pytest.approx(-1.0 / y)


def test_potential_core_length_from_config(make_config):
    config = make_config(
        "liquid_sheet",
        physics={"slice_corrections": {"curvature": {
            "enabled": True, "jet_diameter": 2e-3, "momentum_flux_ratio": 4.5}}},
    )  # fmt: skip
    sim = simulation(config)
    (model,) = [m for m in sim.setup.models if isinstance(m, SliceCurvature)]
    assert model.potential_core_length == pytest.approx(6 * 2e-3 / math.sqrt(4.5))
    assert sim.stepper.inv_lc == pytest.approx(1.0 / model.potential_core_length)
    assert sim.options.slice_curvature and not sim.options.cylindrical_viscosity


def test_corrections_compile_away_when_off(make_config):
    sim = simulation(make_config("poiseuille", scene={"particles_across": 10}))
    o = sim.options
    assert not (o.slice_curvature or o.cylindrical_viscosity or o.radial_velocity)
    assert "dudy" not in sim.store
    cyl = make_config(
        "poiseuille", scene={"particles_across": 10, "centred": True},
        physics={"slice_corrections": {"cylindrical_viscosity": {"enabled": True}}},
    )  # fmt: skip
    sim = simulation(cyl)
    stages = {st.name: st for st in sim.stepper.stages}
    assert stages["velocity_gradient"].halo_fields == ("dudy", "dvdy")  # what it wrote
    assert "dudy" in sim.store and "mu" not in sim.store


@pytest.mark.parametrize(
    ("physics", "message"),
    [
        (
            {"slice_corrections": {"curvature": {"enabled": True}}, "surface_tension": []},
            "physics.slice_corrections.curvature.enabled: the curvature force of Eq. 14 needs a"
            " surface-tension pair",
        ),
        (
            {"slice_corrections": {"curvature": {"enabled": True, "jet_diameter": 2e-3}}},
            "physics.slice_corrections.curvature: 'jet_diameter' without its partner",
        ),
        (
            {"slice_corrections": {"radial_velocity": {"enabled": "yes"}}},
            "physics.slice_corrections.radial_velocity.enabled: expected true or false",
        ),
    ],
    ids=["no-surface-tension", "no-M", "not-boolean"],
)
def test_bad_slice_config_names_the_field(make_config, physics, message):
    config = make_config("liquid_sheet")
    config["physics"].update(physics)
    with pytest.raises(ConfigError) as error:
        validate_config(config, scene_schemas())
    print(f"\n{error.value}")
    assert message in str(error.value)


def test_cylindrical_viscosity_needs_the_axis_on_the_centreline(make_config):
    config = make_config(
        "poiseuille", scene={"particles_across": 10},
        physics={"slice_corrections": {"cylindrical_viscosity": {"enabled": True}}},
    )  # fmt: skip
    with pytest.raises(ConfigError, match="scene.centred: the Hagen-Poiseuille check"):
        simulation(config)


def test_radial_flux_is_not_restored_without_eq16(tmp_path):
    """The same tracers without Eq. 16 keep their velocity, so y v grows with y: the check
    that the case can fail."""
    row = radial_flux(False)(4, tmp_path)
    print(f"\nwithout Eq. 16: change of y v {row['error']:.3f}, path error {row['path_error']:.3f}")
    assert row["error"] > 0.5
    with_eq16 = radial_flux(True)(4, tmp_path)
    assert with_eq16["error"] < 2e-3
    assert np.isfinite(with_eq16["path_error"]) and with_eq16["path_error"] < 1e-3


def test_the_default_radial_velocity_correction_acts_only_away_from_the_axis(tmp_path):
    """Eq. 16 by default (`converging: false`): a tracer moving away from the axis keeps
    y v (decelerated as the paper's term does), one moving towards it keeps its velocity,
    where the paper's term would accelerate it as y v = const, without bound on the axis
    (what stopped the atomizer's cases C and E: a lone liquid particle focused onto it)."""
    from jetsph.driver import Simulation
    from jetsph.verify.slice import _tracers

    setup, config = _tracers(4, True, tmp_path)
    sim = Simulation(config, setup)
    x0, y0, v0 = (setup.particles[k].copy() for k in ("x", "y", "v"))
    sim.advance_to(config["time"]["end"])
    order, first = np.argsort(sim.store["x"]), np.argsort(x0)
    y, v = sim.store["y"][order], sim.store["v"][order]
    y0, v0 = y0[first], v0[first]
    away = y0 * v0 > 0
    flux = np.max(np.abs(y[away] * v[away] / (y0[away] * v0[away]) - 1.0))
    speed = np.max(np.abs(v[~away] / v0[~away] - 1.0))
    print(f"\naway: change of y v {flux:.2e}; towards: change of v {speed:.2e}")
    assert away.sum() == (~away).sum() == 4
    assert flux < 2e-3 and speed < 1e-12


def test_the_radial_velocity_correction_acts_on_the_phases_named(make_config):
    """Eq. 16 on the phases listed (the atomizer: the liquid only), a factor of 0 or 1 per
    phase in the force pass; all phases without a list; an unknown name is refused."""
    from jetsph.models import RadialVelocityCorrection

    assert RadialVelocityCorrection().weights(2).tolist() == [1.0, 1.0]
    assert RadialVelocityCorrection((0,)).weights(2).tolist() == [1.0, 0.0]
    config = make_config("liquid_sheet")
    radial = {"enabled": True, "phases": [config["phases"][0]["name"]]}
    config["physics"]["slice_corrections"] = {"radial_velocity": radial}
    sim = simulation(validate_config(config, scene_schemas()))
    assert sim.stepper.radial_weight.tolist() == [1.0, 0.0]
    radial["phases"] = ["nope"]
    with pytest.raises(ConfigError, match="radial_velocity.phases: unknown phase"):
        simulation(validate_config(config, scene_schemas()))
