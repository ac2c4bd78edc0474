"""The twin-fluid atomizer (paper Fig. 1 and 5): a liquid jet sheared by a coaxial gas
stream from its annulus, discharging into a cavity with slip side walls, an entrainment
co-flow and a pressure outlet. Geometry and layout in atomizer/geometry.py, cases A-E in
atomizer/cases.yaml (`jetsph info CASE`).

Inlets and outlet are inflow and outflow buffers (open_boundaries.py): the liquid laminar,
the gas the power-law turbulent mean profile, the co-flow uniform, each at its flow rate; the
outlet at the background pressure (+ outlet_pressure). Start: the cavity full of gas at
rest, the liquid duct primed with its inflow profile; by default the gas annulus at rest too
and the gas inflows ramped up from rest over 10 acoustic crossings (scene.inflow_ramp: an
impulsive start sends a compression of rho c U into the cavity that the pressure outlet
reflects as a rarefaction of the same size, ten times the background pressure), or with
inflow_ramp 0 the annulus primed with its inflow profile. The liquid is not ramped: its
column meets only the light gas at the exit, and a ramp over the gas's acoustic time would
be about one of the liquid's own (c_l = c_g sqrt(rho_g/rho_l)). Physics: the
liquid (Newtonian or Cross, Eq. 1) with surface tension, the 2D-slice corrections of
Eq. 14-16 with L_c = 6 D_l/sqrt(M) from the scene's velocities and the phases' densities,
the core's default formulation.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..atomizer import geometry as geo
from ..atomizer.numbers import (
    LAMINAR_PEAK,
    momentum_flux_ratio,
    potential_core_length,
    power_law_peak,
)
from ..config import ConfigError
from ..domain import Domain
from ..models import InflowBuffer, OutflowBuffer, SidedWalls, SliceCurvature, WallBody
from ..open_boundaries import BUFFER_KIND, initial_buffer, profile_shape
from ..particles import FLUID, WALL_FREE_SLIP, WALL_NO_SLIP
from ..probe_sampler import probe_points
from ..scene_setup import SceneSetup
from .base import (
    BYTES_PER_PARTICLE,
    WALL_LAYERS,
    common_models,
    lattice_volume,
    phase_named,
    physical_memory,
    sided_wall_layers,
)

_LENGTH = {"type": "number", "exclusiveMinimum": 0}
_DESCRIPTIONS = {
    "liquid_diameter": "liquid duct diameter D_l [m]",
    "separator_thickness": "separator (lip) thickness e_s between liquid and gas [m]",
    "gas_height": "gas annulus height H_g [m]",
    "liquid_duct_length": "liquid duct length upstream of the exit [m] (paper: 1 D_l)",
    "gas_duct_length": "gas duct length upstream of the exit [m] (paper: 6 D_l)",
    "nozzle_wall": "nozzle wall thickness outside the annulus [m]",
    "tip_land": "flat face of the nozzle tip at the exit, outside the annulus [m]",
    "nozzle_protrusion": "nozzle tip downstream of the cavity's back wall [m]",
    "cavity_length": "cavity length from its back wall to the outlet [m]",
    "cavity_height": "cavity half-height at its back wall [m]",
    "coflow_height": "co-flow slit height H_e on each side [m]",
}
SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["type", "spacing", "liquid_velocity", "gas_velocity"],
    "properties": {
        "type": {"const": "atomizer"},
        "spacing": {**_LENGTH, "description": "particle spacing dx = h [m]"},
        **{k: {**_LENGTH, "default": geo.PAPER_GEOMETRY[k], "description": d}
           for k, d in _DESCRIPTIONS.items()},
        "chamfer_angle": {
            "type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 90,
            "default": geo.PAPER_GEOMETRY["chamfer_angle"],
            "description": "chamfer of the nozzle tip from the axis [deg], 0 < angle < 90",
        },
        "cavity_half_angle": {
            "type": "number", "minimum": 0, "exclusiveMaximum": 60,
            "default": geo.PAPER_GEOMETRY["cavity_half_angle"],
            "description": "opening half-angle of the cavity's slip side walls [deg]"
            " (the paper: larger than the jet's 15)",
        },
        "liquid_velocity": {
            "type": "number", "exclusiveMinimum": 0,
            "description": "bulk liquid velocity U_l [m/s] (laminar inflow profile)",
        },
        "gas_velocity": {
            "type": "number", "exclusiveMinimum": 0,
            "description": "bulk gas velocity U_g [m/s] (power-law turbulent mean profile)",
        },
        "coflow_velocity": {
            "type": "number", "minimum": 0, "default": 10.0,
            "description": "entrainment co-flow velocity u_e through the slits [m/s]",
        },
        "gas_profile_exponent": {
            "type": "number", "minimum": 1, "maximum": 20, "default": 7.0,
            "description": "n of the gas inlet's power-law mean profile (7: the 1/7 law)",
        },
        "outlet_pressure": {
            "type": "number", "default": 0.0,
            "description": "outlet pressure above the background pressure [Pa] (the ambient"
            " pressure of a case enters through the gas density)",
        },
        "inflow_ramp": {
            "type": "number", "minimum": 0, "default": 10.0,
            "description": "start of the gas inflows (annulus and co-flow) from rest, ramped"
            " (models.ramp_factor) over this many acoustic crossings of the gas from its"
            " inlet to the outlet, (gas_duct_length + x_out) / c_gas; 0: an impulsive start"
            " with the annulus primed (the liquid duct is primed either way)"
            " (see docs/numerics.md, 'The atomizer')",
        },
        "outlet_backflow": {
            "type": "boolean", "default": False,
            "description": "let gas flow in through the outlet where the jet's entrainment"
            " draws it (the buffer refilled at its end); false: the outlet's buffer is held"
            " where the fluid would flow in (see docs/numerics.md, 'The atomizer')",
        },
        "separator": {
            "type": "string", "enum": ["rows", "sided"], "default": "rows",
            "description": "separator walls: 'rows' fill its thickness (phases apart where it"
            " is 2 spacings or more), 'sided' walls with sides (models.SidedWalls; see"
            " docs/numerics.md, 'The atomizer', for why rows are the default)",
        },
        "liquid_phase": {"type": "string", "description": "phase of the liquid (default: first)"},
        "gas_phase": {"type": "string", "description": "phase of the gas (default: second)"},
    },
}  # fmt: skip

SOUND_SPEED_FACTOR = 10.0  # c >= 10 u_max (the weakly-compressible rule)


def phases_of(config: Mapping) -> tuple[int, int]:
    """Indices of the liquid and the gas phase; they must differ."""
    liquid = phase_named(config, "liquid_phase", 0)
    gas = phase_named(config, "gas_phase", 1)
    if liquid == gas:
        raise ConfigError(
            "scene.gas_phase: the liquid and the gas must be different phases; allowed: any"
            f" phase but {config['phases'][liquid]['name']!r}"
        )
    return liquid, gas


def check_sound_speeds(config: Mapping, liquid: int, gas: int) -> None:
    """Each phase's sound speed carries its inflow: c >= 10 x the inflow's peak speed."""
    sc = config["scene"]
    peaks = {
        liquid: (LAMINAR_PEAK * sc["liquid_velocity"], "scene.liquid_velocity"),
        gas: max(
            (power_law_peak(sc["gas_profile_exponent"]) * sc["gas_velocity"],
             "scene.gas_velocity"),
            (sc["coflow_velocity"], "scene.coflow_velocity"),
        ),
    }  # fmt: skip
    for index, (peak, source) in peaks.items():
        c = config["phases"][index]["sound_speed"]
        if c < SOUND_SPEED_FACTOR * peak:
            raise ConfigError(
                f"phases[{index}].sound_speed: {c:g} m/s cannot carry the inflow peak of"
                f" {peak:.4g} m/s ({source}); allowed: sound_speed >="
                f" {SOUND_SPEED_FACTOR * peak:.4g} m/s (c >= 10 u_max)"
            )


def check_probes(config: Mapping, g: geo.Geometry) -> None:
    """Every probe lies in the fluid (the ducts or the cavity)."""
    block = config.get("probes")
    if not block:
        return
    names, points = probe_points(block)
    region = geo.classify(g, points[:, 0], points[:, 1], 0.0)
    for name, (x, y), code in zip(names, points, region, strict=True):
        if code not in (geo.LIQUID, geo.GAS):
            region = geo.REGION_NAMES.get(int(code))
            where = f"in the {region}" if region else "outside the domain"
            raise ConfigError(
                f"probes: {name} at ({x:g}, {y:g}) m is {where}, not in the fluid;"
                f" allowed: points in the ducts or the cavity (x_out = {g.x_out:g} m)"
            )


def check_config(config: Mapping) -> tuple[geo.Geometry, int, int]:
    """Everything checked before any particle is made (ConfigError naming the field)."""
    sc = config["scene"]
    g = geo.Geometry.from_scene(sc)
    dx = float(sc["spacing"])
    g.check_spacing(dx)
    g.snapped(dx).check()
    n = g.estimated_particles(dx, WALL_LAYERS)
    memory = physical_memory()
    if memory is not None and n * BYTES_PER_PARTICLE > memory:
        raise ConfigError(
            f"scene.spacing: {dx:g} m makes up to {n:.3g} particles, about"
            f" {n * BYTES_PER_PARTICLE / 2**30:.1f} GiB, more than the"
            f" {memory / 2**30:.1f} GiB of this machine; allowed: a larger spacing"
        )
    liquid, gas = phases_of(config)
    check_sound_speeds(config, liquid, gas)
    check_probes(config, g)
    curvature = config["physics"]["slice_corrections"]["curvature"]
    for key in ("jet_diameter", "momentum_flux_ratio"):
        if key in curvature:
            raise ConfigError(
                f"physics.slice_corrections.curvature.{key}: the atomizer computes L_c ="
                " 6 D_l / sqrt(M) from its own diameter, velocities and densities; allowed:"
                " remove it"
            )
    return g, liquid, gas


def potential_core(config: Mapping, liquid: int, gas: int) -> tuple[float, float]:
    """(M, L_c) of the scene: Eq. 2 from its velocities and the phases' densities."""
    sc, ph = config["scene"], config["phases"]
    m = momentum_flux_ratio(
        ph[liquid]["density"], sc["liquid_velocity"], ph[gas]["density"], sc["gas_velocity"]
    )
    return m, potential_core_length(sc["liquid_diameter"], m)


