"""The paper campaign (config campaigns.paper, type paper; jetsph.atomizer.campaign): the runs
it expands the case table into, its config errors, the dry runs at demo and full scale and on
the SLURM profile, and the smoke chain end to end (runs, analyses, tables, figures, report)
with a new case F that reruns nothing else."""

from __future__ import annotations

import re
import time

import pandas as pd
import pytest
import yaml

from jetsph.analysis.probe_data import load_probes
from jetsph.atomizer import campaign
from jetsph.atomizer.cases import ladder
from jetsph.config import ConfigError

BLOCK = {"spacings": {"smoke": "coarsest", "demo": "all", "full": "all"}}
F = {"pressure": 1.1e6, "gas_density": 13.25, "gas_velocity": 80.0, "liquid": "L1",
     "liquid_velocity": 0.8634, "coflow_velocity": 10.0, "spacings": [2.0e-5]}  # fmt: skip


def keys(block: dict, scale: str) -> list[tuple[str, int]]:
    table = campaign.campaign_table(block)
    return [
        (r.name, campaign.resolution(r.spacing))
        for r in campaign.campaign_runs(block, scale, table)
    ]


def test_every_case_of_the_table_runs_and_e_at_both_spacings():
    table = campaign.campaign_table({})
    assert list(table["cases"]) == ["A", "B", "C", "D", "E"]
    full = keys(BLOCK, "full")
    print(f"\nfull: {full}\nsmoke: {keys(BLOCK, 'smoke')}")
    assert full == [("A", 20), ("B", 20), ("C", 20), ("D", 20), ("E", 20), ("E", 10)]
    assert [k[0] for k in keys(BLOCK, "smoke")] == ["A", "B", "C", "D", "E"]
    demo = keys(BLOCK, "demo")
    print(f"demo: {demo}")
    # the demo's pair is 1.5 x finer (cases.yaml, scales.demo.refinement), not the paper's 2
    assert demo == [("A", 100), ("B", 100), ("C", 100), ("D", 100), ("E", 100), ("E", 67)]


def test_a_scale_with_a_refinement_keeps_the_coarsest_and_refines_from_it():
    scale = {"spacing_factor": 5.0, "refinement": 1.5}
    assert ladder([1e-5, 2e-5, 4e-5], scale) == pytest.approx([2e-4, 1.33e-4, 8.9e-5], rel=1e-12)
    assert ladder([1e-5, 2e-5], scale, coarsest_only=True) == pytest.approx([1e-4])
    del scale["refinement"]
    assert ladder([1e-5, 2e-5], scale) == pytest.approx([1e-4, 5e-5], rel=1e-12)


def test_a_case_added_in_config_joins_and_a_known_one_is_overlaid():
    block = {**BLOCK, "atomizer_cases": {"F": F, "E": {"gas_velocity": 60.0}}, "skip": ["B"]}
    table = campaign.campaign_table(block)
    assert table["cases"]["E"]["gas_velocity"] == 60.0
    assert table["cases"]["E"]["liquid"] == "L2"  # the rest of E kept
    assert [k[0] for k in keys(block, "smoke")] == ["A", "C", "D", "E", "F"]
    f_run = campaign.campaign_runs(block, "smoke", table)[-1]
    assert campaign.probe_pairs(f_run)[0] == ("P10", "P15")  # the table's default pairs
    assert campaign.probe_pairs(f_run)[3] == ("P10_low", "P15_low")
    assert campaign.figures(f_run) == {"liquid": 6, "csd": 8}


def test_the_case_table_carries_the_papers_pairs_figures_and_results():
    runs = {r.name: r for r in campaign.campaign_runs(BLOCK, "smoke", campaign.campaign_table({}))}
    assert campaign.probe_pairs(runs["E"])[:3] == [("P8", "P13"), ("P8", "P18"), ("P8", "P23")]
    assert campaign.figures(runs["E"]) == {"liquid": 14, "csd": 15, "closeup": 12, "series": 18}
    assert campaign.figures(runs["A"]) == {"liquid": 6, "csd": 8}
    assert runs["D"].entry["results"]["mean_viscosity"] == 0.122
    assert campaign.dimotakis_inputs(runs["A"]) == (1233.0, 0.8574, 1.20, 58.3)
    assert campaign.is_cross(runs["D"]) and not campaign.is_cross(runs["C"])


