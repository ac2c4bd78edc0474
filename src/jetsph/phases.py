"""Phase table: per-phase constants as arrays indexed by the particles' phase tag."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PhaseTable:
    """Reference density, speed of sound, Tait exponent and dynamic viscosity per phase,
    and the surface-tension partner phase (-1: none) with the pair's coefficient sigma."""

    names: tuple[str, ...]
    rho0: np.ndarray
    sound_speed: np.ndarray
    gamma: np.ndarray
    mu: np.ndarray
    partner: np.ndarray
    sigma: np.ndarray

    @classmethod
    def from_config(
        cls, phases: Sequence[Mapping], surface_tension: Sequence[Mapping] = ()
    ) -> PhaseTable:
        def column(key: str) -> np.ndarray:
            return np.array([float(ph[key]) for ph in phases], dtype=np.float64)

        names = tuple(ph["name"] for ph in phases)
        partner = np.full(len(names), -1, dtype=np.int64)
        sigma = np.zeros(len(names))
        for pair in surface_tension:
            a, b = (names.index(name) for name in pair["phases"])
            partner[a], partner[b] = b, a
            sigma[a] = sigma[b] = float(pair["coefficient"])
        return cls(
            names=names,
            rho0=column("density"),
            sound_speed=column("sound_speed"),
            gamma=column("gamma"),
            mu=column("viscosity"),
            partner=partner,
            sigma=sigma,
        )

    @property
    def nu_max(self) -> float:
        """Largest kinematic viscosity mu/rho0, for the viscous time-step limit."""
        return float(np.max(self.mu / self.rho0))

    @property
    def c_max(self) -> float:
        return float(np.max(self.sound_speed))

    @property
    def stiffness(self) -> np.ndarray:
        """Tait stiffness rho0 c^2 / gamma per phase [Pa] (Eq. 9)."""
        return self.rho0 * self.sound_speed**2 / self.gamma

    def capillary_pairs(self) -> list[tuple[float, float]]:
        """(sigma, mean reference density) of each surface-tension pair."""
        return [
            (float(self.sigma[a]), 0.5 * float(self.rho0[a] + self.rho0[b]))
            for a, b in enumerate(self.partner)
            if b > a
        ]
