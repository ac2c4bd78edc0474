"""Plane Poiseuille flow started from rest by a body force along x (physics.body_force),
between no-slip walls; compared with the series solution of Morris, Fox & Zhu (1997).
With scene.walls: free-slip the walls exert no shear and the fluid accelerates as a plug."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..verify.exact import poiseuille_startup
from .base import SceneSetup
from .channel import build_channel, channel_schema

SCHEMA = channel_schema("poiseuille", {})


def build(config: Mapping) -> SceneSetup:
    setup = build_channel(config)
    ph = config["phases"][int(setup.particles["phase"][0])]
    nu = ph["viscosity"] / ph["density"]
    width = float(config["scene"]["width"])
    force = float(config["physics"]["body_force"][0])
    if nu > 0:
        setup.exact = lambda x, y, t: poiseuille_startup(y, t, width, nu, force)
        setup.info = {"u_max_steady": force * width**2 / (8.0 * nu)}
    else:  # inviscid: the whole channel accelerates as a plug
        setup.exact = lambda x, y, t: np.full_like(np.asarray(y, dtype=float), force * t)
        setup.info = {"u_max_steady": math.inf}
    return setup
