"""The Snakemake campaign: lint, dry runs of the full scale and of the SLURM profile, clear
config errors, and the smoke scale end to end (every rule, a kill and resume, the report)
in a temporary copy of the workflow."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

pytest.importorskip("snakemake", reason="the workflow extra: pip install -e '.[workflow]'")

from test_robustness import ended_within  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
CASES = CONFIG["campaigns"]["verification"]["cases"]


def copy_workflow(dest: Path, config: dict | None = None) -> Path:
    """The workflow files in `dest` (its own .snakemake and results), optionally with
    `config` as config/config.yaml."""
    for name in ("Snakefile", "workflow", "config"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy(src, dest / name)
    (dest / "profiles").symlink_to("workflow/profiles")
    if config is not None:
        (dest / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    return dest


def env() -> dict:
    bin_dir = os.path.dirname(sys.executable)  # jetsph and snakemake of this environment
    return {**os.environ, "PATH": os.pathsep.join([bin_dir, os.environ.get("PATH", "")])}


def snakemake(cwd: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", *args], cwd=cwd, env=env(),
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    if check:
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc


def job_count(output: str, rule: str) -> int:
    """The count of `rule` in Snakemake's job stats table (0 when absent)."""
    for line in output.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0] == rule:
            return int(parts[1])
    return 0


def verification_config() -> dict:
    """config.yaml with config/verification.yaml over it: the verification campaign alone
    (the paper campaign is the default)."""
    config = yaml.safe_load(yaml.safe_dump(CONFIG))
    config["campaigns"]["verification"]["enabled"] = True
    config["campaigns"]["paper"]["enabled"] = False
    return config


def small_config(cases: dict, scale: str = "smoke") -> dict:
    config = verification_config()
    config["scale"] = scale
    config["campaigns"]["verification"]["cases"] = cases
    return config


def kill_when(wf: Path, ready, group: bool = True) -> str:
    """Start `snakemake --cores 2` in `wf` and kill it with all its jobs (SIGKILL to the
    process group, as a lost machine would; snakemake alone if not `group`) once
    `ready(log text)` holds; return the log."""
    log = wf / "snakemake.log"
    with log.open("w") as out:
        proc = subprocess.Popen(
            [sys.executable, "-m", "snakemake", "--cores", "2"], cwd=wf, env=env(),
            stdout=out, stderr=subprocess.STDOUT, start_new_session=True,
        )  # fmt: skip
        deadline = time.monotonic() + 300
        while not ready(log.read_text()) and proc.poll() is None:
            assert time.monotonic() < deadline, "the campaign did not get there in 5 min"
            time.sleep(0.1)
        assert proc.poll() is None, "the campaign finished before it could be killed"
        (os.killpg if group else os.kill)(proc.pid, signal.SIGKILL)
        proc.wait(timeout=60)
    return log.read_text()


def finished_outputs(log: str, rule: str) -> list[str]:
    """The outputs of the jobs of `rule` that Snakemake's log reports finished."""
    outputs = {}
    for block in log.split("\n\n"):
        lines = dict(line.strip().split(": ", 1) for line in block.splitlines() if ": " in line)
        if f"rule {rule}:" in block and "jobid" in lines:
            outputs[lines["jobid"]] = lines["output"]
    done = re.findall(rf"Finished jobid: (\d+) \(Rule: {rule}\)", log)
    return [outputs[j] for j in done]


def test_the_verification_campaign_has_every_verification_case():
    from jetsph.verify.cases import CASES as VERIFY_CASES

    assert set(CASES) == set(VERIFY_CASES)
    for name, ladders in CASES.items():
        assert set(ladders["full"]) >= set(VERIFY_CASES[name].ladder), name


def test_lint_clean(tmp_path):
    proc = snakemake(copy_workflow(tmp_path), "--lint")
    assert "Congratulations" in proc.stdout + proc.stderr


def test_verification_overlay_switches_the_verification_campaign_on_and_the_paper_off():
    overlay = yaml.safe_load((ROOT / "config" / "verification.yaml").read_text())
    assert overlay == {
        "campaigns": {"paper": {"enabled": False}, "verification": {"enabled": True}}
    }
    assert (
        CONFIG["campaigns"]["paper"]["enabled"]
        and not CONFIG["campaigns"]["verification"]["enabled"]
    )


