"""The exact solutions of the surface-tension cases checked against their known limits or
an independent evaluation."""

import math

import numpy as np
import pytest

from jetsph.exact_solutions import (
    capillary_wave_amplitude,
    kelvin_helmholtz_cutoff,
    kelvin_helmholtz_growth_rate,
    kelvin_helmholtz_wave_velocity,
    lamb_frequency,
    lamb_mode_velocity,
)

K = 2.0 * math.pi  # wavelength 1 m
SIGMA = 1.0


def test_capillary_wave_inviscid_limit_is_a_cosine():
    """nu -> 0: a/a0 = cos(omega0 t), omega0^2 = sigma k^3 / (rho1 + rho2)."""
    w0 = math.sqrt(SIGMA * K**3 / 2.0)
    t = np.linspace(0.0, 25.0 / w0, 101)
    a = capillary_wave_amplitude(t, K, SIGMA, 1.0, 1.0, 1e-10)
    err = np.max(np.abs(a - np.cos(w0 * t)))
    print(f"\ninviscid capillary wave: max |a/a0 - cos(w0 t)| = {err:.2e}")
    assert err < 2e-3


def test_capillary_wave_starts_at_rest_with_its_amplitude():
    """a(0) = a0 and da/dt(0) = 0 (released from rest), at La = 3000 (Popinet 2009)."""
    nu = math.sqrt(1.0 / 3000.0)
    w0 = math.sqrt(SIGMA * K**3 / 2.0)
    dt = 1e-6 / w0
    a = capillary_wave_amplitude(np.array([0.0, dt]), K, SIGMA, 1.0, 1.0, nu)
    assert a[0] == pytest.approx(1.0, abs=1e-12)
    assert abs(a[1] - a[0]) / (dt * w0) < 1e-2


def test_capillary_wave_free_surface_decays_at_lambs_rate():
    """One fluid (rho2 -> 0), weak viscosity: the late amplitude decays as exp(-2 nu k^2 t)
    (Lamb 1932, Sec. 348) and oscillates at sqrt(sigma k^3 / rho)."""
    nu = 1e-4
    w = math.sqrt(SIGMA * K**3)
    t = np.linspace(10.0, 60.0, 2001) * 2.0 * math.pi / w
    a = capillary_wave_amplitude(t, K, SIGMA, 1.0, 1e-12, nu)
    envelope = np.exp(-2.0 * nu * K * K * t)
    err = np.max(np.abs(a - envelope * np.cos(w * t)))
    print(f"\nfree-surface capillary wave: max |a/a0 - Lamb| = {err:.2e}")
    assert err < 5e-3


def test_lamb_frequency_and_mode_flow():
    """omega^2 = 6 sigma / ((rho_in + rho_out) R^3) for n = 2; the mode's flow is divergence
    free and its radial velocity is continuous at r = R."""
    assert lamb_frequency(2, 2.0, 1.0, 3.0, 0.5) == pytest.approx(math.sqrt(12.0 / (4.0 * 0.125)))
    R, rate = 0.3, 0.7
    theta = np.linspace(0.0, 2.0 * math.pi, 13)
    for r in (R * (1 - 1e-9), R * (1 + 1e-9)):
        u, v = lamb_mode_velocity(r * np.cos(theta), r * np.sin(theta), R, rate)
        ur = u * np.cos(theta) + v * np.sin(theta)
        assert np.allclose(ur, rate * np.cos(2 * theta), atol=1e-6)
    h = 1e-6
    for x, y in ((0.1, 0.05), (0.5, -0.4)):
        ux = lamb_mode_velocity(x + h, y, R, rate)[0] - lamb_mode_velocity(x - h, y, R, rate)[0]
        vy = lamb_mode_velocity(x, y + h, R, rate)[1] - lamb_mode_velocity(x, y - h, R, rate)[1]
        assert abs(ux + vy) / (2 * h) < 1e-6


@pytest.mark.parametrize(
    ("rho1", "u1", "rho2", "u2", "sigma"),
    [(1.0, 0.5, 1.0, -0.5, 0.04), (1000.0, 0.0, 1.0, -30.0, 0.0716), (3.0, 2.0, 0.5, 7.0, 0.0)],
)
def test_kelvin_helmholtz_rate_and_wave_velocity_are_the_dispersion_roots(
    rho1, u1, rho2, u2, sigma
):
    """Growth rate and wave velocity against the roots of the dispersion relation of a vortex
    sheet (Chandrasekhar 1961, Sec. 101, g = 0), solved as a quadratic in omega:
    rho1 (omega - k U1)^2 + rho2 (omega - k U2)^2 = sigma k^3, modes e^{i (k x - omega t)}."""
    k = 2.0 * math.pi / 1e-3
    coefficients = [
        rho1 + rho2,
        -2.0 * k * (rho1 * u1 + rho2 * u2),
        k * k * (rho1 * u1 * u1 + rho2 * u2 * u2) - sigma * k**3,
    ]
    omega = np.roots(coefficients)
    s = kelvin_helmholtz_growth_rate(k, rho1, rho2, abs(u1 - u2), sigma)
    print(f"\nKH rate {s:.6g} 1/s, roots {omega}")
    assert s == pytest.approx(np.abs(omega.imag).max(), rel=1e-9)
    assert kelvin_helmholtz_wave_velocity(rho1, u1, rho2, u2) == pytest.approx(
        omega.real.mean() / k, rel=1e-9
    )


def test_kelvin_helmholtz_cutoff_and_limits():
    """Equal densities without surface tension: s = k dU / 2; at sigma_c the mode is neutral
    and above it stable (s = 0); at sigma_c / 2 the rate is that without surface tension
    over sqrt(2), at any density ratio."""
    k, du = 2.0 * math.pi, 1.0
    assert kelvin_helmholtz_growth_rate(k, 1.0, 1.0, du, 0.0) == pytest.approx(k * du / 2.0)
    for rho1, rho2 in ((1.0, 1.0), (1000.0, 1.0)):
        cut = kelvin_helmholtz_cutoff(k, rho1, rho2, du)
        s0 = kelvin_helmholtz_growth_rate(k, rho1, rho2, du, 0.0)
        assert s0 == pytest.approx(k * du * math.sqrt(rho1 * rho2) / (rho1 + rho2))
        assert kelvin_helmholtz_growth_rate(k, rho1, rho2, du, cut / 2) == pytest.approx(
            s0 / math.sqrt(2.0)
        )
        assert kelvin_helmholtz_growth_rate(k, rho1, rho2, du, cut * (1 + 1e-9)) == 0.0
        assert kelvin_helmholtz_growth_rate(k, rho1, rho2, du, cut * (1 - 1e-6)) > 0.0
