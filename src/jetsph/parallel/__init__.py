"""Parallel execution. One rank uses the null object below: every sync point is free."""

from __future__ import annotations

from collections.abc import Iterable

from ..particles import ParticleStore


class SerialSync:
    """Null halo exchange for a single rank: the sync points of the step cost nothing."""

    size = 1
    rank = 0

    def exchange(self, store: ParticleStore, fields: Iterable[str]) -> None:
        """Refresh the halo copies of `fields` (nothing to refresh in a serial run)."""
