"""Liquid L1 in an air stream at atomizer speeds (issue 14), measured under the default of
`physics`:

- droplet_in_stream: a 2D droplet of L1 (rho 1233, mu 0.2, sigma 0.0636 against air) at
  rest in a periodic box of air moving at 58 m/s, the particles on rings about it and the
  air in the potential flow's Bernoulli pressure (droplet_start.py), the default pressure
  force (Eq. 8a). Judged: the liquid's density error |rho/rho0 - 1| where it moves fastest
  (within 1 %); reported beside it the error in its interior and its Mach number in its own
  phase, under one Tait stiffness for all phases (c_l = c_g sqrt(rho_g/rho_l), the default
  rule) or a liquid sound speed from its own speed range.
- gas_over_liquid: a plane two-layer channel, L1 below and air above, between no-slip
  walls, the upper wall moving at 58 m/s, started from the exact steady two-layer profile
  (`exact_solutions.two_layer_channel`): the relative L2 error of u(y) in each layer, worst
  over the run, and the largest crossing of the interface in dx.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

from ..config import overlay
from ..exact_solutions import relative_l2, two_layer_channel
from ..health import SimulationError
from ..particles import fluid_mask
from ..scenes import SCENES, simulation
from .air import AIR, GAP, LID
from .droplet_start import bernoulli_masses, ring_start

L1 = {"name": "L1", "density": 1233.0, "viscosity": 0.2}
SIGMA = 0.0636  # N/m, L1 against air
STREAM = LID  # m/s: the gas velocity of cases A-C, as in the air channels
# One Tait stiffness for all phases (docs/numerics.md): c_l = c_g sqrt(rho_g / rho_l).
ONE_STIFFNESS = AIR["sound_speed"] * math.sqrt(AIR["density"] / L1["density"])
# The liquid's own speed range: up to the stream speed, at Mach 0.1.
OWN_RANGE = 10.0 * STREAM
SOUND_SPEED_RULES = {"one_stiffness": ONE_STIFFNESS, "own_range": OWN_RANGE}
# Positive pressure in the stream: about rho_g U^2 / 2 (the lead of the air channels).
BACKGROUND_PRESSURE = 2000.0
DENSITY_TOLERANCE = 0.01
SAMPLE_EVERY = 25  # steps between measures

DROPLET_RADIUS = 0.5e-3  # m
# The box: 8 R, so that the potential-flow start's disturbance at the box edge (R^2 / r^2 at
# r = 4 R) is 6 % of the stream.
BOX_RADII = 8.0
DROPLET_STEPS = 3000
# the interior of the droplet: its particles more than this many spacings inside the outline
# (the support's reach, so that no air particle is in their Eq. 6 sum at the start)
INTERIOR_DX = 3.0
# gas_over_liquid: the claim is at 40 across over 1e5 steps; a smaller rung is the
# quick screen of a few thousand steps.
CLAIMED_ACROSS = 40
CLAIMED_STEPS = 100_000
SCREEN_STEPS = 4000


def _set_phases(config: dict, liquid_sound_speed: float) -> None:
    """L1 and air in place of the scene's two phases (keeping their schema defaults)."""
    liquid, gas = config["phases"]
    config["phases"] = [{**liquid, **L1, "sound_speed": liquid_sound_speed}, {**gas, **AIR}]


def droplet_config(
    resolution: int, directory: Path, sound_speed_rule: str = "one_stiffness",
    physics: Mapping | None = None,
) -> dict:  # fmt: skip
    """The static-droplet scene with L1 in air in a periodic box of BOX_RADII radii,
    R = resolution / BOX_RADII dx (12 dx at 96 across), the droplet phase's sound speed by
    `sound_speed_rule`; `physics` overrides the physics block of the case (the default of
    physics but p_back BACKGROUND_PRESSURE and the scene's density-weighted pressure)."""
    from .cases import case_config  # the cases module imports this one

    config = case_config(
        "static_droplet", resolution, directory, radius=DROPLET_RADIUS,
        length=BOX_RADII * DROPLET_RADIUS,
    )  # fmt: skip
    _set_phases(config, SOUND_SPEED_RULES[sound_speed_rule])
    config["physics"]["surface_tension"] = [{"phases": ["L1", "air"], "coefficient": SIGMA}]
    config["physics"]["background_pressure"] = BACKGROUND_PRESSURE
    config["physics"]["artificial_viscosity"] = 0.0
    # the default of physics' pressure force (Eq. 8a, as the atomizer runs), not the static
    # droplet's density-weighted one: that one hides the liquid's suction from the air, and
    # a gap opened at the droplet's rear (docs/numerics.md, "Liquid L1 in air at 58 m/s")
    config["physics"]["pressure_operator"] = "sum"
    config["physics"] = overlay(config["physics"], physics or {})
    # bounded by its step count, not by a time (the run budget needs one of them)
    config["time"]["end"] = 1.0e9
    return config


