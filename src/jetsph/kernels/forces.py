"""Stage 3: momentum equation (Eq. 7) with the pressure (Eq. 8a), viscous (Eq. 8b, 10) and
body forces. Built by a factory over frozen flags so that switched-off terms compile away.

  f_p = - sum_b V_b (p_b + p_a) grad W_ab                                  (Eq. 8a)
  f_v =   K sum_b V_b mu_ab (u_ab . r_ab) / (r_ab^2 + eta^2) grad W_ab       (Eq. 8b)
  mu_ab = 2 rho_a rho_b / (rho_a + rho_b) (nu_a + nu_b) / 2                 (Eq. 10)
  du_a/dt = (f_p + f_v) / rho_a + g

with K = 8 in 2D and eta = 0.1 h. The default viscous term is instead mu_ab times the
Laplacian of Eq. 5b, f_v = 2 sum_b V_b mu_ab F_ab u_ab (grad W_ab = F_ab r_ab; Morris, Fox &
Zhu 1997), see NewtonianViscosity.
Since rho_a = m_a / V_a exactly (Eq. 6), m_a du_a/dt is V_a (f_p + f_v): antisymmetric in a
and b, so momentum is conserved to round-off.
"""

from functools import cache

from numba import njit, prange

from ..particles import FLUID, WALL_FREE_SLIP
from . import FASTMATH
from .cells import wrap_delta
from .quintic import f_value, w_value

VISCOUS_K_2D = 8.0
ETA_OVER_H = 0.1


@cache
def make_force_pass(
    has_walls: bool, viscous: bool, viscous_operator: str = "morris", shifting: bool = False
):
    """Compile the force pass for one set of flags (cached per process).

    With shifting, the pass also accumulates the particle-concentration gradient of Lind et
    al. (2012), grad C_a = sum_b V_b (1 + 0.2 (W_ab / W(dx))^4) grad W_ab, into gc[:, 0:2],
    and the velocity gradient of Eq. 13, grad u_a = sum_b V_b (u_b - u_a) (x) grad W_ab,
    into gc[:, 2:6] (du/dx, du/dy, dv/dx, dv/dy), so the shift can carry the velocity along.
    """
    K = VISCOUS_K_2D
    monaghan = viscous_operator == "monaghan"

    @njit(parallel=True, fastmath=set(FASTMATH))
    def force_pass(
        kind, phase, x, y, u, v, rho, p, vol, nbr, nbr_count, inv_h, period_x, period_y,
        gx, gy, mu, ax, ay, gc,
    ):  # fmt: skip
        """Acceleration of every fluid particle; mu is the dynamic viscosity per phase."""
        eta2 = (ETA_OVER_H / inv_h) ** 2
        inv_h2 = inv_h * inv_h
        inv_w_dx = 1.0 / w_value(1.0, inv_h2)  # h = dx
        for i in prange(x.shape[0]):
            if kind[i] != FLUID:
                continue
            pa = p[i]
            rhoa = rho[i]
            nua = mu[phase[i]] / rhoa
            fx = 0.0
            fy = 0.0
            cx = 0.0
            cy = 0.0
            uxx = 0.0
            uxy = 0.0
            uyx = 0.0
            uyy = 0.0
            for j in range(nbr_count[i]):
                k = nbr[i, j]
                dx = wrap_delta(x[i] - x[k], period_x)
                dy = wrap_delta(y[i] - y[k], period_y)
                r2 = dx * dx + dy * dy
                F = f_value(r2**0.5, inv_h)
                vb = vol[k]
                s = -vb * (pa + p[k]) * F
                # Free-slip walls exert no shear (Adami et al. 2012).
                if viscous and (not has_walls or kind[k] != WALL_FREE_SLIP):
                    rhob = rho[k]
                    mu_ab = rhoa * rhob / (rhoa + rhob) * (nua + mu[phase[k]] / rhob)
                    if monaghan:
                        du_dot_dr = (u[i] - u[k]) * dx + (v[i] - v[k]) * dy
                        s += K * vb * mu_ab * du_dot_dr / (r2 + eta2) * F
                    else:
                        # F is finite at r = 0: this form needs no eta (which would bias
                        # the viscosity low by ~0.6% at h = dx).
                        m_ab = 2.0 * vb * mu_ab * F
                        fx += m_ab * (u[i] - u[k])
                        fy += m_ab * (v[i] - v[k])
                fx += s * dx
                fy += s * dy
                if shifting:
                    wr = w_value(r2**0.5 * inv_h, inv_h2) * inv_w_dx
                    c = vb * (1.0 + 0.2 * wr * wr * wr * wr) * F
                    cx += c * dx
                    cy += c * dy
                    dub = vb * F * (u[k] - u[i])
                    dvb = vb * F * (v[k] - v[i])
                    uxx += dub * dx
                    uxy += dub * dy
                    uyx += dvb * dx
                    uyy += dvb * dy
            ax[i] = fx / rhoa + gx
            ay[i] = fy / rhoa + gy
            if shifting:
                gc[i, 0] = cx
                gc[i, 1] = cy
                gc[i, 2] = uxx
                gc[i, 3] = uxy
                gc[i, 4] = uyx
                gc[i, 5] = uyy

    return force_pass
