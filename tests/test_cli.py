"""The command line: a malformed config gets one clear error and exit code 2, never a
traceback; a good one runs and writes its outputs."""

import string

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from jetsph.cli import EXIT_INPUT, builtin_config, main

BASE = yaml.safe_load(builtin_config("couette").read_text())


def test_run_writes_snapshots_xdmf_and_checkpoint(tmp_path, capsys):
    out = tmp_path / "run"
    cfg = dict(BASE, output={"directory": str(out), "snapshot_interval": 0.001})
    cfg["scene"] = dict(BASE["scene"], particles_across=10)
    cfg["time"] = {"end": 0.003}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert main(["-q", "run", str(path)]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert "snapshot.xdmf" in names
    assert len([n for n in names if n.startswith("snapshot_")]) == 4  # t = 0 and 3 more
    assert any(n.startswith("checkpoint_") for n in names)


def test_validate_prints_defaults(capsys):
    assert main(["validate", "couette"]) == 0
    assert "viscous_operator: morris" in capsys.readouterr().out


def test_unknown_key_names_field(tmp_path, capsys):
    cfg = dict(BASE, time={"end": 1.0, "cfll": 0.2})
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert main(["run", str(path)]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert "time.cfll: unknown key" in err and "Traceback" not in err


def _mutations():
    leaves = st.one_of(
        st.none(), st.booleans(), st.integers(-10**6, 10**6),
        st.floats(allow_nan=True, allow_infinity=True), st.text(string.printable, max_size=8),
        st.lists(st.integers(), max_size=3),
    )  # fmt: skip
    paths = st.sampled_from(
        [("scene", "width"), ("scene", "particles_across"), ("scene", "type"),
         ("phases", 0, "density"), ("phases", 0, "sound_speed"), ("time", "end"),
         ("output", "directory"), ("physics",), ("scene", "wall_velocity"), ("phases",),
         ("time",), ("run", "threads"), ("scene", "length_particles")]
    )  # fmt: skip
    return st.lists(st.tuples(paths, leaves, st.booleans()), min_size=1, max_size=3)


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(_mutations())
def test_malformed_configs_get_a_clear_error(tmp_path, capsys, mutations):
    import copy

    cfg = copy.deepcopy(BASE)
    cfg["output"] = {"directory": str(tmp_path / "never")}
    cfg["time"] = {"end": 1.0e-9, "max_steps": 2}  # a mutation that stays valid runs briefly
    for path, value, delete in mutations:
        node = cfg
        for key in path[:-1]:
            if isinstance(node, dict):
                node = node.setdefault(key, {})
            elif isinstance(node, list) and node:
                node = node[0]
            else:
                break
        if isinstance(node, dict):
            if delete:
                node.pop(path[-1], None)
            else:
                node[path[-1]] = value
        elif isinstance(node, list) and node:
            node[0] = value
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(cfg))
    code = main(["-q", "run", str(path)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert code in (0, EXIT_INPUT)
    if code == EXIT_INPUT:
        assert "config error" in err


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(st.text(max_size=200))
def test_random_text_gets_a_clear_error(tmp_path, capsys, text):
    path = tmp_path / "r.yaml"
    path.write_text(text, encoding="utf-8")
    assert main(["-q", "validate", str(path)]) == EXIT_INPUT
    assert "Traceback" not in capsys.readouterr().err


def test_bad_thread_count_and_unwritable_output(tmp_path, capsys):
    import pytest

    with pytest.raises(SystemExit) as info:  # argparse: usage error, exit code 2
        main(["run", "couette", "--threads", "0"])
    assert info.value.code == 2
    assert "expected an integer >= 1" in capsys.readouterr().err
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    code = main(["-q", "run", "couette", "--output", str(blocker / "out")])
    err = capsys.readouterr().err
    assert code == EXIT_INPUT and "cannot read or write" in err and "Traceback" not in err
