"""The Laplacians of the sixth-order hyperviscosity (models.HyperViscosity).

The force pass adds C h^4 mu_ab times the Laplacian of B = lap(lap(u)), so that the whole
term is C h^4 mu lap^3 u: the same Morris, Fox & Zhu (1997) Laplacian as the viscous term,
applied three times. Here are its first two applications,
  lap(f)_a = 2 sum_b V_b F_ab (f_a - f_b)   over neighbours of a's phase and no-slip walls,
and the walls' values between them. A no-slip wall carries the mirror of the fluid's
velocity (Adami et al. 2012, u_w = 2 u_wall - <u>); its Laplacians continue the fluid's,
with <f>_w = sum_f W_wf f_f / sum_f W_wf the Shepard average of its fluid neighbours':
  lap(u)_w = +<lap(u)>_w,   lap(lap(u))_w = -<lap(lap(u))>_w.
At a wall at rest the momentum equation gives nu lap(u) = grad p / rho - g, not zero where
a pressure gradient or a body force drives the flow along it (a channel, the nozzle's gas
annulus), and constant in time where that forcing is, so that lap(lap(u)) = 0 there: the
even continuation of lap(u) and the mirror of lap(lap(u)) hold in every steady
unidirectional flow (lap(u) constant across a Poiseuille profile). Mirroring lap(u) too, as
the velocity, would set it to zero at the wall: its jump there made the hyperviscous
force at the first rows of a steady Poiseuille profile several times the viscous one at
any resolution, and the air Poiseuille start-up at 0.5 ms had nu_fit 1.22 x air's (0.99 x
with the continuation; docs/numerics.md). Within a viscosity group only (phases of one
viscosity: PhaseTable.viscosity_groups), as the force pass's last Laplacian: the velocity
of two phases of different viscosities meets with a kink (mu u' continuous, u' jumping by
their viscosity ratio), which across the interface would count as particle noise (measured
in `gas_over_liquid`, with Eq. 10 between the phases: with all phases the resting liquid
is driven to 12 700 % of its profile in 4000 steps, within the phase 22 %, as without the
hyperviscosity); across an interface of one viscosity the velocity is smooth, and a sum
that stopped there would read its shear as noise (the oscillating droplet of density
ratio 1).

Between viscosity groups the sum stops at the interface, and a one-sided sum reads the
velocity's own gradient there as noise: for a shear G, -G sum_b 2 V_b F_ab (y_b - y_a) =
0.93 G / h at the first row, which drove the first air row of `gas_over_liquid` 28 % fast
and its liquid 5.9 % off in 1e5 steps. So where another group cuts a particle's support
its sum loses the part that a linear field gives it (`cut_support_correction`): the
steady two-layer profile has no Laplacian on either side (tested), as on one phase.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from numba import njit, prange

from . import FASTMATH
from .capabilities import exerts_shear, has_fluid_state
from .cells import wrap_delta
from .quintic import SUPPORT_RADIUS, f_value, w_value


@njit(inline="always", cache=True)
def cut_support_correction(
    kind, phase, group, x, y, f, g, vol, nbr, nbr_count, inv_h, period_x, period_y,
    has_walls, i,
):  # fmt: skip
    """(l_f, l_g, scale) for a particle whose support another viscosity group cuts: its
    Laplacian is (sum - l) * scale. l = grad f_a . M_a is what a linear field contributes to
    the one-sided sum, M_a = 2 sum_b V_b F_ab r_ab over the neighbours that take part (0 on
    a full support), grad f_a their renormalised gradient -B^-1 sum_b V_b (f_b - f_a) F_ab
    r_ab with B = sum_b V_b F_ab r_ab (x) r_ab (exact for a linear field); scale =
    min(-2 / tr B, 2) (1 on a full support, about 2 on half of one) gives the remaining
    sum the weight of a full support on particle noise, up to that of half a support.
    (0, 0, 1) where B is near singular (a particle almost alone in its group: no linear
    part to tell from noise)."""
    mx = 0.0
    my = 0.0
    bxx = 0.0
    bxy = 0.0
    byy = 0.0
    gfx = 0.0
    gfy = 0.0
    ggx = 0.0
    ggy = 0.0
    for j in range(nbr_count[i]):
        k = nbr[i, j]
        fluid = has_fluid_state(kind[k])
        takes_part = (fluid & (group[phase[k]] == group[phase[i]])) | (
            (not fluid) & has_walls & exerts_shear(kind[k])
        )
        dx = wrap_delta(x[i] - x[k], period_x)
        dy = wrap_delta(y[i] - y[k], period_y)
        vf = vol[k] * takes_part * f_value((dx * dx + dy * dy) ** 0.5, inv_h)
        mx += 2.0 * vf * dx
        my += 2.0 * vf * dy
        bxx += vf * dx * dx
        bxy += vf * dx * dy
        byy += vf * dy * dy
        df = f[k] - f[i]
        dg = g[k] - g[i]
        gfx += vf * df * dx
        gfy += vf * df * dy
        ggx += vf * dg * dx
        ggy += vf * dg * dy
    det = bxx * byy - bxy * bxy
    if det <= 0.1 * 0.25 * (bxx + byy) ** 2:
        return 0.0, 0.0, 1.0
    # grad f . M = -(B^-1 sum) . M = sum . (-B^-1 M), B symmetric
    ix, iy = -(byy * mx - bxy * my) / det, -(bxx * my - bxy * mx) / det
    # at most a half support's weight: a particle with fewer of its own neighbours would
    # have its noise damped (and the time step's hyperviscous limit exceeded) many-fold
    return gfx * ix + gfy * iy, ggx * ix + ggy * iy, min(-2.0 / (bxx + byy), 2.0)


@njit(inline="always", cache=True)
def finish_laplacian(
    sf, sg, cut, kind, phase, group, x, y, f, g, vol, nbr, nbr_count, inv_h, period_x,
    period_y, has_walls, i,
):  # fmt: skip
    """The Laplacian of particle i from its sums (sf, sg) over its group and no-slip walls:
    as they are, or where another group's fluid cuts the support (`cut`) corrected by
    `cut_support_correction`."""
    if not cut:
        return sf, sg
    lf, lg, scale = cut_support_correction(
        kind, phase, group, x, y, f, g, vol, nbr, nbr_count, inv_h, period_x, period_y,
        has_walls, i,
    )  # fmt: skip
    return (sf - lf) * scale, (sg - lg) * scale


@njit(parallel=True, fastmath=set(FASTMATH), cache=True)
def laplacian_pass(
    kind, phase, group, x, y, f, g, vol, nbr, nbr_count, inv_h, period_x, period_y, has_walls,
    lap_f, lap_g, active,
):  # fmt: skip
    """lap(f), lap(g) of every particle with a fluid state (Eq. 6) into lap_f, lap_g, over
    the neighbours whose phase is in its phase's viscosity group (group[phase]); no-slip
    walls take part with their f, g (with has_walls), other particles not. Where another
    group's fluid cuts the support, `cut_support_correction` removes the sum's linear part
    and restores its weight (a support cut only by walls or a free surface is left as is)."""
    for i in prange(x.shape[0]):
        if not has_fluid_state(kind[i]) or (active.shape[0] > 0 and not active[i]):
            continue
        sf = 0.0
        sg = 0.0
        cut = False
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            # bitwise, not branches: the loop stays vectorised (measured: 1.5 x faster)
            fluid = has_fluid_state(kind[k])
            same = group[phase[k]] == group[phase[i]]
            takes_part = (fluid & same) | ((not fluid) & has_walls & exerts_shear(kind[k]))
            cut |= fluid & (not same)
            dx = wrap_delta(x[i] - x[k], period_x)
            dy = wrap_delta(y[i] - y[k], period_y)
            m = 2.0 * vol[k] * takes_part * f_value((dx * dx + dy * dy) ** 0.5, inv_h)
            sf += m * (f[i] - f[k])
            sg += m * (g[i] - g[k])
        lap_f[i], lap_g[i] = finish_laplacian(
            sf, sg, cut, kind, phase, group, x, y, f, g, vol, nbr, nbr_count, inv_h,
            period_x, period_y, has_walls, i,
        )  # fmt: skip


@njit(parallel=True, fastmath=set(FASTMATH), cache=True)
def wall_mirror_pass(
    kind, x, y, nbr, nbr_count, inv_h, period_x, period_y, parity, lap_f, lap_g, active
):  # fmt: skip
    """lap_f, lap_g of each no-slip wall particle: `parity` (+1: continued, the first
    Laplacian; -1: mirrored, the second) times the Shepard average of its fluid neighbours'
    (0 where it has none)."""
    inv_h2 = inv_h * inv_h
    for i in prange(x.shape[0]):
        if has_fluid_state(kind[i]) or not exerts_shear(kind[i]):
            continue
        if active.shape[0] > 0 and not active[i]:  # a halo copy: its owner's values come
            continue
        sf = 0.0
        sg = 0.0
        ws = 0.0
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            if not has_fluid_state(kind[k]):
                continue
            dx = wrap_delta(x[i] - x[k], period_x)
            dy = wrap_delta(y[i] - y[k], period_y)
            w = w_value((dx * dx + dy * dy) ** 0.5 * inv_h, inv_h2)
            sf += w * lap_f[k]
            sg += w * lap_g[k]
            ws += w
        lap_f[i] = parity * sf / ws if ws > 0.0 else 0.0
        lap_g[i] = parity * sg / ws if ws > 0.0 else 0.0


@cache
def lattice_laplacian_radius() -> float:
    """The largest eigenvalue of -h^2 lap on the square lattice of spacing h (its symbol
    2 sum_b V_b |F_ab| (1 - cos k.r_ab), maximised over the Brillouin zone): 3.84 for the
    quintic spline at h = dx, at the checkerboard mode. The time-step limit of the
    hyperviscosity follows from it (time_step.py)."""
    reach = int(SUPPORT_RADIUS) + 1
    i = np.arange(-reach, reach + 1, dtype=float)
    rx, ry = (a.ravel() for a in np.meshgrid(i, i))
    r = np.hypot(rx, ry)
    inside = (r > 0.0) & (r < SUPPORT_RADIUS)
    rx, ry, r = rx[inside], ry[inside], r[inside]
    weight = -2.0 * np.array([f_value(q, 1.0) for q in r])  # V_b = h^2 = 1 on the lattice
    k = np.linspace(0.0, np.pi, 65)
    kx, ky = (a.ravel() for a in np.meshgrid(k, k))
    symbol = (weight * (1.0 - np.cos(np.outer(kx, rx) + np.outer(ky, ry)))).sum(axis=1)
    return float(symbol.max())
