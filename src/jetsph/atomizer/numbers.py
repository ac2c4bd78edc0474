"""Derived numbers of an atomizer case, from its inputs only (paper Eq. 2, 14 and 17).

  Re = rho D_h U / mu  (D_h = D_l for the liquid, 2 H_g for the gas)
  We = rho_g D_l (U_g - U_l)^2 / sigma,   M = rho_g U_g^2 / (rho_l U_l^2)
  GLR = m_g / m_l with the mass flows through the round duct pi R_l^2 and the annulus
        pi (R_g^2 - R_i^2) of the axisymmetric nozzle (not of the 2D slice)
  L_c = 6 D_l / sqrt(M)  (potential-core length of Eq. 14, Lasheras et al. 1998)
  U_D = (sqrt(rho_l) U_l + sqrt(rho_g) U_g) / (sqrt(rho_l) + sqrt(rho_g))  (Eq. 17)

The liquid's Reynolds number takes the Newtonian viscosity, or for a Cross liquid its
apparent viscosity (Table 1: 0.151 Pa s for L2).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..analysis.velocities import dimotakis_velocity


@dataclass(frozen=True)
class Inputs:
    """What a case sets [SI]: densities, bulk velocities, viscosities, surface tension and
    the nozzle's liquid diameter, separator thickness and gas height."""

    rho_l: float
    rho_g: float
    u_l: float
    u_g: float
    mu_l: float
    mu_g: float
    sigma: float
    d_l: float
    e_s: float
    h_g: float


@dataclass(frozen=True)
class Numbers:
    """The derived numbers of Table 2 and the text (module doc)."""

    U_l: float
    Re_l: float
    Re_g: float
    We: float
    M: float
    GLR: float
    L_c: float
    U_D: float

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def momentum_flux_ratio(rho_l: float, u_l: float, rho_g: float, u_g: float) -> float:
    """M = rho_g U_g^2 / (rho_l U_l^2) (Eq. 2)."""
    return rho_g * u_g**2 / (rho_l * u_l**2)


def potential_core_length(d_l: float, m: float) -> float:
    """L_c = 6 D_l / sqrt(M) (Eq. 14)."""
    return 6.0 * d_l / math.sqrt(m)


def derived(i: Inputs) -> Numbers:
    r_l = 0.5 * i.d_l
    r_i = r_l + i.e_s
    r_g = r_i + i.h_g
    m = momentum_flux_ratio(i.rho_l, i.u_l, i.rho_g, i.u_g)
    mass_g = i.rho_g * i.u_g * math.pi * (r_g**2 - r_i**2)
    mass_l = i.rho_l * i.u_l * math.pi * r_l**2
    return Numbers(
        U_l=i.u_l,
        Re_l=i.rho_l * i.d_l * i.u_l / i.mu_l,
        Re_g=i.rho_g * 2.0 * i.h_g * i.u_g / i.mu_g,
        We=i.rho_g * i.d_l * (i.u_g - i.u_l) ** 2 / i.sigma,
        M=m,
        GLR=mass_g / mass_l,
        L_c=potential_core_length(i.d_l, m),
        U_D=dimotakis_velocity(i.rho_l, i.u_l, i.rho_g, i.u_g),
    )


def power_law_peak(exponent: float) -> float:
    """Peak / mean velocity of the power-law mean profile (n+1)/n (1 - |2 eta - 1|)^(1/n)."""
    return (exponent + 1.0) / exponent


LAMINAR_PEAK = 1.5  # peak / mean of the plane Poiseuille profile 6 eta (1 - eta)
