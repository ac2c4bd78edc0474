"""HDF5 particle snapshots with an XDMF index for ParaView.

Each snapshot is one HDF5 file ``<prefix>_<step:08d>.h5`` laid out as::

    /                       attrs: time (float64), step, n_particles, user attrs
    /particles/position     (N, 2) float64, required
    /particles/<field>      (N,) or (N, 2), any float / int / uint type XDMF knows
    /topology/connectivity  (N,) 0..N-1, gzip-compressed (~0.1 byte per particle)

Next to the snapshots, ``<prefix>.xdmf`` is an XDMF 3 temporal collection with
one Polyvertex grid per snapshot (sorted by step, paths relative to the
directory), so the whole series opens in ParaView as a time-dependent point
cloud. The explicit connectivity is needed because ParaView's Xdmf3 reader
creates one vertex cell per connectivity entry: without it the grid has points
but no cells and renders as nothing. Files are written atomically, and the
index is rebuilt from the snapshot files already in the directory, so it
survives restarts.
"""

from __future__ import annotations

import logging
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .atomic import atomic_h5, atomic_write_text

__all__ = ["SnapshotWriter", "read_snapshot"]

logger = logging.getLogger(__name__)

POSITION = "position"
_CONNECTIVITY = "topology/connectivity"
_RESERVED_ATTRS = frozenset({"time", "step", "n_particles"})

# (dtype kind, itemsize) -> (XDMF NumberType, Precision), as the Xdmf3 reader
# parses them: 1- and 2-byte integers need the Char/Short names ("Int" with
# Precision 1 would be read as a 4-byte integer). uint64 has no XDMF type.
_XDMF_NUMBER_TYPES: dict[tuple[str, int], tuple[str, int]] = {
    ("f", 4): ("Float", 4),
    ("f", 8): ("Float", 8),
    ("i", 1): ("Char", 1),
    ("i", 2): ("Short", 2),
    ("i", 4): ("Int", 4),
    ("i", 8): ("Int", 8),
    ("u", 1): ("UChar", 1),
    ("u", 2): ("UShort", 2),
    ("u", 4): ("UInt", 4),
}


@dataclass(frozen=True)
class _FieldInfo:
    """Name, dtype and shape of one dataset under ``/particles``."""

    name: str
    dtype: np.dtype
    shape: tuple[int, ...]


@dataclass(frozen=True)
class _SnapshotInfo:
    """What the XDMF index needs to know about one snapshot file."""

    filename: str
    time: float
    n_particles: int
    attributes: tuple[_FieldInfo, ...]  # every field except the position


def _prepare_fields(fields: Mapping[str, np.ndarray]) -> tuple[int, dict[str, np.ndarray]]:
    """Validate ``fields``; return N and the arrays to write, position first."""
    if POSITION not in fields:
        raise ValueError(f"snapshot fields must include {POSITION!r}")
    position = np.asarray(fields[POSITION], dtype=np.float64)
    if position.ndim != 2 or position.shape[1] != 2:
        raise ValueError(f"{POSITION!r} must have shape (N, 2), got {position.shape}")
    n = position.shape[0]
    arrays = {POSITION: position}
    for name, value in fields.items():
        if name == POSITION:
            continue
        if not name or "/" in name or name == ".":
            raise ValueError(f"invalid field name {name!r}")
        array = np.asarray(value)
        if array.dtype.kind == "b":
            array = array.astype(np.uint8)  # HDF5 stores bools as enums, XDMF can't read them
        if (array.dtype.kind, array.dtype.itemsize) not in _XDMF_NUMBER_TYPES:
            raise TypeError(f"field {name!r}: dtype {array.dtype} is not supported by XDMF")
        if array.shape not in ((n,), (n, 2)):
            raise ValueError(
                f"field {name!r} must have shape ({n},) or ({n}, 2), got {array.shape}"
            )
        arrays[name] = array
    return n, arrays


def _check_attrs(attrs: Mapping[str, object]) -> None:
    """Reject reserved keys and values that are not strings or numbers."""
    for key, value in attrs.items():
        if key in _RESERVED_ATTRS:
            raise ValueError(f"attribute {key!r} is reserved")
        if not isinstance(value, (str, int, float, np.number, np.bool_)):
            raise TypeError(f"attribute {key!r}: expected a string or number, got {type(value)}")


