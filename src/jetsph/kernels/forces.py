"""Stage 4: momentum equation (Eq. 7) with the pressure (Eq. 8a), viscous (Eq. 8b, 10),
surface-tension (Eq. 8c) and body forces. Built by a factory over frozen flags so that
switched-off terms compile away.

  f_p = - sum_b V_b (p_b + p_a) grad W_ab                                  (Eq. 8a)
  or, with pressure_operator 'density_weighted' (Hu & Adams 2006, used by Adami et al. 2010),
  f_p = - 1/V_a sum_b (V_a^2 + V_b^2) (rho_b p_a + rho_a p_b)/(rho_a + rho_b) grad W_ab,
  f_v =   K sum_b V_b mu_ab (u_ab . r_ab) / (r_ab^2 + eta^2) grad W_ab       (Eq. 8b)
  mu_ab = 2 rho_a rho_b / (rho_a + rho_b) (nu_a + nu_b) / 2                 (Eq. 10)
  du_a/dt = (f_p + f_v) / rho_a + g

with K = 8 in 2D and eta = 0.1 h. The default viscous term is instead mu_ab times the
Laplacian of Eq. 5b, f_v = 2 sum_b V_b mu_ab F_ab u_ab (grad W_ab = F_ab r_ab; Morris, Fox &
Zhu 1997), see NewtonianViscosity.
Surface tension (Adami, Hu & Adams 2010): with the particle curvatures of the curvature
stage (kernels/surface_tension.py), the force is f_st = -sigma kappa~_a grad C_a (Eq. 8c,
delta n = grad C), where kappa~_a is the kernel average of the curvature over a and its
neighbours with a reliable normal on both sides of the interface (the partner phase's
curvature negated, so that it is the curvature of a's phase):
  kappa~_a = sum_b V_b W_ab s_ab kappa_b / sum_b V_b W_ab,  s_ab = +1 (same phase), -1.
A particle's curvature is that of the colour level set through it, 1/(R - d) a distance d
inside a droplet of radius R; the density-weighted colour puts the whole surface force on
the heavy side, so without the average the force acts with the curvature of the heavy side
only, which on a lattice droplet is 20-60 % high while the light side's is as much low
(their mean is within 2 %; tested).
Since rho_a = m_a / V_a exactly (Eq. 6), m_a du_a/dt is V_a (f_p + f_v): antisymmetric in a
and b, so momentum is conserved to round-off.

With `cross` (a Cross phase in the run, Eq. 1) Eq. 10 takes the per-particle viscosities of
the velocity-gradient stage, nu_a = mu_a / rho_a; a wall neighbour takes the viscosity of
the fluid particle it acts on (wall particles have no shear rate of their own).
Corrections of a 2D slice of a round jet, axis y = 0, eps_y = 1 - exp(-y^2/h^2):
  Eq. 15a, b  f_v += mu_a eps_y ((1/y) du/dy, (1/y) dv/dy - v/y^2)   (du/dy, dv/dy: stage)
  Eq. 14      kappa~_a += eps_x eps_y sign(n_y y) / |y| in Eq. 8c, i.e.
              f_curv = -eps_x eps_y sigma_a sign(n_y y)/|y| grad C_a,
              eps_x = (1 - x/L_c)^0.2 on 0 < x < L_c, 1 for x <= 0, 0 for x >= L_c
  Eq. 16      dv_a/dt += -eps_y v_a^2 / y_a   (U_r(y + dy) = U_y (1 - dy/y) along the path),
              by default only where v_a y_a > 0 (moving away from the axis; `converging`)
The sign(n_y y) of Eq. 14 (n the outward normal of a's phase) makes it the azimuthal
curvature of a's own phase: +1/|y| for the jet, -1/|y| for the gas around it, so that both
sides of the interface push the same way, as the two sides of Eq. 8c do. It is taken at
the particle itself: averaging it across the interface as kappa~_a is (tried) leaves the
sheet's jump unchanged at a density ratio of 1000 (6.6 % vs 6.7 % at R = 10 dx; 3.2 % at
R = 20 dx), so that error is not the sampling of 1/|y| (docs/numerics.md).

Each optional term is an inline helper below; adding one (the model, its flag in
kernel_options.KernelOptions, its helper and call here, its arrays in Stepper._forces) is
described in docs/numerics.md, "The step's structure".
"""

