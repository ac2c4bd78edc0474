"""A cost model of the halo for runs too large for this machine (pure arithmetic).

A rank of a recursive bisection holds n = N / P particles in a box of about sqrt(n) dx on a
side (the boxes of RCB have aspect ratios near 1). Its halo copies are the other ranks'
particles within one support s (in particle spacings) of the box: a band around it plus
the rounded corners,
    H = 4 s sqrt(n) + pi s^2.
A step costs compute over owned particles, c_p n, and over the copies the part of a step
that still runs over them (the neighbour stage's sort and the kick and drift; the lists and
the passes are the owned particles' only), f c_p H with f = copy_compute_fraction; work
per copy in packing, unpacking and locating, c_h H; and the messages:
each of `messages` sync points sends one message to each of `peers` ranks (latency
`latency`) with `bytes_per_copy` per copy over all sync points (bandwidth `bandwidth`).
The halo share is the part of the step that is not compute of owned particles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

# Rounds of messages per step without the lists kept: counts and rows for migration, counts
# and rows for the halo, and the refreshes after density, walls, the velocity gradient,
# interface, curvature and forces (a fitted run gives its own: bench_mpi.py).
MESSAGES_PER_STEP = 10
PEERS_2D = 8  # a box of a 2D bisection touches about four edge and four corner neighbours


@dataclass(frozen=True)
class HaloModel:
    support_spacings: float  # s: kernel support / particle spacing
    compute_s: float  # c_p: seconds per particle per step (one core)
    copy_s: float  # c_h: seconds per halo copy per step of packing and locating
    bytes_per_copy: float  # all fields sent for a copy over one step
    # f: the share of a particle's compute that a copy still costs (1: every pass over both)
    copy_compute_fraction: float = 1.0
    latency_s: float = 2e-6  # per message (an InfiniBand-class network)
    bandwidth: float = 10e9  # bytes per second per rank
    peers: int = PEERS_2D
    messages: float = MESSAGES_PER_STEP

    def halo_copies(self, n: float) -> float:
        s = self.support_spacings
        return 4.0 * s * math.sqrt(n) + math.pi * s * s

    def step(self, total: float, ranks: int) -> dict[str, float]:
        """Seconds per step of one rank, by part, and the halo fraction and share."""
        n = total / ranks
        h = self.halo_copies(n)
        owned = self.compute_s * n
        copies = (self.copy_compute_fraction * self.compute_s + self.copy_s) * h
        messages = self.messages * self.peers * self.latency_s + h * self.bytes_per_copy / (
            self.bandwidth
        )
        # Reductions (time step, health): one allreduce of a few numbers, log2 P latencies.
        reductions = 2 * math.ceil(math.log2(max(ranks, 2))) * self.latency_s
        step = owned + copies + messages + reductions
        return {
            "ranks": ranks, "particles_per_rank": n, "halo_copies": h,
            "halo_fraction": h / n, "step_s": step,
            "halo_share": (copies + messages + reductions) / step,
        }  # fmt: skip
