"""Stage 1: volume and density by kernel summation (Eq. 6), then pressure (Eq. 9)."""

from numba import njit, prange

from . import FASTMATH
from .capabilities import has_fluid_state
from .cells import wrap_delta
from .eos import tait_pressure
from .quintic import w_value


@njit(parallel=True, cache=True, fastmath=set(FASTMATH))
def density_pass(
    kind, phase, m, x, y, nbr, nbr_count, inv_h, period_x, period_y,
    rho0, sound_speed, gamma, p_back, rho, p, vol, active,
):  # fmt: skip
    """V_a = 1 / sum_b W_ab, rho_a = m_a / V_a (Eq. 6), p_a from Eq. 9, for fluid particles.

    The sum runs over every neighbour, wall particles included, and over the particle itself.
    """
    inv_h2 = inv_h * inv_h
    w_self = w_value(0.0, inv_h2)
    for i in prange(x.shape[0]):
        if not has_fluid_state(kind[i]) or (active.shape[0] > 0 and not active[i]):
            continue
        s = w_self
        for j in range(nbr_count[i]):
            k = nbr[i, j]
            dx = wrap_delta(x[i] - x[k], period_x)
            dy = wrap_delta(y[i] - y[k], period_y)
            r = (dx * dx + dy * dy) ** 0.5
            s += w_value(r * inv_h, inv_h2)
        ph = phase[i]
        vol[i] = 1.0 / s
        rho[i] = m[i] * s
        p[i] = tait_pressure(rho[i], rho0[ph], sound_speed[ph], gamma[ph], p_back)
