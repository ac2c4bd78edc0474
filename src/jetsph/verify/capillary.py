"""Surface tension in motion (issue 14): the n = 2 oscillation of a 2D droplet against
Lamb's frequency, and Prosperetti's (1981) capillary wave released from rest against the
exact solution of the initial-value problem (jetsph.exact_solutions).

Both measure the interface by smooth area integrals of the phase labels (sums over the
particles of one phase of V0 = m / rho0 times a smooth weight), which do not change when
particles move inside their phase, so that particle noise away from the interface does not
enter. V0 rather than the volume of Eq. 6: an acoustic compression does not move the
interface, but it changes V by delta rho / rho, which the weight (of order the window, 20 x
a0 in the wave) would turn into an apparent displacement:
- droplet: a(t) = sum_{drop} V0 (x^2 - y^2) / (pi R^3), the cos(2 theta) deformation of the
  outline r = R + a cos(2 theta) to first order;
- wave: with s = +1 in the middle band and -1 outside, and phi(y) = cos^2(pi d / (2 w)) for
  |d| = |y - y_i| < w, sum V0 s phi sin(k x) = -+ a lambda phi(y_i) (1 - O((a/w)^2)).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.optimize import curve_fit

from ..driver import Simulation
from ..exact_solutions import capillary_wave_amplitude, lamb_frequency, lamb_mode_velocity
from ..health import SimulationError
from ..particles import ParticleStore
from ..scene_setup import SceneSetup
from ..scenes import SCENES, simulation
from .multiphase import with_density_ratio

# Droplet: resolution = R / dx. The box is BOX_RADII radii wide: the outer flow of the mode
# decays as (R/r)^3, and a rigid circular wall at 3 R would raise the outer fluid's inertia
# by (1 + 3^-4)/(1 - 3^-4) = 1.025, i.e. lower omega by 0.6 % at density ratio 1 (Lamb,
# Sec. 275 with a container); the periodic images do less. At ratio 1000 the outer inertia is
# 1/1000 of the inner one and the smallest box of the scene (4 R) is used.
BOX_RADII = {1: 6.0, 1000: 4.0}
DROPLET_SIGMA = 1.0  # N/m
DROPLET_RADIUS = 0.25  # m (the box is scaled around it)
DROPLET_DENSITY = 1000.0  # kg/m^3
# Ohnesorge mu / sqrt(rho sigma R) of both phases (equal kinematic viscosities at ratio 1):
# the Stokes layer of the mode, delta = sqrt(2 nu / omega), shifts omega by O(k delta), k =
# 2/R; at Oh = 0.002, k delta = 0.1 (docs/numerics.md, "Surface tension in motion").
DROPLET_OHNESORGE = 0.002
DROPLET_AMPLITUDE = 0.05  # largest deformation a_max / R of the started mode
DROPLET_PERIODS = 1.25  # periods followed; the period is fitted over all of them
DROPLET_SAMPLES_PER_PERIOD = 40


def _droplet_config(ratio: int, resolution: int, directory: Path, case_config) -> dict:
    box = BOX_RADII[ratio]
    config = case_config(
        "static_droplet", int(round(box * resolution)), directory,
        length=box * DROPLET_RADIUS, radius=DROPLET_RADIUS, initial_pressure="laplace",
    )  # fmt: skip
    liquid, gas = config["phases"]
    mu = DROPLET_OHNESORGE * math.sqrt(DROPLET_DENSITY * DROPLET_SIGMA * DROPLET_RADIUS)
    liquid.update(density=DROPLET_DENSITY, viscosity=mu)
    gas.update(viscosity=mu / ratio)  # equal kinematic viscosities
    config = with_density_ratio(config, ratio)
    config["physics"]["surface_tension"][0]["coefficient"] = DROPLET_SIGMA
    return config


def fit_damped_sine(t: np.ndarray, a: np.ndarray, omega_guess: float) -> tuple[float, float]:
    """Least-squares fit of a(t) = A exp(-g t) sin(w t + p) + c; returns (w, g)."""

    def model(t, amp, g, w, p, c):
        return amp * np.exp(-g * t) * np.sin(w * t + p) + c

    guess = [float(np.max(np.abs(a))), 0.0, omega_guess, 0.0, 0.0]
    popt, _ = curve_fit(model, t, a, p0=guess, maxfev=20000)
    return float(popt[2]), float(popt[1])


def oscillating_droplet(
    ratio: int, resolution: int, directory: Path, case_config
) -> tuple[dict, SceneSetup, float]:
    """(config, setup, omega): the round droplet given the potential flow of the n = 2 mode,
    da/dt(0) = DROPLET_AMPLITUDE R omega, and Lamb's omega."""
    config = _droplet_config(ratio, resolution, directory, case_config)
    setup = SCENES["static_droplet"].build(config)
    info, p = setup.info, setup.particles
    (cx, cy), radius = info["centre"], info["radius"]
    rho_in, rho_out = (ph["density"] for ph in config["phases"])
    omega = lamb_frequency(2, DROPLET_SIGMA, rho_in, rho_out, radius)
    rate = DROPLET_AMPLITUDE * radius * omega
    p["u"], p["v"] = lamb_mode_velocity(p["x"] - cx, p["y"] - cy, radius, rate)
    return config, setup, omega


