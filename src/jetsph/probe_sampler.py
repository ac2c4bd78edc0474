"""Probes as a solver feature: the points of the config's `probes` block, sampled on the
current particles (kernels/probe_sums.py) at the probe times and recorded (io/probe_file.py)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .config import ConfigError
from .domain import Domain
from .io.probe_file import ProbeRecorder
from .kernels.probe_sums import ordered_probe_sums, probe_terms
from .neighbours import NeighbourSearch
from .parallel import SerialSync
from .particles import ParticleStore
from .phases import PhaseTable

_NO_OWNER = np.zeros(0, dtype=np.int32)  # serial runs: every particle is the rank's own


def probe_points(block: Mapping) -> tuple[list[str], np.ndarray]:
    """Names and positions: the listed points, then each line's points, numbered P0, P1..."""
    points = [tuple(p) for p in block.get("points", [])]
    for line in block.get("lines", []):
        (x0, y0), (dx, dy) = line["start"], line["step"]
        points.extend((x0 + k * dx, y0 + k * dy) for k in range(line["count"]))
    names = list(block.get("names") or [f"P{k}" for k in range(len(points))])
    return names, np.array(points, dtype=np.float64).reshape(-1, 2)


def check_probe_points(block: Mapping, domain: Domain) -> tuple[list[str], np.ndarray]:
    """probe_points, with a ConfigError for a probe outside the fluid region (a
    non-periodic direction; periodic ones wrap)."""
    names, position = probe_points(block)
    for name, (x, y) in zip(names, position, strict=True):
        for axis, value in enumerate((x, y)):
            if not domain.periodic[axis] and not domain.lo[axis] <= value <= domain.hi[axis]:
                raise ConfigError(
                    f"probes: {name} at ({x:g}, {y:g}) m is outside the fluid region"
                    f" [{domain.lo[0]:g}, {domain.hi[0]:g}] x [{domain.lo[1]:g},"
                    f" {domain.hi[1]:g}] m; allowed: points inside it"
                )
    return names, position


class ProbeSampler:
    """Samples the fraction of the signal phase and the chosen fields at every probe."""

    def __init__(
        self,
        block: Mapping,
        store: ParticleStore,
        search: NeighbourSearch,
        domain: Domain,
        phases: PhaseTable,
        directory,
        sync=None,
    ):
        self.names, self.position = check_probe_points(block, domain)
        self.store, self.search = store, search
        self.sync = sync or SerialSync()
        self.fields = list(block["fields"])
        self.signal_phase = phases.names.index(block["phase"])
        self.interval = float(block["interval"])
        self._values = np.empty((len(self.fields), store.capacity))
        self._sums = np.empty((len(self.names), 2 + len(self.fields)))
        self.recorder = ProbeRecorder(
            directory, self.names, self.position, block["phase"], self.fields, self.interval
        )

    def sample(self, t: float) -> None:
        """Record the probes on the current state (the store sorted by the last search).

        A collective under MPI. Each rank lists the terms of the particles it owns (halo
        copies are skipped); the root adds them in the canonical order of kernels/probe_sums.py,
        so that the samples are the same to the bit on any rank count, and records them."""
        s, ns, g = self.store, self.search, self.search.grid
        if self._values.shape[1] < s.n:
            self._values = np.empty((len(self.fields), s.capacity))
        values = self._values[:, : s.n]
        for j, name in enumerate(self.fields):
            values[j] = s[name]
        owner = s.get("owner", _NO_OWNER)
        px = self.position[:, 0].copy()
        py = self.position[:, 1].copy()
        terms = probe_terms(
            px, py, s["x"], s["y"], s["vol"], s["kind"], s["phase"], self.signal_phase,
            values, owner, self.sync.rank, s["gid"], ns.cell_start, g.origin[0], g.origin[1],
            1.0 / g.cell[0], 1.0 / g.cell[1], g.shape[0], g.shape[1], ns.period_x,
            ns.period_y, 1.0 / ns.h, ns.support, ns.segments,
        )  # fmt: skip
        names = ("probe", "slot", "gid", "weight", "signal")
        local = dict(zip(names, terms[:5], strict=True))
        local["values"] = terms[5].T  # one row per term, as concatenate joins them
        every = self.sync.concatenate(local)
        if every is None:
            return
        order = np.lexsort((every["gid"], every["slot"], every["probe"]))
        ordered_probe_sums(
            order, every["probe"], every["weight"], every["signal"],
            np.ascontiguousarray(every["values"].T), self._sums,
        )  # fmt: skip
        weight = self._sums[:, 0]
        with np.errstate(invalid="ignore", divide="ignore"):
            fraction = np.where(weight > 0, self._sums[:, 1] / weight, 0.0)
            values = np.where(weight > 0, self._sums[:, 2:].T / weight, np.nan)
        self.recorder.record(t, fraction, values)