def _liquid_state(sim, liquid: int, phase: Mapping, interior: Callable | None = None) -> dict:
    """Density error where the liquid moves fastest (the fastest tenth of its particles)
    and over all of it, and its largest Mach number in its own phase; with `interior`
    (x, y -> mask) also the error over the particles it selects."""
    s = sim.store
    m = (s["phase"] == liquid) & fluid_mask(s["kind"])
    rho0, c = phase["density"], phase["sound_speed"]
    speed = np.hypot(s["u"][m], s["v"][m])
    err = np.abs(s["rho"][m] / rho0 - 1.0)
    fast = speed >= np.quantile(speed, 0.9)
    out = {
        "density_error_fast": float(err[fast].max()), "density_error": float(err.max()),
        "mach": float(speed.max() / c), "speed": float(speed.max()),
    }  # fmt: skip
    if interior is not None:
        inner = interior(s["x"][m], s["y"][m])
        out["density_error_interior"] = float(err[inner].max()) if inner.any() else math.nan
    return out


def _run_steps(sim, steps: int, measure: Callable[[], dict]) -> tuple[dict, list]:
    """Advance by `steps`, measuring every SAMPLE_EVERY steps (so that a run that a health
    check stops early still has its measures); a health stop ends the run and is recorded."""
    out: dict = {}
    series = []
    t0 = time.perf_counter()
    sim.initialise()
    while sim.step < steps:
        try:
            sim.advance_to(math.inf, max_steps=min(SAMPLE_EVERY, steps - sim.step))
        except SimulationError as failure:
            out.update(failed_at_step=sim.step, failed_at_time=sim.t,
                       failure=str(failure).splitlines()[0])  # fmt: skip
            break
        series.append(measure())
    out.update(wall_time_s=time.perf_counter() - t0, steps=sim.step, time_s=sim.t,
               particles=sim.n_fluid)  # fmt: skip
    out["dt_s"] = sim.t / max(sim.step, 1)
    return out, series


def stream_start(
    x: np.ndarray, y: np.ndarray, radius: float, start: str
) -> tuple[np.ndarray, np.ndarray]:
    """The air's initial velocity at (x, y) from the droplet's centre: 'impulsive', STREAM
    everywhere; 'potential', the potential flow past a cylinder of `radius` with STREAM far
    away, u - i v = U (1 - R^2 / z^2) (Batchelor 1967, Sec. 6.6), which is divergence-free
    and does not run into the droplet, so the start sends no water hammer into it."""
    if start == "impulsive":
        return np.full_like(x, STREAM), np.zeros_like(y)
    z2 = (x + 1j * y) ** 2
    w = STREAM * (1.0 - radius * radius / np.where(z2 == 0, 1.0, z2))
    return w.real, -w.imag


def droplet_in_stream(
    sound_speed_rule: str = "one_stiffness", steps: int = DROPLET_STEPS,
    physics: Mapping | None = None, start: str = "potential",
) -> Callable[[int, Path], dict]:  # fmt: skip
    """Verification case: the largest density error of the liquid where it moves fastest
    over the run (inf after a health stop); beside it the largest in its interior (more
    than INTERIOR_DX spacings inside the outline: the liquid's own compression, without the
    outline's mixed Eq. 6 volume) and the liquid's Mach number. The particles start on
    rings (`droplet_start.ring_start`), the air by `stream_start` (`start`) in its Bernoulli
    pressure (potential start only), the droplet at rest."""

    def run(resolution: int, directory: Path) -> dict:
        config = droplet_config(resolution, directory, sound_speed_rule, physics)
        setup = SCENES["static_droplet"].build(config)
        ring_start(setup, config)
        p, info = setup.particles, setup.info
        liquid = info["droplet_phase"]
        gas = p["phase"] != liquid
        (cx, cy), radius = info["centre"], info["radius"]
        u, v = stream_start(p["x"] - cx, p["y"] - cy, radius, start)
        p["u"], p["v"] = np.where(gas, u, 0.0), np.where(gas, v, 0.0)
        if start == "potential":
            air = config["phases"][1 - liquid]
            p["m"][gas] = bernoulli_masses(
                p["m"][gas], u[gas] ** 2 + v[gas] ** 2, STREAM, air,
                config["physics"]["background_pressure"],
            )  # fmt: skip
        config["time"]["max_steps"] = steps
        sim = simulation(config, setup)
        depth = radius - INTERIOR_DX * setup.dx

        def interior(x: np.ndarray, y: np.ndarray) -> np.ndarray:
            return np.hypot(x - cx, y - cy) < depth  # the droplet moves < 0.1 dx in the run

        out, series = _run_steps(
            sim, steps, lambda: _liquid_state(sim, liquid, config["phases"][liquid], interior)
        )
        out["radius_over_dx"] = setup.info["radius"] / setup.dx
        for key in ("density_error_fast", "density_error", "density_error_interior", "mach",
                    "speed"):  # fmt: skip
            out[key] = max((m[key] for m in series), default=math.nan)
        out["error"] = out["density_error_fast"] if "failure" not in out else math.inf
        return out

    return run


