"""Time-step control for the kick-drift-kick scheme.

The paper is silent on integration; we use the symplectic kick-drift-kick (velocity Verlet)
with one force evaluation per step, which suits Eq. 6 (positions alone give the density):
  u^{n+1/2} = u^n + dt/2 a^n,  x^{n+1} = x^n + dt u^{n+1/2},
  a^{n+1} = a(x^{n+1}, u^{n+1/2}),  u^{n+1} = u^{n+1/2} + dt/2 a^{n+1}.
Limits (Adami, Hu & Adams 2012/2013; Morris et al. 1997), h the smoothing length:
  acoustic  dt <= cfl h / (c_max + |u|_max)
  viscous   dt <= viscous_factor h^2 / max(nu_max, nu_h)   (nu_max: the largest current
            mu_a/rho_a over the fluid when a phase is Cross, Eq. 1; else the phases' largest
            mu/rho0; nu_h the largest nu_p (1 + C_p lambda^2) over the phases p with a
            hyperviscosity C_p, nu_p = mu0/rho0 for a Cross phase, lambda = 3.84 the largest
            eigenvalue of -h^2 lap on the lattice: the hyperviscous rate C nu lambda^3 / h^2
            adds to the viscous nu lambda / h^2 at the fastest mode)
  force     dt <= force_factor sqrt(h / |a|_max)
  capillary dt <= capillary_factor sqrt(rho_mean h^3 / (2 pi sigma))  per surface-tension
            pair, rho_mean the mean of the pair's reference densities (Brackbill, Kothe &
            Zemach 1992; Adami, Hu & Adams 2010)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

# The largest eigenvalue of -h^2 lap on the lattice for the quintic spline at h = dx (the
# checkerboard's), as kernels.hyperviscosity.lattice_laplacian_radius computes it (tested
# equal): a constant here, so that planning a run (jetsph info) does not import numba.
LATTICE_LAPLACIAN_RADIUS = 3.842752374593087


@dataclass(frozen=True)
class TimeStepControl:
    h: float
    c_max: float
    nu_max: float
    cfl: float = 0.25
    viscous_factor: float = 0.125
    force_factor: float = 0.25
    capillary_factor: float = 0.25
    capillary_pairs: tuple[tuple[float, float], ...] = ()  # (sigma, rho_mean) per pair
    hyper_nu: float = 0.0  # nu_h: the largest nu_p (1 + C_p lambda^2) (hyperviscous_nu)
    fixed_dt: float | None = None

    def limits(self, u_max: float, a_max: float, nu_max: float | None = None) -> dict[str, float]:
        """Each stability limit in seconds (infinite where the term is absent); nu_max, when
        given, replaces the constant one (the current viscosity of a Cross run)."""
        nu = max(self.nu_max if nu_max is None else nu_max, self.hyper_nu)
        out = {"acoustic": self.cfl * self.h / (self.c_max + u_max)}
        out["viscous"] = self.viscous_factor * self.h**2 / nu if nu > 0 else math.inf
        out["force"] = self.force_factor * math.sqrt(self.h / a_max) if a_max > 0 else math.inf
        out["capillary"] = min(
            (
                self.capillary_factor * math.sqrt(rho * self.h**3 / (2.0 * math.pi * sigma))
                for sigma, rho in self.capillary_pairs
            ),
            default=math.inf,
        )
        return out

    def dt(self, u_max: float, a_max: float, nu_max: float | None = None) -> float:
        if self.fixed_dt is not None:
            return self.fixed_dt
        return min(self.limits(u_max, a_max, nu_max).values())


def hyperviscous_nu(nu: Sequence[float], coefficients: Sequence[float]) -> float:
    """nu_h of the viscous limit: the largest nu_p (1 + C_p lambda^2) over the phases p
    with a hyperviscosity (0 where none has one)."""
    pairs = zip(nu, coefficients, strict=True)
    factor = LATTICE_LAPLACIAN_RADIUS**2
    return max((n * (1.0 + c * factor) for n, c in pairs if c > 0), default=0.0)
