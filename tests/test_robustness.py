"""A campaign left alone for days: what a hostile but fair environment does to a run (no
home to cache kernels in, a second run on one directory, a killed parent, a full disk, the
debris of interrupted writes) ends in one clear line and a defined exit code, never a hang,
a traceback or two writers of one output (issue 18)."""

from __future__ import annotations

import json
import os
import select
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml

from jetsph.cli import EXIT_INPUT, main
from jetsph.io.lock import LOCK_FILE

SRC = Path(__file__).resolve().parents[1] / "src"


def clean_env(**extra: str) -> dict[str, str]:
    """The environment of this process without the cache locations, plus `extra`."""
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME")}
    env.update(extra)
    return env


def test_an_unwritable_numba_cache_falls_back_with_one_warning(tmp_path):
    """HOME a file (unwritable even for root), no XDG_CACHE_HOME, and a source tree whose
    __pycache__ cannot be made (an installed, read-only package): numba has no cache
    locator left and refused every command with "cannot cache function"."""
    tree = tmp_path / "src"
    shutil.copytree(SRC / "jetsph", tree / "jetsph", ignore=shutil.ignore_patterns("__pycache__"))
    (tree / "jetsph" / "kernels" / "__pycache__").write_text("not a directory")
    home = tmp_path / "home"
    home.write_text("not a directory")
    temp = tmp_path / "tmp"
    temp.mkdir()
    env = clean_env(HOME=str(home), PYTHONPATH=str(tree), TMPDIR=str(temp))
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    for args in (["--help"], ["scenes"], ["validate", "couette"]):
        done = subprocess.run(
            [sys.executable, "-m", "jetsph.cli", *args], env=env, capture_output=True, text=True
        )
        print(args, done.returncode, done.stderr.strip())
        assert done.returncode == 0, done.stderr[-2000:]
        assert "Traceback" not in done.stderr
        warnings = [line for line in done.stderr.splitlines() if "numba cache" in line]
        if args != ["--help"]:  # (--help loads no kernel: nothing to warn about)
            assert len(warnings) == 1 and str(temp) in warnings[0], done.stderr


def write_config(tmp_path: Path, name: str = "couette", **blocks) -> Path:
    """A small built-in config with its output in tmp_path/out (blocks overlay it)."""
    from jetsph.scenes import builtin_config

    config = yaml.safe_load(builtin_config(name).read_text())
    config["scene"]["particles_across"] = 10
    config["output"] = {"directory": str(tmp_path / "out")}
    config["run"] = {"progress_interval": 0}
    for block, values in blocks.items():
        config.setdefault(block, {}).update(values)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(config))
    return path


def wait_for(condition, what: str, proc: subprocess.Popen | None = None, limit: float = 120):
    """Until condition() holds (a file a run writes: its state, not a guessed time)."""
    deadline = time.monotonic() + limit
    while not condition():
        assert proc is None or proc.poll() is None, f"the run ended before {what}"
        assert time.monotonic() < deadline, f"no {what} within {limit} s"
        time.sleep(0.05)


def ended_within(pid: int, seconds: float) -> bool:
    """Whether process pid ends within `seconds` (a pidfd: no polling of /proc)."""
    try:
        fd = os.pidfd_open(pid)
    except ProcessLookupError:
        return True
    try:
        return bool(select.select([fd], [], [], seconds)[0])
    finally:
        os.close(fd)


# Minutes of steps (far longer than any test waits), within the preflight's output limits.
LONG = {"time": {"end": 50.0, "max_steps": 10**5}, "output": {"checkpoint_interval": 1.0e-3}}


def long_run(tmp_path: Path, **popen) -> tuple[subprocess.Popen, Path]:
    """A run that would take hours, started in the background; returns it once it is in
    the time loop (its first checkpoint is written)."""
    config = write_config(tmp_path, **LONG)
    config_data = yaml.safe_load(config.read_text())
    config_data["output"].update(LONG["output"], directory=str(tmp_path / "out"))
    config.write_text(yaml.safe_dump(config_data))
    proc = subprocess.Popen(
        [sys.executable, "-m", "jetsph.cli", "run", str(config)],
        stderr=(tmp_path / "first.log").open("w"), **popen,
    )  # fmt: skip
    out = tmp_path / "out"
    wait_for(lambda: any(out.glob("checkpoint_*.h5")), "first checkpoint", proc)
    return proc, config


