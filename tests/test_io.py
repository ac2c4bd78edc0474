"""Tests for jetsph.io: atomic writes, HDF5/XDMF snapshots and checkpoints."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np
import pytest

from jetsph.io import (
    FORMAT_VERSION,
    CheckpointError,
    SnapshotWriter,
    atomic_path,
    atomic_write_text,
    checkpoint_path,
    latest_checkpoint,
    load_checkpoint,
    read_snapshot,
    save_checkpoint,
)


def _temp_files(directory: Path) -> list[Path]:
    return [p for p in directory.iterdir() if p.name.startswith(".") or p.suffix == ".tmp"]


def _fields(n: int, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {
        "position": rng.random((n, 2)),
        "velocity": rng.standard_normal((n, 2)),
        "density": 1000.0 + rng.random(n),
        "phase": rng.integers(0, 3, n).astype(np.int8),
        "id": np.arange(n, dtype=np.int64),
        "neighbours": rng.integers(0, 50, n).astype(np.int32),
    }


# --- atomic writes -------------------------------------------------------------------------


def test_atomic_write_text_replaces_content(tmp_path: Path) -> None:
    target = tmp_path / "out.txt"
    atomic_write_text(target, "first")
    atomic_write_text(target, "second")
    assert target.read_text() == "second"
    assert _temp_files(tmp_path) == []


def test_atomic_path_yields_hidden_temp_in_same_directory(tmp_path: Path) -> None:
    target = tmp_path / "data.h5"
    with atomic_path(target) as tmp:
        assert tmp.parent == tmp_path
        assert tmp.name.startswith(".") and tmp.name.endswith(".tmp")
        assert not target.exists()
        with h5py.File(tmp, "w") as f:
            f["x"] = np.arange(3)
    assert not tmp.exists()
    with h5py.File(target, "r") as f:
        np.testing.assert_array_equal(f["x"][()], np.arange(3))


def test_atomic_path_exception_keeps_previous_content(tmp_path: Path) -> None:
    target = tmp_path / "out.txt"
    target.write_text("precious")
    with pytest.raises(RuntimeError, match="boom"), atomic_path(target) as tmp:
        tmp.write_text("half-written")
        raise RuntimeError("boom")
    assert target.read_text() == "precious"
    assert _temp_files(tmp_path) == []


def test_atomic_path_exception_creates_nothing(tmp_path: Path) -> None:
    target = tmp_path / "new.txt"
    with pytest.raises(RuntimeError), atomic_path(target):
        raise RuntimeError
    assert list(tmp_path.iterdir()) == []


# --- snapshots -----------------------------------------------------------------------------


def test_snapshot_round_trip(tmp_path: Path) -> None:
    fields = _fields(7)
    fields["wall"] = np.array([True, False] * 3 + [True])
    attrs = {"scene": "jet", "dx": 1e-4, "n_fluid": 5}
    path = SnapshotWriter(tmp_path).write(12, 0.1 + 0.2, fields, attrs)
    assert path == tmp_path / "snapshot_00000012.h5"

    read_fields, read_attrs = read_snapshot(path)
    assert list(read_fields) == list(fields)
    for name, array in fields.items():
        np.testing.assert_array_equal(read_fields[name], array)
        if name != "wall":
            assert read_fields[name].dtype == array.dtype
    assert read_fields["wall"].dtype == np.uint8
    assert read_attrs == {"time": 0.1 + 0.2, "step": 12, "n_particles": 7, **attrs}


@pytest.mark.parametrize(
    ("fields", "error"),
    [
        ({"density": np.ones(3)}, ValueError),
        ({"position": np.ones((3, 3))}, ValueError),
        ({"position": np.ones((3, 2)), "density": np.ones(4)}, ValueError),
        ({"position": np.ones((3, 2)), "stress": np.ones((3, 2, 2))}, ValueError),
        ({"position": np.ones((3, 2)), "big": np.ones(3, dtype=np.uint64)}, TypeError),
    ],
)
def test_snapshot_rejects_bad_fields(tmp_path: Path, fields: dict, error: type) -> None:
    with pytest.raises(error):
        SnapshotWriter(tmp_path).write(0, 0.0, fields)
    assert not list(tmp_path.glob("*.h5"))


def test_snapshot_rejects_reserved_attrs(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="reserved"):
        SnapshotWriter(tmp_path).write(0, 0.0, _fields(2), {"time": 1.0})


def _parse_xdmf(path: Path) -> list[ET.Element]:
    root = ET.parse(path).getroot()
    assert root.tag == "Xdmf"
    assert root.get("Version") == "3.0"
    (collection,) = root.find("Domain").findall("Grid")
    assert collection.get("GridType") == "Collection"
    assert collection.get("CollectionType") == "Temporal"
    return collection.findall("Grid")


def _resolve(xdmf: Path, reference: str) -> np.ndarray:
    """Load the dataset an XDMF DataItem points at, relative to the XDMF's directory."""
    filename, dataset = reference.strip().split(":")
    assert not Path(filename).is_absolute()
    with h5py.File(xdmf.parent / filename, "r") as f:
        return f[dataset][()]