@pytest.mark.parametrize(
    ("block", "message"),
    [
        ({"atomizer_cases": {"F": {"liquid": "L1"}}}, "campaigns.paper.atomizer_cases.F: missing"),
        ({"atomizer_cases": {"F": {**F, "liquid": "L9"}}}, "F.liquid: 'L9' is not in the table"),
        ({"skip": ["Z"]}, "campaigns.paper.skip: 'Z' is not a case"),
        ({"spacings": {"demo": "finest"}}, "campaigns.paper.spacings.demo: 'finest'; allowed"),
        ({"atomizer_cases": {"F": {**F, "spacings": [1.0e-7]}}}, "not a whole number of micro"),
    ],
    ids=["missing-key", "unknown-liquid", "unknown-skip", "bad-spacings", "spacing-not-um"],
)
def test_bad_campaign_blocks_fail_with_the_field(block, message):
    with pytest.raises(ConfigError, match=message.replace("(", r"\(")):
        keys(block, "demo")


def test_walltime_follows_the_cost_estimate():
    run = campaign.campaign_runs(BLOCK, "full", campaign.campaign_table({}))[-1]  # E at 10 um
    one = campaign.walltime_minutes(run, 1e-3, 1, 1)
    many = campaign.walltime_minutes(run, 1e-3, 16, 4)
    hours = run.estimate(1e-3)[3]
    print(f"\nE 10 um, 1 ms: {hours:.3g} core-hours, {one} min on 1 core, {many} min on 64")
    assert one == pytest.approx(1.5 * 60 * hours + 10, abs=1)
    assert many < one / 40


# --- the workflow ------------------------------------------------------------------------

pytest.importorskip("snakemake", reason="the workflow extra: pip install -e '.[workflow]'")

from test_workflow import CONFIG, copy_workflow, job_count, kill_when, snakemake  # noqa: E402


def paper_config(scale: str = "smoke", **paper) -> dict:
    config = yaml.safe_load(yaml.safe_dump(CONFIG))
    config["scale"] = scale
    config["campaigns"]["paper"].update(paper)
    return config


@pytest.mark.parametrize("scale", ["smoke", "demo", "full"])
def test_dry_run_lists_every_paper_job(tmp_path, scale):
    out = snakemake(copy_workflow(tmp_path, paper_config(scale)), "-n").stdout
    runs = keys(CONFIG["campaigns"]["paper"], scale)
    cross = [k for k in runs if k[0] in ("D", "E")]
    counts = {rule: job_count(out, rule) for rule in (
        "resolve_run", "simulate_scene", "paper_spectra", "paper_delays", "paper_csd",
        "paper_liquid", "paper_profile", "paper_closeup", "paper_series", "paper_convergence",
        "paper_tables", "paper_figures", "paper_domain", "paper_cross_curve")}  # fmt: skip
    print(f"\n{scale}: {len(runs)} runs {runs}: {counts}")
    e_runs = sum(k[0] == "E" for k in runs)
    assert len(runs) == 5 + (scale != "smoke") and e_runs == 1 + (scale != "smoke")
    assert counts["simulate_scene"] == counts["resolve_run"] == len(runs)
    for rule in ("paper_spectra", "paper_delays", "paper_csd", "paper_liquid"):
        assert counts[rule] == len(runs), rule
    assert counts["paper_profile"] == len(cross) and counts["paper_closeup"] == 2 * len(cross)
    assert counts["paper_series"] == e_runs and counts["paper_convergence"] == (e_runs > 1)
    for rule in ("paper_tables", "paper_figures", "paper_domain", "paper_cross_curve"):
        assert counts[rule] == 1, rule
    assert job_count(out, "simulate_verification") == 0  # its own target now
    # runs are started costliest first (resolve_run's and simulate_scene's priority: the
    # run's estimated minutes)
    priority = re.findall(r"case=(\w+), resolution=(\d+)\n\s+priority: (\d+)", out)
    first = max(priority, key=lambda p: int(p[2]))
    assert len(priority) == 2 * len(runs)
    if scale != "smoke":  # E's finer run (at smoke the five are within a minute)
        assert (first[0], int(first[1])) == ("E", min(k[1] for k in runs if k[0] == "E"))
    for name in ("fig06_liquid_A", "fig08_csd_A", "fig13_csd_D", "fig12_viscosity_D",
                 "fig15_csd_E", "fig18_series_E", "fig17_viscosity", "fig05_domain",
                 "fig02_cross_curve", "tables/table3.csv", "tables/velocities.csv"):  # fmt: skip
        assert name in out, name


