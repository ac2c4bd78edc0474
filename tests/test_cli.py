"""The command line: a malformed config gets one clear error and exit code 2, never a
traceback; a good one runs and writes its outputs."""

import string
import subprocess
import sys

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from jetsph.cli import EXIT_INPUT, EXIT_UNSTABLE, main
from jetsph.scenes import SCENES, builtin_config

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


SCENE_BASES = {name: yaml.safe_load(builtin_config(name).read_text()) for name in SCENES}


def _leaf_paths(node, prefix=()):
    """Every path to a leaf of a config (dict keys and list indices)."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _leaf_paths(value, (*prefix, key))
    elif isinstance(node, list) and node and isinstance(node[0], dict):
        for index, value in enumerate(node):
            yield from _leaf_paths(value, (*prefix, index))
    else:
        yield prefix


LEAVES = st.one_of(
    st.none(), st.booleans(), st.integers(-10, 500),
    st.floats(allow_nan=True, allow_infinity=True), st.text(string.printable, max_size=8),
    st.lists(st.integers(-3, 3), max_size=3), st.dictionaries(st.text(max_size=3), st.none()),
)  # fmt: skip


def _apply(cfg, path, value, action):
    """Set, delete, or add an unknown key beside, the node at path (a no-op when absent)."""
    node = cfg
    for key in path[:-1]:
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            return
    if not isinstance(node, dict | list):
        return
    if action == "delete" and isinstance(node, dict):
        node.pop(path[-1], None)
    elif action == "unknown" and isinstance(node, dict):
        node["zz_" + str(path[-1])] = value
    else:
        try:
            node[path[-1]] = value
        except (IndexError, TypeError):
            return


@pytest.mark.parametrize("scene", sorted(SCENE_BASES))
@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(data=st.data())
def test_malformed_configs_get_a_clear_error(scene, tmp_path, capsys, monkeypatch, data):
    """Random edits of every leaf of each built-in config: a clear error (exit 2), or a run
    that does its two steps (0) or is stopped with a diagnosis (3); never a traceback."""
    import copy

    monkeypatch.chdir(tmp_path)  # an edited output.directory is relative: keep it in tmp

    cfg = copy.deepcopy(SCENE_BASES[scene])
    cfg["output"] = {"directory": str(tmp_path / "never")}
    cfg["time"] = {"end": 1.0e-9, "max_steps": 2}  # a mutation that stays valid runs briefly
    paths = sorted(set(_leaf_paths(cfg)), key=str)
    actions = st.sampled_from(["set", "delete", "unknown"])
    edit = st.tuples(st.sampled_from(paths), LEAVES, actions)
    edits = data.draw(st.lists(edit, min_size=1, max_size=3))
    for path, value, action in edits:
        _apply(cfg, path, value, action)
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(cfg))
    code = main(["-q", "run", str(path)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert code in (0, EXIT_INPUT, EXIT_UNSTABLE)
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
    with pytest.raises(SystemExit) as info:  # argparse: usage error, exit code 2
        main(["run", "couette", "--threads", "0"])
    assert info.value.code == 2
    assert "expected an integer >= 1" in capsys.readouterr().err
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    code = main(["-q", "run", "couette", "--output", str(blocker / "out")])
    err = capsys.readouterr().err
    assert code == EXIT_INPUT and "cannot read or write" in err and "Traceback" not in err


def test_help_and_analysis_load_neither_numba_nor_the_scenes():
    """Reading a probe file or asking for --help must not compile or import the solver."""
    code = (
        "import sys, jetsph.cli, jetsph.plotting, jetsph.analysis.probe_data,"
        " jetsph.analysis.spectra, jetsph.analysis.profiles; jetsph.cli.build_parser();"
        " print(sorted(m for m in ('numba', 'jetsph.scenes', 'jetsph.driver') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
