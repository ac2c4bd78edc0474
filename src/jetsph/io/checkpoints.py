"""Checkpoints for bit-identical restarts.

A checkpoint is one HDF5 file ``checkpoint_<step:08d>.h5`` laid out as::

    /            attrs: format, format_version, step, time (float64), config_text
    /arrays/<k>  every state array, stored uncompressed with its exact dtype and shape
    /scalars     attrs: the scalar state (floats as float64, ints as int64, strings)

HDF5 stores the raw bytes of the arrays, so a load returns arrays bit-identical
to those saved (NaN payloads, -0.0 and subnormals included), and float64
attributes round-trip Python floats exactly. Files are written atomically and
older checkpoints are rotated out only once the new one is in place.
"""

from __future__ import annotations

import logging
import numbers
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from ..errors import CheckpointError
from .atomic import atomic_h5

__all__ = [
    "FORMAT_VERSION",
    "Checkpoint",
    "CheckpointError",
    "checkpoint_path",
    "latest_checkpoint",
    "load_checkpoint",
    "save_checkpoint",
]

logger = logging.getLogger(__name__)

_FORMAT_NAME = "jetsph-checkpoint"
FORMAT_VERSION = 1
_NAME_PATTERN = re.compile(r"checkpoint_(\d+)\.h5")


@dataclass(frozen=True, eq=False)
class Checkpoint:
    """The state read back from a checkpoint file (compared by identity)."""

    step: int
    time: float
    arrays: dict[str, np.ndarray]
    scalars: dict[str, float | int | str]
    config_text: str


def checkpoint_path(directory: str | os.PathLike[str], step: int) -> Path:
    """Path of the checkpoint for ``step`` in ``directory``."""
    return Path(directory) / f"checkpoint_{step:08d}.h5"


def _list_checkpoints(directory: Path) -> dict[int, Path]:
    """Checkpoint files in ``directory`` keyed by step (temporary files excluded)."""
    if not directory.is_dir():
        return {}
    found = {}
    for path in directory.iterdir():
        match = _NAME_PATTERN.fullmatch(path.name)
        if match:
            found[int(match.group(1))] = path
    return found


def remove_checkpoints_after(directory: str | os.PathLike[str], step: int) -> int:
    """Delete the checkpoints of ``directory`` with a step greater than ``step``; their count."""
    removed = 0
    for file_step, path in _list_checkpoints(Path(directory)).items():
        if file_step > step:
            path.unlink(missing_ok=True)
            removed += 1
    return removed


def _scalar_to_hdf5(key: str, value: float | int | str) -> object:
    """Convert a scalar to the exact HDF5 attribute representation used on disk."""
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        return np.bool_(value)
    if isinstance(value, numbers.Integral):
        return np.int64(value)
    if isinstance(value, numbers.Real):
        return np.float64(value)
    raise TypeError(f"scalar {key!r}: expected float, int or str, got {type(value)}")


def save_checkpoint(
    directory: str | os.PathLike[str],
    step: int,
    time: float,
    arrays: Mapping[str, np.ndarray],
    scalars: Mapping[str, float | int | str],
    config_text: str,
    keep: int = 2,
) -> Path:
    """Atomically write the checkpoint of ``step`` and return its path.

    After the new file is in place, only the ``keep`` checkpoints with the
    highest steps are kept; the file just written is never deleted.
    """
    if keep < 1:
        raise ValueError(f"keep must be at least 1, got {keep}")
    if step < 0:
        raise ValueError(f"step must be non-negative, got {step}")
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = checkpoint_path(directory, step)
    with atomic_h5(path) as f:
        f.attrs["format"] = _FORMAT_NAME
        f.attrs["format_version"] = np.int64(FORMAT_VERSION)
        f.attrs["step"] = np.int64(step)
        f.attrs["time"] = np.float64(time)
        f.attrs["config_text"] = config_text
        group = f.create_group("arrays")
        for name, array in arrays.items():
            group.create_dataset(name, data=np.asarray(array))
        scalar_group = f.create_group("scalars")
        for key, value in scalars.items():
            scalar_group.attrs[key] = _scalar_to_hdf5(key, value)
    logger.info("wrote checkpoint %s (step %d, t=%r)", path, step, time)

    existing = sorted(_list_checkpoints(directory).items())
    for _, old in existing[:-keep]:
        if old != path:
            old.unlink(missing_ok=True)
            logger.debug("removed old checkpoint %s", old)
    return path


def latest_checkpoint(directory: str | os.PathLike[str]) -> Path | None:
    """The checkpoint with the highest step in ``directory``, or None if there is none."""
    found = _list_checkpoints(Path(directory))
    return found[max(found)] if found else None


def _read(f: h5py.File, path: Path) -> Checkpoint:
    """Validate the layout of an open checkpoint file and read it."""
    attrs = f.attrs
    if attrs.get("format") != _FORMAT_NAME:
        raise CheckpointError(path, f"missing or wrong 'format' attribute (not {_FORMAT_NAME!r})")
    version = attrs.get("format_version")
    if version != FORMAT_VERSION:
        raise CheckpointError(
            path, f"format version {version} is not supported (expected {FORMAT_VERSION})"
        )
    for key in ("step", "time", "config_text"):
        if key not in attrs:
            raise CheckpointError(path, f"missing attribute {key!r}")
    for name in ("arrays", "scalars"):
        if not isinstance(f.get(name), h5py.Group):
            raise CheckpointError(path, f"missing group '/{name}'")
    return Checkpoint(
        step=int(attrs["step"]),
        time=float(attrs["time"]),
        # np.asarray keeps 0-d datasets as arrays rather than numpy scalars.
        arrays={name: np.asarray(ds[()]) for name, ds in f["arrays"].items()},
        scalars={
            key: value.item() if isinstance(value, np.generic) else value
            for key, value in f["scalars"].attrs.items()
        },
        config_text=str(attrs["config_text"]),
    )


def load_checkpoint(path: str | os.PathLike[str]) -> Checkpoint:
    """Read a checkpoint file; raise :class:`CheckpointError` if it is not a valid one."""
    path = Path(path)
    try:
        with h5py.File(path, "r") as f:
            return _read(f, path)
    except (OSError, KeyError, TypeError, ValueError) as exc:
        raise CheckpointError(path, f"cannot read HDF5 content ({exc})") from exc
