"""Phase table: per-phase constants as arrays indexed by the particles' phase tag."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PhaseTable:
    """Reference density, speed of sound, Tait exponent and dynamic viscosity per phase,
    and the surface-tension partner phase (-1: none) with the pair's coefficient sigma.

    Cross phases (viscosity_model: cross, Eq. 1) have is_cross set and their constants in
    mu0, mu_inf, tau, m (zero for Newtonian phases); their `mu` is the zero-shear mu0, the
    largest viscosity they can take."""

    names: tuple[str, ...]
    rho0: np.ndarray
    sound_speed: np.ndarray
    gamma: np.ndarray
    mu: np.ndarray
    partner: np.ndarray
    sigma: np.ndarray
    is_cross: np.ndarray
    mu0: np.ndarray
    mu_inf: np.ndarray
    tau: np.ndarray
    m: np.ndarray

    @classmethod
    def from_config(
        cls, phases: Sequence[Mapping], surface_tension: Sequence[Mapping] = ()
    ) -> PhaseTable:
        def column(key: str) -> np.ndarray:
            return np.array([float(ph[key]) for ph in phases], dtype=np.float64)

        def cross(key: str) -> np.ndarray:
            return np.array([float(ph.get("cross", {}).get(key, 0.0)) for ph in phases])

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
            mu=np.array([zero_shear_viscosity(ph) for ph in phases]),
            partner=partner,
            sigma=sigma,
            is_cross=np.array([is_cross_phase(ph) for ph in phases], dtype=np.bool_),
            mu0=cross("mu0"),
            mu_inf=cross("mu_inf"),
            tau=cross("tau"),
            m=cross("m"),
        )

    @property
    def nu_max(self) -> float:
        """Largest kinematic viscosity mu/rho0 (Cross phases: mu0/rho0), for the viscous
        time-step limit of a Newtonian run; with a Cross phase the driver takes the current
        viscosities instead."""
        return float(np.max(self.mu / self.rho0))

    @property
    def c_max(self) -> float:
        return float(np.max(self.sound_speed))

    @property
    def stiffness(self) -> np.ndarray:
        """Tait stiffness rho0 c^2 / gamma per phase [Pa] (Eq. 9)."""
        return self.rho0 * self.sound_speed**2 / self.gamma

    def viscosity_groups(self) -> np.ndarray:
        """A group number per phase, equal for phases of one viscosity (the same Newtonian
        mu, or the same Cross constants): across their interface the velocity is smooth."""
        keys = list(
            zip(self.is_cross, self.mu, self.mu0, self.mu_inf, self.tau, self.m, strict=True)
        )
        return np.array([keys.index(key) for key in keys], dtype=np.int64)

    def capillary_pairs(self) -> list[tuple[float, float]]:
        """(sigma, mean reference density) of each surface-tension pair."""
        return [
            (float(self.sigma[a]), 0.5 * float(self.rho0[a] + self.rho0[b]))
            for a, b in enumerate(self.partner)
            if b > a
        ]


def is_cross_phase(phase: Mapping) -> bool:
    """True for a phase of a validated config with viscosity_model 'cross' (Eq. 1)."""
    return phase.get("viscosity_model", "newtonian") == "cross"


def zero_shear_viscosity(phase: Mapping) -> float:
    """The viscosity of a phase at rest: `viscosity` (Newtonian) or cross.mu0 (Eq. 1)."""
    return float(phase["cross"]["mu0"] if is_cross_phase(phase) else phase["viscosity"])
