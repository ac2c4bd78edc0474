"""SPH interpolation of a field at the particles (paper Eq. 4)."""

from numba import njit, prange

from . import FASTMATH
from .cells import wrap_delta
from .quintic import w_value


@njit(parallel=True, cache=True, fastmath=set(FASTMATH))
def interpolate_at_particles(x, y, vol, f, nbr, nbr_count, inv_h, period_x, period_y, out):
    """out_a = sum_b V_b f_b W_ab over the neighbours and a itself (Eq. 4).

    The kernel-weighted field: what SPH means by the value of f at a, without the
    particle-scale noise of f_a alone.
    """
    inv_h2 = inv_h * inv_h
    w_self = w_value(0.0, inv_h2)
    for i in prange(x.shape[0]):
        s = vol[i] * f[i] * w_self
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            dx = wrap_delta(x[i] - x[k], period_x)
            dy = wrap_delta(y[i] - y[k], period_y)
            s += vol[k] * f[k] * w_value((dx * dx + dy * dy) ** 0.5 * inv_h, inv_h2)
        out[i] = s