def test_dry_run_full_scale_has_every_rung(tmp_path):
    out = snakemake(
        copy_workflow(tmp_path, verification_config()), "-n", "--config", "scale=full"
    ).stdout
    assert job_count(out, "simulate_verification") == sum(len(c["full"]) for c in CASES.values())
    assert job_count(out, "figure_case") == len(CASES)
    for rule in ("resolve_run", "analyse_case", "figure_summary", "tables"):
        assert job_count(out, rule) >= 1


def test_slurm_profile_renders_mpi_submissions(tmp_path):
    """MPI runs are scene runs (verification cases measure in one process): 4 ranks x 2
    threads each become --ntasks=4 --cpus-per-task=2 and an srun launch."""
    wf = copy_workflow(tmp_path)
    ranks = tmp_path / "ranks.yaml"
    scenes = {"enabled": True, "ranks": 4, "threads": 2}
    # the paper's runs on the SLURM profile: tests/test_paper_campaign.py
    ranks.write_text(yaml.safe_dump({"campaigns": {"scenes": scenes, "paper": {"enabled": False}}}))
    out = snakemake(
        wf, "--profile", "workflow/profiles/slurm", "--dry-run", "--configfile", str(ranks),
        "--config", "scale=full",
    ).stdout  # fmt: skip
    scene_cases = CONFIG["campaigns"]["scenes"]["cases"]
    sim = [b for b in out.split("\n\n") if "rule simulate_scene:" in b]
    assert len(sim) == sum(len(c["full"]) for c in scene_cases.values())
    for block in sim:
        assert "tasks=4" in block and "cpus_per_task=2" in block and "mpi=auto" in block
        assert "slurm_account=YOUR_ACCOUNT" in block and "slurm_partition=YOUR_PARTITION" in block
        assert " 4 'auto' fail > " in block  # run_scene ... RANKS MPI ON_STOP: srun -n 4
    # One rank: no MPI resource (the plugin submits a plain --ntasks=1 job).
    (wf / "config" / "config.yaml").write_text(yaml.safe_dump(verification_config()))
    out = snakemake(wf, "--profile", "workflow/profiles/slurm", "--dry-run").stdout
    sim = [b for b in out.split("\n\n") if "rule simulate_verification:" in b]
    assert len(sim) == sum(len(c["demo"]) for c in CASES.values())
    assert all("tasks=1" in b and "mpi=auto" not in b for b in sim)


def test_launcher_runs_one_rank_directly_and_more_through_mpi(tmp_path):
    launch = str(ROOT / "workflow" / "scripts" / "launch")
    one = subprocess.run([launch, "1", "mpiexec", "echo", "hi"], capture_output=True, text=True)
    assert one.stdout == "hi\n"
    four = subprocess.run([launch, "4", "echo mpi", "jetsph"], capture_output=True, text=True)
    assert four.stdout == "mpi -n 4 jetsph\n"
    fake = tmp_path / "srun"  # auto inside a SLURM allocation: srun
    fake.write_text('#!/bin/sh\necho srun "$@"\n')
    fake.chmod(0o755)
    slurm = {**os.environ, "SLURM_JOB_ID": "1", "PATH": f"{tmp_path}:{os.environ['PATH']}"}
    auto = subprocess.run(
        [launch, "2", "auto", "jetsph"], capture_output=True, text=True, env=slurm
    )
    assert auto.stdout == "srun -n 2 jetsph\n"


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda c: c.update(scale="huge"), "'huge' is not one of ['smoke', 'demo', 'full']"),
        (
            lambda c: c["campaigns"]["verification"]["cases"].update(
                nope={"smoke": [1], "demo": [1], "full": [1]}
            ),
            "unknown verification case(s) ['nope']",
        ),
        (
            lambda c: c["campaigns"]["verification"]["cases"]["poiseuille"].update(demo=[0]),
            "0 is less than the minimum of 1",
        ),
        (
            lambda c: c["campaigns"]["verification"].update(ranks=2),
            "(type verification): ranks > 1 for ['air_couette', 'air_poiseuille',"
            " 'air_shear_wave', 'ca",
        ),
    ],
    ids=["bad-scale", "unknown-case", "bad-resolution", "verification-on-ranks"],
)
def test_config_errors_are_clear(tmp_path, edit, message):
    config = verification_config()
    edit(config)
    proc = snakemake(copy_workflow(tmp_path, config), "-n", check=False)
    assert proc.returncode != 0
    assert message in proc.stdout + proc.stderr


