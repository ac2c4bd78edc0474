"""Phase table: per-phase constants as arrays indexed by the particles' phase tag."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PhaseTable:
    """Reference density, speed of sound, Tait exponent and dynamic viscosity per phase."""

    names: tuple[str, ...]
    rho0: np.ndarray
    sound_speed: np.ndarray
    gamma: np.ndarray
    mu: np.ndarray

    @classmethod
    def from_config(cls, phases: Sequence[Mapping]) -> PhaseTable:
        def column(key: str) -> np.ndarray:
            return np.array([float(ph[key]) for ph in phases], dtype=np.float64)

        return cls(
            names=tuple(ph["name"] for ph in phases),
            rho0=column("density"),
            sound_speed=column("sound_speed"),
            gamma=column("gamma"),
            mu=column("viscosity"),
        )

    @property
    def nu_max(self) -> float:
        """Largest kinematic viscosity mu/rho0, for the viscous time-step limit."""
        return float(np.max(self.mu / self.rho0))

    @property
    def c_max(self) -> float:
        return float(np.max(self.sound_speed))
