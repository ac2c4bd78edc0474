"""The sixth-order hyperviscosity (models.HyperViscosity, kernels/hyperviscosity.py): its
Laplacian on the lattice against the exact symbol, the walls' mirror, momentum
conservation, the time-step limit, the option's validation, and the air shear wave at 58 m/s
that it holds where the core without it breaks (docs/numerics.md)."""

from __future__ import annotations

import numpy as np
import pytest

from jetsph.config import ConfigError, validate_config
from jetsph.exact_solutions import relative_l2
from jetsph.kernels.hyperviscosity import (
    laplacian_pass,
    lattice_laplacian_radius,
    wall_mirror_pass,
)
from jetsph.kernels.quintic import f_value
from jetsph.kernels.rheology import velocity_gradient_pass
from jetsph.particles import FLUID, WALL_NO_SLIP
from jetsph.phases import PhaseTable
from jetsph.scenes import scene_schemas, simulation
from jetsph.time_step import LATTICE_LAPLACIAN_RADIUS, TimeStepControl, hyperviscous_nu
from jetsph.verify import air
from jetsph.verify.cases import MORRIS_TIMES, case_config
from test_conservation import momentum_imbalance, perturb

EVERY = np.zeros(0, dtype=np.bool_)  # the passes' `active`: every particle

N = 32  # lattice points per period


def vortex(directory, viscosity: float, hyperviscosity: float):
    """The Taylor-Green box, 24 across, with the hyperviscosity's coefficient C."""
    raw = {
        "scene": {"type": "taylor_green", "particles_across": 24},
        "phases": [{"name": "fluid", "density": 1.0, "viscosity": viscosity, "sound_speed": 10.0}],
        "physics": {"background_pressure": 1.0, "hyperviscosity": hyperviscosity},
        "time": {"end": 0.01},
        "output": {"directory": str(directory)},
        "run": {"progress_interval": 0},
    }
    return simulation(validate_config(raw, scene_schemas()))


def lattice_laplacian(
    values: list[np.ndarray], phase: np.ndarray | None = None, group=(0, 1)
) -> tuple:
    """laplacian_pass over an N x N periodic lattice of spacing 1 (= h), V = 1, of the
    fields in `values` (two at a time), with the neighbour lists built by brute force; all
    of phase 0 unless `phase` is given. Returns (the two Laplacians, (x, y))."""
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    x, y = i.ravel().astype(float), j.ravel().astype(float)
    dx = (x[:, None] - x[None, :] + N / 2) % N - N / 2
    dy = (y[:, None] - y[None, :] + N / 2) % N - N / 2
    inside = np.hypot(dx, dy) < 3.0
    nbr_count = inside.sum(axis=1).astype(np.int64)
    nbr = np.zeros((x.size, nbr_count.max()), dtype=np.int64)
    for a in range(x.size):
        nbr[a, : nbr_count[a]] = np.flatnonzero(inside[a])
    kind = np.full(x.size, FLUID, dtype=np.int8)
    phase = np.zeros(x.size, dtype=np.int8) if phase is None else phase
    out = [np.zeros(x.size), np.zeros(x.size)]
    laplacian_pass(
        kind, phase, np.array(group, dtype=np.int64), x, y, values[0], values[1],
        np.ones(x.size), nbr, nbr_count, 1.0,
        float(N), float(N), False, out[0], out[1], EVERY,
    )  # fmt: skip
    return out, (x, y)


def test_checkerboard_is_the_fastest_mode_and_its_eigenvalue_the_radius():
    """lap of the checkerboard (-1)^(i+j) on the lattice is -lambda times it (an
    eigenvector), lambda the radius the time-step limit uses (its constant, 3.84, equals
    the kernel's computation); the stripe (-1)^i decays slower."""
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    board = ((-1.0) ** (i + j)).ravel()
    stripe = ((-1.0) ** i).ravel()
    (lap_board, lap_stripe), _ = lattice_laplacian([board, stripe])
    radius = lattice_laplacian_radius()
    print(f"\nlattice radius {radius:.6f}; stripe {-lap_stripe[0] / stripe[0]:.6f}")
    assert radius == pytest.approx(LATTICE_LAPLACIAN_RADIUS, rel=1e-12)
    assert np.abs(lap_board + radius * board).max() < 1e-12
    assert -lap_stripe[0] / stripe[0] < radius


