"""Reference velocity of the liquid-gas shear layer."""

from __future__ import annotations

import math

__all__ = ["dimotakis_velocity"]


def dimotakis_velocity(rho_l: float, u_l: float, rho_g: float, u_g: float) -> float:
    """Dimotakis (1986) convective velocity of a two-stream shear layer, the paper's Eq. 17:
    U_D = (sqrt(rho_l) U_l + sqrt(rho_g) U_g) / (sqrt(rho_l) + sqrt(rho_g)) [m/s]."""
    if rho_l <= 0 or rho_g <= 0:
        raise ValueError(f"densities must be positive, got rho_l={rho_l}, rho_g={rho_g}")
    w_l, w_g = math.sqrt(rho_l), math.sqrt(rho_g)
    return (w_l * u_l + w_g * u_g) / (w_l + w_g)
