"""Deep overlay of run configs: the one way a config is changed by another (campaign blocks,
stability bases, verification cases, tests)."""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any


def overlay(base: Mapping[str, Any], *overlays: Mapping[str, Any]) -> dict[str, Any]:
    """A new dict: ``base`` with each of ``overlays`` merged over it in turn, at every depth.

    A mapping merges into a mapping key by key (so ``{physics: {shifting: {max_shift: 0.05}}}``
    changes max_shift and keeps the rest of ``physics.shifting``); anything else, lists
    included, replaces the value it lands on. Neither the base nor the overlays are modified.
    """
    merged = copy.deepcopy(dict(base))
    for layer in overlays:
        _merge_into(merged, layer)
    return merged


def _merge_into(target: dict[str, Any], layer: Mapping[str, Any]) -> None:
    for key, value in layer.items():
        if isinstance(value, Mapping) and isinstance(target.get(key), Mapping):
            target[key] = dict(target[key])
            _merge_into(target[key], value)
        else:
            target[key] = copy.deepcopy(value)
