"""Air at atomizer speeds along no-slip walls (issue 14): the start-up of a body-force-driven
Poiseuille flow and of a Couette flow in the gas annulus of the paper's nozzle
(H_g = 1.6 mm, air rho 1.2 kg/m^3, mu 1.8e-5 Pa s), driven to about 60 m/s; and the same
air sheared without walls, a decaying shear wave of 58 m/s of wavelength H_g in a periodic
box H_g / 2 wide (scene shear_wave: it tells the sheared particles' failure from the wall's;
docs/numerics.md).

Two measures per run, at several times of the start-up:
- the relative L2 error of u(y) against the series solution (Morris, Fox & Zhu 1997);
- the effective kinematic viscosity: the nu for which the series solution fits the profile
  best (`fitted_viscosity`), reported as a ratio to air's. A numerical dissipation that acts
  like a viscosity (artificial viscosity: alpha h c / 8) shows up there directly.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
from scipy.optimize import minimize_scalar

from ..config import overlay
from ..config.validation import validate_config
from ..exact_solutions import couette_startup, poiseuille_startup, relative_l2, shear_wave
from ..health import SimulationError
from ..scenes import scene_schemas, simulation

AIR = {"name": "air", "density": 1.2, "viscosity": 1.8e-5, "sound_speed": 580.0}
GAP = 1.6e-3  # m: the gas annulus H_g of the nozzle (SPEC.md)
FORCE = 29_000.0  # m/s^2: the centreline passes 55 m/s near t = 1.9 ms
LID = 58.0  # m/s: the gas velocity of cases A-C
TIMES = (5e-4, 1e-3, 1.5e-3, 2e-3)  # s; 2 ms is about 1e5 steps at 32 across
FIT_RANGE = 1e4  # the fit searches nu within [nu / FIT_RANGE, nu * FIT_RANGE]


def fitted_viscosity(
    profile: Callable[[float], np.ndarray], u: np.ndarray, nu_guess: float
) -> float:
    """The kinematic viscosity nu that minimises ||profile(nu) - u||_2: profile(nu) is the
    exact solution at the sample points for viscosity nu (e.g. a start-up series at the
    sample time). Searched in log nu over nu_guess * [1/FIT_RANGE, FIT_RANGE]."""
    u = np.asarray(u, dtype=float)
    span = math.log(FIT_RANGE)
    res = minimize_scalar(
        lambda s: float(np.sum((profile(nu_guess * math.exp(s)) - u) ** 2)),
        bounds=(-span, span),
        method="bounded",
        options={"xatol": 1e-6},
    )
    return nu_guess * math.exp(res.x)


def air_config(
    scene: str, resolution: int, directory: Path, physics: Mapping | None = None,
    end: float = TIMES[-1],
) -> dict:  # fmt: skip
    """The built-in channel scene filled with air in the 1.6 mm gap, driven by FORCE
    (poiseuille) or by the lid at LID (couette); `physics` overrides the physics block."""
    from .cases import case_config  # the cases module imports this one

    extra = {"wall_velocity": LID} if scene == "couette" else {}
    config = case_config(scene, resolution, directory, width=GAP, **extra)
    config = copy.deepcopy(config)
    phase = {**config["phases"][0], **AIR}
    config["phases"] = [phase]
    config["physics"]["body_force"] = [FORCE if scene == "poiseuille" else 0.0, 0.0]
    config["physics"] = overlay(config["physics"], physics or {})
    config["time"]["end"] = end
    return config


def channel_profile(scene: str, t: float, y: np.ndarray) -> Callable[[float], np.ndarray]:
    """profile(nu): the exact start-up u at heights y and time t for viscosity nu."""
    if scene == "poiseuille":
        return lambda nu: poiseuille_startup(y, t, GAP, nu, FORCE)
    return lambda nu: couette_startup(y, t, GAP, nu, LID)


def measure(
    scene: str, resolution: int, directory: Path, physics: Mapping | None = None,
    times: tuple[float, ...] = TIMES,
) -> dict:  # fmt: skip
    """Run the air channel to each time; per time the relative L2 error of u(y), the fitted
    viscosity ratio nu_fit / nu_air and the centreline (Poiseuille) or mid-gap (Couette)
    speed. A health stop ends the run: the row then says when ('failed_at_step')."""
    sim = simulation(air_config(scene, resolution, directory, physics, end=times[-1]))

    def sample(t: float, y: np.ndarray, u: np.ndarray, v: np.ndarray) -> tuple:
        mid = np.abs(y - 0.5 * GAP) < 0.6 * GAP / resolution  # the row(s) nearest mid-gap
        return channel_profile(scene, t, y), {"u_mid": float(u[mid].mean())}

    return _measured(sim, times, sample)


def shear_wave_config(
    resolution: int, directory: Path, physics: Mapping | None = None, end: float = TIMES[-1],
    width: float | None = None,
) -> dict:  # fmt: skip
    """The shear_wave scene of wavelength GAP filled with air at LID, with the core's default
    physics and `physics` over it; `width` the box's (None: the scene's GAP / 2)."""
    from .cases import case_config  # the cases module imports this one

    extra = {} if width is None else {"width": width}
    config = case_config("shear_wave", resolution, directory, length=GAP, velocity=LID, **extra)
    config["phases"] = [{**config["phases"][0], **AIR}]
    config["time"]["end"] = end
    # the physics block validated on its own defaults (the case's output block, with its
    # checkpoints switched off by an infinite interval, is not one a user could write)
    raw = {**config, "physics": dict(physics or {}), "output": {"directory": str(directory)}}
    config["physics"] = validate_config(raw, scene_schemas())["physics"]
    return config


def measure_shear_wave(
    resolution: int, directory: Path, physics: Mapping | None = None,
    times: tuple[float, ...] = TIMES, width: float | None = None,
) -> dict:  # fmt: skip
    """Run the shear wave u = LID sin(k y) e^{-nu k^2 t}, v = 0 (exact_solutions.shear_wave)
    from the lattice to each time; per time the relative L2 error of u, the fitted viscosity
    ratio and the rms of v (zero in the exact flow). A health stop ends the run."""
    config = shear_wave_config(resolution, directory, physics, times[-1], width)

    def sample(t: float, y: np.ndarray, u: np.ndarray, v: np.ndarray) -> tuple:
        return (
            lambda nu: shear_wave(y, t, GAP, nu, LID),
            {"v_rms": float(np.sqrt(np.mean(v**2)))},
        )

    return _measured(simulation(config), times, sample)


def _measured(sim, times: tuple[float, ...], sample: Callable) -> dict:
    """Advance to each time and record the relative L2 error of the fluid's u against the
    exact profile(nu_air), the fitted viscosity ratio and the extras of
    sample(t, y, u, v) -> (profile, extras); a health stop ends the record."""
    nu = AIR["viscosity"] / AIR["density"]
    out: dict = {"particles": sim.n_fluid}
    errors, ratios = [], []
    t0 = time.perf_counter()
    for t in times:
        try:
            sim.advance_to(t)
        except SimulationError as failure:
            out["failed_at_step"] = sim.step
            out["failed_at_time"] = sim.t
            out["failure"] = str(failure).splitlines()[0]
            break
        f = sim.fluid
        y, u, v = sim.store["y"][f], sim.store["u"][f], sim.store["v"][f]
        profile, extras = sample(t, y, u, v)
        err = relative_l2(u, profile(nu))
        ratio = fitted_viscosity(profile, u, nu) / nu
        out[f"l2_t{t * 1e3:g}ms"] = err
        out[f"nu_ratio_t{t * 1e3:g}ms"] = ratio
        out.update({f"{name}_t{t * 1e3:g}ms": value for name, value in extras.items()})
        errors.append(err)
        ratios.append(ratio)
    out["wall_time_s"] = time.perf_counter() - t0
    out["steps"] = sim.step
    completed = len(errors) == len(times)
    out["error"] = max(errors) if completed else math.inf
    out["nu_ratio_error"] = max(abs(r - 1.0) for r in ratios) if completed else math.inf
    return out


def air_shear_wave(times: tuple[float, ...] = TIMES) -> Callable[[int, Path], dict]:
    """Verification case: the worst L2 error of the shear wave over `times`, the worst
    |nu_fit / nu_air - 1| beside it."""

    def run(resolution: int, directory: Path) -> dict:
        return measure_shear_wave(resolution, directory, times=times)

    return run


def air_channel(scene: str, times: tuple[float, ...] = TIMES) -> Callable[[int, Path], dict]:
    """Verification case: the worst L2 error over `times` is the error; the worst
    |nu_fit / nu_air - 1| is reported beside it (and judged by the test suite)."""

    def run(resolution: int, directory: Path) -> dict:
        return measure(scene, resolution, directory, times=times)

    return run
