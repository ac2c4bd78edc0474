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
    that does its two steps (0) or is stopped with a diagnosis (3); never a traceback; and
    validate refuses exactly the configs that run refuses as bad input (issue 18.5)."""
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
    checked = main(["-q", "validate", str(path)])
    checked_err = capsys.readouterr().err
    code = main(["-q", "run", str(path)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert code in (0, EXIT_INPUT, EXIT_UNSTABLE)
    if code == EXIT_INPUT:
        assert "config error" in err
    assert (checked == EXIT_INPUT) == (code == EXIT_INPUT), (checked_err, err)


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
    assert code == EXIT_INPUT and "output.directory:" in err and "Traceback" not in err
    assert f"lies inside the file {blocker}" in err


def _blocked_parent(tmp_path):
    """A directory this user cannot create anything in (root may write anywhere it can
    chmod, so root gets sysfs, where even root cannot create directories)."""
    import os

    if os.geteuid() != 0:
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        return locked / "out"
    import pathlib

    if not pathlib.Path("/sys/kernel").is_dir():
        pytest.skip("running as root without /sys: no directory root cannot write")
    return pathlib.Path("/sys/kernel/jetsph-out")


def _output_case(kind, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    dangling = tmp_path / "dangling"
    dangling.symlink_to(tmp_path / "gone")
    return {
        "is_a_file": (str(blocker), "is a file"),
        "inside_a_file": (str(blocker / "a" / "out"), f"lies inside the file {blocker}"),
        "parent_not_writable": (None, "cannot create it in"),
        "name_too_long": (str(tmp_path / ("x" * 300)), "is longer than 255 bytes"),
        "nul_character": (str(tmp_path) + "/a\0b", "contains a NUL character"),
        "broken_symlink": (str(dangling / "out"), "is a broken symbolic link"),
    }[kind]


REFUSED_BEFORE_COMPUTE = {
    # 18.5: validate said yes to each of these, run then said no
    "droplet_wider_than_half_the_box": (
        "square_droplet",
        {"scene": {"side": 0.6}},
        "scene.side: 0.6 makes the droplet wider",
    ),
    "probe_outside_the_domain": (
        "couette",
        {"probes": {"interval": 0.1, "phase": "water", "points": [[0.0, 0.5]]}},
        "probes: P0 at (0, 0.5) m is outside the fluid region",
    ),
    "1e8_particles": (
        "taylor_green",
        {"scene": {"particles_across": 10000}},
        "scene: 10000 x 10000 = 1e+08 particles need about 37.3 GiB",
    ),
    "1e9_particles": (
        "couette",
        {"scene": {"particles_across": 10000, "length_particles": 100000}},
        "scene: 100000 x 10006 = 1e+09 particles need about 372.8 GiB",
    ),
    # 18.6: these ran, wrote snapshots and crashed in the ETA
    "dt_1e-300": (
        "couette",
        {"time": {"dt": 1.0e-300}},
        "time.dt: 1e-300 s makes 1e+300 steps to time.end = 1.0 s, more than 1e+09; allowed:"
        " dt >= 1e-09 s",
    ),
    "snapshot_interval_1e-300": (
        "couette",
        {"output": {"snapshot_interval": 1.0e-300}},
        "output.snapshot_interval: 1e-300 s makes 1e+300 snapshot files (and as many steps) to"
        " time.end = 1.0 s, more than 100000; allowed: snapshot_interval >= 1e-05 s",
    ),
    "checkpoint_interval_1e-300": (
        "couette",
        {"output": {"checkpoint_interval": 1.0e-300}},
        "output.checkpoint_interval: 1e-300 s makes 1e+300 checkpoint writes",
    ),
    "probe_interval_1e-300": (
        "couette",
        {"probes": {"interval": 1.0e-300, "phase": "water", "points": [[1.0e-4, 5.0e-4]]}},
        "probes.interval: 1e-300 s makes 1e+300 probe samples",
    ),
    "adaptive_steps_beyond_reason": (
        "couette",
        {
            "time": {"end": 1.0e6},
            "output": {"snapshot_interval": 1.0e5, "checkpoint_interval": 1.0e5},
        },
        # the viscous limit 0.125 h^2 / nu, h = 1 mm / 40, nu = 1e-6 m^2/s: 7.81e-5 s
        "time.end: 1000000.0 s takes at least 1.28e+10 steps of at most 7.81e-05 s (the stable"
        " step at rest), more than 1e+09; allowed: end <= 7.81e+04 s, or time.max_steps",
    ),
}


def _write(tmp_path, scene, changes, output=None):
    from jetsph.config import overlay

    cfg = overlay(SCENE_BASES[scene], {"output": {"directory": str(tmp_path / "out")}}, changes)
    if output is not None:
        cfg["output"]["directory"] = output
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def _refused(capsys, *argv):
    code = main(["-q", *argv])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err


@pytest.mark.parametrize("case", sorted(REFUSED_BEFORE_COMPUTE))
def test_validate_refuses_what_run_refuses(case, tmp_path, capsys, monkeypatch):
    """Issue 18.5 and 18.6: validate runs every check run makes before compute, and both
    refuse a run beyond reason with one line that names the field and says what would do."""
    import jetsph.scenes.base

    monkeypatch.setattr(jetsph.scenes.base, "physical_memory", lambda: 16 * 2**30)
    scene, changes, expected = REFUSED_BEFORE_COMPUTE[case]
    path = _write(tmp_path, scene, changes)
    for command in ("validate", "run"):
        code, err = _refused(capsys, command, str(path))
        assert code == EXIT_INPUT, (command, err)
        assert expected in err, (command, err)
        assert len(err.strip().splitlines()) == 2  # "config error:" and the one line
    assert not (tmp_path / "out").exists()  # refused before anything was written


@pytest.mark.parametrize(
    "kind", ["is_a_file", "inside_a_file", "parent_not_writable", "name_too_long",
             "nul_character", "broken_symlink"],
)  # fmt: skip
def test_validate_refuses_an_output_directory_run_cannot_use(kind, tmp_path, capsys):
    """Issue 18.5: six output paths that validate accepted and run refused."""
    output, expected = _output_case(kind, tmp_path)
    if output is None:
        output = str(_blocked_parent(tmp_path))
    path = _write(tmp_path, "couette", {"scene": {"particles_across": 10}}, output)
    for command in ("validate", "run"):
        code, err = _refused(capsys, command, str(path))
        assert code == EXIT_INPUT, (command, err)
        assert f"output.directory: {output!r}" in err and expected in err, (command, err)
    leftovers = [p.name for p in tmp_path.rglob(".jetsph-write-test-*")]
    assert leftovers == []


def test_validate_leaves_nothing_behind(tmp_path, capsys):
    """validate checks that the output directory can be created without creating it."""
    path = _write(tmp_path, "couette", {}, str(tmp_path / "new" / "out"))
    assert main(["-q", "validate", str(path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.yaml"]


@pytest.mark.parametrize(
    ("seconds", "text"),
    [(42.4, "42 s"), (725.0, "12 min 05 s"), (6 * 3600 + 12 * 60, "6 h 12 min"),
     (30 * 3600.0, "1 d 06 h"), (1.0e300, "> 100 years"), (float("inf"), "?")],
)  # fmt: skip
def test_eta_in_days_and_hours(seconds, text):
    """Issue 18.6: a 30 h ETA printed as 06:00:00 (a time of day); 1e300 s overflowed."""
    from jetsph.driver import format_duration

    assert format_duration(seconds) == text


def test_help_and_analysis_load_neither_numba_nor_the_scenes():
    """Reading a probe file or asking for --help must not compile or import the solver."""
    code = (
        "import sys, jetsph.cli, jetsph.plotting, jetsph.analysis.probe_data,"
        " jetsph.analysis.spectra, jetsph.analysis.profiles; jetsph.cli.build_parser();"
        " print(sorted(m for m in ('numba', 'jetsph.scenes', 'jetsph.driver') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize(
    "args",
    [
        ["verify", "--cases", "nope"],
        ["verify", "--cases", "couette,nope", "--ladder", "10"],
        ["verify", "--ladder", "10,x"],
        ["verify", "--ladder", "0"],
        ["bench", "--threads", "1,x"],
        ["bench", "--ranks", "2,"],
    ],
)
def test_a_malformed_list_or_case_name_is_one_line_and_exit_2(args, capsys):
    """Before: a traceback and exit 1 (int("x")) or a SystemExit with exit 1 (the case)."""
    assert main(["-q", *args]) == EXIT_INPUT
    err = capsys.readouterr().err.strip()
    print(err)
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert f"jetsph {args[0]}: --" in err and ("allowed:" in err or repr(args[-1]) in err)
