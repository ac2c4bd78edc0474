"""Probe signals: the ``probes.h5`` file the solver writes, read and validated.

Layout (SPEC.md, "Probes and analysis"; the paper's virtual probes of Fig. 5 right)::

    /probes                  attrs: names (str array, P), sample_interval (s), phase (str)
    /probes/time             (T,)   float64, uniform sample times [s]
    /probes/position         (P, 2) float64, probe positions [m]
    /probes/liquid           (T, P) float64, presence signal s in {0, 1} of the signal phase
    /probes/liquid_fraction  (T, P) float64, kernel-interpolated fraction in [0, 1]
    /probes/fields/<name>    (T, P) float64, optional interpolated fields (u, v, p, ...)

Every defect found on reading raises :class:`ProbeDataError` naming the file, the dataset
and, where it applies, the probe and the sample index.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from ..io.probe_file import GROUP, write_probe_file

__all__ = ["ProbeDataError", "ProbeSignals", "load_probes", "write_probes"]

logger = logging.getLogger(__name__)

SIGNALS = ("liquid", "liquid_fraction")
# Sample intervals may differ from sample_interval by this relative amount (float64 rounding
# of t = t0 + k dt over 1e6 samples stays below 1e-9).
UNIFORM_RTOL = 1e-6


class ProbeDataError(ValueError):
    """A probe file or probe data set is missing something or holds invalid samples."""


def _first_bad(mask: np.ndarray) -> tuple[int, ...]:
    """Index of the first True entry of ``mask`` (row-major)."""
    return tuple(int(i) for i in np.argwhere(mask)[0])


@dataclass(frozen=True, eq=False)
class ProbeSignals:
    """Signals of P probes sampled at T uniform times; validated on construction.

    ``liquid[:, k]`` is the presence signal s(t) of probe ``names[k]`` (1 where the phase
    ``phase`` is present), ``liquid_fraction`` the interpolated fraction it is cut from
    (s = fraction > 0.5), ``fields`` optional interpolated fields of the same shape.
    """

    time: np.ndarray
    names: tuple[str, ...]
    position: np.ndarray
    liquid: np.ndarray
    liquid_fraction: np.ndarray
    sample_interval: float
    phase: str
    fields: Mapping[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        convert = {
            "time": self.time,
            "position": self.position,
            "liquid": self.liquid,
            "liquid_fraction": self.liquid_fraction,
        }
        for name, value in convert.items():
            object.__setattr__(self, name, np.asarray(value, dtype=np.float64))
        object.__setattr__(self, "names", tuple(str(n) for n in self.names))
        object.__setattr__(
            self, "fields", {k: np.asarray(v, dtype=np.float64) for k, v in self.fields.items()}
        )
        object.__setattr__(self, "sample_interval", float(self.sample_interval))
        self._validate()

    @property
    def duration(self) -> float:
        """Record length T * sample_interval [s] (the raw spectra's resolution is its inverse)."""
        return self.time.size * self.sample_interval

    def index(self, name: str) -> int:
        """Column of probe ``name``; ProbeDataError listing the known names if there is none."""
        try:
            return self.names.index(name)
        except ValueError:
            known = ", ".join(self.names)
            raise ProbeDataError(f"no probe named {name!r} (probes: {known})") from None

    def signal(self, name: str, quantity: str = "liquid") -> np.ndarray:
        """Time series (T,) of probe ``name``: 'liquid', 'liquid_fraction' or a field name."""
        column = self.index(name)
        if quantity in SIGNALS:
            return getattr(self, quantity)[:, column]
        if quantity in self.fields:
            return self.fields[quantity][:, column]
        known = ", ".join((*SIGNALS, *self.fields))
        raise ProbeDataError(f"no probe quantity {quantity!r} (available: {known})")

    def _validate(self) -> None:
        t, dt = self.time, self.sample_interval
        if t.ndim != 1 or t.size < 2:
            raise ProbeDataError(f"dataset 'time': expected shape (T,) with T >= 2, got {t.shape}")
        n_probes = len(self.names)
        if n_probes == 0 or len(set(self.names)) != n_probes:
            raise ProbeDataError(f"attribute 'names': expected unique names, got {self.names}")
        if self.position.shape != (n_probes, 2):
            raise ProbeDataError(
                f"dataset 'position': expected shape ({n_probes}, 2) for {n_probes} names,"
                f" got {self.position.shape}"
            )
        if not np.isfinite(self.position).all():
            probe = self.names[_first_bad(~np.isfinite(self.position))[0]]
            raise ProbeDataError(f"dataset 'position': non-finite position of probe {probe}")
        if not np.isfinite(t).all():
            raise ProbeDataError(
                f"dataset 'time': non-finite at sample {_first_bad(~np.isfinite(t))[0]}"
            )
        if not (np.isfinite(dt) and dt > 0):
            raise ProbeDataError(f"attribute 'sample_interval': expected > 0, got {dt}")
        steps = np.diff(t)
        if (steps <= 0).any():
            i = _first_bad(steps <= 0)[0] + 1
            raise ProbeDataError(f"dataset 'time': not increasing at sample {i} (t = {t[i]:.9g} s)")
        off = np.abs(steps - dt) > UNIFORM_RTOL * dt
        if off.any():
            i = _first_bad(off)[0] + 1
            raise ProbeDataError(
                f"dataset 'time': non-uniform at sample {i}: interval {steps[i - 1]:.9g} s,"
                f" sample_interval {dt:.9g} s"
            )
        arrays = {name: getattr(self, name) for name in SIGNALS}
        arrays.update({f"fields/{k}": v for k, v in self.fields.items()})
        for name, values in arrays.items():
            if values.shape != (t.size, n_probes):
                raise ProbeDataError(
                    f"dataset {name!r}: expected shape ({t.size}, {n_probes}), got {values.shape}"
                )
            if not np.isfinite(values).all():
                i, k = _first_bad(~np.isfinite(values))
                raise ProbeDataError(
                    f"dataset {name!r}: {values[i, k]} at sample {i} of probe {self.names[k]}"
                )
        checks = {
            "liquid": (self.liquid != 0) & (self.liquid != 1),
            "liquid_fraction": (self.liquid_fraction < 0) | (self.liquid_fraction > 1),
        }
        for name, bad in checks.items():
            if bad.any():
                i, k = _first_bad(bad)
                expected = "0 or 1" if name == "liquid" else "in [0, 1]"
                raise ProbeDataError(
                    f"dataset {name!r}: {getattr(self, name)[i, k]} (expected {expected}) at"
                    f" sample {i} of probe {self.names[k]}"
                )


def _text(value: object) -> str:
    """An HDF5 string attribute value (str or bytes) as str."""
    return value.decode() if isinstance(value, bytes) else str(value)


def load_probes(path: str | os.PathLike[str]) -> ProbeSignals:
    """Read and validate ``probes.h5``; ProbeDataError (naming the file) on any defect."""
    path = Path(path)
    if not path.is_file():
        raise ProbeDataError(f"{path}: no such probe file")
    try:
        with h5py.File(path, "r") as f:
            if GROUP not in f:
                raise ProbeDataError(f"no group '/{GROUP}'")
            group = f[GROUP]
            for key in ("names", "sample_interval", "phase"):
                if key not in group.attrs:
                    raise ProbeDataError(f"missing attribute '{key}' on '/{GROUP}'")
            data = {}
            for key in ("time", "position", *SIGNALS):
                if not isinstance(group.get(key), h5py.Dataset):
                    raise ProbeDataError(f"missing dataset '/{GROUP}/{key}'")
                data[key] = group[key][()]
            fields = {name: ds[()] for name, ds in group.get("fields", {}).items()}
            signals = ProbeSignals(
                names=tuple(_text(n) for n in np.atleast_1d(group.attrs["names"])),
                sample_interval=float(group.attrs["sample_interval"]),
                phase=_text(group.attrs["phase"]),
                fields=fields,
                **data,
            )
    except ProbeDataError as exc:
        raise ProbeDataError(f"{path}: {exc}") from None
    except OSError as exc:
        raise ProbeDataError(f"{path}: not a readable HDF5 file ({exc})") from None
    logger.debug("read %d probes x %d samples from %s", len(signals.names), signals.time.size, path)
    return signals


def write_probes(
    path: str | os.PathLike[str],
    time: np.ndarray,
    position: np.ndarray,
    liquid: np.ndarray,
    liquid_fraction: np.ndarray,
    *,
    names: Sequence[str] | None = None,
    phase: str = "liquid",
    fields: Mapping[str, np.ndarray] | None = None,
) -> Path:
    """Validate and write a probe file atomically (temporary name, then os.replace).

    ``names`` default to P0..P{P-1}; sample_interval is the mean interval of ``time``.
    """
    time = np.asarray(time, dtype=np.float64)
    position = np.asarray(position, dtype=np.float64)
    names = tuple(names) if names is not None else tuple(f"P{k}" for k in range(len(position)))
    dt = (time[-1] - time[0]) / (time.size - 1) if time.size > 1 else float("nan")
    signals = ProbeSignals(
        time, names, position, liquid, liquid_fraction, dt, phase, dict(fields or {})
    )
    s = signals
    path = write_probe_file(
        path, s.time, s.position, s.liquid, s.liquid_fraction, s.names, s.sample_interval,
        s.phase, s.fields,
    )  # fmt: skip
    logger.debug("wrote %d probes x %d samples to %s", len(names), time.size, path)
    return path
