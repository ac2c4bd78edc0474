"""Tait equation of state with background pressure (paper Eq. 9) and its inverse."""

from numba import njit


@njit(inline="always", cache=True)
def tait_pressure(rho: float, rho0: float, c: float, gamma: float, p_back: float) -> float:
    """p = rho0 c^2 / gamma [(rho/rho0)^gamma - 1] + p_back   (Eq. 9)."""
    return rho0 * c * c / gamma * ((rho / rho0) ** gamma - 1.0) + p_back


@njit(inline="always", cache=True)
def tait_density(p: float, rho0: float, c: float, gamma: float, p_back: float) -> float:
    """Inverse of Eq. 9: the density at which the phase has pressure p.

    Pressures below the cavitation limit p_back - rho0 c^2/gamma have no density; they are
    clipped to a tiny positive density ratio so that a wall in tension stays finite.
    """
    base = (p - p_back) * gamma / (rho0 * c * c) + 1.0
    if base < 1e-6:
        base = 1e-6
    return rho0 * base ** (1.0 / gamma)
