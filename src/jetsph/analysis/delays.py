"""Time delay between two probes from their cross-correlation, and the convective velocity.

The paper ("Results and discussion", cases A-E) estimates the delay tau_cc between two probes
from the cross-correlation of their liquid-presence signals and the convective velocity of the
Kelvin-Helmholtz waves as the probe spacing over tau_cc (e.g. case A: 283, 554, 821 us over
0.5, 1.0, 1.5 mm, i.e. 1.77, 1.80, 1.83 m/s).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy.signal import correlate, correlation_lags

__all__ = ["DelayResult", "convective_velocity", "time_delay"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class DelayResult:
    """Delay of s_j behind s_i [s] (None when there is no clear delay; ``reason`` says why),
    the correlation coefficient at the peak and the sample interval the delay was measured at."""

    delay: float | None
    correlation: float
    sample_interval: float
    reason: str = ""

    @property
    def found(self) -> bool:
        return self.delay is not None


def time_delay(
    s_i: np.ndarray,
    s_j: np.ndarray,
    sample_interval: float,
    *,
    max_lag: float | None = None,
    threshold: float = 0.3,
) -> DelayResult:
    """Delay tau such that s_j(t) ~ s_i(t - tau): positive when s_j lags (is downstream).

    Method: the signals are mean-removed and cross-correlated (scipy.signal.correlate) for
    lags |k| dt <= ``max_lag`` (default half the record). The peak is picked on the biased
    coefficient sum a_n b_(n+k) / sqrt(sum a^2 sum b^2), whose taper (T - |k|) / T favours
    the smallest lag among the equal peaks of a periodic signal; it is then moved to the
    local maximum of the unbiased coefficient (divided by the overlap T - |k| instead of T,
    so the taper does not pull it towards zero) and refined by a parabola through the
    three samples around it. ``correlation`` is that unbiased coefficient (normalised by the
    whole-record variances, so it may slightly exceed 1 at a large lag); below
    ``threshold``, or at the edge of the search window, the result is "no clear delay".

    Accuracy (tests): within 0.1 dt for smooth signals, within 1 dt for binary {0, 1}
    signals, whose edges are quantised to the samples.
    """
    a = np.asarray(s_i, dtype=np.float64)
    b = np.asarray(s_j, dtype=np.float64)
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"signals must be 1D of equal length, got {a.shape} and {b.shape}")
    a = a - a.mean()
    b = b - b.mean()
    norm = math.sqrt(float(a @ a) * float(b @ b))
    if norm == 0.0:
        return DelayResult(None, math.nan, sample_interval, "no clear delay: a signal is constant")
    n = a.size
    max_k = n // 2 if max_lag is None else int(math.floor(max_lag / sample_interval))
    lags = correlation_lags(n, n, mode="full")
    window = np.abs(lags) <= min(max_k, n - 2)
    lags = lags[window]
    product = correlate(b, a, mode="full", method="fft")[window] / norm
    unbiased = product * n / (n - np.abs(lags))
    k = int(np.argmax(product))
    while 0 < k < lags.size - 1 and max(unbiased[k - 1], unbiased[k + 1]) > unbiased[k]:
        k += 1 if unbiased[k + 1] > unbiased[k - 1] else -1
    correlation = float(unbiased[k])
    if k in (0, lags.size - 1):
        reason = f"no clear delay: the peak is at the edge of the search window ({lags[k]} samples)"
        return DelayResult(None, correlation, sample_interval, reason)
    if correlation < threshold:
        reason = f"no clear delay: peak correlation {correlation:.3f} is below {threshold:g}"
        return DelayResult(None, correlation, sample_interval, reason)
    lo, mid, hi = unbiased[k - 1 : k + 2]
    curvature = lo - 2.0 * mid + hi
    shift = 0.5 * (lo - hi) / curvature if curvature < 0 else 0.0
    delay = (lags[k] + shift) * sample_interval
    logger.debug("delay %.6g s (correlation %.3f)", delay, correlation)
    return DelayResult(float(delay), correlation, sample_interval)


def convective_velocity(spacing: float, delay: float) -> float:
    """Convective velocity spacing / tau_cc [m/s] of structures passing two probes."""
    if delay == 0.0:
        raise ValueError("zero delay: the convective velocity is undefined")
    return spacing / delay
