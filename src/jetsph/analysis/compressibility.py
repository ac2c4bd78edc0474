"""How far each phase strays from weak compressibility over a run: its density error and its
Mach number in its own phase, from the snapshots.

The paper's rule c >= 10 u_max (Eq. 9) is there to keep the density within about 1 % of
rho0. At one Tait stiffness for all phases the liquid's sound speed is sqrt(rho_g / rho_l) of
the gas', and liquid torn off by the stream passes 0.3 of it while the pressure the gas sets,
not its speed, compresses it (docs/numerics.md, "The atomizer"): this measure is what judges
the liquid there, beside the health check's runaway limit.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..io import read_snapshot
from ..particles import buffer_mask, fluid_mask

__all__ = ["PhaseCompressibility", "phase_compressibility"]


@dataclass(frozen=True)
class PhaseCompressibility:
    """Over the snapshots, for the fluid particles of one phase (buffers excluded): the
    largest |rho/rho0 - 1| (`largest`, at time `time_of_largest`), the largest 99th
    percentile of it in one snapshot (`p99`) and the largest |u| / c (`mach`)."""

    phase: str
    largest: float
    time_of_largest: float
    p99: float
    mach: float


def phase_compressibility(
    snapshots: Iterable[str | os.PathLike[str]], phases: Sequence[Mapping]
) -> list[PhaseCompressibility]:
    """One PhaseCompressibility per phase of `phases` (the run config's list: name, density,
    sound_speed), in that order; a phase absent from every snapshot gets NaN."""
    count = len(phases)
    largest, when = np.full(count, np.nan), np.full(count, np.nan)
    p99, mach = np.full(count, np.nan), np.full(count, np.nan)
    for path in snapshots:
        fields, attrs = read_snapshot(path)
        inside = fluid_mask(fields["kind"]) & ~buffer_mask(fields["kind"])
        speed = np.hypot(*fields["velocity"].T)
        for index, phase in enumerate(phases):
            mine = inside & (fields["phase"] == index)
            if not mine.any():
                continue
            error = np.abs(fields["density"][mine] / float(phase["density"]) - 1.0)
            if not error.max() <= largest[index]:  # also when still NaN
                largest[index], when[index] = error.max(), float(attrs["time"])
            p99[index] = np.fmax(p99[index], np.percentile(error, 99.0))
            mach[index] = np.fmax(mach[index], speed[mine].max() / float(phase["sound_speed"]))
    return [
        PhaseCompressibility(phase["name"], *(float(a[i]) for a in (largest, when, p99, mach)))
        for i, phase in enumerate(phases)
    ]
