"""Plane Poiseuille flow started from rest by a body force along x (physics.body_force),
between no-slip walls; compared with the series solution of Morris, Fox & Zhu (1997).
With scene.walls: free-slip the walls exert no shear and the fluid accelerates as a plug.

With scene.centred the walls are at y = -width/2 and +width/2, so the centreline is the axis
y = 0 of the 2D-slice corrections: with the cylindrical viscosity (Eq. 15) on, the steady
flow is Hagen-Poiseuille, u = F (R^2 - y^2) / (4 nu), R = width/2 (half the plane value).
A Cross phase (Eq. 1) has the steady semi-analytic profile of verify.exact.cross_channel.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..config import ConfigError
from ..config.typed import scene_parameters
from ..exact_solutions import cross_channel, hagen_poiseuille, poiseuille_startup
from ..phases import is_cross_phase
from ..scene_setup import SceneSetup
from .channel import build_channel, channel_schema

SCHEMA = channel_schema(
    "poiseuille",
    {
        "centred": {
            "type": "boolean", "default": False,
            "description": "walls at y = -width/2 and +width/2 (the slice axis y = 0 on the"
            " centreline) instead of y = 0 and width",
        },
    },
)  # fmt: skip


def build(config: Mapping) -> SceneSetup:
    sc = scene_parameters(config)
    width, centred = sc.width, sc.centred
    y0 = -0.5 * width if centred else 0.0
    setup = build_channel(config, y0=y0)
    ph = config["phases"][int(setup.particles["phase"][0])]
    force = float(config["physics"]["body_force"][0])
    cylindrical = config["physics"]["slice_corrections"]["cylindrical_viscosity"]["enabled"]
    if cylindrical and not centred:
        raise ConfigError(
            "scene.centred: the Hagen-Poiseuille check of the cylindrical viscosity (Eq. 15)"
            " needs the axis y = 0 on the centreline; allowed: true"
        )
    if is_cross_phase(ph):
        c = ph["cross"]
        constants = (c["mu0"], c["mu_inf"], c["tau"], c["m"])
        setup.exact = lambda x, y, t: cross_channel(
            np.asarray(y) - y0 - 0.5 * width, width, force, ph["density"], *constants
        )
        setup.info = {"u_max_steady": float(setup.exact(0.0, y0 + 0.5 * width, math.inf))}
        return setup
    nu = ph["viscosity"] / ph["density"]
    if cylindrical:
        setup.exact = lambda x, y, t: hagen_poiseuille(y, 0.5 * width, nu, force)
        setup.info = {"u_max_steady": force * width**2 / (16.0 * nu)}
    elif nu > 0:
        setup.exact = lambda x, y, t: poiseuille_startup(np.asarray(y) - y0, t, width, nu, force)
        setup.info = {"u_max_steady": force * width**2 / (8.0 * nu)}
    else:  # inviscid: the whole channel accelerates as a plug
        setup.exact = lambda x, y, t: np.full_like(np.asarray(y, dtype=float), force * t)
        setup.info = {"u_max_steady": math.inf}
    return setup