def _connectivity_dtype(n: int) -> np.dtype:
    """Smallest XDMF-readable signed integer type holding vertex ids below ``n``."""
    return np.dtype(np.int32 if n <= np.iinfo(np.int32).max else np.int64)


def _to_python(value: object) -> object:
    """Convert numpy scalars read from HDF5 attributes to plain Python values."""
    return value.item() if isinstance(value, np.generic) else value


def _read_info(path: Path) -> _SnapshotInfo:
    """Read the index metadata of an existing snapshot file."""
    with h5py.File(path, "r") as f:
        n = int(f.attrs["n_particles"])
        particles = f["particles"]
        if particles[POSITION].shape != (n, 2) or f[_CONNECTIVITY].shape != (n,):
            raise ValueError(f"{path}: position or connectivity does not match N={n}")
        attributes = tuple(
            _FieldInfo(name, ds.dtype, ds.shape)
            for name, ds in particles.items()
            if name != POSITION
        )
        return _SnapshotInfo(path.name, float(f.attrs["time"]), n, attributes)


def _data_item(parent: ET.Element, reference: str, dtype: np.dtype, shape: tuple[int, ...]) -> None:
    """Append a DataItem for the HDF5 dataset ``reference`` (``file.h5:/path``) to ``parent``."""
    number_type, precision = _XDMF_NUMBER_TYPES[(dtype.kind, dtype.itemsize)]
    item = ET.SubElement(
        parent,
        "DataItem",
        Format="HDF",
        NumberType=number_type,
        Precision=str(precision),
        Dimensions=" ".join(str(d) for d in shape),
    )
    item.text = reference


