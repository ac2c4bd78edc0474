"""Atomic file writing.

Files are written to a hidden temporary file in the destination directory
(``.<name>.<random>.tmp``), flushed to disk with ``fsync`` and then moved onto
the final name with :func:`os.replace`, which is atomic on POSIX and Windows.
Readers therefore see either the complete old file or the complete new one,
never a partial write. If writing fails the temporary file is removed and any
existing file at the destination is left untouched, and the OSError names the file.

HDF5 files (`atomic_h5`) are built in memory and written with plain writes: HDF5 itself
never writes to the disk, so a full disk is one OSError naming the file, not HDF5's errors
at every object it frees (and at times a crash on closing a file it could not write). The
price is one in-memory image of the file while it is written.
"""

from __future__ import annotations

import logging
import os
import re
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import h5py

__all__ = ["atomic_h5", "atomic_path", "atomic_write_text", "remove_temporaries"]

logger = logging.getLogger(__name__)

_TMP_SUFFIX = ".tmp"
_TMP_TAG = 12  # hex digits of the random part of a temporary name


def _fsync_file(path: Path) -> None:
    """Flush the contents of ``path`` to stable storage."""
    fd = os.open(path, os.O_RDWR)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(directory: Path) -> None:
    """Persist a rename in ``directory`` (POSIX only; a no-op elsewhere)."""
    if os.name != "posix":
        return
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextmanager
def atomic_path(final_path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path whose contents replace ``final_path`` on success.

    The temporary file already exists (empty) when yielded; write to it and close
    it inside the ``with`` block, e.g. ``with h5py.File(tmp, "w") as f: ...``.
    On normal exit the file is fsync'ed and atomically renamed onto
    ``final_path``. If the block raises, the temporary file is deleted, the
    exception propagates and ``final_path`` keeps its previous content.
    """
    final = Path(final_path)
    tmp = final.with_name(f".{final.name}.{uuid.uuid4().hex[:_TMP_TAG]}{_TMP_SUFFIX}")
    # O_EXCL guarantees we never clobber someone else's file; mode 0o666 is
    # filtered by the umask, giving the same permissions as a plain open().
    os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    try:
        yield tmp
        _fsync_file(tmp)
        os.replace(tmp, final)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        if exc.filename is None:  # e.g. ENOSPC from a write: say which file it was
            raise OSError(exc.errno, exc.strerror or str(exc), str(final)) from exc
        raise
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    _fsync_dir(final.parent)
    logger.debug("atomically wrote %s", final)


@contextmanager
def atomic_h5(final_path: str | os.PathLike[str]) -> Iterator[h5py.File]:
    """Yield a new, empty HDF5 file (in memory) whose contents replace ``final_path`` on
    success, atomically as atomic_path does."""
    final = Path(final_path)
    f = h5py.File(f"{final.name}.{uuid.uuid4().hex}", "w", driver="core", backing_store=False)
    try:
        yield f
        f.flush()
        image = memoryview(f.id.get_file_image())
    finally:
        f.close()
    with atomic_path(final) as tmp:
        fd = os.open(tmp, os.O_WRONLY)
        try:
            while image:
                image = image[os.write(fd, image) :]
        finally:
            os.close(fd)


def atomic_write_text(path: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> None:
    """Atomically replace the file at ``path`` with ``text``."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding=encoding)


def remove_temporaries(directory: str | os.PathLike[str], names: str) -> list[Path]:
    """Remove the temporary files that atomic_path left in `directory` for final names
    matching the regular expression `names` (writes cut short by SIGKILL or a lost node,
    whose temporaries can be as large as the file). Returns the paths removed."""
    pattern = re.compile(rf"\.(?:{names})\.[0-9a-f]{{{_TMP_TAG}}}{re.escape(_TMP_SUFFIX)}")
    removed = []
    for path in Path(directory).iterdir():
        if pattern.fullmatch(path.name) and path.is_file():
            path.unlink(missing_ok=True)
            removed.append(path)
    return removed
