"""Waiting with a deadline: every MPI wait of a decomposed run goes through a Watchdog.

A rank that is stopped (SIGSTOP), hung or lost with its node leaves the others waiting in
the next collective forever: MPI has no timeout. So the sync points post non-blocking calls
and wait here, polling (MPICH's own waits poll too). A wait longer than run.collective_timeout
asks every other rank, on a communicator of its own, whether it is alive: a rank waiting in
a sync point answers from its polling loop; the ranks that do not answer within a grace time
are the ones this rank waited for. It names them in the log and aborts the job.
"""

from __future__ import annotations

import atexit
import logging
import os
import time
from collections.abc import Sequence

import numpy as np

from ..errors import EXIT_FAILED

log = logging.getLogger(__name__)

_PING, _PONG = 11, 12
GRACE = 10.0  # seconds the live ranks have to answer (at most the timeout itself)


class Watchdog:
    """Waits for MPI requests, aborting the job when one wait exceeds `timeout` seconds."""

    def __init__(self, comm, timeout: float):
        from mpi4py import MPI

        self._mpi = MPI
        self.comm = comm
        self.side = comm.Dup()  # pings and answers apart from the run's own messages
        self.rank = comm.Get_rank()
        self.timeout = float(timeout)
        self.calls = 0  # sync points waited at so far (part of the diagnosis)
        self._inbox = np.zeros(1, dtype=np.int64)
        self._ping = self.side.Irecv(self._inbox, source=MPI.ANY_SOURCE, tag=_PING)
        self._answers: list = []  # sends of answers still in flight
        atexit.register(self._close)  # before mpi4py's finalize (registered at its import)

    def _close(self) -> None:
        """Withdraw the open ping receive: a pending request at MPI_Finalize is an error
        (UCX warns of it)."""
        if not self._mpi.Is_finalized():
            self._ping.Cancel()
            self._ping.Wait()

    def wait(self, requests: Sequence, what: str) -> None:
        """Complete `requests` (the sync point `what`), or abort the job after the timeout."""
        self.calls += 1
        test = self._mpi.Request.Testall
        if test(requests):
            return
        deadline = time.monotonic() + self.timeout
        while not test(requests):
            self._answer()
            if time.monotonic() > deadline:
                self._abort(what)
            os.sched_yield()  # a rank sharing its core lets the one it waits for run

    def _answer(self) -> None:
        """Answer a ping (the rank's sync-point count) if one came."""
        status = self._mpi.Status()
        while self._ping.Test(status):
            answer = np.array([self.calls], dtype=np.int64)
            self._answers.append(self.side.Isend(answer, dest=status.Get_source(), tag=_PONG))
            self._ping = self.side.Irecv(self._inbox, source=self._mpi.ANY_SOURCE, tag=_PING)
        self._answers = [r for r in self._answers if not r.Test()]

    def _abort(self, what: str) -> None:
        others = [r for r in range(self.comm.Get_size()) if r != self.rank]
        ping = np.array([self.calls], dtype=np.int64)
        sends = [self.side.Isend(ping, dest=r, tag=_PING) for r in others]
        answers = {r: np.full(1, -1, dtype=np.int64) for r in others}
        recvs = {r: self.side.Irecv(answers[r], source=r, tag=_PONG) for r in others}
        deadline = time.monotonic() + min(GRACE, self.timeout)
        while time.monotonic() < deadline and not all(q.Test() for q in recvs.values()):
            self._answer()
        silent = [r for r in others if answers[r][0] < 0]
        if silent:
            log.error(
                "rank %d waited %.4g s at %s (its sync point %d) for rank %s, which did not"
                " answer within %.3g s: stopped, hung or lost; aborting the job"
                " (run.collective_timeout)",
                self.rank, self.timeout, what, self.calls, ", ".join(map(str, silent)),
                min(GRACE, self.timeout),
            )  # fmt: skip
        else:
            at = ", ".join(f"rank {r} at {answers[r][0]}" for r in others)
            log.error(
                "rank %d waited %.4g s at %s (its sync point %d); every rank answers (%s): the"
                " ranks wait at different sync points; aborting the job",
                self.rank, self.timeout, what, self.calls, at,
            )  # fmt: skip
        del sends
        self.comm.Abort(EXIT_FAILED)
