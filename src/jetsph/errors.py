"""Exit codes and the exception types that map to them: a leaf module (imports nothing of
the package), so that a command that only reads files (`jetsph analyse`) loads neither numba
nor the scenes to report an error.

Exit codes: 0 success, 1 a verification case or benchmark check failed, 2 bad input (config,
arguments, checkpoint, an output directory another live run owns, an output that cannot be
written), 3 the run went unstable, 4 an MPI run aborted (an unexpected error on one rank, or
a rank that waited at a sync point longer than run.collective_timeout).
"""

from __future__ import annotations

import os
from pathlib import Path

EXIT_INPUT = 2
EXIT_UNSTABLE = 3
EXIT_FAILED = 4  # an MPI run aborted after an unexpected error on one of its ranks


class ConfigError(ValueError):
    """A problem in a run config that the user has to fix.

    The message has one line per problem, each starting with the dotted path of the field
    (``time.cfl``, ``phases[0].density``; ``config`` for the document itself) or, for problems
    reading the file, with the file name.
    """


class CheckpointError(Exception):
    """A file is not a valid, readable checkpoint."""

    def __init__(self, path: str | os.PathLike[str], reason: str) -> None:
        self.path = Path(path)
        self.reason = reason
        super().__init__(f"invalid checkpoint {self.path}: {reason}")


class DirectoryLockedError(Exception):
    """Another live run owns the output directory (io/lock.py)."""


class SimulationError(RuntimeError):
    """The run went unstable; the message is the diagnosis."""

    def __init__(self, diagnosis: str, step: int, time: float, kind: str = "unknown"):
        super().__init__(diagnosis)
        self.step = step
        self.time = time
        self.kind = kind  # what was detected: a name of health.HEALTH_KINDS

    def __reduce__(self):  # pickled to share one rank's diagnosis with the others
        return type(self), (str(self), self.step, self.time, self.kind)