def droplet_deformation(store: ParticleStore, info: dict, rho0: float) -> tuple[float, float]:
    """(a, da/dt) of the outline r = R + a cos(2 theta): a = sum_drop V0 (x^2 - y^2) /
    (pi R^3) and its rate sum_drop V0 2 (x u - y v) / (pi R^3), V0 = m / rho0 (see the
    module's docstring)."""
    d = store["phase"] == info["droplet_phase"]
    (cx, cy), radius = info["centre"], info["radius"]
    x, y = store["x"][d] - cx, store["y"][d] - cy
    vol = store["m"][d] / rho0
    norm = math.pi * radius**3
    rate = np.sum(vol * 2.0 * (x * store["u"][d] - y * store["v"][d])) / norm
    return float(np.sum(vol * (x * x - y * y)) / norm), float(rate)


def droplet_oscillation(ratio: int, case_config) -> Callable[[int, Path], dict]:
    """Lamb's n = 2 mode of a 2D droplet (resolution = R / dx), started round with the
    potential flow of the mode (a(0) = 0, da/dt(0) = a_max omega): relative error of the
    fitted period against 2 pi / omega, omega^2 = 6 sigma / ((rho_in + rho_out) R^3)."""

    def run(resolution: int, directory: Path) -> dict:
        config, setup, omega = oscillating_droplet(ratio, resolution, directory, case_config)
        rho_in = config["phases"][setup.info["droplet_phase"]]["density"]
        end = DROPLET_PERIODS * 2.0 * math.pi / omega
        config["time"]["end"] = end
        sim = simulation(config, setup)
        times = np.linspace(0.0, end, int(DROPLET_PERIODS * DROPLET_SAMPLES_PER_PERIOD) + 1)
        sim.initialise()
        t0 = time.perf_counter()
        a = [droplet_deformation(sim.store, setup.info, rho_in)[0]]
        try:
            for t in times[1:]:
                sim.advance_to(t)
                a.append(droplet_deformation(sim.store, setup.info, rho_in)[0])
        except SimulationError as failure:  # a failed rung, reported as such
            return {
                "particles": sim.n_fluid, "steps": sim.step, "error": math.inf,
                "wall_time_s": time.perf_counter() - t0, "failed_at_step": sim.step,
                "failed_at_time": sim.t, "failure": str(failure).splitlines()[0],
            }  # fmt: skip
        wall = time.perf_counter() - t0
        w, g = fit_damped_sine(times, np.array(a), omega)
        return {
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "error": abs(omega / w - 1.0), "period_error_signed": omega / w - 1.0,
            "period_s": 2.0 * math.pi / w, "period_exact_s": 2.0 * math.pi / omega,
            "damping_over_omega": g / omega, "radius_over_dx": setup.info["radius"] / setup.dx,
        }  # fmt: skip

    return run


# Capillary wave: resolution = particles per wavelength; the shear-layer box (1 x 2
# wavelengths, two interfaces one wavelength apart) at rest, both interfaces displaced.
WAVE_SIGMA = 1.0  # N/m
WAVE_DENSITY = 1.0  # kg/m^3, both phases
WAVE_LAPLACE = 3000.0  # La = sigma rho lambda / mu^2, the case of Popinet (2009)
WAVE_AMPLITUDE = 0.02  # a0 / lambda: k a0 = 0.13 (linear), 0.64 dx at 32 per wavelength
WAVE_SOUND_SPEED = 10.0  # m/s: 70 x the largest speed a0 omega0
WAVE_END = 25.0  # omega0 t
WAVE_SAMPLES = 100
WAVE_WINDOW = 0.4  # w / lambda of the weight phi (the interfaces are 1 wavelength apart)


