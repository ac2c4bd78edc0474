"""What every scene returns, and the pieces scenes share: lattices, walls, common models."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..config import ConfigError
from ..config.typed import scene_parameters
from ..domain import Domain
from ..kernels.quintic import SUPPORT_RADIUS, w_value
from ..models import (
    AdamiWalls,
    ArtificialViscosity,
    BalsaraSwitch,
    BodyForce,
    ContinuityDensity,
    CrossViscosity,
    CylindricalViscosity,
    HyperViscosity,
    Model,
    NewtonianViscosity,
    ParticleShifting,
    RadialVelocityCorrection,
    RiemannReconstruction,
    SliceCurvature,
    SurfaceTensionCSF,
    TaitEOS,
    TransportVelocity,
    VelocityDamping,
)
from ..particles import FLUID, WALL_FREE_SLIP, WALL_NO_SLIP
from ..phases import PhaseTable, is_cross_phase, zero_shear_viscosity
from ..regularisation import hyperviscosity_coefficients, shifted_phases

WALL_KINDS = {"no-slip": WALL_NO_SLIP, "free-slip": WALL_FREE_SLIP}
WALL_LAYERS = int(SUPPORT_RADIUS)  # wall depth = kernel support (h = dx)
BYTES_PER_PARTICLE = 400  # measured peak: 376 B (jetsph bench), with margin


@dataclass(frozen=True)
class Wall:
    """A wall on one side of the box: 'no-slip' or 'free-slip', moving at `velocity`."""

    kind: str = "no-slip"
    velocity: tuple[float, float] = (0.0, 0.0)


def phase_index(config: Mapping) -> int:
    """Index of the phase the scene fills with (scene.phase, default the first phase)."""
    names = [ph["name"] for ph in config["phases"]]
    return names.index(scene_parameters(config).phase or names[0])


def phase_named(config: Mapping, key: str, default: int) -> int:
    """Index of the phase named by scene[key] (default: phases[default]), checked."""
    names = [ph["name"] for ph in config["phases"]]
    name = getattr(scene_parameters(config), key) or names[min(default, len(names) - 1)]
    if name not in names:
        raise ConfigError(f"scene.{key}: {name!r} is not a defined phase; allowed: {names}")
    return names.index(name)


def inner_and_ambient(config: Mapping, inner_key: str, what: str) -> tuple[int, int]:
    """Indices of the phase named by scene[inner_key] (default: the first) and of
    scene.ambient_phase around it (default: the second); they must differ."""
    inside = phase_named(config, inner_key, 0)
    outside = phase_named(config, "ambient_phase", 1)
    if inside == outside:
        raise ConfigError(
            f"scene.ambient_phase: the {what} and the ambient phase must differ; allowed: any"
            f" phase but {config['phases'][inside]['name']!r}"
        )
    return inside, outside


def has_interface(config: Mapping, present: set[int]) -> bool:
    """True when some surface-tension pair has both of its phases among `present`."""
    names = [ph["name"] for ph in config["phases"]]
    return any(
        {names.index(a), names.index(b)} <= present
        for a, b in (pair["phases"] for pair in config["physics"]["surface_tension"])
    )


def surface_tension_coefficient(config: Mapping, a: int, b: int) -> float:
    """sigma of the surface-tension pair of phases a and b (0 when they have none)."""
    names = {config["phases"][a]["name"], config["phases"][b]["name"]}
    pairs = config["physics"]["surface_tension"]
    return next((p["coefficient"] for p in pairs if set(p["phases"]) == names), 0.0)


# physics.wall_pressure 'auto': walls whose density follows Eq. 6 where the phases present span
# at least this density ratio (a light phase can then lie between a wall and a heavy one).
SUMMATION_WALL_RATIO = 10.0


def wall_pressure(config: Mapping, phases_present: set[int] | None = None) -> str:
    """physics.wall_pressure, with 'auto' resolved: 'summation' where the densities of the
    phases present (default: all) span SUMMATION_WALL_RATIO or more, else 'extrapolated'.
    The extrapolated wall lets the gas between a wall and a liquid break through the wall
    (`wall_gas_layer`, docs/numerics.md); one phase, or phases of like density, keep it."""
    chosen = config["physics"]["wall_pressure"]
    if chosen != "auto":
        return chosen
    present = phases_present if phases_present is not None else range(len(config["phases"]))
    rho = [config["phases"][i]["density"] for i in present]
    return "summation" if max(rho) >= SUMMATION_WALL_RATIO * min(rho) else "extrapolated"


def common_models(
    config: Mapping, dx: float, walls: bool, phases_present: set[int] | None = None
) -> list[Model]:
    """EOS always; viscosity when a phase is viscous (Cross per particle when a phase is
    Cross); body force; walls when present; surface tension when a surface-tension pair has
    both phases in the scene; the 2D-slice corrections that physics.slice_corrections
    enables (Eq. 14 only with an interface in the scene); the hyperviscosity and shifting
    of the phases that physics selects at spacing dx (regularisation.py)."""
    physics = config["physics"]
    models: list[Model] = [TaitEOS(physics["pressure_operator"], physics["riemann_dissipation"])]
    if physics["density"] == "continuity":
        if len(config["phases"]) > 1:
            raise ConfigError(
                f"physics.density: continuity is implemented for one phase, the config has"
                f" {len(config['phases'])}; allowed here: summation"
            )
        models.append(ContinuityDensity(physics["density_diffusion"]))
    if any(zero_shear_viscosity(ph) > 0 for ph in config["phases"]):
        present = phases_present if phases_present is not None else range(len(config["phases"]))
        interface = physics["interface_viscosity"] if len(set(present)) > 1 else "eq10"
        models.append(NewtonianViscosity(physics["viscous_operator"], interface))
    if any(is_cross_phase(ph) for ph in config["phases"]):
        models.append(CrossViscosity())
    models.append(BodyForce(tuple(physics["body_force"]), physics["body_force_ramp"]))
    if walls:
        models.append(AdamiWalls(wall_pressure(config, phases_present)))
    if physics["riemann_reconstruction"]:
        if physics["riemann_dissipation"] == "none":
            raise ConfigError(
                "physics.riemann_reconstruction: reconstructs the states of the Riemann"
                " dissipation, which is off; set physics.riemann_dissipation to one of:"
                " limited, full"
            )
        models.append(RiemannReconstruction())
    table = PhaseTable.from_config(config["phases"])
    shifted = shifted_phases(config, table, dx)
    if shifted.any():
        shifting = physics["shifting"]
        models.append(
            ParticleShifting(
                shifting["coefficient"], shifting["max_shift"], tuple(shifted),
                reynolds_switch=shifting["enabled"] == "auto",
            )
        )  # fmt: skip
    transport = physics["transport_velocity"]
    if transport["enabled"]:
        models.append(TransportVelocity(transport_pressure(config)))
    if physics["artificial_viscosity_switch"] != "none" and physics["artificial_viscosity"] == 0:
        raise ConfigError(
            "physics.artificial_viscosity_switch: switches the artificial viscosity, which is"
            " off; set physics.artificial_viscosity > 0 or the switch to: none"
        )
    if physics["artificial_viscosity"] > 0:
        models.append(ArtificialViscosity(physics["artificial_viscosity"]))
        if physics["artificial_viscosity_switch"] == "balsara":
            models.append(BalsaraSwitch())
    explicit = physics["hyperviscosity"] != "auto" and physics["hyperviscosity"] > 0
    if explicit and not any(zero_shear_viscosity(ph) > 0 for ph in config["phases"]):
        raise ConfigError(
            "physics.hyperviscosity: scales with the phases' viscosity, and no phase is"
            " viscous; set it to 0, auto or give a phase a viscosity > 0"
        )
    coefficients = hyperviscosity_coefficients(config, table, dx)
    if coefficients.any():
        models.append(
            HyperViscosity(tuple(coefficients), reynolds_switch=physics["hyperviscosity"] == "auto")
        )
    relaxation = physics["relaxation"]
    if relaxation["duration"] > 0:
        models.append(VelocityDamping(relaxation["duration"], relaxation["timescale"]))
    interface = bool(phases_present) and has_interface(config, phases_present)
    if interface:
        models.append(SurfaceTensionCSF())
    names = [ph["name"] for ph in config["phases"]]
    models.extend(slice_models(physics["slice_corrections"], interface, names))
    return models


def transport_pressure(config: Mapping) -> float:
    """Background pressure of the transport velocity: physics.transport_velocity's
    background_pressure when given, else the largest Tait stiffness rho0 c^2 / gamma of the
    phases (Adami, Hu & Adams 2013 take p_b = p_0, the stiffness of their equation of
    state; with one stiffness for all phases it is the same for each)."""
    given = config["physics"]["transport_velocity"].get("background_pressure")
    if given is not None:
        return float(given)
    return max(ph["density"] * ph["sound_speed"] ** 2 / ph["gamma"] for ph in config["phases"])


def slice_models(block: Mapping, interface: bool, names: Sequence[str]) -> list[Model]:
    """The corrections of a 2D slice of a round jet (Eq. 14, 15, 16) that `block` enables;
    L_c = 6 D_l / sqrt(M) when both are given (Lasheras et al. 1998, the paper's ref. 24)."""
    models: list[Model] = []
    curvature = block["curvature"]
    if curvature["enabled"] and interface:
        length = math.inf
        if "jet_diameter" in curvature:
            length = 6.0 * curvature["jet_diameter"] / math.sqrt(curvature["momentum_flux_ratio"])
        models.append(SliceCurvature(length))
    if block["cylindrical_viscosity"]["enabled"]:
        models.append(CylindricalViscosity())
    radial = block["radial_velocity"]
    if radial["enabled"]:
        converging = radial["converging"]
        if "phases" not in radial:
            models.append(RadialVelocityCorrection(converging=converging))
        else:
            unknown = sorted(set(radial["phases"]) - set(names))
            if unknown:
                raise ConfigError(
                    f"physics.slice_corrections.radial_velocity.phases: unknown phase(s)"
                    f" {unknown}; allowed: {list(names)}"
                )
            phases = tuple(names.index(n) for n in radial["phases"])
            models.append(RadialVelocityCorrection(phases, converging))
    return models


def lattice_volume(dx: float, staggered: bool = False) -> float:
    """Volume of Eq. 6 of a particle inside a square lattice of spacing dx = h:
    1 / sum_b W_ab, which differs from dx^2 by 6e-5 (the lattice quadrature of W). Masses
    rho0 * lattice_volume make the initial lattice exactly rho0, i.e. p = p_back.
    `staggered`: the lattice whose every other row is moved along by dx / 2 (stagger_rows)."""
    reach = int(SUPPORT_RADIUS) + 1
    i = np.arange(-reach, reach + 1)
    ix, iy = np.meshgrid(i, i)
    shift = 0.5 * (iy % 2) if staggered else 0.0
    r = np.hypot(ix + shift, iy).ravel() * dx
    inv_h = 1.0 / dx
    return 1.0 / sum(w_value(q * inv_h, inv_h * inv_h) for q in r)


# scene.lattice of the scenes that offer a staggered start (stratified_layer, shear_layer)
LATTICE_SCHEMA = {
    "enum": ["square", "staggered"], "default": "square",
    "description": "start lattice of the particles: 'square', or 'staggered' (every other row"
    " moved along by dx / 2): without a damper a square lattice under positive pressure"
    " rearranges into the staggered one, its rows sliding by dx / 2 (docs/numerics.md)",
}  # fmt: skip


def stagger_rows(
    x: np.ndarray, y: np.ndarray, mask: np.ndarray, dx: float, y0: float, x0: float, width: float
) -> None:
    """Move the particles `mask` marks on every other row of a lattice (rows at y0 + (j + 1/2)
    dx, odd j) along by dx / 2, wrapped into the periodic [x0, x0 + width): a lattice of the
    same number density whose rows are staggered."""
    row = np.round((y - y0) / dx - 0.5).astype(np.int64)
    odd = mask & (row % 2 == 1)
    x[odd] = x0 + np.mod(x[odd] + 0.5 * dx - x0, width)


def physical_memory() -> int | None:
    """Bytes of physical memory of this machine (None where the OS does not say)."""
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def lattice(lo: tuple[float, float], hi: tuple[float, float], dx: float) -> np.ndarray:
    """Cell-centred square lattice filling [lo, hi] (points at lo + (i + 1/2) dx).

    A scene too large for this machine is refused before anything is allocated.
    """
    nx = int(round((hi[0] - lo[0]) / dx))
    ny = int(round((hi[1] - lo[1]) / dx))
    memory = physical_memory()
    if memory is not None and nx * ny * BYTES_PER_PARTICLE > memory:
        raise ConfigError(
            f"scene: {nx} x {ny} = {nx * ny:.3g} particles need about"
            f" {nx * ny * BYTES_PER_PARTICLE / 2**30:.1f} GiB ({BYTES_PER_PARTICLE} B each),"
            f" more than the {memory / 2**30:.1f} GiB of this machine; allowed: fewer"
            " particles (particles_across, the box size)"
        )
    xs = lo[0] + (np.arange(nx) + 0.5) * dx
    ys = lo[1] + (np.arange(ny) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys)
    return np.column_stack([X.ravel(), Y.ravel()])


def box_particles(
    domain: Domain,
    dx: float,
    rho0: float,
    phase: int,
    walls: Mapping[str, Wall],
) -> dict[str, np.ndarray]:
    """Fluid lattice in the box and WALL_LAYERS of wall particles on its non-periodic sides.

    `walls` maps 'left', 'right', 'bottom', 'top' to a Wall for each non-periodic side.
    Corner particles belong to the bottom and top walls. Masses are rho0 lattice_volume(dx).
    """
    depth = WALL_LAYERS * dx
    lo = [domain.lo[a] - (0.0 if domain.periodic[a] else depth) for a in range(2)]
    hi = [domain.hi[a] + (0.0 if domain.periodic[a] else depth) for a in range(2)]
    pts = lattice(tuple(lo), tuple(hi), dx)
    x, y = pts[:, 0], pts[:, 1]
    below, above = y < domain.lo[1], y > domain.hi[1]
    left, right = x < domain.lo[0], x > domain.hi[0]
    n = len(x)
    kind = np.full(n, FLUID, dtype=np.int8)
    u_wall = np.zeros(n)
    v_wall = np.zeros(n)
    for side, mask in (
        ("left", left & ~below & ~above),
        ("right", right & ~below & ~above),
        ("bottom", below),
        ("top", above),
    ):
        if not mask.any():
            continue
        wall = walls[side]
        kind[mask] = WALL_KINDS[wall.kind]
        u_wall[mask], v_wall[mask] = wall.velocity
    out = {
        "x": x.copy(),
        "y": y.copy(),
        "m": np.full(n, rho0 * lattice_volume(dx)),
        "kind": kind,
        "phase": np.full(n, phase, dtype=np.int8),
    }
    if (kind != FLUID).any():
        out["u_wall"] = u_wall
        out["v_wall"] = v_wall
    return out


def sided_wall_layers(
    start: tuple[float, float], end: tuple[float, float], thickness: float, dx: float
) -> dict[str, np.ndarray]:
    """Wall particles of a straight thin wall (a lip) from `start` to `end`, its mid-line, of
    `thickness`: on each side WALL_LAYERS layers (the support) inside the wall as seen from
    that side, the first half a spacing behind its surface, at (i + 1/2) dx along it. For a
    lip thinner than two supports the layers of the two sides overlap each other and the
    fluid beyond in space; each serves its own side only (models.SidedWalls). Returns
    x, y and side (+1: the left of start -> end, -1: the right)."""
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    length = float(np.hypot(*(b - a)))
    t = (b - a) / length
    n = np.array([-t[1], t[0]])
    along = (np.arange(round(length / dx)) + 0.5) * dx
    depth = (np.arange(WALL_LAYERS) + 0.5) * dx
    x, y, side = [], [], []
    for s in (1, -1):
        offset = s * (0.5 * thickness - depth)
        pts = a + along[:, None, None] * t + offset[None, :, None] * n
        x.append(pts[..., 0].ravel())
        y.append(pts[..., 1].ravel())
        side.append(np.full(pts.shape[0] * pts.shape[1], s, dtype=np.int8))
    return {"x": np.concatenate(x), "y": np.concatenate(y), "side": np.concatenate(side)}


WALL_SCHEMA = {
    "type": "string",
    "enum": sorted(WALL_KINDS),
    "description": "wall boundary: no-slip or free-slip (Adami, Hu & Adams 2012)",
}
PHASE_SCHEMA = {"type": "string", "description": "name of the phase that fills the scene"}
INFLOW_SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["mean_velocity"],
    "description": "inflow buffer (docs/numerics.md, 'Open boundaries')",
    "properties": {
        "profile": {
            "type": "string", "enum": ["parabolic", "power_law", "uniform"],
            "default": "parabolic",
            "description": "velocity profile across the inlet between its walls: laminar"
            " parabolic, turbulent mean power law (1/n law), or uniform",
        },
        "mean_velocity": {
            "type": "number", "exclusiveMinimum": 0,
            "description": "mean velocity U over the inlet [m/s] (flow rate U x width)",
        },
        "exponent": {
            "type": "number", "minimum": 1, "maximum": 20, "default": 7.0,
            "description": "n of the power-law profile (7: the 1/7 law)",
        },
    },
}  # fmt: skip
OUTFLOW_SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "description": "outflow buffer (docs/numerics.md, 'Open boundaries')",
    "properties": {
        "pressure": {
            "type": "number",
            "description": "pressure prescribed at the outlet [Pa] (default:"
            " physics.background_pressure)",
        },
    },
}