def inflow_ramp(config: Mapping, g: geo.Geometry, gas: int) -> float:
    """The gas inflows' ramp [s]: scene.inflow_ramp acoustic crossings of the gas from its
    inlet to the outlet."""
    length = g.gas_duct_length + g.x_out
    return float(config["scene"]["inflow_ramp"]) * length / config["phases"][gas]["sound_speed"]


def particles(
    config: Mapping, lay: geo.Layout, liquid: int, gas: int, rows: bool = True
) -> dict[str, np.ndarray]:
    """SPH particles of a layout without its buffers: fluid, no-slip walls (ducts, nozzle,
    and the separator's rows unless `rows` is false), slip walls (cavity); the liquid duct
    primed with its inflow profile, the gas annulus too unless the gas inflows are ramped
    (then at rest)."""
    sc = config["scene"]
    g = lay.geometry
    keep = ~np.isin(lay.region, geo.BUFFER_REGIONS if rows else (*geo.BUFFER_REGIONS, geo.LIP))
    x, y, region = lay.x[keep], lay.y[keep], lay.region[keep]
    n = len(x)
    kind = np.full(n, FLUID, dtype=np.int8)
    kind[np.isin(region, (geo.NO_SLIP_WALL, geo.LIP))] = WALL_NO_SLIP
    kind[region == geo.SLIP_WALL] = WALL_FREE_SLIP
    served = region.copy()
    walls = kind != FLUID
    served[walls] = geo.nearest_fluid(lay, np.column_stack([x[walls], np.abs(y[walls])]))
    phase = np.where(served == geo.LIQUID, liquid, gas).astype(np.int8)
    u = np.zeros(n)
    duct = region == geo.LIQUID
    u[duct] = sc["liquid_velocity"] * profile_shape("parabolic", (y[duct] + g.r_l) / (2 * g.r_l))
    annulus = (region == geo.GAS) & (x < 0.0) & (np.abs(y) < g.r_g) & (sc["inflow_ramp"] == 0)
    u[annulus] = sc["gas_velocity"] * profile_shape(
        "power_law", (np.abs(y[annulus]) - g.r_i) / g.gas_height, sc["gas_profile_exponent"]
    )
    rho0 = np.array([ph["density"] for ph in config["phases"]])
    return {
        "x": x, "y": y, "u": u, "v": np.zeros(n), "m": rho0[phase] * lattice_volume(lay.dx),
        "kind": kind, "phase": phase, "u_wall": np.zeros(n), "v_wall": np.zeros(n),
    }  # fmt: skip