from __future__ import annotations

import math
from functools import cache
from typing import TYPE_CHECKING

from numba import njit, prange

from . import FASTMATH
from .capabilities import accelerates, exerts_shear, has_fluid_state
from .cells import wrap_delta
from .quintic import f_value, w_and_f, w_value

if TYPE_CHECKING:
    from ..kernel_options import KernelOptions

VISCOUS_K_2D = 8.0
ETA_OVER_H = 0.1


# -- pair and particle terms -----------------------------------------------------------------
# Each optional term is one inline helper: numba inlines it at the IR level, so the compiled
# pass is the same as if it were written out in the loop (same operations in the same order:
# the results are bitwise those of the hand-inlined pass). A helper returns its contribution;
# the pass decides, from the compile-time options, which helpers it calls.


@njit(inline="always", cache=True)
def pressure_sum(vb, pa, pb, F):
    """Pair factor of Eq. 8a, -V_b (p_a + p_b) F_ab (grad W_ab = F_ab r_ab)."""
    return -vb * (pa + pb) * F


@njit(inline="always", cache=True)
def pressure_density_weighted(va, vb, inv_va, rhoa, rhob, pa, pb, inv_rho_sum, F):
    """Pair factor of the inter-particle averaged pressure of Hu & Adams (2006),
    -(V_a^2 + V_b^2) / V_a (rho_b p_a + rho_a p_b) / (rho_a + rho_b) F_ab."""
    return -(va + vb * vb * inv_va) * (rhob * pa + rhoa * pb) * inv_rho_sum * F


@njit(inline="always", cache=True)
def artificial_viscosity(alpha, ca, cb, inv_h, du_dot_dr, r2, eps2, rhoa, rhob, inv_rho_sum, vb, F):
    """Pair factor of the artificial viscosity of Monaghan (1992), approaching pairs only,
    alpha c_ab h min(u_ab . r_ab, 0) / (r^2 + 0.01 h^2) 2 rho_a rho_b / (rho_a + rho_b) V_b F.

    The min() is branch-free: the sign of u_ab . r_ab is unpredictable, and min() costs less
    than a mispredict."""
    du_dot_dr = min(du_dot_dr, 0.0)
    c_ab = 0.5 * (ca + cb)
    return (
        alpha * c_ab / inv_h * du_dot_dr / (r2 + eps2)
        * 2.0 * rhoa * rhob * inv_rho_sum * vb * F
    )  # fmt: skip


@njit(inline="always", cache=True)
def balsara_factor(dudx, dudy, dvdx, dvdy, c, inv_h):
    """Balsara's (1995) switch f = |div u| / (|div u| + |curl u| + 1e-4 c / h): 0 in a
    shear flow, 1 in compression."""
    div = abs(dudx + dvdy)
    return div / (div + abs(dvdx - dudy) + 1e-4 * c * inv_h)


@njit(inline="always", cache=True)
def riemann_pressure_jump(du_dot_r, r, rho0_a, c_a, rho0_b, c_b, limited):
    """Dissipative pressure of the linearised (acoustic) Riemann problem between a and b
    along e = (r_a - r_b)/r (Zhang, Hu & Adams 2017, JCP 335, Eq. 20-21):
      P_d = Z u_j beta,  u_j = (u_b - u_a) . (r_a - r_b)/r (> 0 when the pair approaches),
      Z = 2 Z_a Z_b/(Z_a + Z_b),  Z = rho0 c,
    with their low-dissipation limiter beta = min(3 max(u_j, 0)/c_ab, 1) ('limited'; c_ab
    = (Z_a + Z_b) / (rho0_a + rho0_b)): zero in expansion and quadratic, rho0 u_j^2, for
    slow approach, so that it does not act as a viscosity proportional to c (the artificial
    viscosity's alpha h c / 8). 'full' is beta = 1 (dissipation in expansion too)."""
    u_j = du_dot_r / r
    za = rho0_a * c_a
    zb = rho0_b * c_b
    inv_z_sum = 1.0 / (za + zb)
    jump = 2.0 * za * zb * inv_z_sum * u_j
    if limited:
        jump *= min(3.0 * max(u_j, 0.0) * (rho0_a + rho0_b) * inv_z_sum, 1.0)
    return jump


