"""Plane Couette flow started from rest by the upper wall moving at scene.wall_velocity;
compared with the series solution of Morris, Fox & Zhu (1997)."""

from __future__ import annotations

from collections.abc import Mapping

from ..config.typed import scene_parameters
from ..exact_solutions import couette_startup
from ..phases import zero_shear_viscosity
from ..scene_setup import SceneSetup
from .channel import build_channel, channel_schema

SCHEMA = channel_schema(
    "couette",
    {
        "wall_velocity": {
            "type": "number",
            "description": "velocity of the upper wall along x [m/s]",
        }
    },
)
SCHEMA["required"] = [*SCHEMA["required"], "wall_velocity"]


def build(config: Mapping) -> SceneSetup:
    sc = scene_parameters(config)
    U = sc.wall_velocity
    setup = build_channel(config, lid_velocity=U)
    ph = config["phases"][int(setup.particles["phase"][0])]
    nu = zero_shear_viscosity(ph) / ph["density"]
    width = sc.width
    setup.exact = lambda x, y, t: couette_startup(y, t, width, nu, U)
    setup.info = {"u_max_steady": abs(U)}
    return setup