def sided_separator(
    lay: geo.Layout, liquid: int, gas: int, rho0: np.ndarray
) -> tuple[dict[str, np.ndarray], SidedWalls]:
    """The separator as walls with sides (scene.separator: sided): on each half a thin wall
    body along its mid-line from the gas inlet buffer's upstream end to the exit, with a
    support of wall layers on each side (scenes.base.sided_wall_layers) that serve that
    side's phase only, the liquid's from its inlet buffer on. Replaces the layout's rows."""
    g, dx = lay.geometry, lay.dx
    x0 = -g.gas_duct_length - WALL_LAYERS * dx
    mid = g.r_l + 0.5 * g.separator_thickness
    blocks, bodies = [], []
    for body, sign in enumerate((1.0, -1.0)):
        lip = sided_wall_layers((x0, sign * mid), (0.0, sign * mid), g.separator_thickness, dx)
        # side +1 is the left of +x: away from the axis on the upper half, the gas's side
        gas_side = lip["side"] * sign > 0
        keep = gas_side | (lip["x"] > -g.liquid_duct_length - WALL_LAYERS * dx)
        n = int(keep.sum())
        phase = np.where(gas_side[keep], gas, liquid).astype(np.int8)
        blocks.append({
            "x": lip["x"][keep], "y": lip["y"][keep], "u": np.zeros(n), "v": np.zeros(n),
            "m": rho0[phase] * lattice_volume(dx), "kind": np.full(n, WALL_NO_SLIP, np.int8),
            "phase": phase, "u_wall": np.zeros(n), "v_wall": np.zeros(n),
            "body": np.full(n, body, dtype=np.int16), "side": lip["side"][keep],
        })  # fmt: skip
        bodies.append(WallBody(((x0, sign * mid), (0.0, sign * mid)), g.separator_thickness))
    return {k: np.concatenate([b[k] for b in blocks]) for k in blocks[0]}, SidedWalls(tuple(bodies))


