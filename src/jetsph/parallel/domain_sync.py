"""Domain decomposition over MPI ranks: ownership, migration, halo copies, sync points.

Each rank owns the particles in its box (decomposition.py) and holds, besides them, halo
copies of the other ranks' particles that lie within one kernel support (plus the neighbour
lists' skin) of its box, and farther in the zones where a pass reads beyond a support
(deep_halo.py: the open boundaries' ghost points). In every step that builds the lists the
neighbours stage calls `redistribute` (drop the copies, rebalance when the counts drift
apart, migrate particles that left the box, fetch fresh copies with their whole state) and,
after the sort, `index_halo` (which slot holds which copy); both go by the lists' reference
positions. After every later stage `exchange` refreshes the fields that stage wrote: a copy
then equals its owner at every sync point, and every pass runs unchanged over owned
particles and copies alike. Between builds a copy therefore moves as its owner does, and a
particle that left its box by less than half the skin stays with its rank until the next
build.

The bitwise agreement of 1, 2 and 3 ranks rests on two things: a copy carries exactly its
owner's numbers, and the store is sorted by (cell, global id), so each neighbour sum adds
the same terms in the same order whichever rank computes it.

Messages go point to point to the peers only (the ranks whose boxes lie within the reach):
counts then rows for migration and halo copies, rows for the field refreshes. Only after a
rebalance may a particle move to any rank; that step uses one Alltoallv.
"""

from __future__ import annotations

import logging
import pickle
import resource
from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from ..particles import ParticleStore
from .decomposition import Decomposition, bisect
from .deep_halo import DeepHalo
from .watchdog import Watchdog

log = logging.getLogger(__name__)

# Halo selection margin: a particle at distance d >= support from a box has no neighbour in
# it; the margin only guards the comparison against round-off (an extra copy is harmless).
HALO_SLACK = 1e-9
# By cost, a particle's weight in a re-cut is its rank's busy time per particle over the
# mean, in units of 1/COST_UNIT (integers: the added histograms are exact on every rank).
COST_UNIT = 1024


