"""A plane channel between no-slip walls at y = 0 and y = width, fed at x = 0 by an inflow
buffer with a prescribed profile and flow rate and drained at x = length by an outflow
buffer at a prescribed pressure (docs/numerics.md, "Open boundaries").

With the parabolic profile the steady flow is plane Poiseuille flow of mean velocity U,
u = 6 U eta (1 - eta), eta = y / width, and the pressure falls linearly by
dp/dx = -12 mu U / width^2. The run starts from that state: the velocity of every particle
from the profile and its mass such that its summation density (Eq. 6) is the density of
the phase at the local pressure (inverse of Eq. 9), so that what the verification measures
is whether the open boundaries keep the steady flow steady. The inflow's particles have the
mass of the inlet pressure, so that its lattice has the density of the fluid it enters.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..config import ConfigError
from ..config.typed import scene_parameters
from ..domain import Domain
from ..exact_solutions import plane_poiseuille
from ..kernels.eos import tait_density
from ..kernels.quintic import SUPPORT_RADIUS
from ..models import InflowBuffer, OutflowBuffer
from ..open_boundaries import initial_buffer, profile_shape
from ..particles import FLUID
from ..phases import zero_shear_viscosity
from ..scene_setup import SceneSetup
from .base import (
    INFLOW_SCHEMA,
    OUTFLOW_SCHEMA,
    PHASE_SCHEMA,
    WALL_KINDS,
    WALL_LAYERS,
    common_models,
    lattice,
    lattice_volume,
    phase_index,
)

MIN_LENGTH = 4 * SUPPORT_RADIUS  # in spacings: the two buffers' ghost points stay apart
MACH_FACTOR = 10.0  # c >= 10 max|u|: density variations below 1 % (docs/numerics.md)

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["type", "width", "length", "particles_across", "inflow"],
    "properties": {
        "type": {"const": "open_channel"},
        "width": {
            "type": "number", "exclusiveMinimum": 0,
            "description": "channel width H between the walls [m]",
        },
        "length": {
            "type": "number", "exclusiveMinimum": 0,
            "description": f"channel length L from the inlet to the outlet [m], at least"
            f" {MIN_LENGTH:g} particle spacings",
        },
        "particles_across": {
            "type": "integer", "minimum": 4, "maximum": 10000,
            "description": "fluid particles across the channel",
        },
        "phase": PHASE_SCHEMA,
        "inflow": INFLOW_SCHEMA,
        "outflow": {**OUTFLOW_SCHEMA, "default": {}},
    },
}  # fmt: skip


def poiseuille_gradient(mu: float, mean_velocity: float, width: float) -> float:
    """-dp/dx of plane Poiseuille flow of mean velocity U: 12 mu U / H^2."""
    return 12.0 * mu * mean_velocity / width**2


def build(config: Mapping) -> SceneSetup:
    sc = scene_parameters(config)
    H, L, n = float(sc.width), float(sc.length), int(sc.particles_across)
    dx = H / n
    if L / dx < MIN_LENGTH * (1 - 1e-9):
        raise ConfigError(
            f"scene.length: {L:g} m is {L / dx:.3g} spacings; allowed: at least"
            f" {MIN_LENGTH:g} spacings ({MIN_LENGTH * dx:g} m)"
        )
    ip = phase_index(config)
    ph = config["phases"][ip]
    p_back = float(config["physics"]["background_pressure"])
    p_out = float(sc.outflow.get("pressure", p_back))
    inflow = sc.inflow
    U = float(inflow["mean_velocity"])
    laminar = inflow["profile"] == "parabolic"
    peak = U * float(profile_shape(inflow["profile"], np.array([0.5]), inflow["exponent"])[0])
    if not ph["sound_speed"] >= MACH_FACTOR * peak:
        raise ConfigError(
            f"phases[{ip}].sound_speed: {ph['sound_speed']:g} m/s cannot carry the inflow's"
            f" centreline speed {peak:g} m/s in the weakly-compressible range; allowed: at"
            f" least {MACH_FACTOR:g} times it, >= {MACH_FACTOR * peak:g} m/s"
        )
    mu = zero_shear_viscosity(ph)
    G = poiseuille_gradient(mu, U, H) if laminar else 0.0

    def density(p):
        return np.array(
            [tait_density(q, ph["density"], ph["sound_speed"], ph["gamma"], p_back) for q in p]
        )

    depth = WALL_LAYERS * dx
    volume = lattice_volume(dx)
    p_in = p_out + G * L
    rho_in = float(density([p_in])[0])
    models = common_models(config, dx, walls=True)
    common = {"width": H, "depth": depth, "spacing": dx, "phase": ip}
    inlet = InflowBuffer(
        index=0, origin=(0.0, 0.0), normal=(1.0, 0.0), profile=inflow["profile"],
        exponent=float(inflow["exponent"]), mass_rate=rho_in * U * H, mass=rho_in * volume,
        **common,
    )  # fmt: skip
    outlet = OutflowBuffer(index=1, origin=(L, H), normal=(-1.0, 0.0), pressure=p_out, **common)
    models += [inlet, outlet]

    pts = lattice((-depth, -depth), (L + depth, H + depth), dx)
    x, y = pts[:, 0], pts[:, 1]
    wall = (y < 0.0) | (y > H)
    fluid = ~wall & (x > 0.0) & (x < L)
    parts = {
        "x": np.concatenate([x[wall], x[fluid]]),
        "y": np.concatenate([y[wall], y[fluid]]),
    }
    nw, nf = int(wall.sum()), int(fluid.sum())
    profile = profile_shape(inflow["profile"], parts["y"][nw:] / H, inflow["exponent"]) * U
    parts["u"] = np.concatenate([np.zeros(nw), profile])
    parts["v"] = np.zeros(nw + nf)
    parts["m"] = np.concatenate(
        [np.full(nw, ph["density"] * volume), density(p_out + G * (L - parts["x"][nw:])) * volume]
    )
    parts["kind"] = np.concatenate(
        [np.full(nw, WALL_KINDS["no-slip"], dtype=np.int8), np.full(nf, FLUID, dtype=np.int8)]
    )
    parts["buffer"] = np.full(nw + nf, -1, dtype=np.int8)
    # Buffers: the inflow's at its row speeds, the outflow's with the profile and the masses
    # of the pressure the linear profile continues to.
    ins = initial_buffer(inlet)
    outs = initial_buffer(outlet)
    outs["u"] = profile_shape(inflow["profile"], outs["y"] / H, inflow["exponent"]) * U
    outs["m"] = density(p_out + G * (L - outs["x"])) * volume
    for buf in (ins, outs):
        for k in ("x", "y", "u", "v", "m", "kind", "buffer"):
            parts[k] = np.concatenate([parts[k], buf[k]])
    N = len(parts["x"])
    parts["phase"] = np.full(N, ip, dtype=np.int8)
    parts["u_wall"] = np.zeros(N)
    parts["v_wall"] = np.zeros(N)
    domain = Domain((0.0, 0.0), (L, H), (False, False), margin=depth)
    setup = SceneSetup(parts, domain, dx, models)
    if laminar:
        setup.exact = lambda x, y, t: plane_poiseuille(y, H, U)
    setup.info = {
        "mean_velocity": U, "pressure_gradient": G, "mass_rate": inlet.mass_rate,
        "inlet_pressure": p_in, "outlet_pressure": p_out, "length": L, "width": H,
        "reynolds": ph["density"] * U * H / mu if mu > 0 else np.inf,
    }  # fmt: skip
    return setup