def wave_amplitude(sim: Simulation, k: float, lam: float) -> float:
    """Mean of the two interfaces' sin(k x) displacement (sign of the lower one) in m."""
    s, info = sim.store, sim.setup.info
    sign = np.where(s["phase"] == info["layer_phase"], 1.0, -1.0)
    vol0 = s["m"] / WAVE_DENSITY
    w = WAVE_WINDOW * lam
    out = 0.0
    for yi, orient in zip(info["interfaces"], (-1.0, 1.0), strict=True):
        d = s["y"] - yi
        phi = np.where(np.abs(d) < w, np.cos(0.5 * math.pi * d / w) ** 2, 0.0)
        out += orient * float(np.sum(vol0 * sign * phi * np.sin(k * s["x"]))) / lam
    return 0.5 * out


def wave_config(resolution: int, directory: Path, case_config) -> dict:
    """The shear-layer box at rest with flat interfaces, density ratio 1, equal viscosities
    set by WAVE_LAPLACE (`wave_setup` displaces the interfaces), on the staggered lattice:
    on the square one the rows rearrange into it within the run, by up to dx / 2, and the
    label boundary moves with them (rms 22 % at 64 per wavelength against 10.7 %,
    docs/numerics.md)."""
    config = case_config(
        "shear_layer", resolution, directory, velocity_difference=0.0, amplitude=0.0,
        lattice="staggered",
    )  # fmt: skip
    config["physics"]["surface_tension"][0]["coefficient"] = WAVE_SIGMA
    mu = math.sqrt(WAVE_SIGMA * WAVE_DENSITY * config["scene"]["wavelength"] / WAVE_LAPLACE)
    for ph in config["phases"]:
        ph.update(density=WAVE_DENSITY, viscosity=mu, sound_speed=WAVE_SOUND_SPEED)
    return config


def wave_setup(config: dict) -> SceneSetup:
    """The scene with both interfaces moved to y_i + a0 sin(k x) by the smooth
    divergence-free displacement s_y = a0 sin(k x) f, s_x = (a0 / k) cos(k x) df/dy,
    f = exp(-(k d)^2 / 2), d = y - y_i. The fluid is at rest, as in Prosperetti's problem;
    unlike the vortex-sheet displacement of the scene (a0 e^{-k |d|}, whose tangential part
    jumps by 2 a0 cos(k x) across the interface and whose rows next to it move by
    a0 e^{-k dx / 2} only), this one has no tangential jump and moves the rows next to the
    interface by a0 (1 - (k dx)^2 / 8)."""
    setup = SCENES["shear_layer"].build(config)
    p, info = setup.particles, setup.info
    k, lam = info["wavenumber"], config["scene"]["wavelength"]
    a0 = WAVE_AMPLITUDE * lam
    x, y = p["x"], p["y"]
    sx, sy = np.zeros_like(x), np.zeros_like(y)
    for yi in info["interfaces"]:
        d = y - yi
        f = np.exp(-0.5 * (k * d) ** 2)
        sy += a0 * np.sin(k * x) * f
        sx -= a0 * k * d * np.cos(k * x) * f  # (a0 / k) cos(k x) df/dy
    p["x"], p["y"] = (x + sx) % lam, (y + sy) % (2.0 * lam)
    return setup


def capillary_wave(case_config) -> Callable[[int, Path], dict]:
    """Prosperetti's initial-value problem at density ratio 1 (equal kinematic viscosities,
    La = 3000): rms over omega0 t in [0, 25] of a(t)/a(0) against the exact solution,
    a(0) measured by the same area integral (the quadrature of the labels on the moved
    lattice)."""

    def run(resolution: int, directory: Path) -> dict:
        config = wave_config(resolution, directory, case_config)
        lam, rho, sigma = config["scene"]["wavelength"], WAVE_DENSITY, WAVE_SIGMA
        mu = config["phases"][0]["viscosity"]
        k = 2.0 * math.pi / lam
        omega0 = math.sqrt(sigma * k**3 / (2.0 * rho))
        end = WAVE_END / omega0
        config["time"]["end"] = end
        sim = simulation(config, wave_setup(config))
        times = np.linspace(0.0, end, WAVE_SAMPLES + 1)
        sim.initialise()
        t0 = time.perf_counter()
        a = [wave_amplitude(sim, k, lam)]
        for t in times[1:]:
            sim.advance_to(t)
            a.append(wave_amplitude(sim, k, lam))
        wall = time.perf_counter() - t0
        a = np.array(a)
        exact = capillary_wave_amplitude(times, k, sigma, rho, rho, mu / rho)
        deviation = a / a[0] - exact
        first = deviation[times * omega0 <= 2.0 * math.pi]  # the first period
        return {
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "error": float(np.sqrt(np.mean(deviation**2))),
            "max_deviation": float(np.max(np.abs(deviation))),
            "initial_amplitude_ratio": float(a[0] / (WAVE_AMPLITUDE * lam)),
            "rms_first_period": float(np.sqrt(np.mean(first**2))),
        }  # fmt: skip

    return run
