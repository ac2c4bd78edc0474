"""A periodic channel between two walls at y = 0 and y = width: shared by Poiseuille and
Couette. The periodic length is `length_particles` spacings (at least three supports)."""

from __future__ import annotations

from collections.abc import Mapping

from ..config.typed import scene_parameters
from ..domain import Domain
from ..kernels.quintic import SUPPORT_RADIUS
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

MIN_LENGTH = 3 * int(SUPPORT_RADIUS)


def channel_schema(scene_type: str, extra: Mapping) -> dict:
    """Scene schema of a channel scene with its own extra properties."""
    return {
        "type": "object",
        "additionalProperties": False,
        "required": ["type", "width", "particles_across"],
        "properties": {
            "type": {"const": scene_type},
            "width": {
                "type": "number", "exclusiveMinimum": 0,
                "description": "channel width L between the walls [m]",
            },
            "particles_across": {
                "type": "integer", "minimum": 4, "maximum": 10000,
                "description": "fluid particles across the channel",
            },
            "length_particles": {
                "type": "integer", "minimum": MIN_LENGTH, "maximum": 100000, "default": 12,
                "description": f"periodic length in particle spacings (>= {MIN_LENGTH})",
            },
            "walls": {**WALL_SCHEMA, "default": "no-slip"},
            "phase": PHASE_SCHEMA,
            **extra,
        },
    }  # fmt: skip


def build_channel(config: Mapping, lid_velocity: float = 0.0, y0: float = 0.0) -> SceneSetup:
    """Walls of type scene.walls at y = y0 (at rest) and y = y0 + width (moving at
    lid_velocity)."""
    sc = scene_parameters(config)
    L, n = float(sc.width), int(sc.particles_across)
    dx = L / n
    ip = phase_index(config)
    length = sc.length_particles * dx
    domain = Domain((0.0, y0), (length, y0 + L), (True, False), margin=WALL_LAYERS * dx)
    bottom = Wall(sc.walls)
    top = Wall(sc.walls, (lid_velocity, 0.0))
    parts = box_particles(
        domain, dx, config["phases"][ip]["density"], ip, {"bottom": bottom, "top": top}
    )
    return SceneSetup(parts, domain, dx, common_models(config, dx, walls=True))
