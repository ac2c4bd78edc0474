"""Two phases in a tank periodic in x, one above the other, kept apart by a thin wall (a lip)
of thickness e_s, possibly thinner than a particle spacing: the test of walls with sides
(models.SidedWalls; the atomizer's separator is e_s = 0.1 mm, half a spacing at 200 um).

Rows: the lower layer fills 0 < y < y_s, the lip y_s < y < y_s + e_s, the upper layer
y_s + e_s < y < H + e_s; thick walls below and above. Each layer is a closed tank of its own,
started hydrostatic from p_back at its top (masses through Eq. 9), optionally with a uniform
velocity along x (an impulsively started shear on each side of the lip):
  p(y) = p_back + rho |g| (y_top - y),  y_top = y_s (lower), H + e_s (upper).
Through the lip the layers do not interact at all: each evolves as it would alone on a
wall, which tests/test_thin_wall.py checks to the bit. The phases never meet, so the scene
has no surface tension.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..domain import Domain
from ..kernels.eos import tait_density
from ..kernels.quintic import SUPPORT_RADIUS
from ..models import SidedWalls, WallBody
from ..particles import FLUID
from ..scene_setup import SceneSetup
from .base import (
    WALL_KINDS,
    WALL_LAYERS,
    WALL_SCHEMA,
    common_models,
    lattice,
    lattice_volume,
    phase_named,
    sided_wall_layers,
)

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["type", "height", "particles_across", "separator_thickness"],
    "properties": {
        "type": {"const": "separated_layers"},
        "height": {
            "type": "number", "exclusiveMinimum": 0,
            "description": "height H of the two layers together, without the lip [m]",
        },
        "particles_across": {
            "type": "integer", "minimum": 8, "maximum": 10000,
            "description": "particles over H (the spacing is H / particles_across)",
        },
        "aspect": {
            "type": "number", "minimum": 0.25, "maximum": 100, "default": 1.0,
            "description": "tank width / H",
        },
        "lower_fraction": {
            "type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1, "default": 0.5,
            "description": "lower layer height / H",
        },
        "separator_thickness": {
            "type": "number", "exclusiveMinimum": 0,
            "description": "thickness e_s of the lip between the layers [m]",
        },
        "walls": {**WALL_SCHEMA, "default": "no-slip"},
        "lower_phase": {"type": "string", "description": "phase of the lower layer"},
        "upper_phase": {"type": "string", "description": "phase of the upper layer"},
        "lower_velocity": {
            "type": "number", "default": 0.0, "description": "initial u of the lower layer [m/s]",
        },
        "upper_velocity": {
            "type": "number", "default": 0.0, "description": "initial u of the upper layer [m/s]",
        },
    },
}  # fmt: skip


def build(config: Mapping) -> SceneSetup:
    sc = config["scene"]
    H, n, e = float(sc["height"]), int(sc["particles_across"]), float(sc["separator_thickness"])
    dx = H / n
    n_low = min(max(round(sc["lower_fraction"] * n), 1), n - 1)
    ys, width, top = n_low * dx, round(sc["aspect"] * n) * dx, H + e
    lower = phase_named(config, "lower_phase", 0)
    upper = phase_named(config, "upper_phase", 1)
    depth = WALL_LAYERS * dx
    domain = Domain((0.0, 0.0), (width, top), (True, False), margin=depth)
    wall_kind = WALL_KINDS[sc["walls"]]
    # Rows: bottom wall and lower layer, upper layer and top wall; then the lip's layers.
    blocks = [
        (lattice((0.0, -depth), (width, ys), dx), lower, sc["lower_velocity"]),
        (lattice((0.0, ys + e), (width, top + depth), dx), upper, sc["upper_velocity"]),
    ]
    lip = sided_wall_layers((0.0, ys + 0.5 * e), (width, ys + 0.5 * e), e, dx)
    x = np.concatenate([b[0][:, 0] for b in blocks] + [lip["x"]])
    y = np.concatenate([b[0][:, 1] for b in blocks] + [lip["y"]])
    n_total = len(x)
    phase = np.concatenate(
        [np.full(len(b[0]), b[1]) for b in blocks]
        + [np.where(lip["side"] > 0, upper, lower)]
    ).astype(np.int8)  # fmt: skip
    u = np.concatenate([np.full(len(b[0]), b[2]) for b in blocks] + [np.zeros(len(lip["x"]))])
    n_box = n_total - len(lip["x"])
    kind = np.full(n_total, FLUID, dtype=np.int8)
    kind[:n_box][(y[:n_box] < 0.0) | (y[:n_box] > top)] = wall_kind
    kind[n_box:] = wall_kind
    body = np.full(n_total, -1, dtype=np.int16)
    body[n_box:] = 0
    side = np.zeros(n_total, dtype=np.int8)
    side[n_box:] = lip["side"]
    fluid = kind == FLUID
    u[~fluid] = 0.0
    # Hydrostatic masses per layer (walls: rho0, their density follows the wall pass).
    g = abs(float(config["physics"]["body_force"][1]))
    p_back = config["physics"]["background_pressure"]
    vol = lattice_volume(dx)
    m = np.empty(n_total)
    for ph, y_top in ((lower, ys), (upper, top)):
        c = config["phases"][ph]
        of_phase = phase == ph
        p = p_back + c["density"] * g * (y_top - y[of_phase & fluid])
        m[of_phase] = c["density"] * vol
        m[of_phase & fluid] = vol * np.array(
            [tait_density(q, c["density"], c["sound_speed"], c["gamma"], p_back) for q in p]
        )
    # The mid-line reaches two supports beyond the periodic sides (kernels/visibility.py).
    reach = 2.0 * SUPPORT_RADIUS * dx
    lip_body = WallBody(((-reach, ys + 0.5 * e), (width + reach, ys + 0.5 * e)), e)
    parts = {
        "x": x, "y": y, "u": u, "v": np.zeros(n_total), "m": m, "kind": kind, "phase": phase,
        "body": body, "side": side, "u_wall": np.zeros(n_total), "v_wall": np.zeros(n_total),
    }  # fmt: skip
    models = [*common_models(config, dx, walls=True), SidedWalls((lip_body,))]
    return SceneSetup(
        parts, domain, dx, models,
        info={"separator": (ys, ys + e), "height": top, "g": g,
              "lower_phase": lower, "upper_phase": upper},
    )  # fmt: skip
