"""Planar Kelvin-Helmholtz shear layer in a periodic box of one wavelength.

A band of `layer_phase` (the middle half of the box height, moving at +dU/2) between
`ambient_phase` (moving at -dU/2), so the periodic box holds two interfaces, one wavelength
apart (their coupling is e^{-2 pi} = 0.2 %). Each interface gets the divergence-free
velocity perturbation of a vortex-sheet mode,
  v' = A dU sin(k x) e^{-k |y - y_i|},  u' = -sign(y - y_i) A dU cos(k x) e^{-k |y - y_i|},
with the same sign on both (a sinuous mode), and optionally a displacement of the interfaces
and a uniform velocity that advects the whole pattern (a known answer for probes). Linear
inviscid theory with surface tension (Chandrasekhar 1961, Sec. 101) gives the growth rate s
of the interface and its velocity,
  s^2 = k^2 rho1 rho2 dU^2 / (rho1 + rho2)^2 - sigma k^3 / (rho1 + rho2),
unstable below the cut-off sigma_c = rho1 rho2 dU^2 / (k (rho1 + rho2))
(`exact_solutions.kelvin_helmholtz_growth_rate`, `kelvin_helmholtz_cutoff`). The mode is
advected at the density-weighted mean velocity (`kelvin_helmholtz_wave_velocity`): with
mean_velocity 0 that is 0 at density ratio 1 and nearly the heavy band's +dU/2 at 1000.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..config.typed import scene_parameters
from ..domain import Domain
from ..exact_solutions import (
    kelvin_helmholtz_cutoff,
    kelvin_helmholtz_growth_rate,
    kelvin_helmholtz_wave_velocity,
)
from ..scene_setup import SceneSetup
from .base import (
    LATTICE_SCHEMA,
    box_particles,
    common_models,
    lattice_volume,
    phase_named,
    stagger_rows,
    surface_tension_coefficient,
)

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["type", "particles_across"],
    "properties": {
        "type": {"const": "shear_layer"},
        "particles_across": {
            "type": "integer", "minimum": 8, "maximum": 10000,
            "description": "particles per wavelength (the box is 1 x 2 wavelengths)",
        },
        "wavelength": {
            "type": "number", "exclusiveMinimum": 0, "default": 1.0,
            "description": "wavelength of the perturbation = box width [m]",
        },
        "velocity_difference": {
            "type": "number", "minimum": 0, "default": 1.0,
            "description": "velocity jump dU across each interface [m/s], >= 0",
        },
        "amplitude": {
            "type": "number", "minimum": 0, "maximum": 0.1, "default": 0.01,
            "description": "perturbation velocity amplitude A in units of dU, 0 <= A <= 0.1",
        },
        "displacement": {
            "type": "number", "minimum": 0, "maximum": 0.1, "default": 0.0,
            "description": "interface displacement a sin(k x) in wavelengths, <= 0.1 (the"
            " particles are moved by the divergence-free field of the mode, phases kept)",
        },
        "mean_velocity": {
            "type": "number", "default": 0.0,
            "description": "uniform velocity added along x [m/s]: the pattern is advected",
        },
        "lattice": LATTICE_SCHEMA,
        "layer_phase": {"type": "string", "description": "phase of the middle band"},
        "ambient_phase": {"type": "string", "description": "phase outside the band"},
    },
}  # fmt: skip


def build(config: Mapping) -> SceneSetup:
    sc = scene_parameters(config)
    lam, n = float(sc.wavelength), int(sc.particles_across)
    du, amp = float(sc.velocity_difference), float(sc.amplitude)
    inner = phase_named(config, "layer_phase", 0)
    outer = phase_named(config, "ambient_phase", 1)
    dx = lam / n
    height = 2.0 * lam
    domain = Domain((0.0, 0.0), (lam, height), (True, True))
    parts = box_particles(domain, dx, 1.0, outer, {})
    x, y = parts["x"], parts["y"]
    staggered = sc.lattice == "staggered"
    if staggered:  # 2 n rows: the staggering is periodic in y too
        stagger_rows(x, y, np.ones(len(x), dtype=bool), dx, 0.0, 0.0, lam)
    interfaces = (0.5 * lam, 1.5 * lam)
    band = (y > interfaces[0]) & (y < interfaces[1])
    parts["phase"][band] = inner
    rho0 = np.array([ph["density"] for ph in config["phases"]])
    parts["m"] = rho0[parts["phase"]] * lattice_volume(dx, staggered)
    k = 2.0 * math.pi / lam
    u = np.where(band, 0.5 * du, -0.5 * du)
    v = np.zeros_like(x)
    for yi in interfaces:
        d = y - yi
        decay = amp * du * np.exp(-k * np.abs(d))
        v += decay * np.sin(k * x)
        u -= np.sign(d) * decay * np.cos(k * x)
    a = float(sc.displacement) * lam
    if a > 0:  # the divergence-free displacement of the same vortex-sheet mode
        decay = [a * np.exp(-k * np.abs(y - yi)) for yi in interfaces]
        sx = sum(
            -np.sign(y - yi) * d * np.cos(k * x) for yi, d in zip(interfaces, decay, strict=True)
        )
        sy = sum(d * np.sin(k * x) for d in decay)
        parts["x"], parts["y"] = (x + sx) % lam, (y + sy) % height
    mean = float(sc.mean_velocity)
    parts["u"], parts["v"] = u + mean, v
    sigma = surface_tension_coefficient(config, inner, outer)
    r1, r2 = rho0[inner], rho0[outer]
    return SceneSetup(
        parts, domain, dx, common_models(config, dx, walls=False, phases_present={inner, outer}),
        info={"wavenumber": k, "interfaces": interfaces, "sigma": sigma,
              "mean_velocity": mean,
              "growth_rate": kelvin_helmholtz_growth_rate(k, r1, r2, du, sigma),
              "sigma_cutoff": kelvin_helmholtz_cutoff(k, r1, r2, du), "velocity_difference": du,
              "wave_velocity": kelvin_helmholtz_wave_velocity(
                  r1, mean + 0.5 * du, r2, mean - 0.5 * du),
              "layer_phase": inner, "ambient_phase": outer},
    )  # fmt: skip