@njit(inline="always", cache=True)
def pair_viscosity(rhoa, rhob, mua, mub, inv_rho_sum):
    """rho_a rho_b / (rho_a + rho_b) (nu_a + nu_b) of Eq. 10 (half of mu_ab), one division."""
    return (rhob * mua + rhoa * mub) * inv_rho_sum


@njit(inline="always", cache=True)
def harmonic_viscosity(mua, mub):
    """2 mu_a mu_b / (mu_a + mu_b), the pair viscosity across an interface (Hu & Adams 2006,
    JCP 213): the flux of two layers in series, so that the shear stress is continuous.
    Eq. 10 there is the gas density times the sum of kinematic viscosities, for L1 on air
    5.9 x this and 12 x air's own (docs/numerics.md). Zero when either phase is inviscid."""
    return 2.0 * mua * mub / (mua + mub + 1e-300)


@njit(inline="always", cache=True)
def viscous_monaghan(vb, mu_ab, du_dot_dr, r2, eta2, F):
    """Pair factor of Eq. 8b, K V_b mu_ab (u_ab . r_ab) / (r_ab^2 + eta^2) F_ab, K = 8 (2D)."""
    return VISCOUS_K_2D * vb * mu_ab * du_dot_dr / (r2 + eta2) * F


@njit(inline="always", cache=True)
def viscous_morris(vb, mu_ab, F, du, dv):
    """Pair force of Morris, Fox & Zhu (1997), 2 V_b mu_ab F_ab u_ab (the Laplacian of Eq. 5b
    times mu_ab). F is finite at r = 0: this form needs no eta (which would bias the
    viscosity low by ~0.6 % at h = dx)."""
    m_ab = 2.0 * vb * mu_ab * F
    return m_ab * du, m_ab * dv


@njit(inline="always", cache=True)
def shifting_gradients(vb, F, wr, dx, dy, du, dv):
    """Pair terms of the shift (Lind et al. 2012): of the concentration gradient,
    V_b (1 + 0.2 (W_ab / W(dx))^4) F_ab r_ab, and of the velocity gradient of Eq. 13,
    V_b (u_b - u_a) (x) F_ab r_ab (du = u_b - u_a, dv = v_b - v_a).
    Returns (dC/dx, dC/dy, du/dx, du/dy, dv/dx, dv/dy)."""
    c = vb * (1.0 + 0.2 * wr * wr * wr * wr) * F
    dub = vb * F * du
    dvb = vb * F * dv
    return c * dx, c * dy, dub * dx, dub * dy, dvb * dx, dvb * dy


@njit(inline="always", cache=True)
def transport_stress(vol_b, F, dx, dy, rhoa, ua, va, tua, tva, rhob, ub, vb, tub, tvb):
    """Pair force of the extra stress of the transport-velocity formulation (Adami, Hu &
    Adams 2013, Eq. 8), V_b (A_a + A_b) . grad W_ab with A = rho u (x) (u~ - u) and
    grad W_ab = F_ab r_ab: A . grad W = rho u ((u~ - u) . grad W). Antisymmetric in a and b
    as Eq. 8a (momentum is conserved); (tu, tv) = u~ - u."""
    sa = rhoa * (tua * dx + tva * dy)
    sb = rhob * (tub * dx + tvb * dy)
    m = vol_b * F
    return m * (sa * ua + sb * ub), m * (sa * va + sb * vb)


@njit(inline="always", cache=True)
def cylindrical_viscosity(mua, y, v, dudy, dvdy, inv_h):
    """The axisymmetric viscous terms of a slice, Eq. 15a, b:
    mu_a eps_y ((1/y) du/dy, (1/y) dv/dy - v/y^2)."""
    ey, ey2 = eps_y_over_y(y, inv_h)
    return mua * ey * dudy, mua * (ey * dvdy - ey2 * v)


