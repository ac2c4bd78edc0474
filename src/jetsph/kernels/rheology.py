"""Velocity-gradient stage (scenes with a Cross phase or the cylindrical viscosity of a 2D
slice): the SPH velocity gradient (paper Eq. 13), the shear rate of the trace-free strain
rate (Eq. 11, 12) and the Cross viscosity (Eq. 1) per particle.

  U_a = sum_b V_b (u_b - u_a) (x) grad W_ab                                   (Eq. 13)
  D = (U + U^T)/2 - tr(U)/N I                                                  (Eq. 11)
  gdot = sqrt(2 tr(D^2)) = sqrt((du/dx - dv/dy)^2 + (du/dy + dv/dx)^2)   (Eq. 12, N = 2)
  mu = (mu0 - mu_inf) / (1 + (tau gdot)^m) + mu_inf                           (Eq. 1)

Guard at walls and where the support is cut off (free surface, few neighbours): Eq. 13 is
multiplied by the inverse of its own moment matrix, M = sum_b V_b (r_b - r_a) (x) grad W_ab,
which makes it exact for a linear velocity field on any support (the kernel-gradient
correction of Bonet & Lok 1999); inside a full lattice M = I to 1e-4, so there it is Eq. 13.
No-slip wall particles take part with the velocity the wall pass gives them (the mirror of
the fluid, so a shear flow continues linearly into the wall); free-slip wall particles do
not (their velocity is the fluid's average, no continuation of the field). Where M cannot be
inverted (nearly collinear or no neighbours: a lone particle or a thread of one row) the
plain Eq. 13 is kept, which is bounded and tends to zero with the neighbours, so an
isolated particle gets gdot = 0 and the zero-shear viscosity mu0.
"""

from numba import njit, prange

from . import FASTMATH
from .capabilities import exerts_shear, has_fluid_state
from .cells import wrap_delta
from .hyperviscosity import finish_laplacian
from .quintic import f_value
from .surface_tension import CONDITION  # det M / tr(M)^2 below which M is not inverted


@njit(cache=True)
def cross_viscosity(shear_rate, mu0, mu_inf, tau, m):
    """Cross model, the paper's Eq. 1: mu = (mu0 - mu_inf) / (1 + (tau gdot)^m) + mu_inf.
    Scalar (in the kernels) or array (figures, exact solutions) shear rate in 1/s."""
    return (mu0 - mu_inf) / (1.0 + (tau * shear_rate) ** m) + mu_inf


