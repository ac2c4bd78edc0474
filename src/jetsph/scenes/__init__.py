"""Scenes: each builds the initial particles and picks its models from the config.

A scene module has SCHEMA (the JSON schema of its `scene` block) and build(config).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from types import ModuleType

from . import couette, hydrostatic, poiseuille, taylor_green

SCENES: dict[str, ModuleType] = {
    "couette": couette,
    "hydrostatic": hydrostatic,
    "poiseuille": poiseuille,
    "taylor_green": taylor_green,
}


def scene_schemas() -> dict[str, dict]:
    return {name: module.SCHEMA for name, module in SCENES.items()}


def builtin_config(name: str) -> Path:
    """Path of the default config shipped with a scene."""
    return Path(str(resources.files(__name__) / "configs" / f"{name}.yaml"))
