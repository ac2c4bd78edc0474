"""The probe file of a run, `probes.h5`: signals at fixed points sampled at a fixed rate.

Group /probes with datasets time (T,), position (P, 2), liquid (T, P) in {0, 1},
liquid_fraction (T, P) in [0, 1] and fields/<name> (T, P), and attributes names (P,),
sample_interval [s] and phase (the signal phase). The samples are kept in memory and the
whole file is rewritten atomically (it is small: 30 probes x 10^4 samples is a few MB) at
every checkpoint and at the end, so it always matches a restartable state.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import h5py
import numpy as np

from .atomic import atomic_h5

PROBE_FILE = "probes.h5"
GROUP = "probes"


class ProbeRecorder:
    """Collects probe samples and writes them as `probes.h5` in a run's directory."""

    def __init__(
        self,
        directory: str | os.PathLike[str],
        names: Sequence[str],
        position: np.ndarray,
        phase: str,
        fields: Sequence[str],
        sample_interval: float,
    ):
        self.path = Path(directory) / PROBE_FILE
        self.names = list(names)
        self.position = np.asarray(position, dtype=np.float64)
        self.phase = phase
        self.fields = list(fields)
        self.sample_interval = float(sample_interval)
        self.time: list[float] = []
        self.fraction: list[np.ndarray] = []
        self.values: list[np.ndarray] = []  # (F, P) per sample

    def record(self, t: float, fraction: np.ndarray, values: np.ndarray) -> None:
        self.time.append(float(t))
        self.fraction.append(np.array(fraction, dtype=np.float64))
        self.values.append(np.array(values, dtype=np.float64))

    def resume(self, t: float) -> None:
        """Load the samples of an earlier run up to time t (a restart from there)."""
        self.time, self.fraction, self.values = [], [], []
        if not self.path.is_file():
            return
        with h5py.File(self.path, "r") as f:
            g = f[GROUP]
            keep = g["time"][...] <= t * (1.0 + 1e-12)
            frac = g["liquid_fraction"][...][keep]
            fields = [g["fields"][name][...][keep] for name in self.fields]
            self.time = list(g["time"][...][keep])
        self.fraction = list(frac)
        # (F, P) per sample, as record() keeps them (F = 0 for a liquid-presence-only probe set)
        shape = (len(self.fields), len(self.names))
        self.values = [
            np.array([fv[i] for fv in fields], dtype=np.float64).reshape(shape)
            for i in range(len(self.time))
        ]

    def write(self) -> Path:
        n, p = len(self.time), len(self.names)
        frac = np.clip(np.array(self.fraction).reshape(n, p), 0.0, 1.0)
        values = np.array(self.values).reshape(n, len(self.fields), p)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        return write_probe_file(
            self.path, np.array(self.time), self.position, (frac > 0.5).astype(np.float64),
            frac, self.names, self.sample_interval, self.phase,
            {name: values[:, j, :] for j, name in enumerate(self.fields)},
        )  # fmt: skip


def write_probe_file(
    path: str | os.PathLike[str],
    time: np.ndarray,
    position: np.ndarray,
    liquid: np.ndarray,
    liquid_fraction: np.ndarray,
    names: Sequence[str],
    sample_interval: float,
    phase: str,
    fields: Mapping[str, np.ndarray],
) -> Path:
    """Write the probe file layout of this module atomically (no checks: see
    jetsph.analysis.load_probes for those)."""
    with atomic_h5(path) as f:
        g = f.create_group(GROUP)
        g.attrs["names"] = np.array(list(names), dtype=h5py.string_dtype())
        g.attrs["sample_interval"] = float(sample_interval)
        g.attrs["phase"] = phase
        for key, data in (("time", time), ("position", position), ("liquid", liquid),
                          ("liquid_fraction", liquid_fraction)):  # fmt: skip
            g.create_dataset(key, data=np.asarray(data, dtype=np.float64))
        for name, values in fields.items():
            g.create_dataset(f"fields/{name}", data=np.asarray(values, dtype=np.float64))
    return Path(path)
