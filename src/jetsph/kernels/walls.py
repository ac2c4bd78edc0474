"""Stage 2 (scenes with walls): generalized wall boundary of Adami, Hu & Adams (2012).

For each wall particle w, from the fluid particles f around it:
  p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf   (their Eq. 27)
  rho_w from the inverse of Eq. 9, V_w = m_w / rho_w
  u_w = 2 u_prescribed - sum_f u_f W_wf / sum_f W_wf   for no-slip walls (their Eq. 22-23)
Free-slip walls take part in the pressure force only; the force pass skips their viscosity.
Walls here move at a constant prescribed velocity, so a_w = 0.
With `mirrored` (physics.wall_pressure) p_w holds p_back plus the hydrostatic part of Eq. 27
only, (g - a_w) . sum_f rho_f r_wf W_wf / sum_f W_wf: the force pass adds p_a - p_back of the
fluid particle it acts on (a mirrored pressure), while rho_w and V_w stay those of Eq. 27.
With `summation` the wall's density follows Eq. 6 like the fluid's, and its pressure Eq. 9
of its own phase (the phase of the fluid it faces):
  rho_w = m_w (sum_f W_wf + n_w),  p_w = p(rho_w),  V_w = m_w / rho_w,
where n_w (the field wall_fill) is set at the first wall pass so that the start is Eq. 27's
state: the wall particles do not move, so n_w stands for the constant part of the wall
particle's Eq. 6 sum (itself, its wall neighbours and the support that its outer layers
lack), and rho_w changes by m_w times the change of sum_f W_wf, as a fluid particle's does.
A gas particle that approaches the wall then raises the wall's pressure through Eq. 6, as it
raises the liquid's on the other side of a gas layer (docs/numerics.md, "Liquid and gas").
A wall particle with an inflow or outflow buffer particle in its support at the first pass
keeps Eq. 27 throughout (its n_w is set to +inf to say so): a buffer's rows, each given its
next particle only when its last one has moved a spacing on, keep the kernel sum of such a
wall in a sawtooth that a slow row beside the wall draws out over hundreds of microseconds,
at the buffer's upstream end (counted) or at its line (not counted). Buffers do not move, so
the set of such walls is fixed, and a buffer's own kinematics are prescribed: the gas that
Eq. 6 keeps out of a wall (a lip's end face) meets these walls only in a buffer's flow.
"""

import math

from numba import njit, prange

from . import FASTMATH
from .capabilities import has_fluid_state, is_buffer, is_no_slip, is_wall
from .cells import wrap_delta
from .eos import tait_density, tait_pressure
from .quintic import w_value

# physics.wall_pressure, by its index in the wall pass (`mode`)
WALL_PRESSURES = ("extrapolated", "mirrored", "summation")
MIRRORED = 1
SUMMATION = 2
# n_w of a `summation` wall that keeps Eq. 27 (an open boundary's buffer in its support)
FILL_EXTRAPOLATED = math.inf


@njit(parallel=True, cache=True, fastmath=set(FASTMATH))
def wall_pass(
    kind, phase, m, x, y, u, v, rho, p, vol, u_wall, v_wall, nbr, nbr_count, inv_h,
    period_x, period_y, gx, gy, rho0, sound_speed, gamma, p_back, mode, fill, active,
):  # fmt: skip
    """Set p, rho, vol and the viscous velocity (u, v) of every wall particle; `mode` the
    index of physics.wall_pressure in WALL_PRESSURES, `fill` the n_w of `summation` (NaN
    until the first pass sets it; empty for the other modes)."""
    inv_h2 = inv_h * inv_h
    for i in prange(x.shape[0]):
        if not is_wall(kind[i]) or (active.shape[0] > 0 and not active[i]):
            continue
        sw = 0.0
        beside_buffer = False
        sp = 0.0
        srx = 0.0
        sry = 0.0
        su = 0.0
        sv = 0.0
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            if not has_fluid_state(kind[k]):
                continue
            beside_buffer |= is_buffer(kind[k])
            dx = wrap_delta(x[i] - x[k], period_x)
            dy = wrap_delta(y[i] - y[k], period_y)
            w = w_value((dx * dx + dy * dy) ** 0.5 * inv_h, inv_h2)
            sw += w
            sp += p[k] * w
            srx += rho[k] * dx * w
            sry += rho[k] * dy * w
            su += u[k] * w
            sv += v[k] * w
        ph = phase[i]
        if sw > 0.0:
            pw = (sp + gx * srx + gy * sry) / sw
            ut = su / sw
            vt = sv / sw
        else:
            pw = p_back
            ut = u_wall[i]
            vt = v_wall[i]
        rho[i] = tait_density(pw, rho0[ph], sound_speed[ph], gamma[ph], p_back)
        if mode == SUMMATION and fill[i] != fill[i]:  # NaN: the first pass, Eq. 27's state
            fill[i] = FILL_EXTRAPOLATED if beside_buffer else rho[i] / m[i] - sw
        if mode == SUMMATION and fill[i] != FILL_EXTRAPOLATED:
            rho[i] = m[i] * (sw + fill[i])
            p[i] = tait_pressure(rho[i], rho0[ph], sound_speed[ph], gamma[ph], p_back)
        elif mode == MIRRORED and sw > 0.0:
            p[i] = pw - sp / sw + p_back
        else:
            p[i] = pw
        vol[i] = m[i] / rho[i]
        if is_no_slip(kind[i]):
            u[i] = 2.0 * u_wall[i] - ut
            v[i] = 2.0 * v_wall[i] - vt
        else:
            u[i] = ut
            v[i] = vt