def test_xdmf_lists_every_snapshot_sorted(tmp_path: Path) -> None:
    writer = SnapshotWriter(tmp_path)
    sizes = {20: 5, 0: 3, 10: 4}  # written out of order on purpose
    for step, n in sizes.items():
        writer.write(step, step * 0.01, _fields(n, seed=step))

    grids = _parse_xdmf(writer.xdmf_path)
    assert [g.get("Name") for g in grids] == [f"snapshot_{s:08d}" for s in (0, 10, 20)]
    for grid, step in zip(grids, (0, 10, 20), strict=True):
        n = sizes[step]
        fields = _fields(n, seed=step)
        assert float(grid.find("Time").get("Value")) == step * 0.01
        topology = grid.find("Topology")
        assert topology.get("TopologyType") == "Polyvertex"
        assert topology.get("NumberOfElements") == str(n)
        # ParaView's Xdmf3 reader makes one vertex cell per connectivity entry.
        item = topology.find("DataItem")
        assert (item.get("NumberType"), item.get("Dimensions")) == ("Int", f"{n}")
        np.testing.assert_array_equal(_resolve(writer.xdmf_path, item.text), np.arange(n))
        geometry = grid.find("Geometry")
        assert geometry.get("GeometryType") == "XY"
        item = geometry.find("DataItem")
        assert item.get("Dimensions") == f"{n} 2"
        assert (item.get("NumberType"), item.get("Precision")) == ("Float", "8")
        assert item.text == f"snapshot_{step:08d}.h5:/particles/position"
        np.testing.assert_array_equal(_resolve(writer.xdmf_path, item.text), fields["position"])

        attributes = {a.get("Name"): a for a in grid.findall("Attribute")}
        assert set(attributes) == set(fields) - {"position"}
        expected = {
            "velocity": ("Vector", "Float", "8", f"{n} 2"),
            "density": ("Scalar", "Float", "8", f"{n}"),
            "phase": ("Scalar", "Char", "1", f"{n}"),
            "id": ("Scalar", "Int", "8", f"{n}"),
            "neighbours": ("Scalar", "Int", "4", f"{n}"),
        }
        for name, (kind, number_type, precision, dims) in expected.items():
            attribute = attributes[name]
            item = attribute.find("DataItem")
            assert attribute.get("AttributeType") == kind
            assert attribute.get("Center") == "Node"
            assert item.get("Format") == "HDF"
            assert (item.get("NumberType"), item.get("Precision")) == (number_type, precision)
            assert item.get("Dimensions") == dims
            np.testing.assert_array_equal(_resolve(writer.xdmf_path, item.text), fields[name])
    assert _temp_files(tmp_path) == []