def domain_of(lay: geo.Layout) -> Domain:
    """The box of the layout's points, a wall depth of cell margin around it."""
    x0, x1, y1 = lay.geometry.extent(lay.dx, WALL_LAYERS)
    return Domain((x0, -y1), (x1, y1), (False, False), margin=WALL_LAYERS * lay.dx)


def open_boundary_models(
    config: Mapping, lay: geo.Layout, liquid: int, gas: int
) -> list[InflowBuffer | OutflowBuffer]:
    """The buffers of the inlets (in the order of geometry.boundaries) and the outlet: the
    liquid's laminar profile, the gas' power-law turbulent mean profile (n =
    gas_profile_exponent), the co-flow uniform, each at the flow rate rho0 U width of its
    bulk velocity, the gas's ramped up over inflow_ramp; the outlet at background + outlet_pressure.
    Inflow particles have the lattice mass of their phase at rest (rho0)."""
    sc, ph = config["scene"], config["phases"]
    ramp = inflow_ramp(config, lay.geometry, gas)
    p_out = float(config["physics"]["background_pressure"]) + float(sc["outlet_pressure"])
    volume = lattice_volume(lay.dx)
    speed = {"liquid_inlet": sc["liquid_velocity"], "gas_inlet_upper": sc["gas_velocity"],
             "gas_inlet_lower": sc["gas_velocity"], "coflow_upper": sc["coflow_velocity"],
             "coflow_lower": sc["coflow_velocity"]}  # fmt: skip
    models: list[InflowBuffer | OutflowBuffer] = []
    for b in lay.boundaries:
        if b.profile != "outflow" and speed[b.name] == 0.0:
            continue  # no co-flow
        phase = liquid if b.fluid == "liquid" else gas
        common = {"index": len(models), "origin": b.origin, "normal": b.normal, "width": b.width,
                  "depth": WALL_LAYERS * lay.dx, "spacing": lay.dx, "phase": phase}  # fmt: skip
        if b.profile == "outflow":
            # Refilled with gas where the entrainment draws gas in; p_out through the buffer
            # (the gas' viscous gradient over it is about 1 Pa, 12 mu U / H^2 over 3 dx) and
            # the Shepard velocity: beside the side walls' corners the fit's gradient and
            # its overshoot fed back on themselves (docs/numerics.md, "The atomizer").
            models.append(
                OutflowBuffer(pressure=p_out, mass=ph[gas]["density"] * volume,
                              pressure_slope=0.0, shepard_velocity=True,
                              backflow=bool(sc["outlet_backflow"]), **common)
            )  # fmt: skip
            continue
        rho0 = ph[phase]["density"]
        models.append(
            InflowBuffer(
                profile=b.profile, exponent=float(sc["gas_profile_exponent"]),
                mass_rate=rho0 * speed[b.name] * b.width, mass=rho0 * volume,
                ramp=ramp if phase == gas else 0.0,
                **common,
            )
        )  # fmt: skip
    return models


