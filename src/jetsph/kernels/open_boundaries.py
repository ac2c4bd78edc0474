"""The buffer pass of the open boundaries (Tafuni, Dominguez, Vacondio & Crespo 2018, CMAME
341, their Sec. 3): the fields of a buffer particle b come from the fluid around its ghost
point g, b mirrored into the fluid about the boundary line, r_g = r_b + 2 d n (d the depth
of b outside the line, n the inward normal). At g a first-order moving-least-squares fit
(Dilts 1999; the first-order consistent interpolation Tafuni et al. use) of the fluid
particles k within the support,
    minimise sum_k V_k W(r_k - r_g) (f_k - f_g - grad f_g . (r_k - r_g))^2,
gives f_g (first-order consistent: exact for a linear field) and grad f_g. The buffer
particle takes f_g, mirrored (below), not Tafuni et al.'s continuation
f_g + grad f_g . (r_b - r_g), whose lever arm of up to 5 h multiplies the noise of grad f_g;
only the outflow pressure uses the gradient, over the depth d. Where the fit is singular
(fewer than three independent fluid points, e.g. a corner) the Shepard average is used.

- inflow: the velocity is prescribed (the particle's own); the pressure is the fit's value
  at the ghost point, p_b = p_g (zero normal gradient: the mirror of the fluid's pressure,
  as at a rigid wall, which a steady prescribed inflow is for a pressure wave; its first-
  order continuation over the lever 2 d, up to 5 h, doubled the start-up water hammer of
  the atomizer's gas duct at its inlet, -20 % density at step 1059 of case A at demo);
- outflow: the velocity is the normal component of the fit's value at the ghost point,
  u_b = (u_g . n) n: zero normal gradient (the outlet's Neumann condition), and no motion
  across the straight duct of the buffer, whose side walls are parallel to n (a slip wall
  beside it does not push buffer particles, which do not accelerate). The first-order
  continuation f_g + grad f_g . (r_b - r_g) of the velocity reaches up to 2 supports from g
  and multiplies the particle-scale noise of grad u_g by up to 5 (d / h up to 2.5, twice):
  in the nearly inviscid gas of the atomizer it pumped the buffer at the outlet's corner
  with a side wall to Mach 0.3 in 1000 steps. The pressure is the prescribed one on the
  line, extended with the fluid's normal gradient times slope[b], p_b = p_out - slope d
  n . grad p_g: slope 1 continues a viscous channel's linear pressure without a kink,
  slope 0 holds p_out through the buffer (models.OutflowBuffer.pressure_slope). Where the
  flow comes in through an outflow, the linear fit at a ghost point beside a side wall (the
  fluid on one side only) overshoots the fluid's velocity, the buffer particles, which do
  not accelerate, push the fluid faster still, and the loop ran away (the atomizer at demo
  scale: a corner buffer at -208 m/s within 230 steps); the Shepard mean (shepard[b]) stays
  within the fluid's velocities (models.OutflowBuffer.shepard_velocity).
Then rho_b from the inverse of Eq. 9 and V_b = m_b / rho_b, as for walls.
"""

import numpy as np
from numba import njit, prange

from .capabilities import accelerates, has_fluid_state, is_buffer
from .cells import CELL_REACH, wrap_delta
from .eos import tait_density
from .quintic import w_value

INFLOW = 0
OUTFLOW = 1
OUTFLOW_ONLY = 2  # an outflow whose buffer never moves inward (no backflow)
# det(M) / M_00^3 below this: the least-squares fit is singular, use the Shepard average.
# With offsets in units of h a full support gives about 0.5 and a half support about 0.05.
SINGULAR = 1e-4


@njit(inline="always", cache=True)
def _solve3(s00, s01, s02, s11, s12, s22, b0, b1, b2):
    """(f, a_x, a_y) of the symmetric 3x3 system M (f, a) = b by Cramer's rule; where M is
    singular, the Shepard value and a zero gradient."""
    c00 = s11 * s22 - s12 * s12
    c01 = s02 * s12 - s01 * s22
    c02 = s01 * s12 - s02 * s11
    det = s00 * c00 + s01 * c01 + s02 * c02
    if det <= SINGULAR * s00 * s00 * s00:
        return b0 / s00, 0.0, 0.0
    c11 = s00 * s22 - s02 * s02
    c12 = s01 * s02 - s00 * s12
    c22 = s00 * s11 - s01 * s01
    inv = 1.0 / det
    f = (c00 * b0 + c01 * b1 + c02 * b2) * inv
    ax = (c01 * b0 + c11 * b1 + c12 * b2) * inv
    ay = (c02 * b0 + c12 * b1 + c22 * b2) * inv
    return f, ax, ay


