"""A liquid layer under a gas layer at rest in a tank (periodic in x, walls at the bottom
and the top), under gravity: the state at rest is hydrostatic in each phase,
  p(y) = p_back + rho_g |g| (H - y)                                  above the interface,
  p(y) = p_back + rho_g |g| (H - y_i) + rho_l |g| (y_i - y)            below it,
and is set in the masses through Eq. 9, so the check is that it stays at rest: no particle
crosses the interface y = y_i and the kinetic energy stays bounded. An optional random
velocity (fixed seed) checks that a disturbance decays instead of growing.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..config.typed import scene_parameters
from ..domain import Domain
from ..kernels.eos import tait_density
from ..particles import fluid_mask
from ..scene_setup import SceneSetup
from .base import (
    LATTICE_SCHEMA,
    WALL_LAYERS,
    WALL_SCHEMA,
    Wall,
    box_particles,
    common_models,
    lattice_volume,
    phase_named,
    stagger_rows,
)

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["type", "height", "particles_across"],
    "properties": {
        "type": {"const": "stratified_layer"},
        "height": {"type": "number", "exclusiveMinimum": 0, "description": "tank height H [m]"},
        "particles_across": {
            "type": "integer", "minimum": 8, "maximum": 10000,
            "description": "particles over the tank height",
        },
        "aspect": {
            "type": "number", "minimum": 0.25, "maximum": 100, "default": 1.0,
            "description": "tank width / height",
        },
        "liquid_fraction": {
            "type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1, "default": 0.5,
            "description": "interface height y_i / H, 0 < fraction < 1",
        },
        "walls": {**WALL_SCHEMA, "default": "no-slip"},
        "lattice": LATTICE_SCHEMA,
        "perturbation": {
            "type": "number", "minimum": 0, "default": 0.0,
            "description": "rms of a random initial velocity of the fluid [m/s] (seed 1)",
        },
        "lower_phase": {"type": "string", "description": "phase below the interface"},
        "upper_phase": {"type": "string", "description": "phase above the interface"},
    },
}  # fmt: skip


def build(config: Mapping) -> SceneSetup:
    sc = scene_parameters(config)
    H, n = float(sc.height), int(sc.particles_across)
    dx = H / n
    yi = round(sc.liquid_fraction * n) * dx
    lower = phase_named(config, "lower_phase", 0)
    upper = phase_named(config, "upper_phase", 1)
    domain = Domain(
        (0.0, 0.0), (round(sc.aspect * n) * dx, H), (True, False), margin=WALL_LAYERS * dx
    )
    wall = Wall(sc.walls)
    parts = box_particles(domain, dx, 1.0, upper, {"bottom": wall, "top": wall})
    y = parts["y"]
    staggered = sc.lattice == "staggered"
    if staggered:
        width = domain.hi[0] - domain.lo[0]
        # the walls' layers too, so that Eq. 6 sums the same lattice at the walls
        stagger_rows(parts["x"], y, np.ones(len(y), dtype=bool), dx, 0.0, domain.lo[0], width)
    below = y < yi
    parts["phase"][below] = lower
    g = abs(float(config["physics"]["body_force"][1]))
    p_back = config["physics"]["background_pressure"]
    phases = config["phases"]
    rho_u, rho_l = phases[upper]["density"], phases[lower]["density"]
    p = np.where(
        below,
        p_back + rho_u * g * (H - yi) + rho_l * g * (yi - y),
        p_back + rho_u * g * (H - y),
    )
    vol = lattice_volume(dx, staggered)
    for ph, mask in ((lower, below), (upper, ~below)):
        c = phases[ph]
        parts["m"][mask] = vol * np.array(
            [tait_density(q, c["density"], c["sound_speed"], c["gamma"], p_back) for q in p[mask]]
        )
    fluid = fluid_mask(parts["kind"])
    rng = np.random.default_rng(1)
    amp = float(sc.perturbation) / np.sqrt(2.0)
    parts["u"] = np.where(fluid, amp * rng.standard_normal(len(y)), 0.0)
    parts["v"] = np.where(fluid, amp * rng.standard_normal(len(y)), 0.0)
    return SceneSetup(
        parts, domain, dx,
        common_models(config, dx, walls=True, phases_present={lower, upper}),
        info={"interface": yi, "height": H, "g": g, "lower_phase": lower, "upper_phase": upper},
    )  # fmt: skip