@njit(inline="always", cache=True)
def radial_velocity(y, v, inv_h, converging):
    """eps_y v_a^2 / y_a, which Eq. 16 subtracts from dv_a/dt (U_r(y + dy) = U_y (1 - dy/y)
    along the path); without `converging` 0 where a moves towards the axis (v y < 0), where
    the term would accelerate it as y v = const, without bound on the axis."""
    ey, _ = eps_y_over_y(y, inv_h)
    if not converging and v * y < 0.0:
        return 0.0
    return ey * v * v


@cache
def make_force_pass(options: KernelOptions):
    """Compile the force pass for one set of kernel options (once per process; on disk, the
    compiled pass is cached per distinct options, see `numba_cache_key`).

    With options.riemann 'limited' / 'full' the pair pressure gains the dissipation of the
    acoustic Riemann solver (Zhang, Hu & Adams 2017, `riemann_pressure_jump`), between fluid
    particles, on the jump left after the linear reconstruction with
    options.riemann_reconstruction; with options.wall_pressure 'mirrored' a wall neighbour
    exerts the pressure of the fluid particle it acts on plus the hydrostatic part of the
    wall pass's extrapolation (kernels/walls.py).

    With options.transport_velocity (Adami, Hu & Adams 2013; models.TransportVelocity) the
    momentum gains the extra stress term between fluid particles (`transport_stress`) and the
    pass writes the transport acceleration a~_a = -2 p_tv / rho_a sum_b V_b grad W_ab (every
    neighbour, walls included, as in Eq. 6) for the next drift.

    With options.harmonic_interface a pair of two phases takes the harmonic mean of their
    viscosities (`harmonic_viscosity`) in place of Eq. 10 (models.NewtonianViscosity).

    With options.hyperviscosity (models.HyperViscosity) the viscous term of each pair of one
    phase (or with a no-slip wall) gains C h^4 times the same Morris form applied to
    lap(lap(u)) of the hyperviscosity stage.

    With shifting, the pass also accumulates the particle-concentration gradient of Lind et
    al. (2012) into gc[:, 0:2] and the velocity gradient of Eq. 13 into gc[:, 2:6] (du/dx,
    du/dy, dv/dx, dv/dy), so the shift can carry the velocity along.
    """
    # Plain bools and strings as closure variables: numba folds them as constants (a switched
    # off term compiles away) and keys its disk cache on their values.
    has_walls = options.has_walls
    viscous = options.viscous
    monaghan = options.viscous_operator == "monaghan"
    shifting = options.shifting
    surface_tension = options.surface_tension
    weighted_pressure = options.pressure_operator == "density_weighted"
    artificial = options.artificial_viscosity
    cross = options.cross
    cylindrical = options.cylindrical_viscosity
    slice_curvature = options.slice_curvature
    radial = options.radial_velocity
    radial_converging = options.radial_converging
    dissipative = options.riemann != "none"
    limited = options.riemann == "limited"
    reconstruction = options.riemann_reconstruction
    mirrored = options.wall_pressure == "mirrored"
    transport = options.transport_velocity
    balsara = options.balsara
    hyper = options.hyperviscosity
    harmonic = options.harmonic_interface
    with_w = shifting or surface_tension  # pair terms that need W_ab besides F_ab

    @njit(parallel=True, fastmath=set(FASTMATH), cache=True)
    def force_pass(
        kind, phase, x, y, u, v, rho, p, vol, nbr, nbr_count, inv_h, period_x, period_y,
        gx, gy, mu, ax, ay, gc, partner, sigma, colour_gx, colour_gy, nx, ny, kappa, alpha,
        sound_speed, mu_p, dudy, dvdy, inv_lc, rho0, p_back, dudx, dvdx, p_tv, tu, tv, tax,
        tay, radial_weight, bilap_u, bilap_v, hyper_h4, viscosity_group, active,
    ):  # fmt: skip
        """Acceleration of every fluid particle; mu is the dynamic viscosity per phase (mu_p
        per particle with `cross`), partner and sigma the surface-tension partner phase and
        coefficient per phase, colour_gx, colour_gy the colour gradient grad C of the
        interface stage; inv_lc = 1 / L_c of Eq. 14 (0: eps_x = 1); radial_weight the
        factor per phase of Eq. 16's correction. With the transport
        velocity, p_tv is its background pressure, tu, tv the u~ - u of the drift, and the
        pass writes the transport acceleration into tax, tay (TransportVelocity). With the
        hyperviscosity, hyper_h4 = C h^4 per phase, viscosity_group the phases' groups of one
        viscosity (its pairs act within one) and bilap_u, bilap_v = lap(lap(u)) of its
        stage. `active` marks the particles to compute (empty: all; under MPI the owned
        ones)."""
        eta2 = (ETA_OVER_H / inv_h) ** 2
        eps2 = 0.01 / (inv_h * inv_h)
        inv_h2 = inv_h * inv_h
        inv_w_dx = 1.0 / w_value(1.0, inv_h2)  # h = dx
        for i in prange(x.shape[0]):
            # halo copies (active False) get their owners' accelerations at the sync point
            if not accelerates(kind[i]) or (active.shape[0] > 0 and not active[i]):
                continue
            pa = p[i]
            rhoa = rho[i]
            mua = mu_p[i] if cross else mu[phase[i]]
            inv_va = 1.0 / vol[i]
            ca = sound_speed[phase[i]]
            h4a = hyper_h4[phase[i]] if hyper else 0.0
            fx = 0.0
            fy = 0.0
            # the shift's concentration gradient and velocity gradient
            conc_gx = 0.0
            conc_gy = 0.0
            uxx = 0.0
            uxy = 0.0
            uyx = 0.0
            uyy = 0.0
            if artificial and balsara:
                fa = balsara_factor(dudx[i], dudy[i], dvdx[i], dvdy[i], ca, inv_h)
            # the transport velocity's sum_b V_b grad W_ab
            tgx = 0.0
            tgy = 0.0
            if surface_tension:
                pha = phase[i]
                q = partner[pha]
                curved = nx[i] != 0.0 or ny[i] != 0.0
                ks = w_value(0.0, inv_h2) * vol[i] * kappa[i]
                ws = w_value(0.0, inv_h2) * vol[i]
            for j in range(nbr_count[i]):
                k = nbr[i, j]
                dx = wrap_delta(x[i] - x[k], period_x)
                dy = wrap_delta(y[i] - y[k], period_y)
                r2 = dx * dx + dy * dy
                if with_w:  # the shift and the curvature average need W: one evaluation
                    W, F = w_and_f(r2**0.5, inv_h, inv_h2)
                else:
                    F = f_value(r2**0.5, inv_h)
                vb = vol[k]
                rhob = rho[k]
                # One reciprocal per pair serves the pressure, viscosity and damping terms.
                inv_rho_sum = 1.0 / (rhoa + rhob)
                pb = p[k]
                if mirrored and not has_fluid_state(kind[k]):
                    pb = pa + pb - p_back  # the wall's p is p_back + its hydrostatic part
                if weighted_pressure:
                    s = pressure_density_weighted(
                        vol[i], vb, inv_va, rhoa, rhob, pa, pb, inv_rho_sum, F
                    )
                else:
                    s = pressure_sum(vb, pa, pb, F)
                # Between fluid particles only: a wall's velocity is the no-slip mirror, whose
                # tangential jump across a thin boundary layer the solver would damp as if it
                # were a compression (measured: 3-13 x air's viscosity in the Couette lid).
                if dissipative and has_fluid_state(kind[k]):
                    du = u[k] - u[i]
                    dv = v[k] - v[i]
                    if reconstruction:
                        # remove the linear part G r_ba of the jump, G averaged over the pair
                        # (r_ba = -(dx, dy))
                        du += 0.5 * ((dudx[i] + dudx[k]) * dx + (dudy[i] + dudy[k]) * dy)
                        dv += 0.5 * ((dvdx[i] + dvdx[k]) * dx + (dvdy[i] + dvdy[k]) * dy)
                    # (p_a + p_b) -> 2 P*, with the same V_b for either pressure form so that
                    # the pair force stays antisymmetric
                    s -= vb * F * riemann_pressure_jump(
                        du * dx + dv * dy, r2**0.5, rho0[phase[i]], ca,
                        rho0[phase[k]], sound_speed[phase[k]], limited,
                    )  # fmt: skip
                if artificial:
                    alpha_ab = alpha
                    if balsara and has_fluid_state(kind[k]):
                        alpha_ab *= 0.5 * (fa + balsara_factor(
                            dudx[k], dudy[k], dvdx[k], dvdy[k], sound_speed[phase[k]], inv_h
                        ))  # fmt: skip
                    elif balsara:
                        alpha_ab *= fa
                    s += artificial_viscosity(
                        alpha_ab, ca, sound_speed[phase[k]], inv_h,
                        (u[i] - u[k]) * dx + (v[i] - v[k]) * dy, r2, eps2, rhoa, rhob,
                        inv_rho_sum, vb, F,
                    )  # fmt: skip
                if viscous:
                    # Free-slip walls exert no shear (Adami et al. 2012): a mask on mu_ab, not
                    # a branch, so that the loop stays vectorised.
                    shear = (not has_walls) | exerts_shear(kind[k])
                    # a no-slip wall mirrors the fluid particle's own velocity: its stress
                    mub = (mu_p[k] if cross else mu[phase[k]]) if has_fluid_state(kind[k]) else mua
                    mu_ab = shear * pair_viscosity(rhoa, rhob, mua, mub, inv_rho_sum)
                    if harmonic:
                        # a select, not a branch (the loop stays vectorised)
                        across = phase[k] != phase[i]
                        mu_ab = across * harmonic_viscosity(mua, mub) + (not across) * mu_ab
                    if monaghan:
                        du_dot_dr = (u[i] - u[k]) * dx + (v[i] - v[k]) * dy
                        s += viscous_monaghan(vb, mu_ab, du_dot_dr, r2, eta2, F)
                    else:
                        vfx, vfy = viscous_morris(vb, mu_ab, F, u[i] - u[k], v[i] - v[k])
                        fx += vfx
                        fy += vfy
                    if hyper:
                        # within a phase or with a wall; bitwise, not `or`: a branch here
                        # stops the loop's vectorisation (measured: the pass took 2.2 x)
                        fluid_k = has_fluid_state(kind[k])
                        same = (viscosity_group[phase[k]] == viscosity_group[phase[i]]) | (
                            not fluid_k
                        )
                        # C h^4 of a fluid pair the mean of its phases' (antisymmetric),
                        # of a wall pair the fluid's
                        h4 = 0.5 * (h4a + fluid_k * hyper_h4[phase[k]] + (not fluid_k) * h4a)
                        hfx, hfy = viscous_morris(
                            vb, h4 * same * mu_ab, F,
                            bilap_u[i] - bilap_u[k], bilap_v[i] - bilap_v[k],
                        )  # fmt: skip
                        fx += hfx
                        fy += hfy
                fx += s * dx
                fy += s * dy
                if transport:
                    tgx += vb * F * dx
                    tgy += vb * F * dy
                    # the extra stress between fluid particles: a wall's u~ is its u (A = 0)
                    if has_fluid_state(kind[k]):
                        afx, afy = transport_stress(
                            vb, F, dx, dy, rhoa, u[i], v[i], tu[i], tv[i], rhob, u[k], v[k],
                            tu[k], tv[k],
                        )  # fmt: skip
                        fx += afx
                        fy += afy
                # The curvature average over neighbours with a reliable normal, on a's
                # side or the partner's (other phases and walls do not take part): a mask,
                # not a branch, so that the loop stays vectorised.
                if surface_tension:
                    same = phase[k] == pha
                    takes_part = (
                        curved
                        & has_fluid_state(kind[k])
                        & ((nx[k] != 0.0) | (ny[k] != 0.0))
                        & (same | (phase[k] == q))
                    )
                    wk, wkk = curvature_average_weights(vb, W, kappa[k], same)
                    ws += takes_part * wk
                    ks += takes_part * wkk
                if shifting:
                    wr = W * inv_w_dx
                    # the velocity carried with the shift sees its viscosity group and the
                    # walls: across an interface of two viscosities the gradient jumps by
                    # their ratio (air's shear carried into L1, measured: 18 x its own
                    # profile in 4000 steps); across one of one viscosity it is smooth
                    own = (viscosity_group[phase[k]] == viscosity_group[phase[i]]) | (
                        not has_fluid_state(kind[k])
                    )
                    gcx, gcy, dxx, dxy, dyx, dyy = shifting_gradients(
                        vb, F, wr, dx, dy, own * (u[k] - u[i]), own * (v[k] - v[i])
                    )
                    conc_gx += gcx
                    conc_gy += gcy
                    uxx += dxx
                    uxy += dxy
                    uyx += dyx
                    uyy += dyy
            if surface_tension:
                curv = ks / ws if curved else 0.0
                if slice_curvature and curved:
                    curv += slice_curvature_term(x[i], y[i], ny[i], inv_h, inv_lc)
                st = -sigma[pha] * curv
                fx += st * colour_gx[i]
                fy += st * colour_gy[i]
            if viscous and cylindrical:
                cfx, cfy = cylindrical_viscosity(mua, y[i], v[i], dudy[i], dvdy[i], inv_h)
                fx += cfx
                fy += cfy
            ax[i] = fx / rhoa + gx
            ay[i] = fy / rhoa + gy
            if radial:
                ay[i] -= radial_weight[phase[i]] * radial_velocity(
                    y[i], v[i], inv_h, radial_converging
                )
            if transport:
                tax[i] = -2.0 * p_tv * tgx / rhoa
                tay[i] = -2.0 * p_tv * tgy / rhoa
            if shifting:
                gc[i, 0] = conc_gx
                gc[i, 1] = conc_gy
                gc[i, 2] = uxx
                gc[i, 3] = uxy
                gc[i, 4] = uyx
                gc[i, 5] = uyy

    return force_pass