def test_second_writer_keeps_earlier_snapshots(tmp_path: Path) -> None:
    first = SnapshotWriter(tmp_path)
    first.write(0, 0.0, _fields(3))
    first.write(5, 0.5, _fields(4))

    second = SnapshotWriter(tmp_path)
    assert second.steps == [0, 5]
    second.write(10, 1.0, _fields(6))
    grids = _parse_xdmf(second.xdmf_path)
    assert [g.find("Topology").get("NumberOfElements") for g in grids] == ["3", "4", "6"]
    assert [len(g.findall("Attribute")) for g in grids] == [5, 5, 5]


def test_prefixes_are_independent(tmp_path: Path) -> None:
    SnapshotWriter(tmp_path, prefix="fluid").write(0, 0.0, _fields(3))
    other = SnapshotWriter(tmp_path, prefix="fluid_walls")
    other.write(1, 0.1, _fields(2))
    assert other.steps == [1]
    assert len(_parse_xdmf(tmp_path / "fluid.xdmf")) == 1


def test_truncate_after(tmp_path: Path) -> None:
    writer = SnapshotWriter(tmp_path)
    for step in (0, 10, 20, 30):
        writer.write(step, step / 10, _fields(3))

    restarted = SnapshotWriter(tmp_path)
    restarted.truncate_after(10)
    assert restarted.steps == [0, 10]
    assert sorted(p.name for p in tmp_path.glob("*.h5")) == [
        "snapshot_00000000.h5",
        "snapshot_00000010.h5",
    ]
    restarted.write(15, 1.5, _fields(3))
    grids = _parse_xdmf(restarted.xdmf_path)
    assert [g.get("Name") for g in grids] == [f"snapshot_{s:08d}" for s in (0, 10, 15)]


def test_unreadable_snapshot_is_skipped(tmp_path: Path) -> None:
    SnapshotWriter(tmp_path).write(0, 0.0, _fields(3))
    (tmp_path / "snapshot_00000001.h5").write_bytes(b"not hdf5")
    writer = SnapshotWriter(tmp_path)
    assert writer.steps == [0]


# --- checkpoints ---------------------------------------------------------------------------


def _tricky_arrays() -> dict[str, np.ndarray]:
    tiny = np.finfo(np.float64).smallest_subnormal
    special = np.array(
        [0.0, -0.0, tiny, -tiny, 3 * tiny, np.finfo(np.float64).tiny / 3, np.inf, -np.inf,
         np.nan, np.finfo(np.float64).max, 0.1 + 0.2, 1 / 3],
        dtype=np.float64,
    )  # fmt: skip
    payload_nan = np.array([0x7FF8_0000_DEAD_BEEF], dtype=np.uint64).view(np.float64)
    rng = np.random.default_rng(0)
    return {
        "special": np.concatenate([special, payload_nan]),
        "position": rng.standard_normal((50, 2)),
        "fortran": np.asfortranarray(rng.random((4, 3))),
        "mass": rng.random(50).astype(np.float32),
        "phase": np.array([-128, -1, 0, 1, 127], dtype=np.int8),
        "cells": np.array([np.iinfo(np.int32).min, 0, np.iinfo(np.int32).max], dtype=np.int32),
        "ids": np.array([np.iinfo(np.int64).min, -1, np.iinfo(np.int64).max], dtype=np.int64),
        "flags": np.array([True, False, True]),
        "empty": np.zeros((0, 2)),
        "zero_d": np.array(2.5),
    }