def gas_over_liquid_config(
    resolution: int, directory: Path, physics: Mapping | None = None,
) -> dict:  # fmt: skip
    """The stratified-layer scene as a channel of height 2 GAP, L1 in the lower half, air
    (the 1.6 mm annulus) in the upper, no gravity, one Tait stiffness; `physics` overrides
    the physics block of the default (p_back 0, no artificial viscosity)."""
    from .cases import case_config

    config = case_config(
        "stratified_layer", resolution, directory, height=2.0 * GAP, liquid_fraction=0.5,
        perturbation=0.0, lower_phase="L1", upper_phase="air",
    )  # fmt: skip
    _set_phases(config, ONE_STIFFNESS)
    config["physics"].update(
        body_force=[0.0, 0.0], background_pressure=0.0, artificial_viscosity=0.0,
        surface_tension=[{"phases": ["L1", "air"], "coefficient": SIGMA}],
    )  # fmt: skip
    config["physics"] = overlay(config["physics"], physics or {})
    # bounded by its step count, not by a time (the run budget needs one of them)
    config["time"]["end"] = 1.0e9
    return config


def two_layer_profile(y: np.ndarray, info: Mapping, config: Mapping) -> np.ndarray:
    """The exact steady u(y) of the gas_over_liquid channel (lid at LID, no body force)."""
    ph = config["phases"]
    lo, up = ph[info["lower_phase"]], ph[info["upper_phase"]]
    return two_layer_channel(
        y, info["interface"], info["height"], (lo["viscosity"], up["viscosity"]),
        (lo["density"], up["density"]), 0.0, LID,
    )  # fmt: skip


def gas_over_liquid_steps(resolution: int) -> int:
    """The run's length: CLAIMED_STEPS from the claimed resolution up, else SCREEN_STEPS."""
    return CLAIMED_STEPS if resolution >= CLAIMED_ACROSS else SCREEN_STEPS


def gas_over_liquid(
    steps: int | None = None, physics: Mapping | None = None,
) -> Callable[[int, Path], dict]:  # fmt: skip
    """Verification case: started from the exact steady profile with the lid at LID, the
    worst relative L2 error of u(y) in either layer over the run (inf after a health stop);
    beside it the largest interface crossing in dx and the liquid's density error where it
    moves fastest. `steps`: None for `gas_over_liquid_steps` of the rung."""

    def run(resolution: int, directory: Path) -> dict:
        n_steps = gas_over_liquid_steps(resolution) if steps is None else steps
        config = gas_over_liquid_config(resolution, directory, physics)
        setup = SCENES["stratified_layer"].build(config)
        p, info = setup.particles, setup.info
        fluid = fluid_mask(p["kind"])
        p["u"] = np.where(fluid, two_layer_profile(p["y"], info, config), 0.0)
        p["u_wall"] = np.where(p["y"] > info["height"], LID, p["u_wall"])
        config["time"]["max_steps"] = n_steps
        sim = simulation(config, setup)
        s, dx, yi = sim.store, setup.dx, info["interface"]
        lower, upper = info["lower_phase"], info["upper_phase"]

        def measure() -> dict:
            f = fluid_mask(s["kind"])
            low, up = (s["phase"] == lower) & f, (s["phase"] == upper) & f
            out = {"crossing_dx": max((s["y"][low].max() - yi) / dx,
                                      (yi - s["y"][up].min()) / dx, 0.0)}  # fmt: skip
            for name, m in (("liquid", low), ("air", up)):
                exact = two_layer_profile(s["y"][m], info, config)
                out[f"l2_{name}"] = relative_l2(s["u"][m], exact)
            out.update(_liquid_state(sim, lower, config["phases"][lower]))
            return out

        out, series = _run_steps(sim, n_steps, measure)
        for key in ("crossing_dx", "density_error_fast", "mach", "l2_liquid", "l2_air"):
            out[key] = max((m[key] for m in series), default=math.nan)
        done = "failure" not in out
        out["error"] = max(out["l2_liquid"], out["l2_air"]) if done else math.inf
        return out

    return run
