"""Unit checks of the surface-tension operators (Adami, Hu & Adams 2010; paper Eq. 8c) and
of what a scene with an interface allocates and runs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jetsph.config import ConfigError
from jetsph.domain import Domain
from jetsph.kernels.surface_tension import curvature_pass
from jetsph.neighbours import NeighbourSearch
from jetsph.particles import CORE_FIELDS, FLUID, FieldSpec, ParticleStore
from jetsph.scenes import simulation
from jetsph.time_step import TimeStepControl

EVERY = np.zeros(0, dtype=np.bool_)  # the passes' `active`: every particle


def _half_plane_store(n: int = 16):
    """A lattice filling y < 0.5 of a periodic-in-x box: particles near y = 0.5 have a
    support truncated on one side, as at an interface."""
    dx = 1.0 / n
    xs = (np.arange(n) + 0.5) * dx
    ys = (np.arange(n // 2) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys)
    specs = [*CORE_FIELDS, FieldSpec("nx"), FieldSpec("ny"), FieldSpec("kappa")]
    store = ParticleStore(X.size, specs)
    store.load({"x": X.ravel(), "y": Y.ravel(), "m": np.ones(X.size)})
    domain = Domain((0.0, 0.0), (1.0, 1.0), (True, False), margin=0.0)
    search = NeighbourSearch(domain, dx, store.n)
    search.update(store)
    store["vol"][:] = dx * dx
    return store, search, dx


def test_curvature_is_exact_for_a_linear_normal_field_on_a_truncated_support():
    """div n of n = A r + b is tr(A) = 0.7 everywhere, also where the support is cut off
    (the top rows). The scalar normalisation of Adami et al. (2010, Eq. 20) is exact only on
    a full support; its error at the cut is printed for comparison."""
    store, search, dx = _half_plane_store()
    x, y = store["x"], store["y"]
    store["nx"][:] = 0.3 * y + 0.2 * np.cos(0.0) + 0.5 * (x - 0.5)
    store["ny"][:] = 0.1 * (x - 0.5) + 0.2 * y + 0.3
    curvature_pass(
        store["kind"], store["phase"], x, y, store["vol"], search.nbr, search.nbr_count,
        1.0 / dx, search.period_x, search.period_y, np.array([-1]), store["nx"], store["ny"],
        store["kappa"], EVERY,
    )  # fmt: skip
    # The x-period wraps n = A r: keep particles whose support does not cross x = 0 or 1.
    inner = (x > 3 * dx) & (x < 1 - 3 * dx)
    err = np.abs(store["kappa"][inner] - 0.7).max()
    top = inner & (y > 0.5 - 3 * dx)
    scalar = _scalar_divergence(store, search, dx)
    print(f"\ntensor form: max error {err:.2e}; scalar form at the cut: "
          f"{np.abs(scalar[top] - 0.7).max() / 0.7:.1%}")  # fmt: skip
    assert err < 1e-9
    assert np.abs(scalar[top] - 0.7).max() > 0.05  # the defect the tensor form removes


def _scalar_divergence(store, search, dx):
    """d sum V (n_a - n_b) . grad W / sum V r . grad W, in numpy."""
    from jetsph.kernels.quintic import f_value

    out = np.zeros(store.n)
    for i in range(store.n):
        nb = search.nbr[i, : search.nbr_count[i]]
        rx = store["x"][i] - store["x"][nb]
        ry = store["y"][i] - store["y"][nb]
        F = np.array([f_value(math.hypot(a, b), 1.0 / dx) for a, b in zip(rx, ry, strict=True)])
        w = store["vol"][nb] * F
        num = np.sum(w * ((store["nx"][i] - store["nx"][nb]) * rx
                          + (store["ny"][i] - store["ny"][nb]) * ry))  # fmt: skip
        out[i] = 2.0 * num / np.sum(w * (rx * rx + ry * ry))
    return out


def _ratio_1000_layer(make_config, **scene):
    return make_config(
        "stratified_layer", scene={"particles_across": 20, "perturbation": 0.0, **scene}
    )


def test_colour_gradient_of_a_flat_interface_at_density_ratio_1000(make_config):
    """Across a flat interface the surface delta |grad C| integrates to 1 (Adami et al.
    2010), split between the phases as rho_a / (rho_a + rho_b): the light side carries
    1/1001 of it; the normals are the exact +-y."""
    sim = simulation(_ratio_1000_layer(make_config))
    sim.initialise()
    s, dx = sim.store, sim.setup.dx
    width = sim.setup.domain.hi[0] - sim.setup.domain.lo[0]
    fluid = s["kind"] == FLUID
    total = {}
    for ph in (0, 1):
        m = fluid & (s["phase"] == ph)
        total[ph] = np.sum(s["vol"][m] * np.hypot(s["cx"][m], s["cy"][m])) / width
        reliable = m & (s["ny"] != 0)
        assert np.allclose(np.abs(s["ny"][reliable]), 1.0) and np.allclose(s["nx"][m], 0.0)
    delta = total[0] + total[1]
    print(f"\ndelta integral {delta:.5f}, light share {total[1] / delta:.2e} (exact 1/1001)")
    assert abs(delta - 1.0) < 0.01
    assert total[1] / delta == pytest.approx(1.0 / 1001.0, rel=0.02)
    assert np.abs(s["kappa"][fluid]).max() < 1e-9 / dx  # a flat interface: no curvature


def test_surface_force_on_a_sinusoidal_interface(make_config):
    """The surface force on an interface displaced by a sin(k x) (particles moved smoothly)
    has the mode -sigma a k^2 sin(k x) per unit length (Laplace): its amplitude is measured
    as the difference of the accelerations with and without surface tension."""
    forces = []
    for sigma in (0.04, 1e-300):
        config = make_config(
            "shear_layer", f"s{sigma}", scene={"particles_across": 64},
            physics={"surface_tension": [{"phases": ["upper", "lower"], "coefficient": sigma}]},
        )  # fmt: skip
        sim = simulation(config)
        s, info = sim.store, sim.setup.info
        k, a = info["wavenumber"], 0.02
        for yi in info["interfaces"]:
            s["y"][:] += a * np.sin(k * s["x"]) * np.exp(-k * np.abs(s["y"] - yi))
        sim.initialise()
        order = np.argsort(s["m"] + s["x"] * 1e-9 + s["y"] * 1e-3)  # undo the cell sort
        forces.append((s["rho"] * s["ay"])[order].copy())
        lower = (s["y"] < 1.0)[order]
        xs, vol = s["x"][order], s["vol"][order]
    f = forces[0] - forces[1]
    mode = abs(np.sum(vol[lower] * f[lower] * np.exp(-1j * k * xs[lower])))
    ratio = mode / (0.04 * a * k * k * 0.5)
    print(f"\nsurface force mode / (sigma a k^2 L/2) = {ratio:.4f}")
    assert abs(ratio - 1.0) < 0.1


def test_capillary_time_step_limit():
    """dt <= 0.25 sqrt(rho_mean h^3 / (2 pi sigma)) (Brackbill et al. 1992)."""
    control = TimeStepControl(h=0.01, c_max=1.0, nu_max=0.0, capillary_pairs=((2.0, 500.5),))
    expected = 0.25 * math.sqrt(500.5 * 1e-6 / (2 * math.pi * 2.0))
    assert control.limits(0.0, 0.0)["capillary"] == pytest.approx(expected, rel=1e-12)
    assert TimeStepControl(h=0.01, c_max=1.0, nu_max=0.0).limits(0, 0)["capillary"] == math.inf


def test_scenes_without_an_interface_do_not_pay_for_it(make_config):
    """No surface-tension pair (or a single-phase scene): no colour or curvature fields and
    no interface stages."""
    plain = simulation(make_config("taylor_green", "tg", scene={"particles_across": 10}))
    no_pair = simulation(
        make_config("static_droplet", "d", scene={"particles_across": 16, "radius": 0.2},
                    physics={"surface_tension": []})
    )  # fmt: skip
    with_pair = simulation(
        make_config("static_droplet", "e", scene={"particles_across": 16, "radius": 0.2})
    )
    # (each has the default's hyperviscosity stage: its gas, c dx / nu of 60-80, is over
    # the line of regularisation.py; so is the Taylor-Green fluid at 10 across)
    for sim in (plain, no_pair):
        assert "kappa" not in sim.store and "cx" not in sim.store
        stages = [st.name for st in sim.stepper.stages]
        assert stages == ["neighbours", "density", "hyperviscosity", "forces"]
    names = [st.name for st in with_pair.stepper.stages]
    assert names == ["neighbours", "density", "interface", "curvature", "hyperviscosity", "forces"]


@pytest.mark.parametrize(
    ("pairs", "message"),
    [
        ([{"phases": ["liquid", "air"], "coefficient": 1.0}], "'air' is not a defined phase"),
        ([{"phases": ["gas", "gas"], "coefficient": 1.0}], "the two phases must differ"),
        ([{"phases": ["liquid", "gas"], "coefficient": 1.0},
          {"phases": ["gas", "liquid"], "coefficient": 2.0}], "at most one surface-tension"),
        ([{"phases": ["liquid", "gas"], "coefficient": 0.0}], "coefficient"),
    ],
)  # fmt: skip
def test_bad_surface_tension_config_names_the_field(make_config, pairs, message):
    with pytest.raises(ConfigError) as err:
        make_config("static_droplet", physics={"surface_tension": pairs})
    assert "physics.surface_tension" in str(err.value) and message in str(err.value)
