"""Quintic spline smoothing kernel in 2D (paper Eq. 4; Morris, Fox & Zhu 1997).

W(r, h) = sigma * [(3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5],  q = r/h, each bracket term only
while positive, support radius 3h, sigma = 7 / (478 pi h^2) in 2D.

The gradient of Eq. 5a is grad_a W_ab = (dW/dr) r_ab / r = F_ab r_ab; the kernels below
return W, dW/dq and F = (dW/dr)/r.
"""

import math

from numba import njit

SUPPORT_RADIUS = 3.0  # in units of h
NORM_2D = 7.0 / (478.0 * math.pi)


@njit(inline="always", cache=True)
def w_value(q: float, inv_h2: float) -> float:
    """Kernel value W(q h, h) for q >= 0 (zero beyond q = 3).

    Each bracket is clipped at zero with max() rather than branched on: the same terms in
    the same order (a clipped term adds an exact zero), and loops that sum W vectorise."""
    t3 = max(3.0 - q, 0.0)
    t2 = max(2.0 - q, 0.0)
    t1 = max(1.0 - q, 0.0)
    w = t3 * t3 * t3 * t3 * t3
    w -= 6.0 * t2 * t2 * t2 * t2 * t2
    w += 15.0 * t1 * t1 * t1 * t1 * t1
    return NORM_2D * inv_h2 * w


@njit(inline="always", cache=True)
def w_dq(q: float) -> float:
    """dW/dq without the normalisation sigma (zero at q = 0 and beyond q = 3)."""
    if q >= 3.0:
        return 0.0
    t3 = 3.0 - q
    d = -5.0 * t3 * t3 * t3 * t3
    if q < 2.0:
        t2 = 2.0 - q
        d += 30.0 * t2 * t2 * t2 * t2
        if q < 1.0:
            t1 = 1.0 - q
            d -= 75.0 * t1 * t1 * t1 * t1
    return d


@njit(inline="always", cache=True)
def f_value(r: float, inv_h: float) -> float:
    """F = (dW/dr) / r (Eq. 5a, 8a, 8b use grad W = F r_ab), finite at r = 0.

    dW/dq = -120 q (1 - q^2) + O(q^4) near 0, so below q = 1e-4 F is its limit
    W''(0)/h^2 = -120 sigma/h^4 (to 1e-8), which also avoids the cancellation in dW/dq. A
    branch rather than a max(): the common path stays as fast (measured: max() cost 14 %
    of the force pass, the branch 4 %)."""
    q = r * inv_h
    if q < 1e-4:
        return -120.0 * NORM_2D * (inv_h * inv_h) * (inv_h * inv_h)
    return NORM_2D * inv_h * inv_h * inv_h * w_dq(q) / r


@njit(inline="always", cache=True)
def w_and_f(r: float, inv_h: float, inv_h2: float) -> tuple[float, float]:
    """(W, F) at one distance under one set of the spline's branches, with the expressions
    of w_value and w_dq (so the same numbers where the compiler keeps their order): a pass
    that needs both, as the shift's, then evaluates the pieces once (docs/performance.md)."""
    q = r * inv_h
    if q >= 3.0:
        return 0.0, 0.0
    t3 = 3.0 - q
    w = t3 * t3 * t3 * t3 * t3
    d = -5.0 * t3 * t3 * t3 * t3
    if q < 2.0:
        t2 = 2.0 - q
        w -= 6.0 * t2 * t2 * t2 * t2 * t2
        d += 30.0 * t2 * t2 * t2 * t2
        if q < 1.0:
            t1 = 1.0 - q
            w += 15.0 * t1 * t1 * t1 * t1 * t1
            d -= 75.0 * t1 * t1 * t1 * t1
    if q < 1e-4:
        f = -120.0 * NORM_2D * (inv_h * inv_h) * (inv_h * inv_h)
    else:
        f = NORM_2D * inv_h * inv_h * inv_h * d / r
    return NORM_2D * inv_h2 * w, f
