"""What a scene hands the solver core: the interface between scenes/ (above) and the driver
(below), so that the core never imports a scene."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .domain import Domain
from .models import Model


@dataclass
class SceneSetup:
    """Initial particles, the box, the spacing (h = dx) and the models the scene needs."""

    particles: dict[str, np.ndarray]
    domain: Domain
    dx: float
    models: list[Model]
    # Reference solution for verification, when the scene has one: (x, y, t) -> fields.
    exact: Callable | None = None
    info: dict = field(default_factory=dict)
