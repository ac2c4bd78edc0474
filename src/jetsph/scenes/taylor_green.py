"""Taylor-Green vortex in a periodic square: the decay of a viscous vortex array.

u = -U e^{bt} cos(2 pi x/L) sin(2 pi y/L),  v = U e^{bt} sin(2 pi x/L) cos(2 pi y/L),
p = -rho0 U^2 e^{2bt} (cos(4 pi x/L) + cos(4 pi y/L)) / 4,
b = -8 pi^2 nu / L^2 (= -8 pi^2 / Re with Re = U L / nu), so |u|_max = U e^{bt}.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..config import ConfigError
from ..config.typed import scene_parameters
from ..domain import Domain
from ..phases import zero_shear_viscosity
from ..scene_setup import SceneSetup
from .base import PHASE_SCHEMA, box_particles, common_models, phase_index

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["type", "particles_across"],
    "properties": {
        "type": {"const": "taylor_green"},
        "particles_across": {
            "type": "integer", "minimum": 9, "maximum": 10000,
            "description": "particles along one side of the periodic square",
        },
        "length": {
            "type": "number", "exclusiveMinimum": 0, "default": 1.0,
            "description": "side L of the periodic square [m]",
        },
        "velocity": {
            "type": "number", "exclusiveMinimum": 0, "default": 1.0,
            "description": "velocity amplitude U [m/s]",
        },
        "initial_pressure": {
            "type": "string", "enum": ["exact", "uniform"], "default": "exact",
            "description": "'exact' sets the particle masses so that Eq. 6 and 9 give the"
            " analytical pressure at t = 0; 'uniform' starts at p_back and lets it build up",
        },
        "phase": PHASE_SCHEMA,
    },
}  # fmt: skip


def build(config: Mapping) -> SceneSetup:
    sc = scene_parameters(config)
    L, U, n = float(sc.length), float(sc.velocity), int(sc.particles_across)
    ip = phase_index(config)
    ph = config["phases"][ip]
    dx = L / n
    domain = Domain((0.0, 0.0), (L, L), (True, True))
    parts = box_particles(domain, dx, ph["density"], ip, {})
    k = 2.0 * math.pi / L
    x, y = parts["x"], parts["y"]
    parts["u"] = -U * np.cos(k * x) * np.sin(k * y)
    parts["v"] = U * np.sin(k * x) * np.cos(k * y)
    if sc.initial_pressure == "exact":
        # p = -rho0 U^2/4 (cos 2kx + cos 2ky) on top of p_back, on the lattice volume.
        p = -ph["density"] * U * U / 4.0 * (np.cos(2 * k * x) + np.cos(2 * k * y))
        stiffness = ph["density"] * ph["sound_speed"] ** 2 / ph["gamma"]
        if ph["density"] * U * U / 2.0 >= stiffness:
            raise ConfigError(
                f"scene.initial_pressure: 'exact' needs a pressure swing rho0 U^2/2 below the"
                f" Tait stiffness rho0 c^2/gamma; allowed: phases.sound_speed >"
                f" {U * math.sqrt(ph['gamma'] / 2.0):.4g} m/s (c >= 10 U recommended), or"
                f" initial_pressure: uniform"
            )
        parts["m"] *= (1.0 + p / stiffness) ** (1.0 / ph["gamma"])
    nu = zero_shear_viscosity(ph) / ph["density"]
    decay = -2.0 * k * k * nu  # = -8 pi^2 nu / L^2

    def exact(x, y, t):
        amp = U * math.exp(decay * t)
        return -amp * np.cos(k * x) * np.sin(k * y), amp * np.sin(k * x) * np.cos(k * y)

    return SceneSetup(
        parts, domain, dx, common_models(config, dx, walls=False), exact,
        info={"reynolds": U * L / nu if nu > 0 else math.inf, "decay_rate": decay, "U": U},
    )  # fmt: skip
