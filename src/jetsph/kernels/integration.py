"""Kick-drift-kick updates and the per-step reductions (time-step limits, health scan).

The updates are independent per particle and run in parallel (prange; the same arithmetic
per particle on any thread count). The reductions stay serial: their sums would otherwise
add in an order that depends on the thread count."""

import math

import numpy as np
from numba import njit, prange

from .capabilities import accelerates, has_fluid_state, is_buffer, moves
from .cells import wrap_coordinate


@njit(parallel=True, cache=True)
def kick_drift(
    kind, x, y, u, v, ax, ay, dt, origin_x, origin_y, period_x, period_y, transport, tax, tay,
    tu, tv,
):  # fmt: skip
    """u += dt/2 a for accelerated particles, then x += dt u for moving ones; wrap periodic
    coordinates. With `transport` (Adami, Hu & Adams 2013, Eq. 14) accelerated particles
    drift with the transport velocity u~ = u + dt/2 a~ instead (a~ = tax, tay of the last
    force pass), and u~ - u is kept in tu, tv for the extra stress of the next force pass
    (without it the four arrays may be empty)."""
    half = 0.5 * dt
    for i in prange(x.shape[0]):
        if not moves(kind[i]):
            continue
        su = 0.0
        sv = 0.0
        if accelerates(kind[i]):
            u[i] += half * ax[i]
            v[i] += half * ay[i]
            if transport:
                su = half * tax[i]
                sv = half * tay[i]
                tu[i] = su
                tv[i] = sv
        x[i] = wrap_coordinate(x[i] + dt * (u[i] + su), origin_x, period_x)
        y[i] = wrap_coordinate(y[i] + dt * (v[i] + sv), origin_y, period_y)


@njit(parallel=True, cache=True)
def shift_particles(
    kind, phase, coeff, x, y, u, v, gc, max_shift, origin_x, origin_y, period_x, period_y
):  # fmt: skip
    """Particle shifting dr = -D grad C (Lind et al. 2012), D = coeff[phase] (0: the phase
    is not shifted), |dr| <= max_shift, with the velocity carried to the new position to
    first order, u += (dr . grad) u.

    gc holds grad C in columns 0-1 and grad u (du/dx, du/dy, dv/dx, dv/dy) in columns 2-5.
    """
    for i in prange(x.shape[0]):
        d = coeff[phase[i]]
        if not (accelerates(kind[i]) and d > 0.0):
            continue
        sx = -d * gc[i, 0]
        sy = -d * gc[i, 1]
        mag = math.sqrt(sx * sx + sy * sy)
        if mag > max_shift:
            sx *= max_shift / mag
            sy *= max_shift / mag
        u[i] += sx * gc[i, 2] + sy * gc[i, 3]
        v[i] += sx * gc[i, 4] + sy * gc[i, 5]
        x[i] = wrap_coordinate(x[i] + sx, origin_x, period_x)
        y[i] = wrap_coordinate(y[i] + sy, origin_y, period_y)


@njit(parallel=True, cache=True)
def damp_velocities(kind, u, v, factor):
    """u <- factor u for accelerated particles (the damped start)."""
    for i in prange(u.shape[0]):
        if accelerates(kind[i]):
            u[i] *= factor
            v[i] *= factor


@njit(parallel=True, cache=True)
def kick(kind, u, v, ax, ay, dt):
    """Second half kick: u += dt/2 a for accelerated particles."""
    half = 0.5 * dt
    for i in prange(u.shape[0]):
        if accelerates(kind[i]):
            u[i] += half * ax[i]
            v[i] += half * ay[i]


@njit(cache=True)
def max_speed_and_acceleration(kind, phase, u, v, ax, ay, owner, rank, phase_speed, phase_sums):
    """(max |u| over moving particles, max |a| over accelerated ones), for the time-step
    limits; over the moving particles tagged with phase p (a moving wall counts for its
    fluid's), phase_speed[p] gets their max |u|, which scales the shift of that phase, and
    phase_sums[p], phase_sums[P + p] the sum of |u|^2 and the count of those the rank owns
    (owner[i] == rank; owner empty: all), for their rms speed over the ranks."""
    u2 = 0.0
    a2 = 0.0
    n_phases = phase_speed.shape[0]
    phase_speed[:] = 0.0
    phase_sums[:] = 0.0
    every = owner.shape[0] == 0
    for i in range(u.shape[0]):
        if moves(kind[i]):
            speed2 = u[i] * u[i] + v[i] * v[i]
            u2 = max(u2, speed2)
            phase_speed[phase[i]] = max(phase_speed[phase[i]], speed2)
            if every or owner[i] == rank:
                phase_sums[phase[i]] += speed2
                phase_sums[n_phases + phase[i]] += 1.0
        if accelerates(kind[i]):
            a2 = max(a2, ax[i] * ax[i] + ay[i] * ay[i])
    phase_speed[:] = np.sqrt(phase_speed)
    return math.sqrt(u2), math.sqrt(a2)