def test_slurm_profile_gives_paper_runs_ranks_threads_and_a_walltime(tmp_path):
    config = paper_config("full", ranks=8, threads=2)
    out = snakemake(
        copy_workflow(tmp_path, config), "--profile", "workflow/profiles/slurm", "--dry-run"
    ).stdout
    sim = [b for b in out.split("\n\n") if "rule simulate_scene:" in b]
    assert len(sim) == 6
    table = campaign.campaign_table(config["campaigns"]["paper"])
    for run in campaign.campaign_runs(config["campaigns"]["paper"], "full", table):
        name = f"runs/{run.name}/n{campaign.resolution(run.spacing)}/"
        (block,) = [b for b in sim if name in b]
        minutes = campaign.walltime_minutes(run, 4.5e-2, 8, 2)
        print(f"\n{name}: {minutes} min")
        assert "tasks=8" in block and "cpus_per_task=2" in block and "mpi=auto" in block
        assert f"runtime={minutes}" in block and " 8 'auto' result > " in block


def test_smoke_paper_chain_end_to_end_and_a_new_case_reruns_nothing_else(tmp_path):
    """Case E at smoke scale at its two spacings (50 and 25 um, 2 us), every rule of the
    chain, the report; then a case F added in config: a dry run lists F's jobs and the tables
    and figures over every run, nothing else; a changed E entry reruns E's runs only."""
    short = {"time": {"end": 2.0e-6}, "output": {"snapshot_interval": 1.0e-6},
             "probes": {"interval": 2.5e-7}}  # fmt: skip
    config = paper_config(skip=["A", "B", "C", "D"], atomizer_cases={}, set=short,
                          spacings={"smoke": "all", "demo": "all", "full": "all"})  # fmt: skip
    wf = copy_workflow(tmp_path, config)
    start = time.perf_counter()
    snakemake(wf, "--cores", "2")
    elapsed = time.perf_counter() - start
    print(f"\nsmoke paper chain (E at 50 and 25 um, 2 us): {elapsed:.1f} s wall")
    results = wf / "results" / "paper"
    for name in ("fig14_liquid_E_n50", "fig15_csd_E_n25", "fig12_shear_rate_E_n50",
                 "fig12_viscosity_E_n25", "fig18_series_E_n50", "fig17_viscosity",
                 "convergence_cost", "fig05_domain", "fig02_cross_curve"):  # fmt: skip
        assert (results / "figures" / f"{name}.png").stat().st_size > 0, name
    tables = results / "tables"
    t3 = pd.read_csv(tables / "table3.csv")
    assert list(t3["case"]) == ["E"] and t3["paper_simulated"].iloc[0] == 1320
    assert t3["simulated"].isna().all() and t3["experiment"].isna().all()  # E: no experiment
    assert "no clear peak" in t3["verdict"].iloc[0]  # 2 us hold no KH period: said so
    velocities = pd.read_csv(tables / "velocities.csv")
    assert len(velocities) == 6 and set(velocities["interface"]) == {"upper", "lower"}
    assert velocities["dimotakis"].iloc[0] == pytest.approx(6.764, abs=1e-3)
    assert list(velocities["paper_velocity"].iloc[:3]) == [15.9, 13.7, 13.9]
    convergence = pd.read_csv(tables / "convergence.csv")
    assert "profile_viscosity" in set(convergence["quantity"])
    assert len(convergence) == 6 + 1  # f0 of six pairs and the profile, each with a note
    runs = pd.read_csv(tables / "runs.csv")
    assert list(runs["spacing_um"]) == [50, 25]
    assert (runs["particle_steps"] == runs["particles"] * runs["steps"]).all()
    assert runs["particle_steps"].iloc[1] > runs["particle_steps"].iloc[0]
    assert (runs["cpu_s"] > 0).all() and (runs["wall_s"] >= 0).all()
    table2 = pd.read_csv(tables / "table2.csv")
    assert set(table2["quantity"]) >= {"We", "M", "GLR", "U_D"}
    assert (wf / "results" / "paper" / "tables" / "tables.html").read_text().count("<table") == 6
    assert "Nothing to be done" in snakemake(wf, "-n").stdout
    report = snakemake(wf, "--report", "results/report.html")
    assert report.returncode == 0 and (wf / "results" / "report.html").stat().st_size > 0

    # A new case F: its run and analyses, the tables and figures over every run; nothing else.
    config["campaigns"]["paper"]["atomizer_cases"]["F"] = F
    (wf / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    out = snakemake(wf, "-n").stdout
    assert job_count(out, "resolve_run") == 1 and job_count(out, "simulate_scene") == 1
    assert "runs/F/n50/run.yaml" in out
    for rule in ("paper_spectra", "paper_delays", "paper_csd", "paper_liquid"):
        assert job_count(out, rule) == 1, rule
    for rule in ("paper_profile", "paper_closeup", "paper_series", "paper_convergence",
                 "paper_domain", "paper_cross_curve"):  # fmt: skip
        assert job_count(out, rule) == 0, rule  # F is Newtonian; E's stay as they are
    assert job_count(out, "paper_tables") == 1 and job_count(out, "paper_figures") == 1
    assert "/E/" not in "".join(b for b in out.split("\n\n") if "rule simulate_scene" in b)

    # A changed E entry: E's two runs rerun (their configs changed), F's plan is unchanged.
    config["campaigns"]["paper"]["atomizer_cases"]["E"] = {"coflow_velocity": 12.0}
    (wf / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    out = snakemake(wf, "-n").stdout
    assert job_count(out, "resolve_run") == 3 and job_count(out, "simulate_scene") == 3


@pytest.mark.parametrize(("on_stop", "rc"), [("result", 0), ("fail", 3)])
def test_a_health_stop_is_a_result_of_a_paper_run_and_fails_another(tmp_path, on_stop, rc):
    """run_scene with a `jetsph` that stops on a health check (exit 3): the paper campaign's
    ON_STOP=result records it in the done file (its tables report failure.txt), else the job
    fails; any other exit code fails either way."""
    import os
    import subprocess

    from test_workflow import ROOT

    fake = tmp_path / "bin" / "jetsph"
    fake.parent.mkdir()
    fake.write_text('#!/bin/sh\necho "jetsph $*"\nexit ${JETSPH_FAKE_RC:-3}\n')
    fake.chmod(0o755)
    config = tmp_path / "run.yaml"
    config.write_text("name: x\n")
    done = tmp_path / "done.txt"
    env = {**os.environ, "PATH": f"{fake.parent}:{os.environ['PATH']}"}
    script = str(ROOT / "workflow" / "scripts" / "run_scene")
    args = [script, str(config), str(tmp_path / "out"), str(done), "1", "", on_stop]
    proc = subprocess.run(args, env=env, capture_output=True, text=True)
    assert proc.returncode == rc, proc.stdout + proc.stderr
    assert done.is_file() == (rc == 0)
    if rc == 0:
        lines = done.read_text().splitlines()
        assert "exit 3" in lines and any(line.startswith("cpu_s ") for line in lines)
    other = subprocess.run(args, env={**env, "JETSPH_FAKE_RC": "2"}, capture_output=True)
    assert other.returncode == 2


def test_a_killed_paper_run_continues_and_its_probes_match_an_uninterrupted_run(tmp_path):
    """Case A at smoke (4 us, a checkpoint every 1 us): Snakemake killed at the run's first
    checkpoint; the rerun continues from it, and the probe signals the chain analyses are
    those of the same run done in one go, sample for sample (tolerance zero)."""
    short = {"time": {"end": 4.0e-6}, "probes": {"interval": 2.5e-7},
             "output": {"checkpoint_interval": 1.0e-6, "snapshot_interval": 2.0e-6}}  # fmt: skip
    config = paper_config(skip=["B", "C", "D", "E"], set=short)
    (tmp_path / "killed").mkdir()
    (tmp_path / "whole").mkdir()
    killed = copy_workflow(tmp_path / "killed", config)
    run = killed / "results" / "paper" / "runs" / "A" / "n50"
    kill_when(killed, lambda _: any((run / "output").glob("checkpoint_*.h5")), group=False)
    assert not (run / "done.txt").exists()
    snakemake(killed, "--unlock")
    snakemake(killed, "--cores", "2")
    log = (killed / "logs" / "simulate" / "paper" / "A_n50.log").read_text()
    assert "continuing from a checkpoint" in log and "restarted from" in log
    assert "restarted 1" in (run / "done.txt").read_text()

    whole = copy_workflow(tmp_path / "whole", config)
    snakemake(whole, "--cores", "2", "results/paper/runs/A/n50/done.txt")
    resumed = load_probes(run / "output" / "probes.h5")
    one_go = load_probes(
        whole / "results" / "paper" / "runs" / "A" / "n50" / "output" / "probes.h5"
    )
    print(f"\n{len(resumed.time)} samples to t = {resumed.time[-1]:.3g} s, resumed and in one go")
    assert len(resumed.time) == len(one_go.time) == 17  # 0, 0.25, ..., 4 us: no gap, no repeat
    assert (resumed.time == one_go.time).all()
    assert (resumed.liquid_fraction == one_go.liquid_fraction).all()
    assert (resumed.liquid == one_go.liquid).all()
