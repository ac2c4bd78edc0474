"""Air at atomizer speeds along walls (issue 14, verify/air.py): the fitted-viscosity
measurement and quick runs of the air channel. The claimed rungs (32 across, 2 ms, 1e5
steps) run with `jetsph verify --case air_poiseuille air_couette air_shear_wave`."""

import numpy as np
import pytest

from jetsph.config import ConfigError
from jetsph.exact_solutions import couette_startup, poiseuille_startup, shear_wave
from jetsph.scenes import SCENES
from jetsph.verify import air

NU_AIR = air.AIR["viscosity"] / air.AIR["density"]


@pytest.mark.parametrize("scene", ["poiseuille", "couette"])
@pytest.mark.parametrize("factor", [0.5, 1.0, 20.0])
def test_fitted_viscosity_recovers_the_series_viscosity(scene, factor):
    """The fit returns the viscosity of an exact start-up profile sampled at the lattice
    rows of a 32-across channel, at the first and last measuring time."""
    y = (np.arange(32) + 0.5) * air.GAP / 32
    for t in (air.TIMES[0], air.TIMES[-1]):
        if scene == "poiseuille":
            u = poiseuille_startup(y, t, air.GAP, factor * NU_AIR, air.FORCE)
        else:
            u = couette_startup(y, t, air.GAP, factor * NU_AIR, air.LID)
        fit = air.fitted_viscosity(air.channel_profile(scene, t, y), u, NU_AIR)
        print(f"\n{scene} t = {t:g} s: nu_fit / nu = {fit / (factor * NU_AIR):.6f}")
        assert fit / (factor * NU_AIR) == pytest.approx(1.0, abs=1e-4)


def test_fitted_viscosity_recovers_the_shear_waves_viscosity():
    """The shear wave's decay, sampled at the rows of a 32 x 32 square, gives back its
    viscosity (the fit of the case `air_shear_wave`)."""
    y = (np.arange(32) + 0.5) * air.GAP / 32
    t = air.TIMES[-1]
    for factor in (0.5, 1.0, 20.0):
        u = shear_wave(y, t, air.GAP, factor * NU_AIR, air.LID)
        fit = air.fitted_viscosity(lambda nu: shear_wave(y, t, air.GAP, nu, air.LID), u, NU_AIR)
        assert fit / (factor * NU_AIR) == pytest.approx(1.0, abs=1e-4)


def test_shear_wave_starts_on_the_exact_profile(tmp_path):
    """One step of the shear wave of air (16 per wavelength, the box its least width of 9
    spacings): u is the exact sine within 1e-4, v zero to the noise of one step, and the
    physics is the core's default (true for every phase)."""
    config = air.shear_wave_config(16, tmp_path)
    assert config["physics"]["shifting"]["enabled"] == "auto"
    assert config["physics"]["hyperviscosity"] == "auto"
    assert config["scene"]["length"] == air.GAP and config["phases"][0]["sound_speed"] == 580.0
    out = air.measure_shear_wave(16, tmp_path, times=(1e-8,))
    print(f"\nshear wave after one step: {out}")
    assert out["particles"] == 16 * 9
    assert out["l2_t1e-05ms"] < 1e-4
    assert out["v_rms_t1e-05ms"] < 1e-3 * air.LID


def test_shear_wave_scene_is_half_a_wavelength_wide_and_decays_exactly(tmp_path):
    """The scene shear_wave: a periodic box L high and L / 2 wide by default (no partner
    mode sin(k x) of the wave's wavenumber fits in it), at least 9 spacings, or `width`
    wide; its exact solution decays by exp(-nu k^2 t)."""
    setup = SCENES["shear_wave"].build(air.shear_wave_config(32, tmp_path))
    L, dx = air.GAP, air.GAP / 32
    assert setup.domain.hi == pytest.approx((0.5 * L, L))
    assert len(setup.particles["x"]) == 32 * 16
    np.testing.assert_allclose(
        setup.particles["u"], air.LID * np.sin(2 * np.pi * setup.particles["y"] / L), atol=1e-12
    )
    t = 1e-3
    u, v = setup.exact(np.zeros(3), np.array([0.25 * L, 0.5 * L, 0.75 * L]), t)
    decay = np.exp(-NU_AIR * (2 * np.pi / L) ** 2 * t)
    np.testing.assert_allclose(u, air.LID * decay * np.array([1.0, 0.0, -1.0]), atol=1e-9)
    assert not v.any()
    coarse = SCENES["shear_wave"].build(air.shear_wave_config(16, tmp_path))
    assert coarse.domain.hi == pytest.approx((9 * L / 16, L))
    square = SCENES["shear_wave"].build(air.shear_wave_config(32, tmp_path, width=L))
    assert len(square.particles["x"]) == 32 * 32
    for width in (8 * dx, 12.5 * dx):  # under three kernel supports; not whole spacings
        with pytest.raises(ConfigError, match=r"scene\.width"):
            SCENES["shear_wave"].build(air.shear_wave_config(32, tmp_path, width=width))


def test_artificial_viscosity_thickens_the_air(tmp_path):
    """alpha = 0.2 acts as a kinematic viscosity of about alpha h c / 8 (docs/numerics.md),
    97 times air's at 16 across: the measurement must see a thickened gas. Short run
    (0.1 ms, ~2 400 steps) at 16 across."""
    out = air.measure("poiseuille", 16, tmp_path, {"artificial_viscosity": 0.2}, times=(5e-5, 1e-4))
    print(f"\nalpha = 0.2, 16 across: {out}")
    assert "failed_at_step" not in out
    assert out["nu_ratio_t0.1ms"] > 5.0


def test_riemann_pressure_jump_acts_in_compression_only():
    """The limited dissipative pressure of the acoustic Riemann solver (Zhang et al. 2017):
    zero for a receding pair, 3 rho0 u_j^2 for a slow approach (quadratic: not a
    viscosity proportional to c), rho0 c u_j once u_j > c/3, and the same for a and b."""
    from jetsph.kernels.forces import riemann_pressure_jump

    rho0, c, r = 1.2, 580.0, 1e-4
    for u_j in (-50.0, -1.0):
        assert riemann_pressure_jump(u_j * r, r, rho0, c, rho0, c, True) == 0.0
    for u_j in (0.1, 1.0, 10.0):
        jump = riemann_pressure_jump(u_j * r, r, rho0, c, rho0, c, True)
        assert jump == pytest.approx(3.0 * rho0 * u_j**2, rel=1e-12)
    assert riemann_pressure_jump(300.0 * r, r, rho0, c, rho0, c, True) == pytest.approx(
        rho0 * c * 300.0, rel=1e-12
    )
    # full: linear in the jump, in expansion too
    assert riemann_pressure_jump(-r, r, rho0, c, rho0, c, False) == pytest.approx(-rho0 * c)
    # a liquid/gas pair: symmetric in a and b, at twice the impedance-harmonic mean
    liquid = (1233.0, 580.0 * (1.2 / 1233.0) ** 0.5)
    ab = riemann_pressure_jump(r, r, rho0, c, *liquid, False)
    ba = riemann_pressure_jump(r, r, *liquid, rho0, c, False)
    za, zb = rho0 * c, liquid[0] * liquid[1]
    assert ab == ba == pytest.approx(2.0 * za * zb / (za + zb))


def test_reconstruction_without_riemann_dissipation_is_a_config_error(tmp_path):
    from jetsph.config import ConfigError

    with pytest.raises(ConfigError, match="physics.riemann_reconstruction"):
        air.measure("poiseuille", 8, tmp_path, {"riemann_reconstruction": True}, times=(1e-6,))
