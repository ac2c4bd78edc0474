"""A decaying shear wave in a periodic box: the viscous decay of a sheared particle set with
no wall (the verification case `air_shear_wave`).

u = U e^{-nu k^2 t} sin(k y), v = 0, p uniform, k = 2 pi / L, the box L long in y (the
wavelength) and `width` wide in x.

Why the box is half a wavelength wide by default: in a square box (width L) the wave has a
partner of the same wavenumber, v = V sin(k x); every sum of the two is a steady solution of
Euler's equations, so the partner is neutral, and the discrete flow is unstable to it (seeded
at 0.1 m/s under air at 58 m/s it grows 44-fold in 0.2 ms, and unseeded it breaks the wave
at 2 ms at 32 per wavelength; docs/numerics.md). In a box narrower than L the lowest mode
across is above k (2 k at L / 2), the wave is alone at its wavenumber and stable with a
margin: what the case measures is then the shear's particle noise, not the isotropy of the
discrete operators. The periodic cell grid needs at least three kernel supports across
(MIN_COLUMNS spacings), so below 18 particles per wavelength the box is 9 spacings wide.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..config import ConfigError
from ..config.typed import scene_parameters
from ..domain import Domain
from ..exact_solutions import shear_wave
from ..kernels.quintic import SUPPORT_RADIUS
from ..phases import zero_shear_viscosity
from ..scene_setup import SceneSetup
from .base import PHASE_SCHEMA, box_particles, common_models, phase_index

# the least width in spacings (h = dx): three kernel supports, the periodic cell grid's least
MIN_COLUMNS = int(3 * SUPPORT_RADIUS)

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["type", "particles_across"],
    "properties": {
        "type": {"const": "shear_wave"},
        "particles_across": {
            "type": "integer", "minimum": 8, "maximum": 10000,
            "description": "particles along the wavelength (the box's height L)",
        },
        "length": {
            "type": "number", "minimum": 1e-9, "maximum": 1e6, "default": 1.0,
            "description": "wavelength L = height of the periodic box [m]",
        },
        "width": {
            "type": "number", "minimum": 1e-9, "maximum": 1e6,
            "description": "width of the periodic box [m], a whole number of at least 9"
            " spacings; absent: L / 2, or 9 spacings where that is more (the module's"
            " docstring says why)",
        },
        "velocity": {
            "type": "number", "exclusiveMinimum": 0, "default": 1.0,
            "description": "velocity amplitude U [m/s]",
        },
        "phase": PHASE_SCHEMA,
    },
}  # fmt: skip


def build(config: Mapping) -> SceneSetup:
    sc = scene_parameters(config)
    L, U, n = float(sc.length), float(sc.velocity), int(sc.particles_across)
    dx = L / n
    width = max(0.5 * n, MIN_COLUMNS) * dx if sc.width is None else float(sc.width)
    columns = round(width / dx)
    if columns < MIN_COLUMNS or abs(columns * dx - width) > 1e-9 * width:
        raise ConfigError(
            f"scene.width: {width!r} m is not a whole number (>= {MIN_COLUMNS}) of spacings"
            f" length / particles_across = {dx:.6g} m; allowed: e.g."
            f" {max(columns, MIN_COLUMNS) * dx:.6g}"
        )
    ip = phase_index(config)
    ph = config["phases"][ip]
    domain = Domain((0.0, 0.0), (width, L), (True, True))
    parts = box_particles(domain, dx, ph["density"], ip, {})
    parts["u"] = shear_wave(parts["y"], 0.0, L, 0.0, U)
    parts["v"] = np.zeros_like(parts["u"])
    nu = zero_shear_viscosity(ph) / ph["density"]
    decay = -((2.0 * math.pi / L) ** 2) * nu

    def exact(x, y, t):
        return shear_wave(y, t, L, nu, U), np.zeros_like(y)

    return SceneSetup(
        parts, domain, dx, common_models(config, dx, walls=False), exact,
        info={"reynolds": U * L / nu if nu > 0 else math.inf, "decay_rate": decay, "U": U},
    )  # fmt: skip
