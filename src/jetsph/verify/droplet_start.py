"""The start of a droplet in a stream (`droplet_in_stream`): particles on rings about the
droplet's centre, and the air's masses that put the potential flow's Bernoulli pressure
into Eq. 6.

Why rings: on the square lattice a circle is a staircase of 1 dx steps, and the air that
slides past it at up to twice the stream speed runs into its corners; within 25 steps the
liquid particles there were 6 % off rho0 in number density (measured at 96 across), a
start artefact and not the stream's. On rings the droplet's outline is the circle itself,
so the air slides along it (1 % at the same step). The rings reach the largest circle
inside the periodic box; the lattice fills the corners beyond.

Why the Bernoulli pressure: the potential flow past the droplet is the steady inviscid
state only with its pressure p = p_inf + rho_g (U^2 - |u|^2) / 2 (6 kPa lower than far away
at the droplet's sides, 2 kPa higher at its front); started at a uniform pressure, the
stream first has to build it acoustically (R / c_g, about 60 steps), and meanwhile the air
at the sides is not turned along the droplet.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from scipy.spatial import cKDTree

from ..kernels.eos import tait_density
from ..kernels.quintic import SUPPORT_RADIUS, w_value
from ..scene_setup import SceneSetup

_W = np.vectorize(w_value, otypes=[float])


def ring_positions(
    centre: tuple[float, float], box: float, dx: float, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """Points on rings of radius (k + 1/2) dx about `centre` with round(2 pi r / dx) points
    each (each at a random angular offset, so that no radial lines of points form), out to
    the largest ring inside the periodic square of side `box`, then the square lattice
    beyond one spacing past it."""
    rng = np.random.default_rng(seed)
    cx, cy = centre
    xs, ys = [], []
    k = 0
    while (k + 1.5) * dx < 0.5 * box:
        r = (k + 0.5) * dx
        n = max(1, round(2.0 * math.pi * r / dx))
        a = rng.uniform(0.0, 2.0 * math.pi) + 2.0 * math.pi * np.arange(n) / n
        xs.append(cx + r * np.cos(a))
        ys.append(cy + r * np.sin(a))
        k += 1
    g = (np.arange(round(box / dx)) + 0.5) * dx
    lx, ly = (a.ravel() for a in np.meshgrid(g, g))
    beyond = np.hypot(lx - cx, ly - cy) > k * dx
    return np.concatenate([*xs, lx[beyond]]), np.concatenate([*ys, ly[beyond]])


def number_density(x: np.ndarray, y: np.ndarray, box: float, dx: float) -> np.ndarray:
    """sum_b W_ab (h = dx) of every point of a periodic square of side `box`, itself
    included: 1 / V_a of Eq. 6."""
    pts = np.c_[x % box, y % box]
    pairs = cKDTree(pts, boxsize=box).query_pairs(SUPPORT_RADIUS * dx, output_type="ndarray")
    d = pts[pairs[:, 0]] - pts[pairs[:, 1]]
    d -= box * np.round(d / box)
    w = _W(np.hypot(d[:, 0], d[:, 1]) / dx, 1.0 / (dx * dx))
    total = np.full(len(x), w_value(0.0, 1.0 / (dx * dx)))
    np.add.at(total, pairs[:, 0], w)
    np.add.at(total, pairs[:, 1], w)
    return total


def ring_start(setup: SceneSetup, config: Mapping) -> None:
    """Replace the static-droplet scene's lattice by `ring_positions` about its droplet, in
    place: inside the radius the droplet's phase, outside the other; masses rho0 / sum W
    (Eq. 6 gives rho0 at the start), the droplet's times the scene's Laplace-pressure
    density ratio. Other fields take the scene's first particle's values (at rest)."""
    p, info, dx = setup.particles, setup.info, setup.dx
    (cx, cy), radius = info["centre"], info["radius"]
    box = setup.domain.hi[0] - setup.domain.lo[0]
    inside, outside = info["droplet_phase"], int(p["phase"][p["phase"] != info["droplet_phase"]][0])
    x, y = ring_positions((cx, cy), box, dx)
    drop = np.hypot(x - cx, y - cy) < radius
    rho0 = np.array([ph["density"] for ph in config["phases"]])
    # the scene's droplet masses carry its Laplace pressure (static_droplet's initial_pressure)
    laplace = p["m"][p["phase"] == inside][0] / (
        rho0[inside] * p["m"][p["phase"] == outside][0] / rho0[outside]
    )
    fields = {key: np.repeat(arr[:1], len(x), axis=0) for key, arr in p.items()}
    fields["x"], fields["y"] = x, y
    fields["phase"] = np.where(drop, inside, outside).astype(p["phase"].dtype)
    fields["m"] = rho0[fields["phase"]] / number_density(x, y, box, dx)
    fields["m"][drop] *= laplace
    p.clear()
    p.update(fields)
    info["droplet_particles"] = int(drop.sum())


def bernoulli_masses(
    m: np.ndarray, speed2: np.ndarray, stream: float, phase: Mapping, p_back: float
) -> np.ndarray:
    """Masses m of a phase at rest scaled so that Eq. 6 and 9 give the pressure of the steady
    stream p_back + rho0 (stream^2 - |u|^2) / 2 (speed2 = |u|^2) on the same positions."""
    rho0, c, gamma = phase["density"], phase["sound_speed"], phase["gamma"]
    p = p_back + 0.5 * rho0 * (stream * stream - speed2)
    return m * np.array([tait_density(q, rho0, c, gamma, p_back) for q in p]) / rho0