@njit(inline="always", cache=True)
def curvature_average_weights(vb, w, kappa_b, same_phase):
    """Neighbour b's terms of the curvature average of Eq. 8c,
    kappa~_a = sum_b V_b W_ab s_ab kappa_b / sum_b V_b W_ab (s_ab = +1 same phase, -1 the
    partner), w = W_ab: returns (V_b W_ab, V_b W_ab s_ab kappa_b)."""
    wk = vb * w
    return wk, (2.0 * same_phase - 1.0) * wk * kappa_b


@njit(inline="always", cache=True)
def eps_y_over_y(y, inv_h):
    """(eps_y / y, eps_y / y^2) with eps_y = 1 - exp(-y^2/h^2) (Eq. 14), finite on the axis:
    their limits at y -> 0 are y/h^2 -> 0 and 1/h^2."""
    q2 = y * y * inv_h * inv_h
    if q2 < 1e-12:
        return y * inv_h * inv_h, inv_h * inv_h
    e = -math.expm1(-q2)
    return e / y, e / (y * y)


@njit(inline="always", cache=True)
def eps_x(x, inv_lc):
    """eps_x = (1 - x/L_c)^0.2 on 0 < x < L_c, 1 upstream (x <= 0), 0 beyond L_c (Eq. 14)."""
    if x <= 0.0:
        return 1.0
    t = 1.0 - x * inv_lc
    return t**0.2 if t > 0.0 else 0.0


@njit(inline="always", cache=True)
def slice_curvature_term(x, y, ny, inv_h, inv_lc):
    """eps_x eps_y sign(n_y y) / |y| (Eq. 14): the azimuthal curvature of a's phase."""
    s = ny * y
    if s == 0.0:
        return 0.0
    ey, _ = eps_y_over_y(y, inv_h)
    return eps_x(x, inv_lc) * ey * (1.0 if s > 0.0 else -1.0) * (1.0 if y > 0.0 else -1.0)
