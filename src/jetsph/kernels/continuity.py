"""Stage 1 with physics.density `continuity`: the density integrated in time instead of Eq. 6.

  d rho_a/dt = rho_a sum_b V_b (u_a - u_b) . grad W_ab                       (continuity)
               + 2 delta h c_a sum_b V_b (rho_a - rho_b) F_ab    (b fluid; density diffusion)

with V_b = m_b / rho_b and grad W_ab = F_ab r_ab. The first term is the continuity equation
in the form that vanishes for a uniform velocity on any particle set (Monaghan 1992). The
second is the density diffusion of Molteni & Colagrossi (2009), Antuono et al.'s (2010)
delta-SPH term D_a = delta h c sum_b psi_ab . grad_a W_ab V_b with psi_ab = 2 (rho_b - rho_a)
(r_b - r_a) / |r_b - r_a|^2, without its renormalised-gradient correction: delta h c times
Brookshaw's Laplacian of rho (the operator of the viscous term). It runs over fluid pairs
only, so that no density diffuses through a wall (zero flux there) and the sum of V_a D_a
over the fluid is zero. A wall neighbour enters the continuity term with its prescribed
velocity (u_wall, v_wall; its u, v hold the no-slip mirror of the viscous term) and the
volume m_w / rho_w of the last wall pass.
The time integration (Stepper): the first half kick rho += dt/2 drho with the last rate
after the drift, then this stage's rate at the new positions, u^{n+1/2} and that half-step
density, and the second half kick rho += dt/2 drho before Eq. 9, so that the force pass
sees the density of the step's end (velocity Verlet, the rate taking u^{n+1/2} as the
viscous force does).
"""

from numba import njit, prange

from . import FASTMATH
from .capabilities import has_fluid_state, is_wall
from .cells import wrap_delta
from .eos import tait_pressure
from .quintic import f_value


@njit(parallel=True, cache=True, fastmath=set(FASTMATH))
def continuity_rate(
    kind, phase, m, x, y, u, v, rho, u_wall, v_wall, nbr, nbr_count, inv_h, period_x,
    period_y, diffusion, sound_speed, drho, active,
):  # fmt: skip
    """drho_a of the continuity equation and the density diffusion (module docstring) for
    every fluid particle; `diffusion` is delta (0: none). u_wall, v_wall may be empty in a
    scene without walls."""
    h = 1.0 / inv_h
    for i in prange(x.shape[0]):
        if not has_fluid_state(kind[i]) or (active.shape[0] > 0 and not active[i]):
            continue
        div = 0.0
        lap = 0.0
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            dx = wrap_delta(x[i] - x[k], period_x)
            dy = wrap_delta(y[i] - y[k], period_y)
            f = f_value((dx * dx + dy * dy) ** 0.5, inv_h)
            vb = m[k] / rho[k]
            if is_wall(kind[k]):
                div += vb * ((u[i] - u_wall[k]) * dx + (v[i] - v_wall[k]) * dy) * f
            else:
                div += vb * ((u[i] - u[k]) * dx + (v[i] - v[k]) * dy) * f
                lap += vb * (rho[i] - rho[k]) * f
        drho[i] = rho[i] * div + 2.0 * diffusion * h * sound_speed[phase[i]] * lap


@njit(parallel=True, cache=True)
def kick_density(kind, phase, m, rho, drho, half_dt, rho0, sound_speed, gamma, p_back, p, vol):
    """rho += half_dt drho for fluid particles, then p by Eq. 9 and V = m / rho (half_dt 0:
    the pressure and volume of the density as it is, after a restart)."""
    for i in prange(rho.shape[0]):
        if not has_fluid_state(kind[i]):
            continue
        rho[i] += half_dt * drho[i]
        ph = phase[i]
        p[i] = tait_pressure(rho[i], rho0[ph], sound_speed[ph], gamma[ph], p_back)
        vol[i] = m[i] / rho[i]
