"""The lock of a run's output directory: one live run per directory.

``<directory>/.jetsph.lock`` holds an exclusive ``flock`` for as long as the run lives and
names its holder (host, pid, start time, command). The kernel drops the ``flock`` when its
process ends, however it ends (SIGKILL included), so a lock file without a lock is the
trace of a dead run: the next run takes it over and says whose it was. A second run while
the first is alive refuses with the holder's name. ``flock`` works across the hosts of a
cluster file system that supports it (NFS v4 and Lustre with ``flock`` mounted): a run
there sees a run of another host as alive as long as that run lives.
"""

from __future__ import annotations

import datetime
import fcntl
import json
import logging
import os
import socket
import sys
from pathlib import Path

from ..errors import DirectoryLockedError

log = logging.getLogger(__name__)

LOCK_FILE = ".jetsph.lock"


class RunLock:
    """An exclusive lock on `directory`, held from `acquire()` to `release()`."""

    def __init__(self, directory: str | os.PathLike[str]):
        self.path = Path(directory) / LOCK_FILE
        self._fd: int | None = None

    def acquire(self) -> None:
        """Take the lock (taking over a dead run's), or raise DirectoryLockedError."""
        while True:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = _describe(_read(fd))
                os.close(fd)
                raise DirectoryLockedError(
                    f"output directory {self.path.parent} is in use by {holder} (lock file"
                    f" {self.path}); wait for that run to end or stop it, or choose another"
                    " output.directory"
                ) from None
            # The file may have been unlinked by its holder's release between the open and
            # the flock: then this lock guards nothing, and the next open makes a new file.
            try:
                same = os.stat(self.path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        previous = _read(fd)
        if previous:
            log.warning(
                "taking over the lock of %s in %s (that run is no longer alive)",
                _describe(previous), self.path.parent,
            )  # fmt: skip
        holder = {
            "host": socket.gethostname(), "pid": os.getpid(),
            "started": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "command": " ".join(sys.argv),
        }  # fmt: skip
        os.ftruncate(fd, 0)
        os.pwrite(fd, (json.dumps(holder) + "\n").encode(), 0)
        self._fd = fd

    def release(self) -> None:
        """Remove the lock file and drop the lock (the file first: see acquire)."""
        if self._fd is None:
            return
        self.path.unlink(missing_ok=True)
        os.close(self._fd)
        self._fd = None

    def __enter__(self) -> RunLock:
        self.acquire()
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def _read(fd: int) -> dict:
    try:
        return json.loads(os.pread(fd, 4096, 0).decode() or "{}")
    except (ValueError, UnicodeDecodeError):
        return {"pid": "?", "host": "?", "started": "?", "command": "unreadable lock file"}


def _describe(holder: dict) -> str:
    if not holder:
        return "a run that has not yet named itself"
    return (
        f"pid {holder.get('pid')} on {holder.get('host')} started {holder.get('started')}"
        f" ({holder.get('command')})"
    )
