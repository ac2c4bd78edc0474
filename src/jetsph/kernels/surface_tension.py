"""Stage 3 (scenes with an interface): colour gradient and interface normal for the
continuum surface force of Adami, Hu & Adams (2010), paper Eq. 8c.

For a particle a whose phase has a surface-tension partner phase q, the colour is
c_b = 1 on particles of phase q and c_b = 0 elsewhere, so c_a = 0, and their Eq. 14-15
(the density-weighted inter-particle colour c~_ab = rho_a / (rho_a + rho_b) c_b) reads

  grad C_a = 1/V_a sum_{b in q} (V_a^2 + V_b^2) rho_a / (rho_a + rho_b) grad W_ab .

It points out of a's phase into q. The density weight puts almost all of the interface on
the heavy side at a density ratio of 1000 (the light phase sees 1/1000 of the colour jump),
so that the light phase is not accelerated by a force meant for the heavy one. Taking each
particle's colour as "the other phase" (c_a = 0) rather than one colour field for both
sides removes the gradient-of-a-constant term sum_b (V_a^2 + V_b^2) grad W_ab that a
single colour field leaves on the side where c = 1 (zero only on a perfect lattice).

The normal n_a = grad C_a / |grad C_a| is kept only where it is reliable,
|grad C_a| > RELIABLE_NORMAL / h times the phase's share rho0_a / (rho0_a + rho0_q) of the
colour jump (Morris 2000: a cut-off removes the noisy normals at the edge of the interface
zone); elsewhere n_a = 0.

The curvature pass then takes the divergence of n by the reproducing divergence of their
Eq. 20, over the neighbours b with a reliable normal in a's phase or its partner phase (the
partner's normal reversed, so that n is the outward normal of a's phase on both sides):
  kappa_a = d sum_b V_b (n_a - n_b) . grad W_ab / sum_b V_b r_ab . grad W_ab   (d = 2),
which is div n (> 0 for a convex blob of a's phase). That scalar normalisation is exact for
a linear n only where the reliable neighbours are isotropic around a; in the band of
reliable normals at an interface they are not, so we use the tensor form of the same
reproducing idea, kappa_a = tr(M^-1 G) with M = sum_b V_b (r_b - r_a) (x) grad W_ab and
G = sum_b V_b grad W_ab (x) (n_b - n_a), exact for a linear n on any support (the kernel
gradient correction of Bonet & Lok 1999); see `curvature`. The force pass averages the
curvature across the interface and applies Eq. 8c.
"""

from numba import njit, prange

from . import FASTMATH
from .capabilities import has_fluid_state
from .cells import wrap_delta
from .quintic import f_value

RELIABLE_NORMAL = 0.01
CONDITION = 0.05  # det M / tr(M)^2 below which M is not inverted (isotropic support: 0.25)


@njit(parallel=True, cache=True, fastmath=set(FASTMATH))
def colour_gradient_pass(
    kind, phase, x, y, rho, vol, nbr, nbr_count, inv_h, period_x, period_y,
    partner, rho0, cx, cy, nx, ny, active,
):  # fmt: skip
    """Colour gradient (cx, cy) and reliable unit normal (nx, ny) of every fluid particle."""
    for i in prange(x.shape[0]):
        if active.shape[0] > 0 and not active[i]:  # a halo copy: its owner's values come
            continue
        cx[i] = 0.0
        cy[i] = 0.0
        nx[i] = 0.0
        ny[i] = 0.0
        if not has_fluid_state(kind[i]):
            continue
        ph = phase[i]
        q = partner[ph]
        if q < 0:
            continue
        va = vol[i]
        va2 = va * va
        rhoa = rho[i]
        sx = 0.0
        sy = 0.0
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            if not has_fluid_state(kind[k]) or phase[k] != q:
                continue
            dx = wrap_delta(x[i] - x[k], period_x)
            dy = wrap_delta(y[i] - y[k], period_y)
            F = f_value((dx * dx + dy * dy) ** 0.5, inv_h)
            c = (va2 + vol[k] * vol[k]) * rhoa / (rhoa + rho[k]) * F
            sx += c * dx
            sy += c * dy
        gx = sx / va
        gy = sy / va
        cx[i] = gx
        cy[i] = gy
        mag = (gx * gx + gy * gy) ** 0.5
        share = rho0[ph] / (rho0[ph] + rho0[q])
        if mag > RELIABLE_NORMAL * inv_h * share:
            nx[i] = gx / mag
            ny[i] = gy / mag


@njit(inline="always", cache=True)
def curvature(mxx, mxy, myy, gxx, gxy, gyx, gyy):
    """div n = tr(M^-1 G); where the reliable neighbours are too few to invert M (nearly
    collinear), the scalar normalisation of Adami et al. (2010, Eq. 20) instead."""
    trace = mxx + myy
    if trace <= 0.0:
        return 0.0
    det = mxx * myy - mxy * mxy
    if det > CONDITION * trace * trace:
        return (myy * gxx - mxy * gyx - mxy * gxy + mxx * gyy) / det
    return 2.0 * (gxx + gyy) / trace


@njit(parallel=True, cache=True, fastmath=set(FASTMATH))
def curvature_pass(
    kind, phase, x, y, vol, nbr, nbr_count, inv_h, period_x, period_y, partner, nx, ny, kappa,
    active,
):  # fmt: skip
    """Curvature kappa = div n of every fluid particle with a reliable normal (else 0)."""
    for i in prange(x.shape[0]):
        if active.shape[0] > 0 and not active[i]:  # a halo copy: its owner's values come
            continue
        kappa[i] = 0.0
        nxa = nx[i]
        nya = ny[i]
        if not has_fluid_state(kind[i]) or (nxa == 0.0 and nya == 0.0):
            continue
        pha = phase[i]
        q = partner[pha]
        # M = -sum V F r r^T and G_ij = sum V F r_i (n_b - n_a)_j, with grad W_ab = F r_ab.
        mxx = 0.0
        mxy = 0.0
        myy = 0.0
        gxx = 0.0
        gxy = 0.0
        gyx = 0.0
        gyy = 0.0
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            if not has_fluid_state(kind[k]):
                continue
            phb = phase[k]
            nxb = nx[k]
            nyb = ny[k]
            if (nxb == 0.0 and nyb == 0.0) or (phb != pha and phb != q):
                continue
            if phb != pha:
                nxb = -nxb
                nyb = -nyb
            dx = wrap_delta(x[i] - x[k], period_x)
            dy = wrap_delta(y[i] - y[k], period_y)
            w = vol[k] * f_value((dx * dx + dy * dy) ** 0.5, inv_h)
            mxx -= w * dx * dx
            mxy -= w * dx * dy
            myy -= w * dy * dy
            gxx += w * dx * (nxb - nxa)
            gxy += w * dx * (nyb - nya)
            gyx += w * dy * (nxb - nxa)
            gyy += w * dy * (nyb - nya)
        kappa[i] = curvature(mxx, mxy, myy, gxx, gxy, gyx, gyy)
