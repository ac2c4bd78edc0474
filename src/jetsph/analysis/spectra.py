"""Fourier transform, cross-spectral density and the fundamental frequency of probe signals.

The paper ("Results and discussion", Figs. 8-10, 13, 15, 16) takes the Fourier transform
F(s) of each liquid-presence signal and the cross-spectral density of two probes,
CSD(f) = F(s_i) F*(s_j), which keeps the frequencies the two probes share and filters out
uncorrelated noise. :func:`csd_raw` is that product (one-sided, mean removed, resolution
1 / duration); :func:`csd_welch` is its Welch average (Hann-windowed, half-overlapping
segments), smoother at a coarser resolution. Both follow the paper's sign convention
(the phase of CSD is that of s_i minus that of s_j); scipy's ``csd(x, y)`` is conj(X) Y.

Peak finding (:func:`find_fundamental`) works on any power-like spectrum (|CSD|, |F|^2 or
a Welch density), see its docstring for the criteria and the accuracy.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import median_filter
from scipy.signal import csd, find_peaks

__all__ = [
    "PeakResult",
    "csd_raw",
    "csd_welch",
    "default_threshold",
    "find_fundamental",
    "spectrum",
]

logger = logging.getLogger(__name__)


def spectrum(
    signal: np.ndarray, sample_interval: float, *, pad: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    """One-sided Fourier transform F(s) of the mean-removed ``signal``: (frequencies, F).

    F approximates the continuous transform (``dt * rfft``, units of s times the signal).
    ``pad`` > 1 zero-pads to pad * T samples: the resolution stays 1 / duration but the
    spectrum is sampled pad times finer, which sharpens the peak location (see
    :func:`find_fundamental`).
    """
    s = np.asarray(signal, dtype=np.float64)
    if pad < 1:
        raise ValueError(f"pad must be >= 1, got {pad}")
    n = pad * s.size
    values = np.fft.rfft(s - s.mean(), n=n) * sample_interval
    return np.fft.rfftfreq(n, sample_interval), values


def csd_raw(
    s_i: np.ndarray, s_j: np.ndarray, sample_interval: float, *, pad: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    """The paper's cross-spectral density CSD(f) = F(s_i) F*(s_j): (frequencies, CSD).

    Complex, one-sided, resolution 1 / duration (sampled ``pad`` times finer when padded).
    ``2 * csd_raw / duration`` is the one-sided periodogram density that :func:`csd_welch`
    averages.
    """
    freqs, f_i = spectrum(s_i, sample_interval, pad=pad)
    _, f_j = spectrum(s_j, sample_interval, pad=pad)
    return freqs, f_i * np.conj(f_j)


def csd_welch(
    s_i: np.ndarray, s_j: np.ndarray, sample_interval: float, *, nperseg: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Welch-averaged CSD (density, signal^2/Hz) with the paper's sign: (frequencies, CSD).

    Hann segments of ``nperseg`` samples (default a quarter of the record: 7 half-overlapping
    segments) overlapping by half, each mean-removed; resolution 1 / (nperseg dt).
    """
    s_i = np.asarray(s_i, dtype=np.float64)
    if nperseg is None:
        nperseg = max(s_i.size // 4, 1)
    return csd(s_j, s_i, fs=1.0 / sample_interval, nperseg=nperseg, detrend="constant")


@dataclass(frozen=True)
class PeakResult:
    """The fundamental f0 and first harmonic f1 of a spectrum, or why there is none.

    ``f0`` is None when no clear peak was found (``reason`` says why); ``f1`` is None when
    no peak near 2 f0 stands out. ``significance`` is the fundamental's height over the
    local noise floor (without a peak: the highest bin's), ``threshold`` the prominence over
    the floor a peak had to reach, ``resolution`` the bin spacing of the spectrum searched [Hz].
    """

    f0: float | None
    f1: float | None
    significance: float
    resolution: float
    threshold: float
    reason: str = ""

    @property
    def found(self) -> bool:
        return self.f0 is not None


def _refine(freqs: np.ndarray, power: np.ndarray, k: int) -> float:
    """Peak frequency from a parabola through the log power of bins k-1, k, k+1."""
    if k == 0 or k == power.size - 1 or (power[k - 1 : k + 2] <= 0).any():
        return float(freqs[k])
    lo, mid, hi = np.log(power[k - 1 : k + 2])
    curvature = lo - 2.0 * mid + hi
    delta = 0.5 * (lo - hi) / curvature if curvature < 0 else 0.0
    return float(freqs[k] + delta * (freqs[1] - freqs[0]))


def default_threshold(n_bins: int, false_alarm: float = 1e-3) -> float:
    """log2(n_bins / false_alarm): the peak-over-median ratio that the largest of ``n_bins``
    exponentially distributed bins (a white-noise periodogram |F|^2) exceeds with
    probability ``false_alarm``. Cross-spectra of independent noises have a lighter tail."""
    return math.log2(max(n_bins, 1) / false_alarm)


def find_fundamental(
    freqs: np.ndarray,
    power: np.ndarray,
    duration: float,
    *,
    f_min: float | None = None,
    f_max: float | None = None,
    threshold: float | None = None,
    floor_window: int = 65,
    min_periods: float = 4.0,
    harmonic_tolerance: float = 0.1,
) -> PeakResult:
    """Fundamental frequency f0 and first harmonic f1 of a power-like spectrum.

    ``power`` is |CSD| (as in the paper's Figs. 8-10), |F|^2 or a Welch density; complex
    input is taken by magnitude. ``duration`` is the record length (for a Welch spectrum the
    whole record, not a segment).

    Method:

    1. Search band: f_min <= f <= f_max, with f_min = 2 / duration by default (at least two
       periods in the record) and f_max the Nyquist frequency.
    2. Noise floor: running median of ``power`` over ``floor_window`` bins, so a coloured
       (e.g. red) background does not count as a peak.
    3. Candidates: local maxima (scipy.signal.find_peaks) whose prominence is at least
       ``threshold`` times the local floor. The default threshold is
       :func:`default_threshold` of the number of bins searched (about 22 for 5000 bins),
       nominally a 0.1 % false-alarm rate for a white-noise periodogram. Because the
       local median of 65 bins is itself noisy, the measured rates (200 records of 4500
       samples each) are higher: 3/200 for |F|^2 of white or Bernoulli noise, 6/200 for
       |F|^2 of a random telegraph (binary, red) signal, at most 1/200 for the raw or Welch
       |CSD| of two independent such noises, the paper's use.
    4. f0 is the highest candidate. If there is none, or f0 spans fewer than
       ``min_periods`` periods of the record (f0 < min_periods / duration), the result is
       "no clear peak" with the reason.
    5. f1 is the highest candidate within ``harmonic_tolerance`` * 2 f0 of 2 f0 (the paper's
       harmonics are 1.97 f0 for case B and 2.08 f0 for case C).

    Accuracy: peaks are refined by a parabola through the log power of the three bins
    around the maximum. For a sinusoid, measured over all offsets from the bin centres, the
    error of the raw CSD (rectangular window) is below 0.2 bins (0.2 / duration; 0.17
    measured), below 0.02 bins of 1 / duration when zero-padded with ``pad`` >= 2, and below
    0.02 of its own bin for the Welch CSD (Hann window). Two peaks closer than about two
    bins are not resolved.
    """
    freqs = np.asarray(freqs, dtype=np.float64)
    power = np.abs(np.asarray(power))
    resolution = float(freqs[1] - freqs[0])
    f_min = 2.0 / duration if f_min is None else f_min
    f_max = freqs[-1] if f_max is None else f_max
    band = np.flatnonzero((freqs >= f_min) & (freqs <= f_max))
    if band.size < 3:
        reason = f"fewer than 3 bins between {f_min:.4g} and {f_max:.4g} Hz"
        return PeakResult(None, None, math.nan, resolution, math.nan, f"no clear peak: {reason}")
    lo, hi = band[0], band[-1] + 1
    segment = power[lo:hi]
    floor = median_filter(segment, size=floor_window, mode="reflect")
    floor = np.maximum(floor, np.finfo(float).tiny)
    if threshold is None:
        threshold = default_threshold(band.size)
    peaks, props = find_peaks(segment, prominence=0.0)
    peaks = peaks[props["prominences"] >= threshold * floor[peaks]]
    if peaks.size == 0:
        best = float(np.max(segment / floor))
        reason = (
            f"no clear peak: the highest bin is {best:.3g} x the noise floor, below {threshold:.3g}"
        )
        return PeakResult(None, None, best, resolution, threshold, reason)
    k0 = peaks[np.argmax(segment[peaks])]
    f0 = _refine(freqs, power, lo + k0)
    significance = float(segment[k0] / floor[k0])
    if f0 * duration < min_periods:
        reason = (
            f"no clear peak: the record holds {f0 * duration:.2g} periods of the candidate"
            f" {f0:.4g} Hz, fewer than {min_periods:g}"
        )
        return PeakResult(None, None, significance, resolution, threshold, reason)
    near = peaks[np.abs(freqs[lo + peaks] - 2.0 * f0) <= harmonic_tolerance * 2.0 * f0]
    f1 = _refine(freqs, power, lo + near[np.argmax(segment[near])]) if near.size else None
    logger.debug("f0 = %.5g Hz (%.3g x floor), f1 = %s", f0, significance, f1)
    return PeakResult(f0, f1, significance, resolution, threshold)
