"""The exact solutions of the surface-tension cases checked against their known limits."""

import math

import numpy as np
import pytest

from jetsph.exact_solutions import capillary_wave_amplitude, lamb_frequency, lamb_mode_velocity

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