def buffer_particles(
    lay: geo.Layout, buffers: list[InflowBuffer | OutflowBuffer], gas: int, mass_gas: float
) -> dict[str, np.ndarray]:
    """The initial buffers: each inflow's at its row speeds (open_boundaries.initial_buffer,
    whose rows continue the ducts' rows), the outlet's on the cavity's lattice, gas at rest."""
    parts = [initial_buffer(m) for m in buffers if isinstance(m, InflowBuffer)]
    outlet = next(m for m in buffers if isinstance(m, OutflowBuffer))
    pick = lay.region == geo.OUTLET
    n = int(pick.sum())
    parts.append({
        "x": lay.x[pick], "y": lay.y[pick], "u": np.zeros(n), "v": np.zeros(n),
        "m": np.full(n, mass_gas), "kind": np.full(n, BUFFER_KIND, dtype=np.int8),
        "phase": np.full(n, gas, dtype=np.int8),
        "buffer": np.full(n, outlet.index, dtype=np.int8),
    })  # fmt: skip
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


# Fields that only some blocks of particles have, and their value elsewhere.
FILL = {"u_wall": 0.0, "v_wall": 0.0, "buffer": -1, "body": -1, "side": 0}
FILL_TYPES = {"buffer": np.int8, "body": np.int16, "side": np.int8}


def join(*blocks: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Blocks of particles in one set, fields a block lacks at their FILL value."""
    names = {k for b in blocks for k in b}
    out = {}
    for name in sorted(names):
        dtype = FILL_TYPES.get(name)
        out[name] = np.concatenate([
            b[name] if name in b else np.full(len(b["x"]), FILL[name], dtype=dtype or float)
            for b in blocks
        ])  # fmt: skip
    return out


def separated(
    config: Mapping, lay: geo.Layout, liquid: int, gas: int
) -> tuple[dict[str, np.ndarray], list[SidedWalls]]:
    """The particles with the separator that scene.separator asks for, and its model."""
    if config["scene"]["separator"] == "rows":
        return particles(config, lay, liquid, gas), []
    parts = particles(config, lay, liquid, gas, rows=False)
    rho0 = np.array([ph["density"] for ph in config["phases"]])
    lip, sided = sided_separator(lay, liquid, gas, rho0)
    n = len(parts["x"])
    parts.update(body=np.full(n, -1, dtype=np.int16), side=np.zeros(n, dtype=np.int8))
    return {k: np.concatenate([parts[k], lip[k]]) for k in parts}, [sided]


def build(config: Mapping) -> SceneSetup:
    g, liquid, gas = check_config(config)
    dx = float(config["scene"]["spacing"])
    lay = geo.layout(g, dx, WALL_LAYERS)
    buffers = open_boundary_models(config, lay, liquid, gas)
    parts, walls = separated(config, lay, liquid, gas)
    rho0 = np.array([ph["density"] for ph in config["phases"]])
    parts = join(parts, buffer_particles(lay, buffers, gas, rho0[gas] * lattice_volume(dx)))
    m, l_c = potential_core(config, liquid, gas)
    models = [
        SliceCurvature(l_c) if isinstance(model, SliceCurvature) else model
        for model in common_models(config, dx, walls=True, phases_present={liquid, gas})
    ]
    return SceneSetup(
        parts, domain_of(lay), dx, [*models, *walls, *buffers],
        info={"geometry": lay.geometry, "boundaries": lay.boundaries, "M": m, "L_c": l_c,
              "liquid_phase": liquid, "gas_phase": gas, "potential_core": math.isfinite(l_c)},
    )  # fmt: skip
