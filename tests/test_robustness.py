"""A campaign left alone for days: what a hostile but fair environment does to a run (no
home to cache kernels in, a second run on one directory, a killed parent, a full disk, the
debris of interrupted writes) ends in one clear line and a defined exit code, never a hang,
a traceback or two writers of one output (issue 18)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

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
    for args in (["--help"], ["validate", "couette"]):
        done = subprocess.run(
            [sys.executable, "-m", "jetsph.cli", *args], env=env, capture_output=True, text=True
        )
        print(args, done.returncode, done.stderr.strip())
        assert done.returncode == 0, done.stderr[-2000:]
        assert "Traceback" not in done.stderr
        warnings = [line for line in done.stderr.splitlines() if "numba cache" in line]
        assert len(warnings) == 1 and str(temp) in warnings[0], done.stderr
