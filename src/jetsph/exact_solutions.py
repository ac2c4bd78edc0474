"""Exact solutions of the flows the scenes set up and the verification cases compare with
(kept apart from verify/, so that a scene can start from one without importing the
verification layer)."""

from __future__ import annotations

import numpy as np

from .kernels.rheology import cross_viscosity

SERIES_TERMS = 200  # truncation error of both series is below 1e-7 of the maximum here


def poiseuille_startup(y, t: float, width: float, nu: float, force: float) -> np.ndarray:
    """Start-up of plane Poiseuille flow from rest (Morris, Fox & Zhu 1997, Eq. 22).

    u(y, t) = F/(2 nu) y (L - y)
              - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin(pi y (2n+1)/L) exp(-(2n+1)^2 pi^2 nu t/L^2)
    for walls at y = 0 and y = L and a body force F along x.
    """
    y = np.asarray(y, dtype=float)
    L = width
    u = force / (2.0 * nu) * y * (L - y)
    for n in range(SERIES_TERMS):
        k = 2 * n + 1
        u -= (
            4.0 * force * L * L / (nu * np.pi**3 * k**3)
            * np.sin(np.pi * y * k / L) * np.exp(-(k * k) * np.pi**2 * nu * t / (L * L))
        )  # fmt: skip
    return u


def couette_startup(y, t: float, width: float, nu: float, wall_velocity: float) -> np.ndarray:
    """Start-up of plane Couette flow, upper wall at y = L moving at U (Morris et al. 1997).

    u(y, t) = U y/L + sum_{n>=1} 2U/(n pi) (-1)^n sin(n pi y/L) exp(-n^2 pi^2 nu t/L^2)
    """
    y = np.asarray(y, dtype=float)
    L, U = width, wall_velocity
    u = U * y / L
    for n in range(1, SERIES_TERMS + 1):
        u += (
            2.0 * U / (n * np.pi) * (-1.0) ** n
            * np.sin(n * np.pi * y / L) * np.exp(-(n * n) * np.pi**2 * nu * t / (L * L))
        )  # fmt: skip
    return u


def shear_wave(y, t: float, length: float, nu: float, amplitude: float) -> np.ndarray:
    """Decaying shear wave of a periodic box of side L, an exact solution of the
    Navier-Stokes equations at uniform pressure (its advection term u . grad u is zero):
    u(y, t) = U sin(k y) exp(-nu k^2 t), v = 0, k = 2 pi / L."""
    k = 2.0 * np.pi / length
    return amplitude * np.sin(k * np.asarray(y, dtype=float)) * np.exp(-nu * k * k * t)


def relative_l2(numeric, exact) -> float:
    """||numeric - exact||_2 / ||exact||_2 over the sample points."""
    numeric, exact = np.asarray(numeric, float), np.asarray(exact, float)
    return float(np.sqrt(np.sum((numeric - exact) ** 2) / np.sum(exact**2)))


def hagen_poiseuille(y, radius: float, nu: float, force: float) -> np.ndarray:
    """Steady pipe flow of radius R, axis y = 0: u = F (R^2 - y^2) / (4 nu)."""
    y = np.asarray(y, dtype=float)
    return force * (radius * radius - y * y) / (4.0 * nu)


CROSS_GRID = 4001  # nodes over the half-width: the quadrature error is below 1e-7 here
BISECTIONS = 200


def cross_shear_rate(stress, mu0: float, mu_inf: float, tau: float, m: float) -> np.ndarray:
    """The shear rate g with mu(g) g = stress (Eq. 1), by bisection on log g: mu(g) g grows
    monotonically (for 0 < m <= 1), from stress/mu0 (mu = mu0) to stress/mu_inf."""
    stress = np.asarray(stress, dtype=float)
    out = np.zeros_like(stress)
    pos = stress > 0
    lo = np.log(stress[pos] / mu0)
    hi = np.log(stress[pos] / max(mu_inf, 1e-12 * mu0))
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        g = np.exp(mid)
        low = cross_viscosity(g, mu0, mu_inf, tau, m) * g < stress[pos]
        lo = np.where(low, mid, lo)
        hi = np.where(low, hi, mid)
    out[pos] = np.exp(0.5 * (lo + hi))
    return out


