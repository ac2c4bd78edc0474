"""The Cross viscosity (paper Eq. 1) per particle: shear rate of the SPH velocity gradient
(Eq. 11-13) and its guards, what a Cross scene allocates and runs, the viscous time-step
limit at the current viscosity, and the config checks."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from jetsph.config import ConfigError, validate_config
from jetsph.domain import Domain
from jetsph.kernels.rheology import cross_viscosity, velocity_gradient_pass
from jetsph.models import L2_CROSS
from jetsph.neighbours import NeighbourSearch
from jetsph.particles import CORE_FIELDS, FieldSpec, ParticleStore
from jetsph.phases import PhaseTable
from jetsph.scenes import scene_schemas, simulation
from jetsph.scenes.base import lattice_volume

EVERY = np.zeros(0, dtype=np.bool_)  # the passes' `active`: every particle

L2 = {"mu0": L2_CROSS["mu0"], "mu_inf": L2_CROSS["mu_inf"]}  # tau, m: the defaults


def _block(n: int = 16):
    """An n x n lattice block of fluid in a closed box without walls: particles within 3 h
    of its edges have a support cut off on one or two sides (a free surface, corners)."""
    dx = 1.0 / n
    xs = (np.arange(n) + 0.5) * dx
    X, Y = np.meshgrid(xs, xs)
    specs = [*CORE_FIELDS, *(FieldSpec(f) for f in ("shear_rate", "mu", "dudy", "dvdy"))]
    store = ParticleStore(X.size, specs)
    store.load({"x": X.ravel(), "y": Y.ravel(), "m": np.ones(X.size)})
    search = NeighbourSearch(Domain((0.0, 0.0), (1.0, 1.0), (False, False)), dx, store.n)
    search.update(store)
    store["vol"][:] = lattice_volume(dx)
    return store, search, dx


def _phases(model: str = "cross") -> PhaseTable:
    phase = {"name": "l2", "density": 1006.0, "sound_speed": 1.0, "gamma": 7.0}
    if model == "cross":
        phase.update(viscosity_model="cross", cross={**L2_CROSS})
    else:
        phase.update(viscosity_model="newtonian", viscosity=0.2)
    return PhaseTable.from_config([phase])


def _gradient(store, search, dx, phases, cylindrical=False):
    s = store
    velocity_gradient_pass(
        s["kind"], s["phase"], s["x"], s["y"], s["u"], s["v"], s["vol"], search.nbr,
        search.nbr_count, 1.0 / dx, search.period_x, search.period_y, phases.is_cross,
        phases.mu, phases.mu0, phases.mu_inf, phases.tau, phases.m, True, cylindrical, False,
        s["shear_rate"], s["mu"], np.zeros(0), s["dudy"], np.zeros(0), s["dvdy"], False,
        np.zeros(1, dtype=np.int64), False, np.zeros(0), np.zeros(0), EVERY,
    )  # fmt: skip


@pytest.mark.parametrize(
    ("flow", "exact"),
    [("shear", 300.0), ("extension", 2.0 * 300.0)],
    ids=["pure-shear", "extension"],
)
def test_shear_rate_of_a_linear_field(flow, exact):
    """u = (a y, 0) has gdot = |a|; u = (e x, -e y) has gdot = 2 e (Eq. 12). Exact to 0.1 %
    in the bulk (plain Eq. 13 is exact there to the lattice quadrature, 1e-4); with the
    moment-matrix correction also at the cut-off edges and corners (to round-off)."""
    store, search, dx = _block()
    x, y = store["x"], store["y"]
    if flow == "shear":
        store["u"][:] = 300.0 * y
    else:
        store["u"][:] = 300.0 * x
        store["v"][:] = -300.0 * y
    phases = _phases()
    _gradient(store, search, dx, phases, cylindrical=True)
    err = np.abs(store["shear_rate"] / exact - 1.0)
    bulk = (np.minimum(x, y) > 3 * dx) & (np.maximum(x, y) < 1 - 3 * dx)
    print(f"\n{flow}: shear rate error bulk {err[bulk].max():.2e}, edges {err[~bulk].max():.2e}")
    assert err[bulk].max() < 1e-3
    assert err[~bulk].max() < 1e-9
    expected_mu = cross_viscosity(exact, *(L2_CROSS[k] for k in ("mu0", "mu_inf", "tau", "m")))
    assert np.allclose(store["mu"], expected_mu, rtol=1e-9)
    assert np.allclose(store["dudy"], 300.0 if flow == "shear" else 0.0, atol=1e-9)
    assert np.allclose(store["dvdy"], 0.0 if flow == "shear" else -300.0, atol=1e-9)


def test_lone_particle_gets_the_zero_shear_viscosity():
    """The guard where M cannot be inverted: a particle without neighbours (a lone droplet
    particle) keeps the plain Eq. 13, which is 0 there: gdot = 0 and mu = mu0."""
    store, search, dx = _block(8)
    store["u"][:] = 100.0 * store["y"]
    search.nbr_count[:] = 0  # every particle alone
    _gradient(store, search, dx, _phases())
    assert np.all(store["shear_rate"] == 0.0)
    assert np.allclose(store["mu"], L2_CROSS["mu0"])


def test_newtonian_phase_skips_the_gradient():
    """A Newtonian phase gets its constant viscosity and no shear rate, whatever the flow."""
    store, search, dx = _block(8)
    store["u"][:] = 100.0 * store["y"]
    _gradient(store, search, dx, _phases("newtonian"))
    assert np.all(store["mu"] == 0.2)
    assert np.all(store["shear_rate"] == 0.0)


def _cross_channel(make_config, n: int = 20, **physics):
    """The Poiseuille channel (1 mm) filled with liquid L2, driven at 250 m/s^2 (wall shear
    stress 126 Pa, shear rate there about 1100 1/s)."""
    config = make_config(
        "poiseuille", scene={"particles_across": n},
        physics={"body_force": [250.0, 0.0], **physics}, time={"end": 1e-3},
    )  # fmt: skip
    config["phases"] = [
        {"name": "l2", "density": 1006.0, "sound_speed": 5.0, "viscosity_model": "cross",
         "cross": dict(L2)}
    ]  # fmt: skip
    return validate_config(config, scene_schemas())


def test_cross_scene_allocates_the_stage_and_newtonian_does_not(make_config):
    newtonian = simulation(make_config("poiseuille", scene={"particles_across": 10}))
    assert "mu" not in newtonian.store and "shear_rate" not in newtonian.store
    assert "velocity_gradient" not in [st.name for st in newtonian.stepper.stages]
    assert not newtonian.options.cross
    sim = simulation(_cross_channel(make_config, 10))
    names = [st.name for st in sim.stepper.stages]
    assert names.index("walls") < names.index("velocity_gradient") < names.index("forces")
    stage = sim.stepper.stages[names.index("velocity_gradient")]
    assert stage.halo_fields == ("shear_rate", "mu")  # what it wrote: copies equal owners
    assert sim.options.cross and "mu" in sim.store and "shear_rate" in sim.store


def test_viscous_time_step_follows_the_current_viscosity(make_config):
    """Once sheared, the fluid is thinner than mu0: the viscous limit is h^2/8 over the
    largest current mu/rho, longer than with mu0."""
    sim = simulation(_cross_channel(make_config, 20))
    sim.advance_to(1e-3)
    s, f = sim.store, sim.fluid
    assert s["shear_rate"][f].max() > 100.0
    nu_now = float(np.max(s["mu"][f] / s["rho"][f]))
    limits = sim.control.limits(0.0, 0.0, nu_now)
    assert limits["viscous"] == pytest.approx(0.125 * sim.setup.dx**2 / nu_now)
    assert nu_now < sim.phases.nu_max  # mu0 / rho0
    near_wall = f & (s["y"] < 2 * sim.setup.dx)
    centre = f & (np.abs(s["y"] - 0.5e-3) < sim.setup.dx)
    print(
        f"\nmu near the wall {s['mu'][near_wall].mean():.4f}, centre {s['mu'][centre].mean():.4f}"
    )
    assert s["mu"][near_wall].mean() < s["mu"][centre].mean()


def _base_phase_config(make_config):
    config = _cross_channel(make_config, 10)
    return {k: copy.deepcopy(v) for k, v in config.items()}


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda c: c["phases"][0].pop("cross"), "phases[0]: missing required key 'cross'"),
        (
            lambda c: c["phases"][0].update(viscosity=0.1),
            "phases[0].viscosity: not used by a Cross phase",
        ),
        (
            lambda c: c["phases"][0]["cross"].update(mu_inf=0.5),
            "phases[0].cross.mu_inf: 0.5 is not below mu0 = 0.42; allowed: 0 <= mu_inf < mu0",
        ),
        (
            lambda c: c["phases"][0]["cross"].update(m=1.5),
            "phases[0].cross.m: 1.5 is out of range; allowed: 0 < m <= 1",
        ),
        (
            lambda c: c["phases"][0].update(viscosity_model="carreau"),
            "phases[0].viscosity_model: 'carreau' is not an allowed value; allowed: cross,"
            " newtonian",
        ),
        (
            lambda c: c["phases"][0].update(viscosity_model="newtonian"),
            "phases[0]: missing required key 'viscosity'",
        ),
    ],
    ids=["no-constants", "viscosity-given", "mu-inf-above", "m-range", "model", "newtonian"],
)
def test_bad_cross_config_names_the_field(make_config, change, message):
    config = _base_phase_config(make_config)
    change(config)
    with pytest.raises(ConfigError) as error:
        validate_config(config, scene_schemas())
    print(f"\n{error.value}")
    assert message in str(error.value)


def test_cross_defaults_and_output_fields(make_config):
    config = _cross_channel(make_config, 10)
    assert config["phases"][0]["cross"]["tau"] == 6.02e-3
    assert config["phases"][0]["cross"]["m"] == 0.630
    newtonian = make_config("poiseuille", scene={"particles_across": 10})
    newtonian["output"]["fields"] = ["position", "shear_rate"]
    with pytest.raises(ConfigError, match=r"output.fields: 'shear_rate' needs a phase with"):
        validate_config(newtonian, scene_schemas())
    config["output"]["fields"] = ["position", "shear_rate", "viscosity"]
    sim = simulation(validate_config(config, scene_schemas()))
    sim.initialise()
    fields = sim.snapshot_fields()
    assert set(fields) == {"position", "shear_rate", "viscosity"}


def test_shear_rate_next_to_a_no_slip_wall(make_config):
    """A linear shear u = U y / L between no-slip walls (the Couette scene, liquid L2): the
    wall particles carry the mirrored velocity 2 u_wall - u~ of the wall pass, which is not
    exactly the linear continuation (u~ is a one-sided kernel average), so the first fluid
    row is a few percent off; from the third row on the support holds no wall particle with
    a biased velocity and the rate is exact. Measured so that a change is noticed."""
    config = make_config("couette", scene={"particles_across": 20})
    config["phases"] = [
        {"name": "l2", "density": 1006.0, "sound_speed": 5.0, "viscosity_model": "cross",
         "cross": dict(L2)}
    ]  # fmt: skip
    sim = simulation(validate_config(config, scene_schemas()))
    s, f, dx = sim.store, sim.fluid, sim.setup.dx
    rate = config["scene"]["wall_velocity"] / config["scene"]["width"]
    s["u"][f] = rate * s["y"][f]
    sim.initialise()
    f = sim.fluid
    rows = [f & (np.abs(s["y"] - (r + 0.5) * dx) < 1e-3 * dx) for r in range(4)]
    err = [float(np.abs(s["shear_rate"][row] / rate - 1).max()) for row in rows]
    print(f"\nshear rate error by row from the wall: {', '.join(f'{e:.2e}' for e in err)}")
    assert err[0] < 0.03
    assert err[1] < 2e-3
    assert max(err[2:]) < 1e-9


def test_shear_rate_stays_within_the_phase():
    """Two phases sheared at different rates, u = a y below y = 1/2 and continuous above
    with slope 40 a (a gas over a liquid): the gradient of each particle is its own
    phase's, to round-off up to the interface (one-sided sums, corrected); summed over
    both phases the liquid's rows next to the interface would read the gas's shear."""
    store, search, dx = _block()
    y = store["y"]
    upper = y > 0.5
    store["phase"][:] = upper.astype(np.int8)
    store["u"][:] = np.where(upper, 0.5 * 300.0 + 40 * 300.0 * (y - 0.5), 300.0 * y)
    cross = {"viscosity_model": "cross", "cross": {**L2_CROSS}, "sound_speed": 1.0, "gamma": 7.0}
    phases = PhaseTable.from_config(
        [{"name": "l2", "density": 1006.0, **cross}, {"name": "gas", "density": 1.2, **cross}]
    )
    _gradient(store, search, dx, phases, cylindrical=True)
    inside = (store["x"] > 3 * dx) & (store["x"] < 1 - 3 * dx)
    expected = np.where(upper, 40 * 300.0, 300.0)
    err = np.abs(store["dudy"] / expected - 1.0)[inside]
    print(f"\ntwo phases: largest du/dy error {err.max():.2e}")
    assert err.max() < 1e-9