class SnapshotWriter:
    """Write particle snapshots into ``directory`` and keep ``<prefix>.xdmf`` up to date.

    On construction, snapshots ``<prefix>_*.h5`` already present in the
    directory (e.g. from before a restart) are indexed, so the XDMF file keeps
    listing them. Unreadable files are skipped with a warning.
    """

    def __init__(self, directory: str | os.PathLike[str], prefix: str = "snapshot") -> None:
        if not prefix or os.sep in prefix or "/" in prefix:
            raise ValueError(f"invalid snapshot prefix {prefix!r}")
        self.directory = Path(directory)
        self.prefix = prefix
        self.directory.mkdir(parents=True, exist_ok=True)
        self._pattern = re.compile(rf"{re.escape(prefix)}_(\d+)\.h5")
        self._index: dict[int, _SnapshotInfo] = {}
        for step, path in self._existing_files().items():
            try:
                self._index[step] = _read_info(path)
            except (OSError, KeyError, ValueError) as exc:
                logger.warning("ignoring unreadable snapshot %s: %s", path, exc)
        logger.debug("indexed %d existing snapshots in %s", len(self._index), self.directory)

    @property
    def xdmf_path(self) -> Path:
        """Path of the XDMF index file."""
        return self.directory / f"{self.prefix}.xdmf"

    @property
    def steps(self) -> list[int]:
        """Steps of all indexed snapshots, ascending."""
        return sorted(self._index)

    def path_for(self, step: int) -> Path:
        """Path of the snapshot file for ``step``."""
        return self.directory / f"{self.prefix}_{step:08d}.h5"

    def write(
        self,
        step: int,
        time: float,
        fields: Mapping[str, np.ndarray],
        attrs: Mapping[str, object] | None = None,
    ) -> Path:
        """Write the snapshot of ``step`` atomically, update the XDMF index, return its path.

        ``fields`` must contain ``position`` with shape (N, 2); other fields are
        1D (N,) scalars or (N, 2) vectors. Boolean fields are stored as uint8.
        ``attrs`` (strings or numbers) become HDF5 file attributes.
        """
        if step < 0:
            raise ValueError(f"step must be non-negative, got {step}")
        n, arrays = _prepare_fields(fields)
        attrs = attrs or {}
        _check_attrs(attrs)
        path = self.path_for(step)
        with atomic_h5(path) as f:
            f.attrs["time"] = np.float64(time)
            f.attrs["step"] = np.int64(step)
            f.attrs["n_particles"] = np.int64(n)
            for key, value in attrs.items():
                f.attrs[key] = value
            particles = f.create_group("particles", track_order=True)
            for name, array in arrays.items():
                particles.create_dataset(name, data=array)
            f.create_dataset(
                _CONNECTIVITY,
                data=np.arange(n, dtype=_connectivity_dtype(n)),
                compression="gzip",
                compression_opts=1,
                shuffle=True,
            )
        self._index[step] = _SnapshotInfo(
            path.name,
            float(time),
            n,
            tuple(_FieldInfo(k, a.dtype, a.shape) for k, a in arrays.items() if k != POSITION),
        )
        self._write_xdmf()
        logger.debug("wrote snapshot %s (%d particles, t=%g)", path, n, time)
        return path

    def truncate_after(self, step: int) -> None:
        """Delete snapshots with a step greater than ``step`` and rewrite the XDMF index.

        Use this when restarting from a checkpoint older than the newest snapshot.
        """
        removed = 0
        for file_step, path in self._existing_files().items():
            if file_step > step:
                path.unlink(missing_ok=True)
                removed += 1
        self._index = {s: info for s, info in self._index.items() if s <= step}
        self._write_xdmf()
        if removed:
            logger.info("removed %d snapshots after step %d in %s", removed, step, self.directory)

    def _existing_files(self) -> dict[int, Path]:
        """Snapshot files of this prefix in the directory, keyed by step."""
        found = {}
        for path in self.directory.iterdir():
            match = self._pattern.fullmatch(path.name)
            if match:
                found[int(match.group(1))] = path
        return found

    def _write_xdmf(self) -> None:
        """Atomically rewrite the XDMF temporal collection of all indexed snapshots."""
        root = ET.Element("Xdmf", Version="3.0")
        domain = ET.SubElement(root, "Domain")
        collection = ET.SubElement(
            domain, "Grid", Name=self.prefix, GridType="Collection", CollectionType="Temporal"
        )
        for step in sorted(self._index):
            info = self._index[step]
            n = info.n_particles
            grid = ET.SubElement(
                collection, "Grid", Name=f"{self.prefix}_{step:08d}", GridType="Uniform"
            )
            ET.SubElement(grid, "Time", Value=repr(info.time))
            topology = ET.SubElement(
                grid,
                "Topology",
                TopologyType="Polyvertex",
                NumberOfElements=str(n),
                NodesPerElement="1",
            )
            reference = f"{info.filename}:/{_CONNECTIVITY}"
            _data_item(topology, reference, _connectivity_dtype(n), (n,))
            geometry = ET.SubElement(grid, "Geometry", GeometryType="XY")
            reference = f"{info.filename}:/particles/{POSITION}"
            _data_item(geometry, reference, np.dtype(np.float64), (n, 2))
            for field in info.attributes:
                kind = "Scalar" if len(field.shape) == 1 else "Vector"
                attribute = ET.SubElement(
                    grid, "Attribute", Name=field.name, AttributeType=kind, Center="Node"
                )
                reference = f"{info.filename}:/particles/{field.name}"
                _data_item(attribute, reference, field.dtype, field.shape)
        ET.indent(root)
        text = (
            '<?xml version="1.0" encoding="utf-8"?>\n'
            '<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n'
            f"{ET.tostring(root, encoding='unicode')}\n"
        )
        atomic_write_text(self.xdmf_path, text)


def read_snapshot(path: str | os.PathLike[str]) -> tuple[dict[str, np.ndarray], dict[str, object]]:
    """Read a snapshot file; return ``(fields, attrs)`` with attrs as plain Python values."""
    with h5py.File(path, "r") as f:
        if "particles" not in f:
            raise ValueError(f"{path}: not a snapshot file (no /particles group)")
        fields = {name: ds[()] for name, ds in f["particles"].items()}
        attrs = {key: _to_python(value) for key, value in f.attrs.items()}
    return fields, attrs
