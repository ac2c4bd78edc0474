"""The run config after validation as frozen dataclasses, read by attribute.

:func:`run_config` turns a validated dict (defaults filled in) into a :class:`RunConfig`;
:meth:`RunConfig.to_dict` gives the plain dict back (what checkpoints and resolved-config
files store, and what the overlay of :func:`jetsph.config.overlay` works on). A key the
schema leaves optional and the config omits is ``None`` here (the schema allows no null).

The ``scene`` block's class is made per scene type from the scene's schema
(:func:`scene_parameters_class`; the scenes read theirs with :func:`scene_parameters`): the
schema stays the one place a scene parameter is declared, and ``sc.particles_across`` is
typed and frozen like the rest. The solver core, which imports no scene, gets a class made
from the keys present (it reads only ``scene.type``).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Decomposition:
    method: str
    rebalance_interval: int
    imbalance: float
    balance: str


@dataclass(frozen=True)
class RunSettings:
    threads: int | str
    neighbour_skin: float
    neighbour_candidates: str
    decomposition: Decomposition
    progress_interval: float
    collective_timeout: float
    max_density_deviation: float
    max_mach: float | dict[str, float]
    check_interval: int


@dataclass(frozen=True)
class TimeSettings:
    end: float
    cfl: float
    viscous_factor: float
    force_factor: float
    capillary_factor: float
    dt: float | None = None
    max_steps: int | None = None


@dataclass(frozen=True)
class OutputSettings:
    directory: str
    fields: tuple[str, ...]
    snapshot_interval: float | None = None
    checkpoint_interval: float | None = None


@dataclass(frozen=True)
class CrossConstants:
    """Eq. 1: mu = (mu0 - mu_inf) / (1 + (tau gdot)^m) + mu_inf."""

    mu0: float
    mu_inf: float
    tau: float
    m: float


@dataclass(frozen=True)
class Phase:
    name: str
    density: float
    sound_speed: float
    gamma: float
    viscosity_model: str
    viscosity: float | None = None
    cross: CrossConstants | None = None


@dataclass(frozen=True)
class SurfaceTensionPair:
    phases: tuple[str, ...]
    coefficient: float


@dataclass(frozen=True)
class Relaxation:
    duration: float
    timescale: float


@dataclass(frozen=True)
class Shifting:
    enabled: bool | str  # or 'auto'
    coefficient: float
    max_shift: float


@dataclass(frozen=True)
class TransportVelocitySettings:
    enabled: bool
    background_pressure: float | None = None


@dataclass(frozen=True)
class Switch:
    enabled: bool


@dataclass(frozen=True)
class Curvature:
    enabled: bool
    jet_diameter: float | None = None
    momentum_flux_ratio: float | None = None


@dataclass(frozen=True)
class RadialVelocity:
    enabled: bool
    converging: bool = False
    phases: tuple[str, ...] | None = None


@dataclass(frozen=True)
class SliceCorrections:
    curvature: Curvature
    cylindrical_viscosity: Switch
    radial_velocity: RadialVelocity


@dataclass(frozen=True)
class Physics:
    background_pressure: float
    body_force: tuple[float, ...]
    body_force_ramp: float
    density: str
    density_diffusion: float
    pressure_operator: str
    riemann_dissipation: str
    riemann_reconstruction: bool
    wall_pressure: str
    viscous_operator: str
    interface_viscosity: str
    surface_tension: tuple[SurfaceTensionPair, ...]
    artificial_viscosity: float
    artificial_viscosity_switch: str
    hyperviscosity: float | str  # or 'auto'
    relaxation: Relaxation
    slice_corrections: SliceCorrections
    shifting: Shifting
    transport_velocity: TransportVelocitySettings


@dataclass(frozen=True)
class ProbeLine:
    start: tuple[float, ...]
    step: tuple[float, ...]
    count: int


@dataclass(frozen=True)
class Probes:
    interval: float
    phase: str
    points: tuple[tuple[float, ...], ...]
    lines: tuple[ProbeLine, ...]
    fields: tuple[str, ...]
    names: tuple[str, ...] | None = None


@dataclass(frozen=True)
class RunConfig:
    """A whole validated run config. ``scene`` is an instance of the scene type's parameter
    class (:func:`scene_parameters_class`)."""

    name: str
    scene: Any
    phases: tuple[Phase, ...]
    physics: Physics
    time: TimeSettings
    output: OutputSettings
    run: RunSettings
    probes: Probes | None = None

    def to_dict(self) -> dict[str, Any]:
        """The plain dict (lists for tuples, absent keys for None), as validation gave it."""
        return _plain(self)


_JSON_TYPES: dict[str, Any] = {
    "number": float, "integer": int, "string": str, "boolean": bool, "array": tuple,
    "object": dict,
}  # fmt: skip


@functools.cache
def _scene_class(scene_type: str, schema_text: str) -> type:
    schema = json.loads(schema_text)
    required = set(schema.get("required", ()))
    fields: list[tuple[str, Any, Any]] = []
    for key, sub in schema.get("properties", {}).items():
        kind = _JSON_TYPES.get(sub.get("type"), str if "const" in sub else Any)
        if key in required or "default" in sub:
            fields.append((key, kind))
        else:
            fields.append((key, kind | None, dataclasses.field(default=None)))
    fields.sort(key=len)  # fields with defaults last
    name = "".join(part.title() for part in scene_type.split("_")) + "Parameters"
    return dataclasses.make_dataclass(name, fields, frozen=True)


def scene_parameters_class(scene_type: str, schema: Mapping[str, Any]) -> type:
    """The frozen dataclass of a scene's parameters: one field per property of its schema,
    typed from the JSON type; optional without a default: None when absent."""
    return _scene_class(scene_type, json.dumps(schema, sort_keys=True))


def run_config(
    config: Mapping[str, Any] | RunConfig, scene_schema: Mapping[str, Any] | None = None
) -> RunConfig:
    """The typed view of a validated config (a RunConfig is returned as it is).

    The scene block's class comes from `scene_schema` when given; else (the solver core,
    which knows no scene) from the keys and values present."""
    if isinstance(config, RunConfig):
        return config
    hints = _hints(RunConfig)
    values = {key: _build(hints[key], value) for key, value in config.items() if key != "scene"}
    scene = config["scene"]
    schema = _schema_of(scene) if scene_schema is None else scene_schema
    return RunConfig(scene=_build(scene_parameters_class(scene["type"], schema), scene), **values)


def scene_parameters(config: Mapping[str, Any] | RunConfig) -> Any:
    """The scene block of a validated config as its scene's frozen parameter dataclass."""
    if isinstance(config, RunConfig):
        return config.scene
    from ..scenes import SCENES  # the scenes layer, above this package

    scene = config["scene"]
    return _build(scene_parameters_class(scene["type"], SCENES[scene["type"]].SCHEMA), scene)


