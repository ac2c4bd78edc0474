"""Shape of a 2D droplet from its particles: the Fourier modes of its outline r(theta).

For an outline r(theta) = R (1 + sum_m a_m cos(m theta - phi_m)) close to a circle, the area
moments of the droplet give the modes to first order in a_m:
  sum_drop V r^m e^{i m theta} = pi R^{m+2} a_m e^{i phi_m}.
These are sums over particles, smooth in their positions, so the shape measure does not
jump when a particle crosses a bin edge (which an outline traced from the outermost
particles would, by up to dx/2).
"""

from __future__ import annotations

import numpy as np

MODES = range(2, 9)  # m = 0 is the size, m = 1 a shift of the centre


def outline(x: np.ndarray, y: np.ndarray, vol: np.ndarray, period: float | None = None,
            theta: np.ndarray | None = None) -> tuple[np.ndarray, float]:  # fmt: skip
    """(r(theta) / R, R): the outline from modes 2..8 about the area centroid, R the
    equivalent radius sqrt(area / pi). A droplet in a periodic box must not straddle its
    edge (it is centred in the box by the droplet scenes)."""
    theta = np.linspace(0.0, 2.0 * np.pi, 361) if theta is None else theta
    area = float(np.sum(vol))
    radius = np.sqrt(area / np.pi)
    cx, cy = np.sum(vol * x) / area, np.sum(vol * y) / area
    z = (x - cx) + 1j * (y - cy)
    r = np.ones_like(theta)
    for m in MODES:
        c = np.sum(vol * z**m) / (np.pi * radius ** (m + 2))  # a_m e^{i phi_m}
        r += np.real(c * np.exp(-1j * m * theta))
    return r, radius


def radius_spread(x: np.ndarray, y: np.ndarray, vol: np.ndarray) -> float:
    """(max r - min r) / R of the outline: 0 for a circle, 0.37 for a square."""
    r, _ = outline(x, y, vol)
    return float(r.max() - r.min())
