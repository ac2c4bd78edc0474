"""Which phases the default physics regularises at the particle scale (not in the paper;
issue 14, docs/numerics.md "The default's particle regularisation").

A phase whose viscosity is small at the particle scale grows particle noise under a
sustained shear (air at 58 m/s: U h / nu of 200-400) and needs the sixth-order
hyperviscosity (models.HyperViscosity, C = 2) and particle shifting; a viscous one is
damped there by its own viscosity and would only pay for them: the hyperviscosity
divides the viscous time-step limit by 1 + C lambda^2 (time_step.py). Phase p is
regularised when its acoustic particle Reynolds number reaches the line

    c_p h / nu_p >= cfl (1 + C lambda^2) / viscous_factor   (61 at the defaults), h = dx,

which says two things. (1) The hyperviscosity costs the phase no time step: its limit
viscous_factor h^2 / (nu_p (1 + C lambda^2)) is then not below the acoustic cfl h / c_max
(c_p <= c_max). (2) Below the line the phase is viscous at the particle scale: the health
check holds its Mach number U / c_p under run.max_mach (0.3), so its particle Reynolds
number U h / nu_p stays below 0.3 x 61 = 18 (6 at a weakly-compressible Mach 0.1). The
phase's own sound speed, not the scene's largest, because (2) needs it: with one Tait
stiffness for all phases a liquid's sound speed is sqrt(rho_g / rho_l) of the gas's, and a
very viscous liquid (the square droplet's, 10 Pa s) is not noisy because its gas is fast.
An inviscid phase is always above the line (it gets shifting; the hyperviscosity scales
with mu, so it gets none of that).

`physics.hyperviscosity: auto` and `physics.shifting.enabled: auto` (the defaults) apply
the rule; a number, or true/false, sets every phase alike.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .phases import PhaseTable
from .time_step import LATTICE_LAPLACIAN_RADIUS

#: The particle Reynolds number U_p dx / nu_p (U_p the phase's rms speed: the largest is
#: set by a few fast particles, e.g. the parasitic currents of an interface) from which a
#: phase selected by the line is regularised, step by step: lambda = 3.84, the largest
#: eigenvalue of -h^2 lap on the lattice, where the viscous decay of the particle-scale mode
#: (rate nu lambda / dx^2) is as fast as the advection across a spacing (U / dx). Below it
#: the viscosity smooths the particle scale faster than the flow disorders it.
REYNOLDS_ON = LATTICE_LAPLACIAN_RADIUS

#: The physics overlay that turns the regularisation off: the paper's Eq. 8a/8b alone, with
#: the walls of Adami et al. (2012) that it uses (the default's are 'auto': scenes/base.py).
PAPERS_METHOD = {
    "hyperviscosity": 0.0,
    "shifting": {"enabled": False},
    "wall_pressure": "extrapolated",
}

#: The hyperviscosity's C where `auto` switches it on (measured, docs/numerics.md: C = 1
#: loses the two-layer channel, C = 4 is no better than 2).
AUTO_HYPERVISCOSITY = 2.0


def regularisation_threshold(cfl: float, viscous_factor: float) -> float:
    """c h / nu from which a phase is regularised (module docstring)."""
    return cfl * (1.0 + AUTO_HYPERVISCOSITY * LATTICE_LAPLACIAN_RADIUS**2) / viscous_factor


def regularised_phases(phases: PhaseTable, dx: float, time: Mapping) -> np.ndarray:
    """True per phase where c dx / nu >= regularisation_threshold, c the phase's sound
    speed, nu = mu / rho0 (mu0 / rho0 of a Cross phase, the largest it takes); `time` the
    config's time block."""
    nu = phases.mu / phases.rho0
    line = regularisation_threshold(time["cfl"], time["viscous_factor"])
    return phases.sound_speed * dx >= line * nu


def hyperviscosity_coefficients(config: Mapping, phases: PhaseTable, dx: float) -> np.ndarray:
    """C per phase: physics.hyperviscosity for every viscous phase, or with `auto`
    AUTO_HYPERVISCOSITY for the viscous phases that regularised_phases selects."""
    setting = config["physics"]["hyperviscosity"]
    viscous = phases.mu > 0
    if setting == "auto":
        chosen = regularised_phases(phases, dx, config["time"]) & viscous
        return np.where(chosen, AUTO_HYPERVISCOSITY, 0.0)
    return np.where(viscous, float(setting), 0.0)


def shifted_phases(config: Mapping, phases: PhaseTable, dx: float) -> np.ndarray:
    """True per phase whose particles are shifted: physics.shifting.enabled for all, or
    with `auto` the phases that regularised_phases selects."""
    setting = config["physics"]["shifting"]["enabled"]
    if setting == "auto":
        return regularised_phases(phases, dx, config["time"])
    return np.full(len(phases.names), bool(setting))


def particle_scale_is_inertial(phase_speed: np.ndarray, dx: float, nu: np.ndarray) -> np.ndarray:
    """1.0 per phase whose particle Reynolds number phase_speed dx / nu reaches REYNOLDS_ON
    (an inviscid phase: always), else 0.0."""
    return (phase_speed * dx >= REYNOLDS_ON * nu).astype(np.float64)