def test_triple_laplacian_of_a_sine_against_minus_k_to_the_sixth():
    """lap^3 sin(k y) on the lattice, 32 points per wavelength (k h = 0.196), against the
    exact -k^6 sin(k y): the relative error is the lattice's O((k h)^2), below 2 %."""
    k = 2.0 * np.pi / N
    _, (x, y) = lattice_laplacian([np.zeros(N * N), np.zeros(N * N)])
    u = np.sin(k * y)
    f = [u, np.cos(k * x)]
    for _ in range(3):
        f, _ = lattice_laplacian(f)
    error = np.abs(f[0] + k**6 * u).max() / k**6
    print(f"\nlap^3 sin(ky) at 32 per wavelength: max error {error:.3e} of k^6")
    assert error < 0.02
    assert np.abs(f[1] + k**6 * np.cos(k * x)).max() / k**6 < 0.02


def test_laplacian_stays_within_a_phase():
    """Two phases in horizontal bands: the Laplacian of one does not see the other's
    velocity (a kink of u at the interface is physics, not particle noise), so randomising
    the upper band leaves the lower band's Laplacian unchanged, bit for bit."""
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    phase = (j.ravel() >= N // 2).astype(np.int8)
    u = 3.0 * j.ravel().astype(float)
    (before, _), _ = lattice_laplacian([u, u], phase)
    u[phase == 1] = np.random.default_rng(2).standard_normal((phase == 1).sum())
    (after, _), _ = lattice_laplacian([u, u], phase)
    assert np.array_equal(before[phase == 0], after[phase == 0])
    assert not np.array_equal(before[phase == 1], after[phase == 1])


def test_laplacian_crosses_an_interface_of_one_viscosity():
    """Two phases of one viscosity group (the oscillating droplet's at density ratio 1): the
    Laplacian of a smooth wave across their interfaces is that of one phase, bit for bit;
    with a group each, the rows within the support of the interfaces see a one-sided sum
    (its linear part removed, its curvature part one-sided), the rows beyond it are exact."""
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    phase = (j.ravel() >= N // 2).astype(np.int8)
    u = np.sin(2.0 * np.pi * j.ravel() / N)
    (one, _), _ = lattice_laplacian([u, u])
    (grouped, _), _ = lattice_laplacian([u, u], phase, group=(0, 0))
    (apart, _), _ = lattice_laplacian([u, u], phase, group=(0, 1))
    assert np.array_equal(grouped, one)
    near = np.minimum(j.ravel() % (N // 2), N // 2 - 1 - j.ravel() % (N // 2)) < 3
    off = np.abs(apart - one)[near].max() / np.abs(one).max()
    print(f"\none-sided Laplacian at the interface: largest error {off:.2f} of max |lap u|")
    assert off > 0.1
    assert np.array_equal(apart[~near], one[~near])


def test_laplacian_of_a_two_layer_shear_is_zero_at_its_kink():
    """The steady two-layer Couette profile, u = G_phase (y - y_i) with the shear jumping by
    the viscosity ratio (here 300) at the interface y_i: no particle noise, so its
    Laplacian within each phase is zero up to round-off on both sides, the rows next to
    the interface included. The one-sided sum alone would read the shear as noise:
    -G sum_b 2 V_b F_ab (y_b - y_a) over the upper half of a support, 0.93 G / h at the
    first row (the hyperviscosity drove the air of `gas_over_liquid` 28 % fast there)."""
    i, j = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
    phase = (j.ravel() >= N // 2).astype(np.int8)
    y = j.ravel() + 0.5 - N // 2
    shear = np.where(phase == 1, 3.0, 0.01)
    u = shear * y
    (lap_u, lap_v), _ = lattice_laplacian([u, u], phase)
    band = np.abs(y) < 8  # away from the periodic images of the interface
    one_sided = -(2.0 * np.array([f_value(np.hypot(a, b), 1.0) * b
                                 for a in range(-2, 3) for b in range(1, 3)
                                 if np.hypot(a, b) < 3.0])).sum()  # fmt: skip
    print(f"\nlap u at the kink: largest {np.abs(lap_u[band]).max():.2e} (shear 3 / h);"
          f" the one-sided sum alone {one_sided * 3.0:.2f}")  # fmt: skip
    assert np.abs(lap_u[band]).max() < 1e-12 * 3.0
    assert np.array_equal(lap_u, lap_v)


def test_velocity_gradient_pass_gives_the_first_laplacian_of_laplacian_pass():
    """The first Laplacian fused into the velocity-gradient pass (one loop over the
    neighbours) equals laplacian_pass's to round-off on a disordered cloud of two viscosity
    groups (so the cut support's correction acts) beside a no-slip wall."""
    rng = np.random.default_rng(5)
    i, j = np.meshgrid(np.arange(16), np.arange(16), indexing="ij")
    x = i.ravel() + 0.2 * rng.standard_normal(i.size)
    y = j.ravel() - 3.0 + 0.2 * rng.standard_normal(i.size)
    kind = np.where(y < 0.0, WALL_NO_SLIP, FLUID).astype(np.int8)
    phase = (y > 6.0).astype(np.int8)
    u, v = rng.standard_normal(x.size), rng.standard_normal(x.size)
    vol = 1.0 + 0.1 * rng.random(x.size)
    r = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    inside = (r < 3.0) & (r > 0.0)
    nbr_count = inside.sum(axis=1).astype(np.int64)
    nbr = np.zeros((x.size, nbr_count.max()), dtype=np.int64)
    for a in range(x.size):
        nbr[a, : nbr_count[a]] = np.flatnonzero(inside[a])
    group = np.array([0, 1], dtype=np.int64)
    alone = [np.zeros(x.size), np.zeros(x.size)]
    laplacian_pass(
        kind, phase, group, x, y, u, v, vol, nbr, nbr_count, 1.0, 0.0, 0.0, True, *alone, EVERY
    )  # fmt: skip
    fused = [np.zeros(x.size), np.zeros(x.size)]
    n, e = x.size, np.zeros(0)
    table = np.ones(2)
    velocity_gradient_pass(
        kind, phase, x, y, u, v, vol, nbr, nbr_count, 1.0, 0.0, 0.0, np.zeros(2, np.bool_),
        table, table, table, table, table, False, True, False, e, e, e, np.zeros(n), e,
        np.zeros(n), True, group, True, *fused, EVERY,
    )  # fmt: skip
    fluid = kind == FLUID
    scale = np.abs(alone[0][fluid]).max()
    off = max(np.abs(fused[k] - alone[k])[fluid].max() for k in (0, 1)) / scale
    print(f"\nfused against alone: largest difference {off:.1e} of max |lap u|")
    assert off < 1e-12
    assert np.abs(alone[0][fluid]).min() > 0.0  # every fluid particle has a Laplacian


def test_viscosity_groups_join_phases_of_one_viscosity():
    table = PhaseTable.from_config(
        [
            {"name": "a", "density": 1.0, "viscosity": 0.1, "sound_speed": 1.0, "gamma": 7},
            {"name": "b", "density": 1000.0, "viscosity": 0.1, "sound_speed": 1.0, "gamma": 7},
            {"name": "c", "density": 1.0, "viscosity": 0.2, "sound_speed": 1.0, "gamma": 7},
        ]
    )
    assert table.viscosity_groups().tolist() == [0, 0, 2]


@pytest.mark.parametrize("parity", [1.0, -1.0])
def test_no_slip_wall_continues_or_mirrors_the_fluids_laplacian(parity):
    """A wall particle's Laplacian is parity times the Shepard average of its fluid
    neighbours' (continued for lap u, mirrored for lap lap u): for a fluid value of 2 and
    -3 the wall's is 2 parity and -3 parity whatever the weights (to round-off); a wall
    with no fluid neighbour gets 0."""
    x = np.array([0.0, 0.5, 1.2, 0.3, 10.0])
    y = np.array([0.0, 0.9, 1.1, -0.8, 10.0])
    kind = np.array([WALL_NO_SLIP, FLUID, FLUID, WALL_NO_SLIP, WALL_NO_SLIP], dtype=np.int8)
    nbr = np.array([[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2], [0, 0, 0]], dtype=np.int64)
    nbr_count = np.array([3, 3, 3, 3, 0], dtype=np.int64)
    lf = np.array([7.0, 2.0, 2.0, 7.0, 7.0])
    lg = np.array([7.0, -3.0, -3.0, 7.0, 7.0])
    wall_mirror_pass(kind, x, y, nbr, nbr_count, 1.0, 0.0, 0.0, parity, lf, lg, EVERY)
    assert lf == pytest.approx([2 * parity, 2.0, 2.0, 2 * parity, 0.0], abs=1e-14)
    assert lg == pytest.approx([-3 * parity, -3.0, -3.0, -3 * parity, 0.0], abs=1e-14)


def test_hyperviscosity_leaves_a_poiseuille_start_up_as_accurate_as_without_it(tmp_path):
    """The water Poiseuille start-up at 20 across (Morris et al. 1997) at its first time,
    t = 0.0225 s, where the layers at the walls are thinnest: with the hyperviscosity
    switched on (C = 2) its relative L2 error against the series solution is no larger
    than without it (measured 0.48 % against 0.94 %). With the first Laplacian mirrored at
    the walls like the velocity, lap u = 0 there against nu lap u = -g of the exact
    profile, the hyperviscosity gave 1.79 %."""
    errors = {}
    for c in (0.0, 2.0):
        config = case_config("poiseuille", 20, tmp_path / str(c))
        config["physics"]["hyperviscosity"] = c
        sim = simulation(config)
        sim.advance_to(MORRIS_TIMES[0])
        s, f = sim.store, sim.fluid
        exact = sim.setup.exact(s["x"][f], s["y"][f], sim.t)
        errors[c] = relative_l2(s["u"][f], exact)
        assert sim.stepper.hyper_h4.any() == (c > 0)
    print(f"\nPoiseuille at t = {MORRIS_TIMES[0]} s: L2 {errors[2.0]:.3%} with the"
          f" hyperviscosity, {errors[0.0]:.3%} without")  # fmt: skip
    assert errors[2.0] <= errors[0.0]


def test_hyperviscosity_conserves_momentum(tmp_path):
    """The last Laplacian is the viscous term's Morris form on lap(lap(u)), antisymmetric in
    a and b: with random positions and velocities, the force with the hyperviscosity
    (C = 4) still sums to round-off (1e-12 of sum |m a|), and the term itself is not
    small (its own sum |m a| at least a tenth of the viscous one's)."""
    forces = {}
    for c in (0.0, 4.0):
        sim = vortex(tmp_path / str(c), viscosity=0.05, hyperviscosity=c)
        perturb(sim, seed=11, position=0.25, velocity=1.0)
        sim.initialise()
        s = sim.store
        s["p"][:] = 0.0
        for stage in sim.stepper.stages:
            if stage.name in ("hyperviscosity", "forces"):
                stage.run(sim.t)
        imbalance, scale = momentum_imbalance(sim)
        forces[c] = (s["m"] * s["ax"], s["m"] * s["ay"])
        print(f"\nC = {c}: |sum m a| / sum |m a| = {imbalance:.2e} (sum {scale:.3g})")
        assert imbalance < 1e-12
    assert sim.options.hyperviscosity
    added = np.hypot(forces[4.0][0] - forces[0.0][0], forces[4.0][1] - forces[0.0][1]).sum()
    assert added > 0.1 * np.hypot(*forces[0.0]).sum()


def test_time_step_limit_scales_with_one_plus_c_lambda_squared():
    plain = TimeStepControl(h=1e-4, c_max=10.0, nu_max=1e-3)
    hyper = TimeStepControl(
        h=1e-4, c_max=10.0, nu_max=1e-3, hyper_nu=hyperviscous_nu([1e-3, 1e-4], [4.0, 0.0])
    )
    ratio = plain.limits(0.0, 0.0)["viscous"] / hyper.limits(0.0, 0.0)["viscous"]
    assert ratio == pytest.approx(1.0 + 4.0 * lattice_laplacian_radius() ** 2, rel=1e-12)
    assert plain.limits(0.0, 0.0)["acoustic"] == hyper.limits(0.0, 0.0)["acoustic"]


def test_hyperviscosity_without_a_viscous_phase_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="physics.hyperviscosity"):
        vortex(tmp_path, viscosity=0.0, hyperviscosity=1.0)


def test_air_shear_wave_holds_with_background_pressure_and_hyperviscosity(tmp_path):
    """The shear wave of air at 58 m/s, 32 across (U h / nu = 193), to 0.4 ms (a strain of
    90 at the rows of largest shear, 20 000 steps): with background_pressure 2000 Pa and
    C = 4, no shifting, the profile stays within 3 % of the exact decay and the fitted
    viscosity within 10 % of air's (measured: 0.1 % and 1.00 to 2 ms, docs/numerics.md); without the
    hyperviscosity the same settings are at 22 % by 0.25 ms."""
    physics = {"background_pressure": 2000.0, "hyperviscosity": 4.0, "shifting": {"enabled": False}}
    out = air.measure_shear_wave(32, tmp_path, physics, times=(2e-4, 4e-4))
    print(f"\nshear wave, p_back 2000 + hyperviscosity 4, 32 across: {out}")
    assert "failed_at_step" not in out
    assert out["error"] < 0.03
    assert out["nu_ratio_error"] < 0.1


@pytest.mark.parametrize("value", [-1.0, 101.0])
def test_hyperviscosity_out_of_range_names_the_field(tmp_path, value):
    with pytest.raises(ConfigError, match=r"physics\.hyperviscosity"):
        vortex(tmp_path, viscosity=0.05, hyperviscosity=value)