def test_checkpoint_round_trip_is_bit_identical(tmp_path: Path) -> None:
    arrays = _tricky_arrays()
    scalars = {
        "dt": 0.1 + 0.2,
        "third": 1 / 3,
        "neg_zero": -0.0,
        "tiny": 5e-324,
        "rng_state": 2**63 - 1,
        "count": 42,
        "scene": "jet",
    }
    config = "scene: jet\n# ünïcode\ndx: 1.0e-4\n"
    path = save_checkpoint(tmp_path, 1234, 0.1 + 0.2, arrays, scalars, config)
    assert path == checkpoint_path(tmp_path, 1234) == tmp_path / "checkpoint_00001234.h5"

    ckpt = load_checkpoint(path)
    assert ckpt.step == 1234
    assert ckpt.time == 0.1 + 0.2
    assert ckpt.config_text == config
    assert set(ckpt.arrays) == set(arrays)
    for name, array in arrays.items():
        loaded = ckpt.arrays[name]
        assert isinstance(loaded, np.ndarray)
        assert loaded.dtype == array.dtype and loaded.shape == array.shape, name
        assert loaded.tobytes() == array.tobytes(), name  # bitwise, NaN payloads too
    assert ckpt.scalars == scalars
    assert all(type(ckpt.scalars[k]) is type(v) for k, v in scalars.items())
    assert math.copysign(1.0, ckpt.scalars["neg_zero"]) == -1.0


def test_checkpoint_rotation_keeps_newest(tmp_path: Path) -> None:
    for step in (100, 200, 300, 400):
        save_checkpoint(tmp_path, step, step * 1e-3, {"x": np.ones(2)}, {}, "")
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "checkpoint_00000300.h5",
        "checkpoint_00000400.h5",
    ]
    save_checkpoint(tmp_path, 500, 0.5, {"x": np.ones(2)}, {}, "", keep=3)
    assert len(list(tmp_path.glob("checkpoint_*.h5"))) == 3


def test_failed_checkpoint_keeps_previous_ones(tmp_path: Path) -> None:
    save_checkpoint(tmp_path, 1, 0.1, {"x": np.arange(3)}, {}, "a")
    save_checkpoint(tmp_path, 2, 0.2, {"x": np.arange(3)}, {}, "b")
    with pytest.raises(TypeError):
        save_checkpoint(tmp_path, 3, 0.3, {"x": np.arange(3)}, {"bad": [1, 2]}, "c")
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "checkpoint_00000001.h5",
        "checkpoint_00000002.h5",
    ]
    assert load_checkpoint(latest_checkpoint(tmp_path)).config_text == "b"


def test_latest_checkpoint(tmp_path: Path) -> None:
    assert latest_checkpoint(tmp_path) is None
    assert latest_checkpoint(tmp_path / "missing") is None
    for step in (9, 100_000_000, 10):
        save_checkpoint(tmp_path, step, 0.0, {}, {}, "", keep=10)
    (tmp_path / ".checkpoint_999999999.h5.0123.tmp").write_bytes(b"partial")
    (tmp_path / "checkpoint_notes.txt").write_text("x")
    assert latest_checkpoint(tmp_path) == tmp_path / "checkpoint_100000000.h5"


def test_truncated_checkpoint_raises(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    path = save_checkpoint(tmp_path, 7, 0.7, {"x": rng.random(10_000)}, {"a": 1}, "cfg")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(CheckpointError, match="checkpoint_00000007.h5") as info:
        load_checkpoint(path)
    assert info.value.path == path


def test_non_hdf5_file_raises(tmp_path: Path) -> None:
    path = tmp_path / "checkpoint_00000001.h5"
    path.write_text("garbage")
    with pytest.raises(CheckpointError, match="cannot read HDF5"):
        load_checkpoint(path)


def _corrupt_version(f: h5py.File) -> None:
    f.attrs["format_version"] = FORMAT_VERSION + 1


def _drop_arrays(f: h5py.File) -> None:
    del f["arrays"]


def _drop_format(f: h5py.File) -> None:
    del f.attrs["format"]


@pytest.mark.parametrize(
    ("corrupt", "message"),
    [(_corrupt_version, "version"), (_drop_arrays, "/arrays"), (_drop_format, "format")],
)
def test_invalid_layout_raises(tmp_path: Path, corrupt, message: str) -> None:
    path = save_checkpoint(tmp_path, 3, 0.3, {"x": np.ones(3)}, {}, "")
    with h5py.File(path, "a") as f:
        corrupt(f)
    with pytest.raises(CheckpointError, match=message):
        load_checkpoint(path)
