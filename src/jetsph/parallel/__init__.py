"""Parallel execution. One rank uses the null object below: every sync point is free and no
MPI module is imported; several ranks use DomainSync (domain_sync.py) through mpi4py."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import replace
from typing import TypeVar

import numpy as np

from ..particles import ParticleStore
from .deep_halo import DeepHalo
from .environment import end_with_workflow, launched_ranks, threads_per_rank

Setup = TypeVar("Setup")


def build_on_root(build: Callable[[], Setup]) -> Setup:
    """A scene's setup (scene_setup.SceneSetup): built by `build()` here on one rank; on
    several only the root builds it and the others get it without its particles and its
    exact solution (which only single-rank verification reads), so that the scene's whole
    particle set is never held by more than one rank (DomainSync.distribute sends each rank
    its own). A failure of the root's build aborts the job (cli's MPI entry point)."""
    if launched_ranks() <= 1:
        return build()
    from mpi4py import MPI

    comm = MPI.COMM_WORLD
    if comm.Get_size() == 1:
        return build()
    setup = build() if comm.Get_rank() == 0 else None
    bare = comm.bcast(replace(setup, particles={}, exact=None) if setup is not None else None)
    return setup if comm.Get_rank() == 0 else bare


class SerialSync:
    """The sync interface for a single rank: one process owns every particle."""

    size = 1
    rank = 0
    is_root = True
    halo_count = 0

    def distribute(self, arrays: Mapping[str, np.ndarray]) -> Mapping[str, np.ndarray]:
        """The particles this rank owns: all of them."""
        return arrays

    def redistribute(self, store: ParticleStore) -> None:
        """Migrate and fetch halo copies (nothing to migrate in a serial run)."""

    def index_halo(self, store: ParticleStore) -> None:
        """Locate the halo copies after the sort (there are none)."""

    def exchange(self, store: ParticleStore, fields: Iterable[str]) -> None:
        """Refresh the halo copies of `fields` (nothing to refresh in a serial run)."""

    def owned(self, store: ParticleStore) -> slice:
        return slice(None)

    def gather(self, store: ParticleStore, names: Iterable[str]) -> dict[str, np.ndarray]:
        """The named fields of all particles in global-id order."""
        order = np.argsort(store["gid"], kind="stable")
        return {name: store[name][order] for name in (*names, "gid")}

    def concatenate(self, arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray] | None:
        """Each named array of every rank, joined along the first axis in rank order, on
        the root (None elsewhere); a collective."""
        return dict(arrays)

    def mine(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Which of the points (x, y) this rank owns: all of them."""
        return np.ones(np.shape(x), dtype=bool)

    def check_count(self, store: ParticleStore, expected: int) -> None:
        """No particle can be lost to a migration here: the count is the run's."""
        if store.n != expected:
            raise RuntimeError(f"particle count {store.n}, expected {expected}")

    def max(self, *values: float) -> tuple[float, ...]:
        return values

    def sum(self, value):
        return value

    def sum_array(self, values: np.ndarray) -> None:
        """Add an array over the ranks, in place (one rank: as it is)."""

    def first_failure(self, failure: BaseException | None) -> BaseException | None:
        return failure

    def bcast(self, value):
        """Rank 0's value on every rank."""
        return value

    def stats(self, store: ParticleStore) -> list[dict] | None:
        """Per-rank decomposition statistics (none for one rank)."""
        return None


def make_sync(
    domain,
    support: float,
    block: Mapping,
    timeout: float = 300.0,
    positions: tuple[str, str] = ("x", "y"),
    deep: DeepHalo | None = None,
) -> SerialSync:
    """SerialSync for one rank; DomainSync over MPI_COMM_WORLD when launched on several.

    `support` is the halo's reach (a kernel support and the lists' skin); `deep` the zones
    where a pass reads particles farther (the open boundaries' ghost points). `block` is
    the config's run.decomposition (method, rebalance_interval, imbalance, balance);
    `timeout` its run.collective_timeout (the watchdog's limit on a wait, seconds);
    `positions` the fields the ranks are cut by (the neighbour lists' reference positions,
    with a skin).
    """
    if launched_ranks() <= 1:
        return SerialSync()
    from mpi4py import MPI

    from .domain_sync import DomainSync

    comm = MPI.COMM_WORLD
    if comm.Get_size() == 1:
        return SerialSync()
    lo = [domain.lo[a] if domain.periodic[a] else domain.lo[a] - domain.margin for a in range(2)]
    hi = [domain.hi[a] if domain.periodic[a] else domain.hi[a] + domain.margin for a in range(2)]
    return DomainSync(
        comm, ((lo[0], hi[0]), (lo[1], hi[1])), (domain.period(0), domain.period(1)), support,
        block["method"], block["rebalance_interval"], block["imbalance"], timeout, positions,
        deep, block["balance"],
    )  # fmt: skip


__all__ = [
    "SerialSync",
    "build_on_root",
    "end_with_workflow",
    "launched_ranks",
    "make_sync",
    "threads_per_rank",
]