def test_a_second_run_on_a_live_runs_directory_refuses_and_a_dead_ones_lock_is_taken_over(
    tmp_path,
):
    """Before: the second run started, cleared the first one's outputs, and both wrote."""
    first, config = long_run(tmp_path)
    try:
        lock = json.loads((tmp_path / "out" / LOCK_FILE).read_text())
        assert lock["pid"] == first.pid
        second = subprocess.run(
            [sys.executable, "-m", "jetsph.cli", "run", str(config), "--restart"],
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip
        print(second.stderr.strip())
        assert second.returncode == EXIT_INPUT
        errors = [line for line in second.stderr.splitlines() if "ERROR" in line]
        assert len(errors) == 1 and f"pid {first.pid}" in errors[0], second.stderr
        assert first.poll() is None, "the second run stopped the first"
    finally:
        first.kill()
        first.wait()
    # SIGKILL left the lock file: the next run takes it over and says whose it was.
    assert (tmp_path / "out" / LOCK_FILE).exists()
    config_data = yaml.safe_load(config.read_text())
    config_data["time"] = {"end": 0.002}
    config.write_text(yaml.safe_dump(config_data))
    third = subprocess.run(
        [sys.executable, "-m", "jetsph.cli", "run", str(config)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert third.returncode == 0, third.stderr[-2000:]
    assert f"taking over the lock of pid {first.pid}" in third.stderr
    assert not (tmp_path / "out" / LOCK_FILE).exists(), "a finished run leaves no lock"


def test_a_job_ends_when_the_workflow_that_started_it_is_killed(tmp_path):
    """Before: SIGKILL of snakemake left its job running (reparented to init)."""
    config = write_config(tmp_path, **LONG)
    pid_file = tmp_path / "job.pid"
    workflow = subprocess.Popen(
        [sys.executable, "-c", WORKFLOW, str(pid_file), sys.executable, "-m", "jetsph.cli",
         "run", str(config)],
        stderr=(tmp_path / "job.log").open("w"),
    )  # fmt: skip
    out = tmp_path / "out"
    wait_for(lambda: any(out.glob("checkpoint_*.h5")) and pid_file.exists(), "job", workflow)
    job = int(pid_file.read_text())
    workflow.kill()
    workflow.wait()
    ended = ended_within(job, 60)
    if not ended:
        os.kill(job, signal.SIGKILL)
    print((tmp_path / "job.log").read_text()[-500:])
    assert ended, "the job outlived its workflow"
    assert "the workflow (pid" in (tmp_path / "job.log").read_text()


# A stand-in for snakemake: names itself in JETSPH_WORKFLOW (as the Snakefile does), starts
# the job through a shell (as a shell rule does: the job is its grandchild), writes its pid.
WORKFLOW = """
import os, shlex, socket, subprocess, sys
os.environ["JETSPH_WORKFLOW"] = f"{socket.gethostname()}:{os.getpid()}"
command = shlex.join(sys.argv[2:])
shell = subprocess.Popen(["/bin/bash", "-c", f"{command} & echo $! > {sys.argv[1]}; wait"])
shell.wait()
"""


def test_temporaries_of_interrupted_writes_are_removed_on_start_and_restart(tmp_path, capsys):
    """Only the run's own (atomic_path's names for its outputs), in its own directory."""
    config = write_config(tmp_path, time={"end": 0.002})
    out = tmp_path / "out"
    out.mkdir()
    own = [".checkpoint_00000010.h5.0123456789ab.tmp", ".snapshot_00000003.h5.abcdef012345.tmp",
           ".probes.h5.00000000ffff.tmp", ".snapshot.xdmf.0123456789ab.tmp"]  # fmt: skip
    others = [".notes.txt.0123456789ab.tmp", "checkpoint.tmp", ".checkpoint_1.h5.xyz.tmp"]
    for restart in (False, True):
        for name in own + others:
            (out / name).write_bytes(b"\0" * 1000)
        assert main(["run", str(config), *(["--restart"] if restart else [])]) == 0
        left = sorted(p.name for p in out.iterdir() if p.name.endswith(".tmp"))
        print(f"restart={restart}: left {left}")
        assert left == sorted(others)
        assert "removed 4 temporary files of interrupted writes" in capsys.readouterr().err


def limit_file_size() -> None:
    """In the child: files may not grow beyond 16 kB (writes past it fail with EFBIG, as
    they would with ENOSPC on a full disk; SIGXFSZ ignored so that the write returns)."""
    import resource

    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (16_000, 16_000))


def test_a_full_disk_is_one_line_naming_the_file(tmp_path):
    """Before: a dozen 'Exception ignored in h5py ... __dealloc__' tracebacks from HDF5, at
    times a segmentation fault, or 'cannot read or write a file' without its name."""
    config = write_config(tmp_path, time={"end": 0.002}, output={"snapshot_interval": 0.001})
    done = subprocess.run(
        [sys.executable, "-m", "jetsph.cli", "-q", "run", str(config)],
        capture_output=True, text=True, timeout=120, preexec_fn=limit_file_size,
    )  # fmt: skip
    print(done.returncode, done.stderr)
    assert done.returncode == EXIT_INPUT
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr
    assert f"cannot read or write {tmp_path / 'out' / 'snapshot_00000000.h5'}" in lines[0]
    assert not list((tmp_path / "out").glob(".*.tmp")), "the temporary file was left behind"