def _schema_of(block: Mapping[str, Any]) -> dict[str, Any]:
    """A schema that has each key of `block` with the JSON type of its value, all required."""
    names = {bool: "boolean", int: "integer", float: "number", str: "string", list: "array",
             tuple: "array", dict: "object"}  # fmt: skip
    properties = {key: {"type": names.get(type(value), "null")} for key, value in block.items()}
    return {"properties": properties, "required": sorted(block)}


@functools.cache
def _hints(kind: type) -> dict[str, Any]:
    return typing.get_type_hints(kind)


def _build(kind: Any, value: Any) -> Any:
    """Convert a plain value to `kind`: dataclasses from mappings, tuples from lists."""
    origin = typing.get_origin(kind)
    if origin in (typing.Union, types.UnionType):
        options = [arg for arg in typing.get_args(kind) if arg is not type(None)]
        return None if value is None else _build(options[0], value)
    if dataclasses.is_dataclass(kind):
        hints = _hints(kind)
        return kind(**{key: _build(hints[key], item) for key, item in value.items()})
    if origin is tuple or kind is tuple:
        args = typing.get_args(kind)
        item = args[0] if args else Any
        return tuple(_build(item, element) for element in value)
    return value


def _plain(value: Any) -> Any:
    if dataclasses.is_dataclass(value):
        return {
            f.name: _plain(getattr(value, f.name))
            for f in dataclasses.fields(value)
            if getattr(value, f.name) is not None
        }
    if isinstance(value, tuple):
        return [_plain(item) for item in value]
    return value
