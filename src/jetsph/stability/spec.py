"""The stability campaign's block: bases, knobs, maps -> the points, each a run config.

    bases:   name -> {scene, heavy_phase, set, steps, end}: a small liquid/gas scene (a
             built-in scene or a config file) with the blocks of `set` merged over it, run
             for at most `steps` steps and `end` seconds;
    knobs:   knob name -> {smoke, demo, full}: its values at each scale;
    maps:    name -> {base, knobs: [x, y], fixed: {knob: value}}: one heat map, the product of
             the two knobs' values, the other knobs at the base's values or `fixed`.

Everything is checked here, before any run, with the field and what is allowed.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..config import ConfigError, load_config, overlay, validate_config
from ..scenes import SCENES, builtin_config, scene_schemas
from .knobs import apply_knobs, knob_named

SCALES = ("smoke", "demo", "full")


@dataclass(frozen=True)
class Point:
    """One run of a map: its base and the knob settings (the map's two knobs and `fixed`)."""

    map: str
    base: str
    x: str
    y: str
    settings: dict[str, Any]

    @property
    def name(self) -> str:
        """The point's directory name, from its two map knobs: density_ratio-1000_weber-25."""
        return f"{self.x}-{_text(self.settings[self.x])}_{self.y}-{_text(self.settings[self.y])}"


def _text(value: Any) -> str:
    return f"{value:g}" if isinstance(value, (int, float)) else str(value)


def _base_path(scene: str) -> Path:
    return builtin_config(scene) if scene in SCENES else Path(scene)


def check_campaign(name: str, block: Mapping) -> None:
    """Raise ConfigError for the first problem of a stability campaign block."""
    where = f"campaigns.{name}"
    for key in ("bases", "knobs", "maps"):
        if not isinstance(block.get(key), Mapping) or not block[key]:
            raise ConfigError(f"{where}.{key}: missing or empty; a stability campaign needs"
                              " bases, knobs and maps (config/README.md)")  # fmt: skip
    for knob, values in block["knobs"].items():
        spec = knob_named(knob, f"{where}.knobs")
        for scale in SCALES:
            for value in values.get(scale, []):
                bad = spec.check(value)
                if bad:
                    raise ConfigError(
                        f"{where}.knobs.{knob}.{scale}: {value!r} is not allowed; allowed: {bad}"
                    )
    for m, spec in block["maps"].items():
        at = f"{where}.maps.{m}"
        if spec.get("base") not in block["bases"]:
            raise ConfigError(f"{at}.base: {spec.get('base')!r}; allowed: {sorted(block['bases'])}")
        pair = spec.get("knobs", [])
        if len(pair) != 2 or pair[0] == pair[1]:
            raise ConfigError(
                f"{at}.knobs: {pair!r}; allowed: two different knobs of {where}.knobs"
            )
        for knob in pair:
            knob_named(knob, f"{at}.knobs")
            if knob not in block["knobs"]:
                raise ConfigError(
                    f"{at}.knobs: {knob!r} has no values; allowed: {list(block['knobs'])}"
                )
        for knob, value in spec.get("fixed", {}).items():
            bad = knob_named(knob, f"{at}.fixed").check(value)
            if bad or knob in pair:
                raise ConfigError(
                    f"{at}.fixed.{knob}: {value!r}; allowed: {bad or 'a knob not mapped'}"
                )
    for b, base in block["bases"].items():
        if not _base_path(base["scene"]).is_file():
            raise ConfigError(f"{where}.bases.{b}.scene: {base['scene']!r} is neither a built-in"
                              f" scene ({', '.join(SCENES)}) nor a config file")  # fmt: skip


def campaign_points(block: Mapping, scale: str) -> list[Point]:
    """Every point of every map at `scale` (maps in config order, y slowest)."""
    points = []
    for m, spec in block["maps"].items():
        x, y = spec["knobs"]
        for vy in block["knobs"][y].get(scale, []):
            for vx in block["knobs"][x].get(scale, []):
                settings = {**spec.get("fixed", {}), x: vx, y: vy}
                points.append(Point(m, spec["base"], x, y, settings))
    return points


def point_config(
    base: Mapping, settings: Mapping[str, Any], directory: str, threads: int = 1
) -> dict:
    """The validated run config of one point: the base scene's config, `set` merged over it
    at every depth, the knobs applied, the step and time budget, outputs in `directory` (only
    a failure's state is written)."""
    config = overlay(load_config(_base_path(base["scene"]), scene_schemas()), base.get("set", {}))
    config = validate_config(config, scene_schemas())
    names = [p["name"] for p in config["phases"]]
    heavy_name = base.get("heavy_phase", names[0])
    if heavy_name not in names or len(names) != 2:
        raise ConfigError(f"stability base {base['scene']!r}: heavy_phase {heavy_name!r};"
                          f" allowed: one of the two phases {names}")  # fmt: skip
    heavy = names.index(heavy_name)
    apply_knobs(config, settings, heavy, 1 - heavy)
    config["time"]["end"] = float(base["end"])
    config["time"]["max_steps"] = int(base["steps"])
    config["output"] = {
        "directory": str(directory),
        "checkpoint_interval": 2.0 * float(base["end"]),  # never: a point is one short run
        "fields": config["output"]["fields"],
    }
    config["run"]["threads"] = threads
    config["run"]["progress_interval"] = 0.0
    return validate_config(config, scene_schemas())