# Health scan codes (see health.py for the diagnoses).
HEALTHY = 0
NOT_FINITE = 1
DENSITY_RUNAWAY = 2
LEFT_DOMAIN = 3
MACH_EXCEEDED = 4


@njit(parallel=True, cache=True)
def count_unhealthy(
    kind, phase, x, y, u, v, ax, ay, rho, rho0, sound_speed, max_dev, max_mach,
    lo_x, lo_y, hi_x, hi_y,
):  # fmt: skip
    """How many fluid particles fail any test of health_scan (an integer sum: the same on
    any thread count); the parallel fast path of a healthy step, health_scan then names
    the first failure."""
    bad = 0
    for i in prange(x.shape[0]):
        if not has_fluid_state(kind[i]):
            continue
        finite = (
            np.isfinite(x[i]) and np.isfinite(y[i]) and np.isfinite(u[i])
            and np.isfinite(v[i]) and np.isfinite(ax[i]) and np.isfinite(ay[i])
            and np.isfinite(rho[i])
        )  # fmt: skip
        outside = x[i] < lo_x or x[i] > hi_x or y[i] < lo_y or y[i] > hi_y
        limit = sound_speed[phase[i]] * max_mach[phase[i]]
        if (
            not finite
            or (outside and not is_buffer(kind[i]))
            or abs(rho[i] / rho0[phase[i]] - 1.0) > max_dev
            or u[i] * u[i] + v[i] * v[i] > limit * limit
        ):
            bad += 1
    return bad


@njit(cache=True)
def health_scan(
    kind, phase, x, y, u, v, ax, ay, rho, rho0, sound_speed, max_dev, max_mach,
    lo_x, lo_y, hi_x, hi_y,
):  # fmt: skip
    """First unhealthy fluid particle as (code, index), or (HEALTHY, -1).

    Checked in this order, so that the root cause is named: not finite (any of x, y, u, v,
    ax, ay, rho is NaN or infinite); left the domain (outside [lo, hi], the fluid region:
    through a wall or out of the grid in a non-periodic direction); density runaway
    (|rho/rho0 - 1| > max_dev). Buffer particles lie outside the fluid region by design
    (their buffer creates and removes them; a particle past an outlet has become a buffer
    particle or been removed before the check), so they are not tested for leaving it.
    Only when no particle fails those: the particle furthest beyond the weakly-compressible
    range, |u| / c_phase > max_mach[phase] (a silent failure otherwise: the Tait equation of
    state, Eq. 9, keeps the density near rho0 only for Mach numbers well below 1, and a run
    past it goes on with compressible, wrong results). max_mach is per phase.
    """
    worst, fastest = 1.0, -1
    for i in range(x.shape[0]):
        if not has_fluid_state(kind[i]):
            continue
        if not (
            np.isfinite(x[i]) and np.isfinite(y[i]) and np.isfinite(u[i])
            and np.isfinite(v[i]) and np.isfinite(ax[i]) and np.isfinite(ay[i])
            and np.isfinite(rho[i])
        ):  # fmt: skip
            return NOT_FINITE, i
        outside = x[i] < lo_x or x[i] > hi_x or y[i] < lo_y or y[i] > hi_y
        if outside and not is_buffer(kind[i]):
            return LEFT_DOMAIN, i
        if abs(rho[i] / rho0[phase[i]] - 1.0) > max_dev:
            return DENSITY_RUNAWAY, i
        limit = sound_speed[phase[i]] * max_mach[phase[i]]
        excess = (u[i] * u[i] + v[i] * v[i]) / (limit * limit)
        if excess > worst:
            worst, fastest = excess, i
    if fastest >= 0:
        return MACH_EXCEEDED, fastest
    return HEALTHY, -1
