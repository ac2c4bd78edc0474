"""The peer benchmark against PySPH, tiny: jetsph's side always, PySPH's where it is installed
(the optional 'peer' extra)."""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "benchmarks"))
import bench_peer as bp  # noqa: E402 (benchmarks/ is not a package)


def test_benchmark_does_not_import_pysph_until_it_drives_it():
    code = "import sys, bench_peer, jetsph.cli; print('pysph' in sys.modules)"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("case", bp.PEER_CASES)
def test_jetsph_side(case):
    r = bp.measure_jetsph(case, 20, 3)
    assert (r["case"], r["code"], r["particles"], r["steps"]) == (case, "jetsph", 400, 3)
    assert r["particle_steps_per_s"] > 0 and r["us_per_particle_step"] > 0
    assert set(r["profile_s"]) >= {"neighbours", "density", "forces"}
    if case == "square_droplet":  # density ratio 1: the ambient phase is the droplet's
        config = bp.bench_config(case, 20, 1, "unused", bp.jetsph_edit(case))
        a, b = config["phases"]
        assert all(a[k] == b[k] for k in ("density", "sound_speed", "viscosity"))
        assert config["physics"]["artificial_viscosity"] == 0  # as PySPH's droplet
        av = bp.bench_config(case, 20, 1, "unused", bp.jetsph_edit(case, "av"))
        assert av["physics"]["artificial_viscosity"] == bp.AV_ALPHA > 0
        assert bp.codes_of(case) == ["jetsph", "jetsph-av", "pysph-adami"]
    with pytest.raises(ValueError, match="allowed"):
        bp.jetsph_edit(case, "nonsense")


def test_summary_ratio_and_goal():
    rows = [
        {"case": "taylor_green", "side": 10, "particles": 100, "code": c, "repeat": i,
         "particle_steps_per_s": v}
        for c, vs in (("jetsph", (4.0, 6.0, 5.0)), ("pysph-edac", (1.0, 2.0, 1.5)))
        for i, v in enumerate(vs)
    ]  # fmt: skip
    (s,) = bp.summarise(rows)
    assert (s["jetsph_best"], s["jetsph_median"], s["pysph_best"], s["pysph_median"]) == (
        6.0, 5.0, 2.0, 1.5,
    )  # fmt: skip
    assert s["ratio_best"] == 3.0 and s["ratio_median"] == pytest.approx(10 / 3)
    assert s["met"] is True and s["goal"] == bp.GOALS["taylor_green"]


def test_checks_judged():
    t = 0.1
    exact = math.exp(-16 * math.pi**2 * 0.01 * t)
    checks = bp.judge_checks([
        {"case": "taylor_green", "code": "jetsph", "t": t, "ke_ratio": exact * 1.01},
        {"case": "taylor_green", "code": "pysph-tvf", "t": t, "ke_ratio": exact * 0.6},
        {"case": "square_droplet", "code": "jetsph", "t": t, "spread_start": 0.46,
         "spread_end": 0.3},
        {"case": "square_droplet", "code": "pysph-adami", "t": t, "spread_start": 0.46,
         "spread_end": math.nan},
    ])  # fmt: skip
    assert [c["passed"] for c in checks] == [True, False, True, False]


def test_cli_jetsph_only(tmp_path, monkeypatch):
    """The benchmark's command line end to end on jetsph's side (PySPH hidden), files written."""
    monkeypatch.setattr(bp, "pysph_available", lambda: False)
    monkeypatch.setattr(bp, "CHECK_SIDE", {"taylor_green": 20})
    monkeypatch.setattr(bp, "CHECK_TIME", {"taylor_green": 0.01})
    path = tmp_path / "peer.csv"
    args = ["--case", "taylor_green", "--sides", "20", "--repeats", "2",
            "--particle-steps", "4000", "--csv", str(path)]  # fmt: skip
    assert bp.main(args) == 0
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["case"], r["code"], r["steps"]) for r in rows] == [
        ("taylor_green", "jetsph", "10"), ("taylor_green", "jetsph", "10"),
    ]  # fmt: skip
    doc = json.loads(path.with_suffix(".json").read_text())
    assert {c["code"] for c in doc["checks"]} == {"jetsph"}
    assert all(c["passed"] for c in doc["checks"])
    assert len(doc["machine_before"]["load_1_5_15"]) == 3


@pytest.mark.parametrize("case", bp.PEER_CASES)
def test_pysph_side(case):
    pytest.importorskip("pysph")
    scheme = bp.PYSPH_SCHEMES[case][0]
    r = bp.measure_pysph(case, 20, 3, scheme)
    assert (r["code"], r["particles"], r["steps"]) == (f"pysph-{scheme}", 400, 3)
    assert r["particle_steps_per_s"] > 0
    t = {"taylor_green": 0.01, "square_droplet": 0.1}[case]
    c = bp.judge_checks([bp.check_pysph(case, 20, t, scheme)])[0]
    assert c["steps"] > 0 and c["t"] == pytest.approx(t)
    assert c["passed"], c
