"""Hydrostatic column: a closed tank of liquid settling under gravity (physics.body_force).

Eq. 6 gives a free surface a truncated kernel sum (a density deficit, hence tension) in a
single-phase run, so the column is closed by a lid: with the tank full, the settled state
is p(y) = p(H) + rho0 |g| (H - y), and the check is on p(0) - p(H) = rho0 |g| H. Choose the
background pressure at least rho0 |g| H / 2 so that no particle is in tension.
"""

from __future__ import annotations

from collections.abc import Mapping

from ..config.typed import scene_parameters
from ..domain import Domain
from ..scene_setup import SceneSetup
from .base import (
    PHASE_SCHEMA,
    WALL_LAYERS,
    WALL_SCHEMA,
    Wall,
    box_particles,
    common_models,
    phase_index,
)

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["type", "height", "particles_across"],
    "properties": {
        "type": {"const": "hydrostatic"},
        "height": {
            "type": "number", "exclusiveMinimum": 0, "description": "column height H [m]",
        },
        "particles_across": {
            "type": "integer", "minimum": 4, "maximum": 10000,
            "description": "particles over the column height",
        },
        "aspect": {
            "type": "number", "minimum": 0.25, "maximum": 100, "default": 1.0,
            "description": "tank width / height",
        },
        "walls": {**WALL_SCHEMA, "default": "no-slip"},
        "side_walls": {
            "type": "string", "enum": ["free-slip", "no-slip", "periodic"],
            "default": "free-slip", "description": "left and right sides",
        },
        "phase": PHASE_SCHEMA,
    },
}  # fmt: skip


def build(config: Mapping) -> SceneSetup:
    sc = scene_parameters(config)
    H, n = float(sc.height), int(sc.particles_across)
    dx = H / n
    width = round(sc.aspect * n) * dx
    periodic_x = sc.side_walls == "periodic"
    ip = phase_index(config)
    domain = Domain((0.0, 0.0), (width, H), (periodic_x, False), margin=WALL_LAYERS * dx)
    floor = Wall(sc.walls)
    walls = {"bottom": floor, "top": floor}
    if not periodic_x:
        walls["left"] = walls["right"] = Wall(sc.side_walls)
    parts = box_particles(domain, dx, config["phases"][ip]["density"], ip, walls)
    g = abs(float(config["physics"]["body_force"][1]))
    rho0 = config["phases"][ip]["density"]
    return SceneSetup(
        parts, domain, dx, common_models(config, dx, walls=True),
        info={"delta_p_exact": rho0 * g * H, "height": H, "g": g},
    )  # fmt: skip