class DomainSync:
    """The MPI implementation of the sync interface (see SerialSync for the null object)."""

    def __init__(
        self,
        comm,
        bounds: tuple[tuple[float, float], tuple[float, float]],
        periods: tuple[float, float],
        support: float,
        method: str = "rcb",
        rebalance_interval: int = 100,
        imbalance: float = 0.05,
        timeout: float = 300.0,
        positions: tuple[str, str] = ("x", "y"),
        deep: DeepHalo | None = None,
        balance: str = "cost",
    ):
        from mpi4py import MPI  # only MPI runs import it

        self._mpi = MPI
        self.comm = comm
        self.size = comm.Get_size()
        self.rank = comm.Get_rank()
        self.is_root = self.rank == 0
        self.bounds = bounds
        self.periods = periods
        self.reach = support * (1.0 + HALO_SLACK)
        # Particles in the deep zones are copied to the ranks within the deep reach.
        self.deep = deep
        self.band = max(self.reach, deep.reach * (1.0 + HALO_SLACK) if deep else 0.0)
        # The fields that cut and migrate by: the neighbour lists' reference positions, so
        # that a rank holds, between two builds, every particle its lists can name.
        self.positions = positions
        self.method = method
        self.rebalance_interval = rebalance_interval
        self.imbalance = imbalance
        self.balance = balance
        # Busy time (wall time outside MPI waits) since the last load-balance check.
        self._busy_mark = (0.0, 0.0)
        self.decomposition: Decomposition | None = None
        self.peers: list[int] = []
        self._calls = 0
        self._send: dict[int, np.ndarray] = {}
        self._recv: dict[int, np.ndarray] = {}
        # Local work of the sync points, and the time inside MPI calls (transfer + waiting).
        self.seconds = {"migration": 0.0, "halo": 0.0, "exchange": 0.0, "wait": 0.0}
        self.halo_count = 0
        self._halo_sum = 0
        self.migrated = 0  # particles received from other ranks' boxes
        # Rounds of messages to the peers (counts, rows, refreshes) and float64 values sent:
        # what the halo model (model.py) charges latency and bandwidth for.
        self.sync_points = 0
        self.sent_values = 0
        self.rebalances = 0
        self.watchdog = Watchdog(comm, timeout)  # every wait below has a deadline

    # -- decomposition --------------------------------------------------------------------
    def _decompose(self, x: np.ndarray, y: np.ndarray, replicated: bool, weight: int = 1) -> None:
        """Cut the plane for the particles at (x, y), each of `weight`: every rank's own
        (replicated=False) or the full set, on the root (replicated=True: no sums needed)."""
        add = (lambda c: c) if replicated else self._add_counts
        weights = None if weight == 1 else np.full(x.shape[0], weight, dtype=np.int64)
        self.decomposition = bisect(
            x, y, self.size, self.bounds, self.periods, add, self.method, weights
        )
        self.peers = self.decomposition.peers(self.rank, self.band)

    def _add_counts(self, counts: np.ndarray) -> np.ndarray:
        out = np.empty_like(counts)
        self._wait([self.comm.Iallreduce(counts, out, op=self._mpi.SUM)], "decomposition")
        return out

    def distribute(self, arrays: Mapping[str, np.ndarray] | None) -> dict[str, np.ndarray]:
        """From the full particle set on the root (a scene or a checkpoint; the other ranks'
        `arrays` are not read and may be None), the particles of this rank's box, with their
        owner: the root cuts the plane, sends each rank its rows (in the set's order) and
        every rank gets the cuts, so that only the root ever holds the whole set."""
        if self.is_root:
            x, y = (arrays[name] for name in self.positions)
            self._decompose(x, y, replicated=True)
            owner = self.decomposition.owner_of(x, y)
            order = np.argsort(owner, kind="stable")
            counts = np.bincount(owner, minlength=self.size).astype(np.int64)
            header = [(name, np.asarray(v).dtype.str) for name, v in arrays.items()]
            shared = (self.decomposition, header, counts)
        else:
            shared = None
        self.decomposition, header, counts = self._bcast_object(shared, 0, "distribute")
        self.peers = self.decomposition.peers(self.rank, self.band)
        displ = np.concatenate(([0], np.cumsum(counts)[:-1]))
        out = {}
        for name, dtype in header:
            mine = np.empty(int(counts[self.rank]), dtype=dtype)
            send = None
            if self.is_root:
                send = [np.ascontiguousarray(np.asarray(arrays[name])[order]), (counts, displ)]
            self._wait([self.comm.Iscatterv(send, mine, root=0)], "distribute")
            out[name] = mine
        out["owner"] = np.full(mine.size if header else 0, self.rank, dtype=np.int32)
        self._busy_mark = (self._mpi.Wtime(), self.seconds["wait"])
        return out

    # -- per step -------------------------------------------------------------------------
    def redistribute(self, store: ParticleStore) -> None:
        """Drop the halo copies, rebalance if due, migrate, and fetch new halo copies."""
        t0, wait0 = self._mpi.Wtime(), self.seconds["wait"]
        store.remove(store["owner"] != self.rank)
        self._calls += 1
        check = self._calls % self.rebalance_interval == 0
        weight = self._rebalance_weight(store.n) if check else 0
        rebalance = weight > 0
        if rebalance:
            x, y = (store[name] for name in self.positions)
            self._decompose(x, y, replicated=False, weight=weight)
            self.rebalances += 1
            log.debug("rank %d: rebalanced, %d peers", self.rank, len(self.peers))
        x, y = (store[name] for name in self.positions)
        leaving = np.flatnonzero(~self._inside(x, y))
        dest = self.decomposition.owner_of(x[leaving], y[leaving])
        leavers = {int(r): leaving[dest == r] for r in np.unique(dest)}
        # Particles move less than a support per step, so they go to peers, except after a
        # rebalance (or a box thinner than a step): then every rank may send to every rank.
        far = rebalance or bool(
            self._reduce([not set(leavers) <= set(self.peers)], self._mpi.MAX, "migration")[0]
        )
        arrived = self._route(store, leavers, everywhere=far)
        drop = np.zeros(store.n, dtype=bool)
        drop[leaving] = True
        store.remove(drop)
        _append(store, arrived, self.rank)
        self.migrated += arrived.shape[0]
        t1, wait1 = self._mpi.Wtime(), self.seconds["wait"]
        self.seconds["migration"] += (t1 - t0) - (wait1 - wait0)
        copies = self._route(store, self._halo_sends(store, np.ones(store.n, dtype=bool)), False)
        n_own = store.n
        _append(store, copies, None)
        self.halo_count = store.n - n_own
        self._halo_sum += self.halo_count
        self.seconds["halo"] += (self._mpi.Wtime() - t1) - (self.seconds["wait"] - wait1)

    def _inside(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Points in this rank's box (below a cut is the lower box, as in owner_of)."""
        b = self.decomposition.boxes[self.rank]
        return (x >= b[0]) & (x < b[1]) & (y >= b[2]) & (y < b[3])

    def _halo_sends(self, store: ParticleStore, own: np.ndarray) -> dict[int, np.ndarray]:
        """The slots of own particles each peer needs as copies, in slot order."""
        x, y = (store[name] for name in self.positions)
        return self.decomposition.halo_sends(
            self.rank, self.peers, x, y, own, self.reach, self.deep
        )

    def _wait(self, requests: Sequence, what: str) -> None:
        """Complete non-blocking MPI calls (with the watchdog's deadline), counting the time
        as waiting (transfer plus the wait for the slowest peer), apart from the local work
        of the sync points."""
        t0 = self._mpi.Wtime()
        self.watchdog.wait(requests, what)
        self.seconds["wait"] += self._mpi.Wtime() - t0

    def _reduce(self, values, op, what: str) -> np.ndarray:
        """Element-wise reduction of a short list of numbers over the ranks (ints stay
        int64, floats float64)."""
        out = np.array(values)
        if out.dtype.kind in "bui":  # flags and counts: MPI reduces int64, not numpy bools
            out = out.astype(np.int64)
        self._wait([self.comm.Iallreduce(self._mpi.IN_PLACE, out, op=op)], what)
        return out

    def _bcast_object(self, value, root: int, what: str):
        """A picklable value of rank `root` on every rank."""
        data = pickle.dumps(value) if self.rank == root else b""
        size = np.array([len(data)], dtype=np.int64)
        self._wait([self.comm.Ibcast(size, root=root)], what)
        buf = bytearray(data) if self.rank == root else bytearray(int(size[0]))
        self._wait([self.comm.Ibcast([buf, self._mpi.BYTE], root=root)], what)
        return value if self.rank == root else pickle.loads(buf)

    def _gather_objects(self, value, what: str) -> list | None:
        """The picklable values of every rank, in rank order, on the root (None elsewhere)."""
        data = pickle.dumps(value)
        sizes = np.zeros(self.size, dtype=np.int64)
        self._wait([self.comm.Igather(np.array([len(data)], dtype=np.int64), sizes)], what)
        if not self.is_root:
            self._wait([self.comm.Igatherv([data, self._mpi.BYTE], None)], what)
            return None
        buf = bytearray(int(sizes.sum()))
        displ = np.concatenate(([0], np.cumsum(sizes)[:-1]))
        self._wait(
            [self.comm.Igatherv([data, self._mpi.BYTE], [buf, (sizes, displ), self._mpi.BYTE])],
            what,
        )
        view = memoryview(buf)
        return [pickle.loads(view[d : d + n]) for d, n in zip(displ, sizes, strict=True)]

    def _rebalance_weight(self, owned: int) -> int:
        """At a load-balance check: 0 where the ranks' loads are within the imbalance, else
        the weight of each of this rank's particles in the new cut. By count the load is the
        owned count and the weight 1; by cost the load is the busy time since the last check
        (wall time outside MPI waits: compute, the sync points' own work, output) and the
        weight that time per particle over the mean, in 1/COST_UNIT. Loads are summed as
        integers (microseconds), so that every rank takes the same decision."""
        now, wait = self._mpi.Wtime(), self.seconds["wait"]
        busy = (now - self._busy_mark[0]) - (wait - self._busy_mark[1])
        self._busy_mark = (now, wait)
        load = owned if self.balance == "count" else max(int(1e6 * busy), 1)
        most = self._reduce([load], self._mpi.MAX, "rebalance")[0]
        total = self.sum(load)
        if most <= (1.0 + self.imbalance) * total / self.size:
            return 0
        if self.balance == "count":
            return 1
        particles = self.sum(owned)
        return max(round(COST_UNIT * load * particles / (total * max(owned, 1))), 1)

    def _route(
        self, store: ParticleStore, send: Mapping[int, np.ndarray], everywhere: bool
    ) -> np.ndarray:
        """Send the whole state of the particles send[r] to rank r; returns what arrived,
        one row per particle, one column per state field. A collective: to the peers only
        (counts, then rows, point to point), or, with `everywhere`, one Alltoallv over all
        ranks."""
        names = store.state_fields
        width = len(names)
        packed = {r: np.empty((idx.size, width)) for r, idx in send.items()}
        for r, idx in send.items():
            for f, name in enumerate(names):
                packed[r][:, f] = store[name][idx]  # ints are exact in float64 below 2^53
        self.sync_points += 2  # counts, then rows
        self.sent_values += sum(rows.size for rows in packed.values())
        if everywhere:
            return self._alltoallv(packed, width)
        comm = self.comm
        counts = {r: np.zeros(1, dtype=np.int64) for r in self.peers}
        requests = [comm.Irecv(counts[r], source=r, tag=1) for r in self.peers]
        sizes = [np.array([packed[r].shape[0] if r in packed else 0]) for r in self.peers]
        requests += [comm.Isend(n, dest=r, tag=1) for r, n in zip(self.peers, sizes, strict=True)]
        self._wait(requests, "migration/halo counts")
        inbox = {r: np.empty((int(counts[r][0]), width)) for r in self.peers}
        requests = [comm.Irecv(inbox[r], source=r, tag=2) for r in self.peers]
        empty = np.empty((0, width))
        requests += [comm.Isend(packed.get(r, empty), dest=r, tag=2) for r in self.peers]
        self._wait(requests, "migration/halo rows")
        return np.concatenate([inbox[r] for r in self.peers] or [empty])

    def _alltoallv(self, packed: Mapping[int, np.ndarray], width: int) -> np.ndarray:
        counts = np.zeros(self.size, dtype=np.int64)
        for r, rows in packed.items():
            counts[r] = rows.shape[0]
        flat = np.concatenate([packed[r] for r in sorted(packed)] or [np.empty((0, width))])
        incoming = np.empty(self.size, dtype=np.int64)
        self._wait([self.comm.Ialltoall(counts, incoming)], "rebalance counts")
        received = np.empty((int(incoming.sum()), width))
        displ = np.concatenate(([0], np.cumsum(counts)[:-1])) * width
        rdispl = np.concatenate(([0], np.cumsum(incoming)[:-1])) * width
        dtype = self._mpi.DOUBLE
        self._wait([self.comm.Ialltoallv(
            [flat, (counts * width, displ), dtype], [received, (incoming * width, rdispl), dtype],
        )], "rebalance rows")  # fmt: skip
        return received

    def index_halo(self, store: ParticleStore) -> None:
        """After the sort: the slots of the copies from each peer and of the particles sent
        to each peer, both in global-id order (so that the two sides agree)."""
        t0 = self._mpi.Wtime()
        owner, gid = store["owner"], store["gid"]
        own = owner == self.rank
        copies = np.flatnonzero(~own)
        copies = copies[np.lexsort((gid[copies], owner[copies]))]
        first = np.searchsorted(owner[copies], self.peers, side="left")
        last = np.searchsorted(owner[copies], self.peers, side="right")
        for r, lo, hi in zip(self.peers, first, last, strict=True):
            self._recv[r] = copies[lo:hi]
        for r, send in self._halo_sends(store, own).items():
            self._send[r] = send[np.argsort(gid[send], kind="stable")]
        self.seconds["halo"] += self._mpi.Wtime() - t0

    def exchange(self, store: ParticleStore, fields: Iterable[str]) -> None:
        """Refresh `fields` of the halo copies from their owners (peers only)."""
        fields = tuple(fields)
        if not fields:
            return
        t0, wait0 = self._mpi.Wtime(), self.seconds["wait"]
        self.sync_points += 1
        self.sent_values += len(fields) * sum(self._send[r].size for r in self.peers)
        requests, inbox = [], {}
        for r in self.peers:
            buf = np.empty((len(fields), self._recv[r].size))
            inbox[r] = buf
            requests.append(self.comm.Irecv(buf, source=r, tag=7))
        outbox = []
        for r in self.peers:
            idx = self._send[r]
            buf = np.empty((len(fields), idx.size))
            for f, name in enumerate(fields):
                np.take(store[name], idx, out=buf[f])
            outbox.append(buf)
            requests.append(self.comm.Isend(buf, dest=r, tag=7))
        self._wait(requests, "halo exchange")
        for r, buf in inbox.items():
            for f, name in enumerate(fields):
                store[name][self._recv[r]] = buf[f]
        elapsed = self._mpi.Wtime() - t0
        self.seconds["exchange"] += elapsed - (self.seconds["wait"] - wait0)

    # -- whole-run views ------------------------------------------------------------------
    def owned(self, store: ParticleStore) -> np.ndarray:
        return store["owner"] == self.rank

    def gather(self, store: ParticleStore, names: Iterable[str]) -> dict[str, np.ndarray] | None:
        """The named fields of all particles on the root, in global-id order (None elsewhere)."""
        own = self.owned(store)
        local = {name: store[name][own] for name in (*names, "gid")}
        pieces = self._gather_objects(local, "gather")
        if not self.is_root:
            return None
        merged = {k: np.concatenate([p[k] for p in pieces]) for k in local}
        order = np.argsort(merged["gid"], kind="stable")
        return {k: v[order] for k, v in merged.items()}

    def concatenate(self, arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray] | None:
        """Each named array of every rank, joined along the first axis in rank order, on
        the root (None elsewhere)."""
        pieces = self._gather_objects(dict(arrays), "gather")
        if not self.is_root:
            return None
        return {k: np.concatenate([p[k] for p in pieces]) for k in arrays}

    def mine(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Which of the points (x, y) lie in this rank's box (where a new particle belongs)."""
        return self._inside(x, y)

    def check_count(self, store: ParticleStore, expected: int) -> None:
        """Migration keeps every particle exactly once: the owned counts add up to the
        particles of the run (the scene's, plus those created, minus those removed)."""
        total = self.sum(int(np.count_nonzero(self.owned(store))))
        if total != expected:
            raise RuntimeError(f"particle count {total} after migration, expected {expected}")

    def max(self, *values: float) -> tuple[float, ...]:
        out = self._reduce(np.array(values, dtype=np.float64), self._mpi.MAX, "maximum")
        return tuple(float(v) for v in out)

    def sum(self, value):
        return self._reduce([value], self._mpi.SUM, "sum")[0].item()

    def sum_array(self, values: np.ndarray) -> None:
        """Add an array over the ranks, in place."""
        self._wait([self.comm.Iallreduce(self._mpi.IN_PLACE, values, op=self._mpi.SUM)], "sum")

    def first_failure(self, failure: BaseException | None) -> BaseException | None:
        """The failure of the lowest rank that has one, on every rank (None if none has)."""
        flags = np.zeros(self.size, dtype=np.int64)
        mine = np.array([failure is not None], dtype=np.int64)
        self._wait([self.comm.Iallgather(mine, flags)], "health verdict")
        if not flags.any():
            return None
        return self._bcast_object(failure, int(np.argmax(flags)), "health verdict")

    def bcast(self, value):
        return self._bcast_object(value, 0, "broadcast")

    def stats(self, store: ParticleStore) -> list[dict] | None:
        """Per rank (on the root): particles owned, mean halo copies per step, particles
        migrated, rebalances, rounds of messages and float64 values sent, peak resident
        memory, and seconds in migration, halo building and exchanges."""
        mine = {
            "rank": self.rank, "owned": int(np.count_nonzero(self.owned(store))),
            "halo_mean": self._halo_sum / max(self._calls, 1), "migrated": self.migrated,
            "rebalances": self.rebalances, "sync_points": self.sync_points,
            "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
            "sent_values": self.sent_values, **{f"{k}_s": v for k, v in self.seconds.items()},
        }  # fmt: skip
        return self._gather_objects(mine, "statistics")


def _append(store: ParticleStore, rows: np.ndarray, owner: int | None) -> None:
    """Append particles packed by _route; owner None keeps the sender's owner field."""
    new = store.insert({name: rows[:, f] for f, name in enumerate(store.state_fields)})
    if owner is not None:
        store["owner"][new] = owner
