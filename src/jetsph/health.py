"""Health checks of a running simulation and their diagnoses."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from .config.schema import MAX_MACH
from .errors import SimulationError
from .kernels.integration import (
    DENSITY_RUNAWAY,
    HEALTHY,
    LEFT_DOMAIN,
    MACH_EXCEEDED,
    NOT_FINITE,
    count_unhealthy,
    health_scan,
)
from .particles import ParticleStore, kind_name
from .phases import PhaseTable

#: Health code -> the name a SimulationError carries as `kind` (and the stability map shows).
HEALTH_KINDS = {
    NOT_FINITE: "not_finite",
    LEFT_DOMAIN: "left_domain",
    DENSITY_RUNAWAY: "density_runaway",
    MACH_EXCEEDED: "mach_exceeded",
}


def mach_limits(max_mach: float | Mapping[str, float], phases: PhaseTable) -> np.ndarray:
    """run.max_mach per phase (in the order of `phases`): one number for all, or a mapping
    of phase names (validated to be defined phases) with MAX_MACH for the phases it omits."""
    if isinstance(max_mach, Mapping):
        return np.array([float(max_mach.get(name, MAX_MACH)) for name in phases.names])
    return np.full(len(phases.names), float(max_mach))


def check(
    store: ParticleStore,
    phases: PhaseTable,
    max_density_deviation: float,
    bounds: tuple[tuple[float, float], tuple[float, float]],
    step: int,
    t: float,
    u_max: float,
    max_mach: np.ndarray,
) -> None:
    """Raise SimulationError naming the first unhealthy particle and the likely cause;
    max_mach: the limit of each phase (`mach_limits`)."""
    s = store
    (lo_x, lo_y), (hi_x, hi_y) = bounds
    fields = (
        s["kind"], s["phase"], s["x"], s["y"], s["u"], s["v"], s["ax"], s["ay"], s["rho"],
        phases.rho0, phases.sound_speed, max_density_deviation, max_mach, lo_x, lo_y, hi_x, hi_y,
    )  # fmt: skip
    if count_unhealthy(*fields) == 0:  # the parallel check of a healthy step
        return
    code, i = health_scan(*fields)
    if code == HEALTHY:
        return
    ph = int(s["phase"][i])
    particle_kind = kind_name(int(s["kind"][i]))
    where = (
        f"step {step}, t = {t:.6g} s: particle {int(s['gid'][i])} ({particle_kind}, phase "
        f"{phases.names[ph]!r}) at ({s['x'][i]:.6g}, {s['y'][i]:.6g}) m"
    )
    c = phases.sound_speed[ph]
    mach = f"max |u| = {u_max:.3g} m/s against c = {c:.3g} m/s (need c >= 10 max |u|)"
    ratio = float(phases.rho0.max() / phases.rho0[ph])
    if ratio > 10.0:  # the light phase of a large density ratio: its known failure modes
        mach += (
            f". Phase {phases.names[ph]!r} is {ratio:.3g} times lighter than the heaviest:"
            " a light layer between a wall and a liquid needs walls whose pressure follows"
            " Eq. 6 (physics.wall_pressure: summation, what 'auto' gives at this ratio) or,"
            " on extrapolated walls, physics.artificial_viscosity (about 0.2;"
            " docs/numerics.md, 'Liquid and gas')"
        )
    kind = HEALTH_KINDS[code]
    if code == NOT_FINITE:
        fields = {k: s[k][i] for k in ("x", "y", "u", "v", "ax", "ay", "rho")}
        bad = ", ".join(f"{k} = {val!r}" for k, val in fields.items())
        raise SimulationError(
            f"{where}: non-finite state ({bad}). The time step is probably too large for the"
            f" forces (lower time.cfl / time.force_factor); {mach}.",
            step, t, kind,
        )  # fmt: skip
    if code == DENSITY_RUNAWAY:
        ratio = s["rho"][i] / phases.rho0[ph]
        # The two signs have different causes: a compression outruns the sound speed, a
        # rarefaction is a tension (an expansion wave, e.g. an impulsive inflow's rho c U,
        # deeper than the background pressure) that opens gaps between particles.
        cause = (
            "Compression beyond the weakly-compressible range: raise the sound speed or lower"
            " the time step"
            if ratio > 1.0
            else "Rarefaction beyond the weakly-compressible range (the particles pulled apart):"
            " raise physics.background_pressure above the expansion (rho c du of a sudden"
            " change of speed du) or start the flow more gently"
        )
        raise SimulationError(
            f"{where}: density {s['rho'][i]:.6g} kg/m^3 is {100 * (ratio - 1):+.1f}% off"
            f" rho0 = {phases.rho0[ph]:.6g} (limit run.max_density_deviation ="
            f" {100 * max_density_deviation:.0f}%). {cause}; {mach}.",
            step, t, kind,
        )  # fmt: skip
    if code == LEFT_DOMAIN:
        raise SimulationError(
            f"{where}: the particle left the fluid region [{lo_x:.6g}, {hi_x:.6g}] x"
            f" [{lo_y:.6g}, {hi_y:.6g}] m (through a wall or out of the box). Walls too thin"
            f" or time step too large; {mach}.",
            step, t, kind,
        )  # fmt: skip
    if code == MACH_EXCEEDED:
        speed = float(math.hypot(s["u"][i], s["v"][i]))
        raise SimulationError(
            f"{where}: speed {speed:.4g} m/s is Mach {speed / c:.3g} against c = {c:.4g} m/s of"
            f" its phase (limit run.max_mach = {max_mach[ph]:g}): the flow has left the"
            f" weakly-compressible range, its densities and pressures no longer follow the"
            f" incompressible flow (a silent failure: velocities grow beyond physical ones). Raise"
            f" the phase's sound_speed (keep rho0 c^2 / gamma common, docs/numerics.md) to >= 10"
            f" times the largest physical speed; at large surface tension (a low Weber number)"
            f" also the capillary speed sqrt(sigma / (rho dx)). A heavy phase that a lighter,"
            f" faster one carries at a common stiffness (liquid torn off by a gas stream) is"
            f" compressed by the pressure, not by its speed: give it its own limit"
            f" (run.max_mach: {{{phases.names[ph]}: ...}}) once its density error is measured.",
            step, t, kind,
        )  # fmt: skip
    raise AssertionError(f"unknown health code {code}")