@njit(parallel=True, cache=True, fastmath=set(FASTMATH))
def velocity_gradient_pass(
    kind, phase, x, y, u, v, vol, nbr, nbr_count, inv_h, period_x, period_y,
    is_cross, mu_phase, mu0, mu_inf, tau, m, cross, cylindrical, full,
    shear_rate, mu, dudx, dudy, dvdx, dvdy,
    laplacian, group, has_walls, lap_u, lap_v, active,
):  # fmt: skip
    """Per fluid particle: the corrected velocity gradient; with `cross`, the shear rate and
    viscosity (Cross phases, Eq. 1; other phases their constant mu, without any gradient);
    with `cylindrical`, du/dy and dv/dy for the cylindrical Laplacian (Eq. 15); with `full`
    all four components (for the reconstruction of the Riemann dissipation, forces.py).
    With `laplacian`, also the hyperviscosity's first Laplacian of (u, v) into lap_u, lap_v,
    as hyperviscosity.laplacian_pass computes it (over the viscosity group[phase] and, with
    has_walls, the no-slip walls): one loop over the neighbours instead of two (measured in
    docs/performance.md).

    Over the particle's own phase and the no-slip walls: across an interface the velocity
    is continuous but its gradient jumps by the viscosity ratio, and a sum over both phases
    gave the liquid next to the gas the gas's shear (case D at demo scale: its mean
    viscosity 0.091 Pa s with both phases, 0.123 with its own; the paper's 0.122). The
    moment-matrix correction keeps the one-sided sum exact for a linear field."""
    for i in prange(x.shape[0]):
        if not has_fluid_state(kind[i]) or (active.shape[0] > 0 and not active[i]):
            continue
        ph = phase[i]
        need = cylindrical or full or (cross and is_cross[ph])
        if cross:
            mu[i] = mu_phase[ph]
            shear_rate[i] = 0.0
        if not (need or laplacian):
            continue
        # G = sum V F (u_b - u_a) r_ba^T and M = sum V F r_ba r_ba^T (grad W_ab = -F r_ba).
        mxx = 0.0
        mxy = 0.0
        myy = 0.0
        gxx = 0.0
        gxy = 0.0
        gyx = 0.0
        gyy = 0.0
        # a's fields in locals: loaded once, not at every neighbour (measured: 4-7 % of the
        # pass; numba cannot tell that the loop's stores leave them unchanged)
        xa = x[i]
        ya = y[i]
        ua = u[i]
        va = v[i]
        sf = 0.0
        sg = 0.0
        cut = False
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            # a weight, not a branch: the loop stays vectorised (measured: with the branch
            # the pass took 2.1 x as long)
            fluid = has_fluid_state(kind[k])
            takes_part = exerts_shear(kind[k]) & ((not fluid) | (phase[k] == ph))
            dx = wrap_delta(xa - x[k], period_x)
            dy = wrap_delta(ya - y[k], period_y)
            vf = vol[k] * f_value((dx * dx + dy * dy) ** 0.5, inv_h)
            w = takes_part * vf
            du = u[k] - ua
            dv = v[k] - va
            if laplacian:  # the same for every particle: hoisted out of the loop
                same = group[phase[k]] == group[ph]
                lap_part = (fluid & same) | ((not fluid) & has_walls & exerts_shear(kind[k]))
                cut |= fluid & (not same)
                ml = 2.0 * vf * lap_part
                sf += ml * (ua - u[k])
                sg += ml * (va - v[k])
            # grad W_ab = F r_ab with r_ab = r_a - r_b = (dx, dy)
            gxx += w * du * dx
            gxy += w * du * dy
            gyx += w * dv * dx
            gyy += w * dv * dy
            mxx -= w * dx * dx
            mxy -= w * dx * dy
            myy -= w * dy * dy
        if laplacian:
            lap_u[i], lap_v[i] = finish_laplacian(
                sf, sg, cut, kind, phase, group, x, y, u, v, vol, nbr, nbr_count, inv_h,
                period_x, period_y, has_walls, i,
            )  # fmt: skip
        if not need:
            continue
        # U = G M^-1 (U_ij = du_i/dx_j), with M symmetric; plain Eq. 13 where M is singular.
        trace = mxx + myy
        det = mxx * myy - mxy * mxy
        if trace > 0.0 and det > CONDITION * trace * trace:
            ixx = myy / det
            ixy = -mxy / det
            iyy = mxx / det
            uxx = gxx * ixx + gxy * ixy
            uxy = gxx * ixy + gxy * iyy
            uyx = gyx * ixx + gyy * ixy
            uyy = gyx * ixy + gyy * iyy
        else:
            uxx, uxy, uyx, uyy = gxx, gxy, gyx, gyy
        if cylindrical or full:
            dudy[i] = uxy
            dvdy[i] = uyy
        if full:
            dudx[i] = uxx
            dvdx[i] = uyx
        if cross and is_cross[ph]:
            a = uxx - uyy
            b = uxy + uyx
            g = (a * a + b * b) ** 0.5
            shear_rate[i] = g
            mu[i] = cross_viscosity(g, mu0[ph], mu_inf[ph], tau[ph], m[ph])


@njit(cache=True)
def max_kinematic_viscosity(kind, mu, rho):
    """max over fluid particles of mu_a / rho_a, for the viscous time-step limit."""
    out = 0.0
    for i in range(kind.shape[0]):
        if has_fluid_state(kind[i]):
            out = max(out, mu[i] / rho[i])
    return out
