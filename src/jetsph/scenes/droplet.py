"""Droplet scenes in a periodic square box, for the surface-tension verification:

- static_droplet: a circle of radius R of one phase in another; at rest the pressure jump
  is the Laplace pressure dp = sigma / R (2D);
- square_droplet: a square of side s that surface tension pulls into a circle of the same
  area, radius R = s / sqrt(pi) (Adami, Hu & Adams 2010, Sec. 4.2).

Both start at rest on a square lattice. The square droplet starts at uniform pressure
p_back; the static droplet by default starts with the Laplace pressure inside (the masses set
by Eq. 9 for p_back + sigma/R, as the Taylor-Green scene sets its initial pressure), so that
the run checks that this equilibrium holds rather than waiting out the undamped acoustic
breathing of a droplet that has to compress itself ('uniform' is that harder start).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..config import ConfigError
from ..config.typed import scene_parameters
from ..domain import Domain
from ..kernels.eos import tait_density
from ..scene_setup import SceneSetup
from .base import (
    box_particles,
    common_models,
    inner_and_ambient,
    lattice_volume,
    surface_tension_coefficient,
)

_COMMON = {
    "particles_across": {
        "type": "integer", "minimum": 8, "maximum": 10000,
        "description": "particles along one side of the periodic box",
    },
    "length": {
        "type": "number", "exclusiveMinimum": 0, "default": 1.0,
        "description": "side L of the periodic box [m]",
    },
    "droplet_phase": {
        "type": "string", "description": "phase of the droplet (default: the first phase)",
    },
    "ambient_phase": {
        "type": "string", "description": "phase around it (default: the second phase)",
    },
}  # fmt: skip


_INITIAL_PRESSURE = {
    "initial_pressure": {
        "type": "string", "enum": ["laplace", "uniform"], "default": "laplace",
        "description": "'laplace': p_back + sigma/R inside, p_back outside; 'uniform': p_back",
    },
}  # fmt: skip


@dataclass(frozen=True)
class DropletScene:
    """A droplet of shape 'circle' (size = radius) or 'square' (size = side)."""

    type: str
    shape: str
    size_key: str

    @property
    def SCHEMA(self) -> dict:  # noqa: N802 (the scene protocol's name)
        return {
            "type": "object",
            "additionalProperties": False,
            "required": ["type", "particles_across", self.size_key],
            "properties": {
                "type": {"const": self.type},
                **_COMMON,
                **(_INITIAL_PRESSURE if self.shape == "circle" else {}),
                self.size_key: {
                    "type": "number", "exclusiveMinimum": 0,
                    "description": f"droplet {self.size_key} [m], less than half the box",
                },
            },
        }  # fmt: skip

    def build(self, config: Mapping) -> SceneSetup:
        sc = scene_parameters(config)
        L, n, size = float(sc.length), int(sc.particles_across), float(getattr(sc, self.size_key))
        extent = 2.0 * size if self.shape == "circle" else size
        if extent > 0.5 * L:
            raise ConfigError(
                f"scene.{self.size_key}: {size!r} makes the droplet wider than half the box"
                f" (periodic images would touch); allowed: {self.size_key} <="
                f" {0.25 * L if self.shape == 'circle' else 0.5 * L:g}"
            )
        inside, outside = inner_and_ambient(config, "droplet_phase", "droplet")
        dx = L / n
        domain = Domain((0.0, 0.0), (L, L), (True, True))
        parts = box_particles(domain, dx, 1.0, outside, {})
        rx, ry = parts["x"] - 0.5 * L, parts["y"] - 0.5 * L
        if self.shape == "circle":
            drop = np.hypot(rx, ry) < size
            radius = size
        else:
            drop = (np.abs(rx) < 0.5 * size) & (np.abs(ry) < 0.5 * size)
            radius = size / math.sqrt(math.pi)
        parts["phase"][drop] = inside
        rho0 = np.array([ph["density"] for ph in config["phases"]])
        parts["m"] = rho0[parts["phase"]] * lattice_volume(dx)
        sigma = surface_tension_coefficient(config, inside, outside)
        if self.shape == "circle" and sc.initial_pressure == "laplace":  # a static droplet
            ph = config["phases"][inside]
            p_back = config["physics"]["background_pressure"]
            rho = tait_density(
                p_back + sigma / radius, ph["density"], ph["sound_speed"], ph["gamma"], p_back
            )
            parts["m"][drop] = rho * lattice_volume(dx)
        return SceneSetup(
            parts, domain, dx,
            common_models(config, dx, walls=False, phases_present={inside, outside}),
            info={"radius": radius, "centre": (0.5 * L, 0.5 * L), "sigma": sigma,
                  "laplace_pressure": sigma / radius, "droplet_phase": inside,
                  "droplet_particles": int(drop.sum())},
        )  # fmt: skip


static_droplet = DropletScene("static_droplet", "circle", "radius")
square_droplet = DropletScene("square_droplet", "square", "side")
