"""Exact solutions the verification cases compare with."""

from __future__ import annotations

import numpy as np

SERIES_TERMS = 200  # truncation error of both series is below 1e-7 of the maximum here


def poiseuille_startup(y, t: float, width: float, nu: float, force: float) -> np.ndarray:
    """Start-up of plane Poiseuille flow from rest (Morris, Fox & Zhu 1997, Eq. 22).

    u(y, t) = F/(2 nu) y (L - y)
              - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin(pi y (2n+1)/L) exp(-(2n+1)^2 pi^2 nu t/L^2)
    for walls at y = 0 and y = L and a body force F along x.
    """
    y = np.asarray(y, dtype=float)
    L = width
    u = force / (2.0 * nu) * y * (L - y)
    for n in range(SERIES_TERMS):
        k = 2 * n + 1
        u -= (
            4.0 * force * L * L / (nu * np.pi**3 * k**3)
            * np.sin(np.pi * y * k / L) * np.exp(-(k * k) * np.pi**2 * nu * t / (L * L))
        )  # fmt: skip
    return u


def couette_startup(y, t: float, width: float, nu: float, wall_velocity: float) -> np.ndarray:
    """Start-up of plane Couette flow, upper wall at y = L moving at U (Morris et al. 1997).

    u(y, t) = U y/L + sum_{n>=1} 2U/(n pi) (-1)^n sin(n pi y/L) exp(-n^2 pi^2 nu t/L^2)
    """
    y = np.asarray(y, dtype=float)
    L, U = width, wall_velocity
    u = U * y / L
    for n in range(1, SERIES_TERMS + 1):
        u += (
            2.0 * U / (n * np.pi) * (-1.0) ** n
            * np.sin(n * np.pi * y / L) * np.exp(-(n * n) * np.pi**2 * nu * t / (L * L))
        )  # fmt: skip
    return u


def relative_l2(numeric, exact) -> float:
    """||numeric - exact||_2 / ||exact||_2 over the sample points."""
    numeric, exact = np.asarray(numeric, float), np.asarray(exact, float)
    return float(np.sqrt(np.sum((numeric - exact) ** 2) / np.sum(exact**2)))
