"""Agreement of a result between two resolutions of a run (the paper's case E at 10 and 20 um:
CSD peaks at 1252 and 1307 Hz, Figs. 15-16, and matching viscosity profiles, Fig. 17)."""

from __future__ import annotations

import numpy as np
from scipy.integrate import trapezoid

__all__ = ["compare_frequencies", "compare_profiles"]


def compare_frequencies(reference: float, other: float) -> float:
    """Signed relative difference (other - reference) / reference of two peak frequencies."""
    if reference == 0:
        raise ValueError("the reference frequency is zero")
    return (other - reference) / reference


def compare_profiles(x_ref: np.ndarray, y_ref: np.ndarray, x: np.ndarray, y: np.ndarray) -> float:
    """Relative L2 difference ||y - y_ref|| / ||y_ref|| of two profiles (x ascending) on their
    common x range.

    Both are linearly interpolated onto the union of their abscissae inside the overlap of
    their x ranges (NaN entries, e.g. empty bins, are dropped first) and the norms are
    integrals over x (trapezoidal rule).
    """
    x_ref, y_ref, x, y = (np.asarray(a, dtype=np.float64) for a in (x_ref, y_ref, x, y))
    ok_ref, ok = np.isfinite(y_ref), np.isfinite(y)
    x_ref, y_ref, x, y = x_ref[ok_ref], y_ref[ok_ref], x[ok], y[ok]
    if x_ref.size < 2 or x.size < 2:
        raise ValueError("each profile needs at least two finite points")
    lo, hi = max(x_ref.min(), x.min()), min(x_ref.max(), x.max())
    if lo >= hi:
        raise ValueError(f"the profiles do not overlap in x ({lo:g} >= {hi:g})")
    grid = np.union1d(x_ref, x)
    grid = grid[(grid >= lo) & (grid <= hi)]
    a = np.interp(grid, x_ref, y_ref)
    b = np.interp(grid, x, y)
    norm = trapezoid(a**2, grid)
    if norm == 0:
        raise ValueError("the reference profile is zero on the common range")
    return float(np.sqrt(trapezoid((b - a) ** 2, grid) / norm))
