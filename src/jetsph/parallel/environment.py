"""What the launcher says about this process: how many ranks share the job, how many cores
this rank may use. Read from the environment, so that a serial run never imports MPI."""

from __future__ import annotations

import ctypes
import logging
import os
import select
import signal
import socket
import threading

log = logging.getLogger(__name__)

# World size as set by the common launchers: MPICH/Hydra and Intel MPI (PMI_SIZE), Open MPI,
# MVAPICH, and SLURM's srun (PMI_SIZE with PMI-2, PMIX with PMIx: then SLURM_NTASKS counts
# the tasks of this step).
_SIZE_VARIABLES = ("PMI_SIZE", "OMPI_COMM_WORLD_SIZE", "MV2_COMM_WORLD_SIZE", "PMIX_SIZE")
FORCE_VARIABLE = "JETSPH_MPI"  # "1": use MPI even where no launcher variable is seen
# "host:pid" of the workflow (snakemake) that started this job: the job ends when it does.
WORKFLOW_VARIABLE = "JETSPH_WORKFLOW"
_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def launched_ranks() -> int:
    """The number of ranks the launcher started (1 when run without one)."""
    if os.environ.get(FORCE_VARIABLE) == "1":
        return 2  # any value > 1: ask MPI itself
    for name in _SIZE_VARIABLES:
        value = os.environ.get(name, "")
        if value.isdigit():
            return int(value)
    if "PMIX_RANK" in os.environ and os.environ.get("SLURM_STEP_NUM_TASKS", "").isdigit():
        return int(os.environ["SLURM_STEP_NUM_TASKS"])
    return 1


def local_ranks() -> int:
    """Ranks on this node, from the launcher's variables (1 when none says)."""
    for name in ("MPI_LOCALNRANKS", "OMPI_COMM_WORLD_LOCAL_SIZE", "SLURM_NTASKS_PER_NODE"):
        value = os.environ.get(name, "")
        if value.isdigit():
            return int(value)
    return launched_ranks()


def cores_per_rank() -> int:
    """Cores this rank may use: its own binding if the launcher bound it (srun, mpiexec
    -bind-to), else the node's cores shared among the ranks on the node."""
    total = os.cpu_count() or 1
    try:
        bound = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        bound = total
    if bound < total:
        return bound
    return max(1, total // local_ranks())


def threads_per_rank(requested: int | str, numba_threads: int) -> int:
    """Numba threads for this rank.

    requested: run.threads, an integer or "auto" (SLURM_CPUS_PER_TASK where set, else the
    cores of this rank). JETSPH_THREADS in the environment overrides it. The result is
    capped by numba's pool and, with several ranks on the node, by the cores of this rank,
    so that ranks x threads never oversubscribes the node.
    """
    env = os.environ.get("JETSPH_THREADS", "")
    if env.isdigit() and int(env) >= 1:
        requested = int(env)
    cores = cores_per_rank()
    if requested == "auto":
        slurm = os.environ.get("SLURM_CPUS_PER_TASK", "")
        requested = int(slurm) if slurm.isdigit() else cores
    threads = min(int(requested), numba_threads)
    if threads < requested:
        log.warning(
            "%d threads asked, but numba has %d (NUMBA_NUM_THREADS): using %d",
            requested, numba_threads, threads,
        )  # fmt: skip
    if local_ranks() > 1 and threads > cores:
        log.warning(
            "%d threads x %d ranks on this node would oversubscribe its cores: using %d",
            threads, local_ranks(), cores,
        )  # fmt: skip
        threads = cores
    return threads


def end_with_workflow() -> None:
    """End this process (SIGTERM) when the workflow named by JETSPH_WORKFLOW ends.

    A job must not outlive the workflow that started it: after a SIGKILL of snakemake its
    rerun would start the same job again beside the orphan, two writers of one output.
    The workflow is watched through a pidfd (Linux >= 5.3) by a thread that sleeps in
    select() until it ends (no polling); where there is none and the workflow is this
    process's parent, the parent-death signal (prctl PR_SET_PDEATHSIG) does it. A workflow
    of another host (a batch job) is not watched: there the scheduler ends the jobs.
    Every rank of an MPI run watches it, so that all end together.
    """
    host, _, pid = os.environ.get(WORKFLOW_VARIABLE, "").rpartition(":")
    if not pid.isdigit() or host != socket.gethostname():
        return
    try:
        fd = os.pidfd_open(int(pid))
    except ProcessLookupError:
        _workflow_ended(int(pid))
        return
    except (AttributeError, OSError):  # no pidfd here
        if int(pid) == os.getppid():
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
            if os.getppid() != int(pid):  # it ended before the prctl
                _workflow_ended(int(pid))
        return

    def wait() -> None:
        select.select([fd], [], [])
        _workflow_ended(int(pid))

    threading.Thread(target=wait, name="workflow-watch", daemon=True).start()


def _workflow_ended(pid: int) -> None:
    log.error("the workflow (pid %d) that started this job has ended: stopping", pid)
    os.kill(os.getpid(), signal.SIGTERM)
