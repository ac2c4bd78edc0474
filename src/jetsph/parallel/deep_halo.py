"""Where the halo must reach farther than a support: rectangles whose particles are copied
to every rank within a longer reach.

A pass that reads the particles around a point other than a particle's own (the open
boundaries' ghost points, mirrored up to two buffer depths into the fluid) needs them on
the rank of the particle, which may be farther than a support from them. A halo as deep as
that everywhere costs a rank of the paper's 20 um case three times the copies (9 spacings
instead of 3 around a box of about 48); copying at the longer reach only the particles in
the zones the pass can read keeps every other rank's band a support deep.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DeepZone:
    """The rectangle origin + a normal + b tangent, a in [normal_lo, normal_hi] and b in
    [tangent_lo, tangent_hi] (normal and tangent unit vectors at right angles)."""

    origin: tuple[float, float]
    normal: tuple[float, float]
    normal_lo: float
    normal_hi: float
    tangent_lo: float
    tangent_hi: float

    @property
    def tangent(self) -> tuple[float, float]:
        return (-self.normal[1], self.normal[0])


@dataclass(frozen=True)
class DeepHalo:
    """Particles in any of `zones` are copied to the ranks within `reach` of them."""

    reach: float
    zones: tuple[DeepZone, ...]

    def table(self) -> np.ndarray:
        """The zones as rows (ox, oy, nx, ny, a_lo, a_hi, b_lo, b_hi), as
        kernels/halo.py reads them."""
        rows = [
            (*z.origin, *z.normal, z.normal_lo, z.normal_hi, z.tangent_lo, z.tangent_hi)
            for z in self.zones
        ]
        return np.array(rows, dtype=np.float64).reshape(-1, 8)