@njit(parallel=True, cache=True)
def buffer_pass(
    kind, m, x, y, u, v, rho, p, vol, phase, buffer, line_x, line_y, normal_x, normal_y,
    mode, pressure, slope, shepard, cell_start, origin_x, origin_y, inv_cell_x, inv_cell_y,
    ncx, ncy, period_x, period_y, inv_h, support, rho0, sound_speed, gamma, p_back, active,
):  # fmt: skip
    """Set p, rho, vol (and, in outflows, u, v) of every buffer particle (module doc).

    The store must be sorted by cell (cell_start of the last neighbour search). Boundary
    b is the line through (line_x[b], line_y[b]) with inward normal (normal_x[b],
    normal_y[b]), of mode INFLOW, OUTFLOW or OUTFLOW_ONLY (its buffer held where the fluid
    flows in), with the outflow pressure pressure[b] and its
    normal gradient's weight slope[b]; shepard[b] takes an outflow's velocity from the
    Shepard mean instead of the linear fit.
    """
    inv_h2 = inv_h * inv_h
    support2 = support * support
    for i in prange(x.shape[0]):
        if not is_buffer(kind[i]) or (active.shape[0] > 0 and not active[i]):
            continue
        b = buffer[i]
        nx = normal_x[b]
        ny = normal_y[b]
        depth = (line_x[b] - x[i]) * nx + (line_y[b] - y[i]) * ny
        gx = x[i] + 2.0 * depth * nx
        gy = y[i] + 2.0 * depth * ny
        s00 = s01 = s02 = s11 = s12 = s22 = 0.0
        p0 = p1 = p2 = u0 = u1 = u2 = v0 = v1 = v2 = 0.0
        cx = int((gx - origin_x) * inv_cell_x)
        cy = int((gy - origin_y) * inv_cell_y)
        for oy in range(-CELL_REACH, CELL_REACH + 1):
            jy = cy + oy
            if period_y > 0.0:
                jy %= ncy
            elif jy < 0 or jy >= ncy:
                continue
            for ox in range(-CELL_REACH, CELL_REACH + 1):
                jx = cx + ox
                if period_x > 0.0:
                    jx %= ncx
                elif jx < 0 or jx >= ncx:
                    continue
                cell = jy * ncx + jx
                # unsigned bounds: x[k] needs no negative-index test (as in cells.py)
                for k in range(np.uint32(cell_start[cell]), np.uint32(cell_start[cell + 1])):
                    if not has_fluid_state(kind[k]) or is_buffer(kind[k]):
                        continue
                    dx = wrap_delta(x[k] - gx, period_x)
                    dy = wrap_delta(y[k] - gy, period_y)
                    r2 = dx * dx + dy * dy
                    if r2 >= support2:
                        continue
                    w = vol[k] * w_value(r2**0.5 * inv_h, inv_h2)
                    qx = dx * inv_h
                    qy = dy * inv_h
                    s00 += w
                    s01 += w * qx
                    s02 += w * qy
                    s11 += w * qx * qx
                    s12 += w * qx * qy
                    s22 += w * qy * qy
                    p0 += w * p[k]
                    p1 += w * p[k] * qx
                    p2 += w * p[k] * qy
                    u0 += w * u[k]
                    u1 += w * u[k] * qx
                    u2 += w * u[k] * qy
                    v0 += w * v[k]
                    v1 += w * v[k] * qx
                    v2 += w * v[k] * qy
        ph = phase[i]
        if mode[b] == INFLOW:
            if s00 > 0.0:
                p[i], _, _ = _solve3(s00, s01, s02, s11, s12, s22, p0, p1, p2)
        else:
            pb = pressure[b]
            if s00 > 0.0:
                fp, apx, apy = _solve3(s00, s01, s02, s11, s12, s22, p0, p1, p2)
                pb -= slope[b] * depth * inv_h * (apx * nx + apy * ny)
                if shepard[b]:  # the weighted mean: within the fluid's range
                    fu = u0 / s00
                    fv = v0 / s00
                else:
                    fu, _, _ = _solve3(s00, s01, s02, s11, s12, s22, u0, u1, u2)
                    fv, _, _ = _solve3(s00, s01, s02, s11, s12, s22, v0, v1, v2)
                un = fu * nx + fv * ny
                if mode[b] == OUTFLOW_ONLY and un > 0.0:  # n points inward: no backflow
                    un = 0.0
                u[i] = un * nx
                v[i] = un * ny
            p[i] = pb
        rho[i] = tait_density(p[i], rho0[ph], sound_speed[ph], gamma[ph], p_back)
        vol[i] = m[i] / rho[i]


@njit(cache=True)
def life_cycle_candidates(
    kind, x, y, line_x, line_y, normal_x, normal_y, tangent_x, tangent_y, width, depth
):  # fmt: skip
    """Indices, increasing, of the particles whose kind the life cycle of the open
    boundaries (open_boundaries.OpenBoundaries.update) may change: buffer particles, and
    free fluid particles (fluid state, accelerated, not in a buffer) closer than a buffer
    depth to the outside of a boundary line b, i.e. inward distance below depth[b] and
    lateral position within width[b] widened by depth[b] at both ends. A superset of those
    the rules convert or remove (which are outside the line, within the width), so that
    the rules, run on these alone, do what they would do on every particle."""
    out = np.empty(x.shape[0], dtype=np.int64)
    count = 0
    for i in range(x.shape[0]):
        kd = kind[i]
        candidate = is_buffer(kd)
        if not candidate and has_fluid_state(kd) and accelerates(kd):
            for b in range(line_x.shape[0]):
                rx = x[i] - line_x[b]
                ry = y[i] - line_y[b]
                inward = rx * normal_x[b] + ry * normal_y[b]
                lateral = rx * tangent_x[b] + ry * tangent_y[b]
                if inward < depth[b] and -depth[b] <= lateral <= width[b] + depth[b]:
                    candidate = True
                    break
        if candidate:
            out[count] = i
            count += 1
    return out[:count]
