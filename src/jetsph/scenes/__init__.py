"""Scenes: each builds the initial particles and picks its models from the config.

A scene (a module or an object) has SCHEMA (the JSON schema of its `scene` block) and
build(config) -> SceneSetup.
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from ..driver import Simulation
from ..parallel import build_on_root
from ..preflight import check_before_compute
from ..scene_setup import SceneSetup
from . import (
    atomizer,
    couette,
    hydrostatic,
    liquid_sheet,
    open_channel,
    poiseuille,
    separated_layers,
    shear_layer,
    shear_wave,
    stratified_layer,
    taylor_green,
)
from .droplet import square_droplet, static_droplet

SCENES: dict[str, Any] = {
    "atomizer": atomizer,
    "couette": couette,
    "hydrostatic": hydrostatic,
    "liquid_sheet": liquid_sheet,
    "open_channel": open_channel,
    "poiseuille": poiseuille,
    "separated_layers": separated_layers,
    "shear_layer": shear_layer,
    "shear_wave": shear_wave,
    "square_droplet": square_droplet,
    "static_droplet": static_droplet,
    "stratified_layer": stratified_layer,
    "taylor_green": taylor_green,
}


def simulation(config: Mapping, setup: SceneSetup | None = None) -> Simulation:
    """A Simulation of the config's scene: built by the scene unless a setup is given (e.g. a
    built scene whose initial fields a script has changed); under MPI by the root only
    (parallel.build_on_root)."""
    if setup is None:
        setup = build_on_root(lambda: SCENES[config["scene"]["type"]].build(config))
    return Simulation(config, setup)


def preflight(config: Mapping) -> SceneSetup:
    """Every check of `jetsph run` before compute, for a validated config, without computing:
    build the scene (its checks, and the memory refusal before a lattice is allocated), then
    the probes, the budget and the output directory (jetsph.preflight). Returns the setup."""
    setup = SCENES[config["scene"]["type"]].build(config)
    check_before_compute(config, setup)
    return setup


def scene_schemas() -> dict[str, dict]:
    return {name: module.SCHEMA for name, module in SCENES.items()}


def builtin_config(name: str) -> Path:
    """Path of the default config shipped with a scene."""
    return Path(str(resources.files(__name__) / "configs" / f"{name}.yaml"))