def cross_channel(
    s, width: float, force: float, rho: float, mu0: float, mu_inf: float, tau: float, m: float
) -> np.ndarray:
    """Steady channel flow of a Cross fluid (Eq. 1) driven by a body force F between walls at
    s = -width/2 and +width/2 (s from the centreline): the shear stress is tau = rho F |s|,
    the shear rate solves mu(g) g = tau, and u(s) = integral from |s| to width/2 of g."""
    half = 0.5 * width
    grid = np.linspace(0.0, half, CROSS_GRID)
    rate = cross_shear_rate(rho * abs(force) * grid, mu0, mu_inf, tau, m)
    # cumulative trapezoid from the wall inwards: u(wall) = 0
    steps = 0.5 * (rate[1:] + rate[:-1]) * np.diff(grid)
    u_grid = np.concatenate([np.cumsum(steps[::-1])[::-1], [0.0]])
    return np.sign(force) * np.interp(np.abs(np.asarray(s, dtype=float)), grid, u_grid)


def plane_poiseuille(y, width: float, mean_velocity: float) -> np.ndarray:
    """Steady plane Poiseuille flow of mean velocity U between walls at y = 0 and width H:
    u = 6 U (y/H) (1 - y/H), driven by -dp/dx = 12 mu U / H^2."""
    eta = np.asarray(y, dtype=float) / width
    return 6.0 * mean_velocity * eta * (1.0 - eta)


def capillary_wave_amplitude(
    t, wavenumber: float, sigma: float, rho1: float, rho2: float, nu: float
) -> np.ndarray:
    """Amplitude a(t)/a0 of a plane capillary wave between two unbounded fluids of equal
    kinematic viscosity nu, released from rest with the interface at a0 cos(k x): the exact
    solution of the initial-value problem of Prosperetti (1981, Phys. Fluids 24, 1217, Eq. 21;
    the form of Popinet 2009, J. Comput. Phys. 228, Eq. 26), no gravity:

      a/a0 = 4 (1 - 4 beta) nu^2 k^4 / (8 (1 - 4 beta) nu^2 k^4 + w0^2) erfc(sqrt(nu k^2 t))
             + sum_i z_i / Z_i  w0^2 / (z_i^2 - nu k^2) exp((z_i^2 - nu k^2) t) erfc(z_i sqrt t)

    with w0^2 = sigma k^3 / (rho1 + rho2), beta = rho1 rho2 / (rho1 + rho2)^2, z_i the four
    roots of z^4 - 4 beta sqrt(nu k^2) z^3 + 2 (1 - 6 beta) nu k^2 z^2
    + 4 (1 - 3 beta) (nu k^2)^(3/2) z + (1 - 4 beta) nu^2 k^4 + w0^2 = 0 and
    Z_i = prod_{j != i} (z_j - z_i). The products exp(z^2 t) erfc(z sqrt t) are evaluated as
    w(i z sqrt t) with the Faddeeva function w (scipy.special.wofz), which does not overflow
    where exp(z^2 t) alone would."""
    from scipy.special import erfc, wofz

    t = np.asarray(t, dtype=float)
    k2nu = wavenumber * wavenumber * nu
    w02 = sigma * wavenumber**3 / (rho1 + rho2)
    beta = rho1 * rho2 / (rho1 + rho2) ** 2
    roots = np.roots(
        [
            1.0,
            -4.0 * beta * np.sqrt(k2nu),
            2.0 * (1.0 - 6.0 * beta) * k2nu,
            4.0 * (1.0 - 3.0 * beta) * k2nu**1.5,
            (1.0 - 4.0 * beta) * k2nu * k2nu + w02,
        ]
    ).astype(complex)
    c = 1.0 - 4.0 * beta
    out = 4.0 * c * k2nu * k2nu / (8.0 * c * k2nu * k2nu + w02) * erfc(np.sqrt(k2nu * t))
    sqrt_t = np.sqrt(t)
    total = np.zeros(t.shape, dtype=complex)
    for i, z in enumerate(roots):
        big_z = np.prod([roots[j] - z for j in range(4) if j != i])
        total += z / big_z * w02 / (z * z - k2nu) * np.exp(-k2nu * t) * wofz(1j * z * sqrt_t)
    return out + total.real


def lamb_frequency(mode: int, sigma: float, rho_in: float, rho_out: float, radius: float) -> float:
    """Angular frequency of the small inviscid oscillation of mode n of a 2D (cylindrical)
    droplet of radius R in another fluid (Lamb 1932, Sec. 275; Rayleigh 1879):
    omega^2 = n (n^2 - 1) sigma / ((rho_in + rho_out) R^3)."""
    n = mode
    return float(np.sqrt(n * (n * n - 1) * sigma / ((rho_in + rho_out) * radius**3)))


