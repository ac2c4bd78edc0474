"""Output layer: atomic writes, HDF5/XDMF particle snapshots and restart checkpoints."""

from .atomic import atomic_path, atomic_write_text, remove_temporaries
from .checkpoints import (
    FORMAT_VERSION,
    Checkpoint,
    CheckpointError,
    checkpoint_path,
    latest_checkpoint,
    load_checkpoint,
    remove_checkpoints_after,
    save_checkpoint,
)
from .lock import DirectoryLockedError, RunLock
from .snapshots import SnapshotWriter, read_snapshot

__all__ = [
    "FORMAT_VERSION",
    "Checkpoint",
    "CheckpointError",
    "DirectoryLockedError",
    "RunLock",
    "SnapshotWriter",
    "atomic_path",
    "atomic_write_text",
    "checkpoint_path",
    "latest_checkpoint",
    "load_checkpoint",
    "read_snapshot",
    "remove_checkpoints_after",
    "remove_temporaries",
    "save_checkpoint",
]
