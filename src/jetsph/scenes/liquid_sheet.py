"""A plane liquid sheet |y| < R at rest in gas, periodic in x and y, the axis y = 0 on its
midplane: the 2D slice through a round jet of radius R. A plane sheet has no in-plane
curvature, so Eq. 8c alone gives no pressure jump; the extra force of Eq. 14 stands for the
azimuthal curvature 1/R of the jet and must give the jet's jump sigma/R (2D-slice check).

Starts at rest on a square lattice at p_back; the jump builds up under a damped start
(physics.relaxation), as the static droplet's 'uniform' start.
"""

from __future__ import annotations

from collections.abc import Mapping

from ..config import ConfigError
from ..config.typed import scene_parameters
from ..domain import Domain
from ..scene_setup import SceneSetup
from .base import (
    box_particles,
    common_models,
    inner_and_ambient,
    lattice_volume,
    surface_tension_coefficient,
)

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["type", "particles_across", "half_width"],
    "properties": {
        "type": {"const": "liquid_sheet"},
        "particles_across": {
            "type": "integer", "minimum": 8, "maximum": 10000,
            "description": "particles over the box height (y from -height/2 to height/2)",
        },
        "height": {
            "type": "number", "exclusiveMinimum": 0, "default": 1.0,
            "description": "periodic box height [m]",
        },
        "length_particles": {
            "type": "integer", "minimum": 9, "maximum": 100000, "default": 12,
            "description": "periodic length along x in particle spacings (>= 9)",
        },
        "half_width": {
            "type": "number", "exclusiveMinimum": 0,
            "description": "sheet half-width R [m], below a quarter of the height",
        },
        "sheet_phase": {"type": "string", "description": "phase of the sheet (default: first)"},
        "ambient_phase": {"type": "string", "description": "phase around it (default: second)"},
    },
}  # fmt: skip


def build(config: Mapping) -> SceneSetup:
    sc = scene_parameters(config)
    H, n, R = float(sc.height), int(sc.particles_across), float(sc.half_width)
    if R > 0.25 * H:
        raise ConfigError(
            f"scene.half_width: {R!r} leaves less gas than liquid across the periodic box;"
            f" allowed: half_width <= {0.25 * H:g}"
        )
    inside, outside = inner_and_ambient(config, "sheet_phase", "sheet")
    dx = H / n
    domain = Domain((0.0, -0.5 * H), (sc.length_particles * dx, 0.5 * H), (True, True))
    parts = box_particles(domain, dx, 1.0, outside, {})
    sheet = abs(parts["y"]) < R
    parts["phase"][sheet] = inside
    rho0 = [ph["density"] for ph in config["phases"]]
    parts["m"][:] = [rho0[p] * lattice_volume(dx) for p in parts["phase"]]
    sigma = surface_tension_coefficient(config, inside, outside)
    return SceneSetup(
        parts, domain, dx, common_models(config, dx, walls=False, phases_present={inside, outside}),
        info={"half_width": R, "sigma": sigma, "sheet_phase": inside, "jet_jump": sigma / R},
    )  # fmt: skip