def lamb_mode_velocity(x, y, radius: float, rate: float) -> tuple[np.ndarray, np.ndarray]:
    """Potential flow of the n = 2 mode of a 2D droplet centred at the origin whose outline
    r = R + a(t) cos(2 theta) moves at da/dt = rate: inside phi = rate r^2 cos(2 theta) /
    (2 R), u = rate (x, -y) / R; outside phi = -rate R^3 cos(2 theta) / (2 r^2), whose
    radial velocity rate (R/r)^3 cos(2 theta) meets the inner one at r = R."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    r = np.maximum(np.hypot(x, y), 1e-300)
    cos2, sin2 = (x * x - y * y) / (r * r), 2.0 * x * y / (r * r)
    outer = rate * (radius / r) ** 3  # u_r = outer cos(2 theta), u_theta = outer sin(2 theta)
    ux = outer * (cos2 * x - sin2 * y) / r
    uy = outer * (cos2 * y + sin2 * x) / r
    inside = r < radius
    return np.where(inside, rate * x / radius, ux), np.where(inside, -rate * y / radius, uy)


def kelvin_helmholtz_growth_rate(
    k: float, rho1: float, rho2: float, du: float, sigma: float
) -> float:  # fmt: skip
    """Growth rate s of the inviscid Kelvin-Helmholtz mode of wavenumber k on a vortex sheet
    between two deep fluids with velocity jump dU and surface tension sigma, no gravity
    (Chandrasekhar 1961, Sec. 101, Eq. 25 with g = 0):
      s^2 = k^2 rho1 rho2 dU^2 / (rho1 + rho2)^2 - sigma k^3 / (rho1 + rho2),
    0 where the mode is stable (sigma above `kelvin_helmholtz_cutoff`)."""
    with np.errstate(over="ignore", invalid="ignore"):  # absurd sizes give inf, not NaN
        s2 = (k * du) ** 2 * rho1 * rho2 / (rho1 + rho2) ** 2 - sigma * k**3 / (rho1 + rho2)
    return float(np.sqrt(s2)) if np.isfinite(s2) and s2 > 0 else 0.0


def kelvin_helmholtz_cutoff(k: float, rho1: float, rho2: float, du: float) -> float:
    """The surface tension above which the Kelvin-Helmholtz mode k is stable:
    sigma_c = rho1 rho2 dU^2 / (k (rho1 + rho2))."""
    return rho1 * rho2 * du * du / (k * (rho1 + rho2))


def kelvin_helmholtz_wave_velocity(rho1: float, u1: float, rho2: float, u2: float) -> float:
    """Velocity at which the unstable mode is advected, the real part of omega / k of the
    same dispersion relation (rho1 (omega - k U1)^2 + rho2 (omega - k U2)^2 = sigma k^3):
    the density-weighted mean (rho1 U1 + rho2 U2) / (rho1 + rho2). In the frame moving
    with it (the zero-momentum frame of two equal volumes) the wave stands still."""
    return (rho1 * u1 + rho2 * u2) / (rho1 + rho2)


def two_layer_channel(
    y, interface: float, height: float, mu: tuple[float, float], rho: tuple[float, float],
    force: float, lid_velocity: float,
) -> np.ndarray:  # fmt: skip
    """Steady plane flow of two immiscible layers between no-slip walls: phase 0 in
    0 < y < h (the interface), phase 1 in h < y < H; the lower wall at rest, the upper one
    moving at U, both layers driven by the body force F per unit mass (a gravity-like
    acceleration along x, so a layer of density rho feels rho F per volume). In each layer
    mu_i u'' = -rho_i F; u(0) = 0, u(H) = U, u and the shear stress mu u' continuous at h:
      u_0 = -rho_0 F y^2 / (2 mu_0) + A y,
      u_1 = u_i - rho_1 F (y - h)^2 / (2 mu_1) + B (y - h),  u_i = -rho_0 F h^2/(2 mu_0) + A h,
    with mu_0 A - rho_0 F h = mu_1 B (stress) and u_1(H) = U fixing A and B."""
    y = np.asarray(y, dtype=float)
    (mu0, mu1), (rho0, rho1), h = mu, rho, interface
    g = height - h
    # unknowns A, B: [mu0, -mu1] . (A, B) = rho0 F h;  [h, g] . (A, B) = U + terms
    rhs_lid = lid_velocity + rho0 * force * h * h / (2.0 * mu0) + rho1 * force * g * g / (2.0 * mu1)
    a, b = np.linalg.solve([[mu0, -mu1], [h, g]], [rho0 * force * h, rhs_lid])
    u_i = -rho0 * force * h * h / (2.0 * mu0) + a * h
    lower = -rho0 * force * y * y / (2.0 * mu0) + a * y
    upper = u_i - rho1 * force * (y - h) ** 2 / (2.0 * mu1) + b * (y - h)
    return np.where(y < h, lower, upper)
