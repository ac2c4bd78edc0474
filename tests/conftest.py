"""Shared helpers for the tests: small validated configs of the built-in scenes."""

from __future__ import annotations

import pytest

from jetsph.config import load_config, overlay, validate_config
from jetsph.scenes import builtin_config, scene_schemas


def scene_config(scene_type: str, directory, /, **overrides) -> dict:
    """The built-in config of `scene_type`, output in `directory`, with overrides merged at
    every depth, given as block=dict (e.g. scene={"particles_across": 10}, time={"end": 0.1})."""
    config = overlay(
        load_config(builtin_config(scene_type), scene_schemas()),
        {"output": {"directory": str(directory)}, "run": {"progress_interval": 0.0}},
        overrides,
    )
    return validate_config(config, scene_schemas())


@pytest.fixture
def make_config(tmp_path):
    def make(scene_type: str, subdir: str = "run", /, **overrides) -> dict:
        return scene_config(scene_type, tmp_path / subdir, **overrides)

    return make