def test_smoke_campaign_end_to_end_resumes_and_reruns_only_what_changed(tmp_path):
    """Every rule on two cases; a campaign stopped mid-way finishes without redoing its
    finished runs; adding a rung in config yields only that run and its case's charts."""
    cases = {
        "poiseuille": {"smoke": [10, 20], "demo": [10], "full": [10]},
        "hydrostatic": {"smoke": [10], "demo": [10], "full": [10]},
    }
    wf = copy_workflow(tmp_path, small_config(cases))
    log = kill_when(wf, lambda log: finished_outputs(log, "simulate_verification"))
    done = {
        wf / p: (wf / p).stat().st_mtime_ns for p in finished_outputs(log, "simulate_verification")
    }
    assert len(done) < 3, "every run finished before the kill"

    snakemake(wf, "--unlock")  # a hard kill leaves Snakemake's lock behind
    snakemake(wf, "--cores", "2")
    for path, mtime in done.items():
        assert path.stat().st_mtime_ns == mtime, f"{path} was redone"
    results = wf / "results" / "verification"
    for name in ("poiseuille", "hydrostatic", "summary"):
        assert (results / "figures" / f"{name}.png").stat().st_size > 0
        assert (results / "figures" / f"{name}.pdf").stat().st_size > 0
    runs = (results / "verification.csv").read_text().splitlines()
    assert len(runs) == 1 + 3 and runs[0].startswith("scale,case,resolution")
    summary = (results / "summary.csv").read_text()
    assert "poiseuille" in summary and "hydrostatic" in summary
    for stage in ("resolve", "simulate", "analyse", "figures", "tables"):
        assert list((wf / "logs" / stage).rglob("*.log")), f"no {stage} log"
    assert "Nothing to be done" in snakemake(wf, "--cores", "2", "-n").stdout

    report = snakemake(wf, "--report", "results/report.html")
    assert report.returncode == 0 and (wf / "results" / "report.html").stat().st_size > 0

    # A new rung of one case: its run, its case table and figure, the summaries; no other run.
    cases["poiseuille"]["smoke"] = [10, 20, 30]
    (wf / "config" / "config.yaml").write_text(yaml.safe_dump(small_config(cases)))
    out = snakemake(wf, "-n").stdout
    assert job_count(out, "resolve_run") == 1 and job_count(out, "simulate_verification") == 1
    assert job_count(out, "analyse_case") == 1 and job_count(out, "figure_case") == 1
    assert "poiseuille/n30/run.yaml" in out


def test_killed_scene_run_continues_from_its_checkpoint(tmp_path):
    """A scene campaign killed mid-run: the rerun continues the run from its latest
    checkpoint (same resolved config), and a changed config starts it from t = 0."""
    config = small_config({}, scale="smoke")
    del config["campaigns"]["verification"]
    scenes = config["campaigns"]["scenes"]
    scenes["enabled"] = True
    scenes["cases"]["couette"]["set"]["time"] = {"end": 4.0}
    scenes["cases"]["couette"]["smoke"] = [20]
    wf = copy_workflow(tmp_path, config)
    run = wf / "results" / "scenes" / "runs" / "couette" / "n20"
    # Snakemake alone killed at the run's first checkpoint (checkpoints rotate: waiting for
    # one by name can miss it): its job ends too (it watches the workflow named in
    # JETSPH_WORKFLOW), instead of writing beside the rerun's job.
    kill_when(wf, lambda _: any((run / "output").glob("checkpoint_*.h5")), group=False)
    job = json.loads((run / "output" / ".jetsph.lock").read_text())["pid"]
    assert ended_within(job, 60), "the job outlived the workflow"
    assert not (run / "done.txt").exists()
    snakemake(wf, "--unlock")
    snakemake(wf, "--cores", "2")
    log = (wf / "logs" / "simulate" / "scenes" / "couette_n20.log").read_text()
    assert "continuing from a checkpoint" in log and "restarted from" in log
    assert (run / "done.txt").exists()

    scenes["cases"]["couette"]["set"]["time"] = {"end": 0.1}
    (wf / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    snakemake(wf, "--cores", "2")
    log = (wf / "logs" / "simulate" / "scenes" / "couette_n20.log").read_text()
    assert "restarted from" not in log and "done:" in log
