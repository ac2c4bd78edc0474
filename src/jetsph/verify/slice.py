"""Verification of the Cross viscosity (Eq. 1, 11-13) and of the 2D-slice corrections of a
round jet (Eq. 14, 15, 16), each against an exact or semi-analytic result:

- cross_channel: steady channel flow of liquid L2 driven by a body force, against the
  profile from tau = rho F |s|, mu(g) g = tau, u = integral of g (verify.exact.cross_channel);
- hagen_poiseuille: the centred channel with the cylindrical viscosity of Eq. 15: steady
  centreline velocity F R^2 / (4 nu); with the correction off, the plane F R^2 / (2 nu);
- liquid_sheet: the pressure jump of a plane sheet of half-width R at rest, sigma / R with
  Eq. 14 and 0 without it;
- radial_flux: tracer particles moving radially away from the axis (and towards it) with
  nothing but Eq. 16 acting: axisymmetric continuity of a source flow, 2 pi y rho v =
  const along each path, i.e. y v = y0 v0 and y(t) = sqrt(y0^2 + 2 y0 v0 t); without
  Eq. 16 a 2D slice keeps v = v0 and y v grows with y.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..config import validate_config
from ..domain import Domain
from ..driver import Simulation
from ..exact_solutions import relative_l2
from ..kernels.quintic import SUPPORT_RADIUS, w_value
from ..models import L2_CROSS, RadialVelocityCorrection, TaitEOS
from ..particles import FLUID
from ..scene_setup import SceneSetup
from ..scenes import scene_schemas, simulation

# Cross channel: L = 1 mm of liquid L2 at F = 250 m/s^2: wall shear stress 126 Pa, wall
# shear rate 1140 1/s, mu from 0.42 (centre) to 0.11 Pa s (wall), u_max 0.219 m/s.
CROSS_FORCE = 250.0  # m/s^2
L2_DENSITY = 1006.0  # kg/m^3 (Table 1)
CROSS_SOUND_SPEED = 3.0  # m/s: 14 u_max
CROSS_STEADY = 3.0  # in L^2 / nu0; the slowest (thinnest) mode has decayed below 1e-5 by then
# Hagen-Poiseuille in the slice: the built-in Poiseuille channel (R = 0.5 mm, nu = 1e-6),
# steady by t = 1 s (the slowest pipe mode decays as exp(-5.78 nu t / R^2) = e^-23).
PIPE_STEADY = 1.0  # s
SHEET_WINDOW = 0.5  # s of averaging after the damped start (as the static droplet's)
SAMPLES = 25


def cross_channel(case_config) -> Callable[[int, Path], dict]:
    """Relative L2 error of the steady u(y) of the Cross channel against the semi-analytic
    profile; also the error of the centreline velocity."""

    def run(resolution: int, directory: Path) -> dict:
        config = case_config("poiseuille", resolution, directory)
        config["phases"] = [
            {"name": "l2", "density": L2_DENSITY, "sound_speed": CROSS_SOUND_SPEED,
             "gamma": 7.0, "viscosity_model": "cross", "cross": dict(L2_CROSS)}
        ]  # fmt: skip
        config["physics"]["body_force"] = [CROSS_FORCE, 0.0]
        width = config["scene"]["width"]
        end = CROSS_STEADY * width**2 * L2_DENSITY / L2_CROSS["mu0"]
        config["time"]["end"] = end
        sim = simulation(config)
        t0 = time.perf_counter()
        sim.advance_to(end)
        wall = time.perf_counter() - t0
        s, f = sim.store, sim.fluid
        exact = sim.setup.exact(s["x"][f], s["y"][f], end)
        u_max = sim.setup.info["u_max_steady"]
        centre = f & (np.abs(s["y"] - 0.5 * width) < sim.setup.dx)
        return {
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "error": relative_l2(s["u"][f], exact), "u_max_exact_m_s": u_max,
            "centreline_error": abs(float(s["u"][centre].mean()) / u_max - 1.0),
            "wall_shear_rate": float(s["shear_rate"][f].max()),
            "mu_min_pa_s": float(s["mu"][f].min()),
        }  # fmt: skip

    return run


def hagen_poiseuille(cylindrical: bool, case_config) -> Callable[[int, Path], dict]:
    """Steady centreline velocity of the centred channel (walls at y = +-R) against
    F R^2 / (4 nu) with Eq. 15 (cylindrical) or F R^2 / (2 nu) without."""

    def run(resolution: int, directory: Path) -> dict:
        config = case_config("poiseuille", resolution, directory, centred=True)
        config["physics"]["slice_corrections"]["cylindrical_viscosity"]["enabled"] = cylindrical
        config["time"]["end"] = PIPE_STEADY
        sim = simulation(config)
        t0 = time.perf_counter()
        sim.advance_to(PIPE_STEADY)
        wall = time.perf_counter() - t0
        s, f, dx = sim.store, sim.fluid, sim.setup.dx
        ph = config["phases"][0]
        nu = ph["viscosity"] / ph["density"]
        R, force = 0.5 * config["scene"]["width"], config["physics"]["body_force"][0]
        expected = force * R**2 / ((4.0 if cylindrical else 2.0) * nu)
        # the two rows next to the axis (y = +-dx/2), corrected to y = 0 by the parabola
        near = f & (np.abs(s["y"]) < dx)
        u0 = float(np.mean(s["u"][near] / (1.0 - (s["y"][near] / R) ** 2)))
        return {
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "error": abs(u0 / expected - 1.0), "u_centre_m_s": u0, "u_exact_m_s": expected,
            "profile_l2": relative_l2(s["u"][f], expected * (1.0 - (s["y"][f] / R) ** 2)),
        }  # fmt: skip

    return run


def liquid_sheet(curvature: bool, ratio: int, case_config) -> Callable[[int, Path], dict]:
    """Mean over the window of p in the sheet (|y| < R - 3 dx) minus p in the gas
    (|y| > R + 3 dx) after the damped start: error |dp / (sigma/R) - 1| with Eq. 14, and
    |dp| / (sigma/R) without (the exact jump is 0)."""

    def run(resolution: int, directory: Path) -> dict:
        config = case_config("liquid_sheet", resolution, directory)
        config["physics"]["slice_corrections"]["curvature"]["enabled"] = curvature
        if ratio == 1:
            liquid = config["phases"][0]
            config["phases"][1].update(
                {k: liquid[k] for k in ("density", "sound_speed", "viscosity")}
            )
        relax = config["physics"]["relaxation"]["duration"]
        config["time"]["end"] = relax + SHEET_WINDOW
        sim = simulation(config)
        info, dx, s = sim.setup.info, sim.setup.dx, sim.store
        R, jump = info["half_width"], info["jet_jump"]

        def measure() -> float:
            y = np.abs(s["y"])
            return float(s["p"][y < R - 3 * dx].mean() - s["p"][y > R + 3 * dx].mean())

        t0 = time.perf_counter()
        samples = []
        for t in relax + SHEET_WINDOW * np.arange(SAMPLES + 1) / SAMPLES:
            sim.advance_to(t)
            samples.append(measure())
        wall = time.perf_counter() - t0
        dp = float(np.mean(samples))
        error = abs(dp / jump - 1.0) if curvature else abs(dp) / jump
        return {
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "error": error, "delta_p_pa": dp, "delta_p_exact_pa": jump if curvature else 0.0,
            "half_width_over_dx": R / dx,
        }  # fmt: skip

    return run


def radial_flux(corrected: bool, case_config=None) -> Callable[[int, Path], dict]:
    """Tracers 4 h apart (no neighbours: only Eq. 16 acts) started at y0 = +-(10..20) h,
    half moving away from the axis at 1 m/s, half towards it at 0.2 m/s (which stays clear
    of it), for 1 s; resolution = tracers per side. The error is the largest relative
    change of the radial mass flux per unit density and angle, y v, from y0 v0 (0 for
    axisymmetric continuity); also the largest error of y(t) against
    sqrt(y0^2 + 2 y0 v0 t). Eq. 16 acts in both directions here (`converging`), as the
    paper writes it: the default acts only away from the axis. `case_config` is unused (the
    tracers need no built-in scene)."""

    def run(resolution: int, directory: Path) -> dict:
        setup, config = _tracers(resolution, corrected, directory, converging=True)
        sim = Simulation(config, setup)
        y0, v0 = setup.particles["y"].copy(), setup.particles["v"].copy()
        t0 = time.perf_counter()
        sim.advance_to(config["time"]["end"])
        wall = time.perf_counter() - t0
        order = np.argsort(sim.store["x"])  # the tracers sit at distinct x
        y, v = sim.store["y"][order], sim.store["v"][order]
        first = np.argsort(setup.particles["x"])
        y0, v0 = y0[first], v0[first]
        flux_error = float(np.max(np.abs(y * v / (y0 * v0) - 1.0)))
        y_exact = np.sign(y0) * np.sqrt(y0**2 + 2.0 * y0 * v0 * config["time"]["end"])
        return {
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "error": flux_error, "path_error": float(np.max(np.abs(y / y_exact - 1.0))),
        }  # fmt: skip

    return run


TRACER_H = 0.1  # m
TRACER_END = 1.0  # s


def _tracers(
    per_side: int, corrected: bool, directory: Path, converging: bool = False
) -> tuple[SceneSetup, dict]:
    """A periodic box with tracers at x = 4 h k; the k-th starts at y0 = +-(10 + 10 k /
    count) h, on both sides of the axis, moving away from it (even k, 1 m/s) or towards it
    (odd k, 0.2 m/s)."""
    h = TRACER_H
    count = 2 * per_side
    k = np.arange(count)
    y0 = (10.0 + 10.0 * k / count) * h * np.where(k % 4 < 2, 1.0, -1.0)
    outward = k % 2 == 0
    v0 = np.where(outward, 1.0, -0.2) * np.sign(y0)
    rho0 = 1.0
    mass = rho0 / w_value(0.0, 1.0 / (h * h))  # alone, Eq. 6 gives rho = rho0: p = p_back
    spacing = (SUPPORT_RADIUS + 1.0) * h
    domain = Domain((0.0, -40.0 * h), (count * spacing, 40.0 * h), (True, True))
    particles = {
        "x": (k + 0.5) * spacing, "y": y0, "u": np.zeros(count), "v": v0,
        "m": np.full(count, mass), "kind": np.full(count, FLUID, dtype=np.int8),
        "phase": np.zeros(count, dtype=np.int8),
    }  # fmt: skip
    models = [TaitEOS(), *([RadialVelocityCorrection(converging=converging)] if corrected else [])]
    config = copy.deepcopy(_TRACER_CONFIG)
    config["output"]["directory"] = str(directory)
    config = validate_config(config, scene_schemas())
    config["output"]["checkpoint_interval"] = math.inf
    return SceneSetup(particles, domain, h, models), config


_TRACER_CONFIG = {
    "name": "radial_flux",
    "scene": {"type": "liquid_sheet", "particles_across": 8, "half_width": 0.1},
    "phases": [{"name": "fluid", "density": 1.0, "viscosity": 0.0, "sound_speed": 10.0,
                "gamma": 7.0}],
    "physics": {"slice_corrections": {"radial_velocity": {"enabled": True}}},
    "time": {"end": TRACER_END},
    "output": {"directory": "", "fields": ["position"]},
    "run": {"progress_interval": 0.0},
}  # fmt: skip
