"""Config validation, the run table (what runs, from config only) and every path pattern."""

import os
import sys

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

validate(config, workflow.source_path("../../config/schema.yaml"))

# The jobs call `jetsph` from PATH, with the bin directory of the environment that runs
# Snakemake first on it: `.venv/bin/snakemake` runs its own package's jobs even where another
# environment with a `jetsph` is activated (a demo once ran an older checkout's solver so).
shell.prefix(f"set -euo pipefail; export PATH={os.path.dirname(sys.executable)}:$PATH; ")

# Every path of the campaign, in one place. {campaign}, {case} and {resolution} are
# wildcards; a run is one case at one resolution.
PATHS = {
    "run_config": "results/{campaign}/runs/{case}/n{resolution}/run.yaml",
    "run_row": "results/{campaign}/runs/{case}/n{resolution}/row.csv",
    "run_output": "results/{campaign}/runs/{case}/n{resolution}/output",
    "run_done": "results/{campaign}/runs/{case}/n{resolution}/done.txt",
    "case_table": "results/{campaign}/cases/{case}.csv",
    "case_figure": "results/{campaign}/figures/{case}.png",
    "summary_figure": "results/{campaign}/figures/summary.png",
    "campaign_table": "results/{campaign}/{campaign}.csv",
    "summary_table": "results/{campaign}/summary.csv",
    # stability campaigns: one run per point of a map of two knobs
    "point_config": "results/{campaign}/points/{map}/{point}/point.yaml",
    "point_row": "results/{campaign}/points/{map}/{point}/outcome.csv",
    "point_output": "results/{campaign}/points/{map}/{point}/output",
    "map_figure": "results/{campaign}/maps/{map}.png",
    "stability_table": "results/{campaign}/points.csv",
}
ENV = "../envs/jetsph.yaml"  # the software of every rule (--sdm conda)


def log_path(stage, name="{campaign}"):
    """logs/<stage>/<name>.log: one log per rule and job."""
    return f"logs/{stage}/{name}.log"


wildcard_constraints:
    campaign="[A-Za-z0-9_-]+",
    case="[A-Za-z0-9_]+",
    resolution="[0-9]+",
    map="[A-Za-z0-9_]+",
    point="[A-Za-z0-9_.+-]+",


def _verification_cases():
    from jetsph.verify.cases import CASES

    return CASES


def _check_cases(name, block):
    """A config that names a case the package does not have, or a scene case without its
    scene, or a stability campaign with an unknown knob, fails here with what is allowed."""
    if block["type"] == "stability":
        from jetsph.config import ConfigError
        from jetsph.stability import check_campaign

        try:
            check_campaign(name, block)
        except ConfigError as exc:
            raise WorkflowError(f"config: {exc}") from None
        return
    if block["type"] == "paper":  # the case table and its runs are checked in paper.smk
        return
    if block["type"] == "scenes":
        missing = sorted(c for c, b in block["cases"].items() if "scene" not in b)
        if missing:
            raise WorkflowError(
                f"config: campaign {name!r} (type scenes): case(s) {missing} have no 'scene' "
                "(a built-in scene name, see `jetsph scenes`, or a run config file)"
            )
        return
    multi = sorted(c for c, b in block["cases"].items() if b.get("ranks", block["ranks"]) > 1)
    if multi:
        raise WorkflowError(
            f"config: campaign {name!r} (type verification): ranks > 1 for {multi}; allowed: 1 "
            "(a verification case measures its error in one process; MPI runs: type scenes)"
        )
    known = _verification_cases()
    unknown = sorted(set(block["cases"]) - set(known))
    if unknown:
        raise WorkflowError(
            f"config: campaign {name!r} has unknown verification case(s) {unknown}; "
            f"known cases: {sorted(known)} (see config/README.md)"
        )


SCALE = config["scale"]
CAMPAIGNS = {n: b for n, b in config["campaigns"].items() if b.get("enabled", True)}
for _name, _block in CAMPAIGNS.items():
    _check_cases(_name, _block)


def ladder(campaign, case):
    """The resolutions of `case` at the configured scale."""
    return CAMPAIGNS[campaign]["cases"][case][SCALE]


def run_block(wildcards):
    """Everything that defines one run: the resolve rule's params, so a run reruns exactly
    when its own block changes (not when another case, the scale or the launcher does)."""
    block = CAMPAIGNS[wildcards.campaign]
    if block["type"] == "paper":
        return paper_run_block(wildcards)
    case = block["cases"][wildcards.case]
    run = {
        "campaign": wildcards.campaign,
        "type": block["type"],
        "case": wildcards.case,
        "resolution": int(wildcards.resolution),
        "ranks": case.get("ranks", block["ranks"]),
        "threads": case.get("threads", block["threads"]),
    }
    if block["type"] == "scenes":
        run.update(
            scene=case["scene"],
            set=case.get("set", {}),
            resolution_key=case["resolution_key"],
            output=PATHS["run_output"].format(**run),
        )
    return run


def mpi_launcher(wildcards):
    """The MPI launcher of a run with ranks > 1; empty (no MPI) for one rank."""
    return config["launcher"]["mpi"] if run_block(wildcards)["ranks"] > 1 else ""


def run_threads(wildcards):
    """Cores a run takes: ranks x threads per rank."""
    return run_block(wildcards)["ranks"] * run_block(wildcards)["threads"]


# A simulate job's resources: MPI tasks and threads per task (what the SLURM plugin
# submits as --ntasks and --cpus-per-task), and the launcher (set only for ranks > 1).
RUN_RESOURCES = {
    "tasks": lambda wc: run_block(wc)["ranks"],
    "cpus_per_task": lambda wc: run_block(wc)["threads"],
    "mpi": mpi_launcher,
}


def scene_runtime(wildcards):
    """Minutes a scene run's cluster job asks for: a paper run's from its estimated cost,
    another scene run's the profile's default hour."""
    if CAMPAIGNS[wildcards.campaign]["type"] == "paper":
        return paper_walltime(wildcards)
    return 60


def scene_priority(wildcards):
    """A paper run's estimated minutes, so that the costliest run starts first and the
    others fill the remaining cores beside it (E's finer run at demo); other runs 0."""
    if CAMPAIGNS[wildcards.campaign]["type"] == "paper":
        return paper_walltime(wildcards)
    return 0


def stability_points(campaign):
    """The points of a stability campaign at this scale (jetsph.stability.campaign_points)."""
    from jetsph.stability import campaign_points

    return campaign_points(CAMPAIGNS[campaign], SCALE)


def point_block(wildcards):
    """Everything that defines one point: its base block, knob settings and threads (the
    resolve rule's params: a point reruns exactly when these change)."""
    block = CAMPAIGNS[wildcards.campaign]
    for p in stability_points(wildcards.campaign):
        if p.map == wildcards.map and p.name == wildcards.point:
            return {
                "campaign": wildcards.campaign, "map": p.map, "point": p.name,
                "base": block["bases"][p.base], "settings": p.settings, "x": p.x, "y": p.y,
                "threads": block["threads"],
                "output": PATHS["point_output"].format(**wildcards),
            }
    raise WorkflowError(f"no point {wildcards.point} in map {wildcards.map}")


def point_rows(wildcards, map_name=None):
    """The outcome rows of the points of one map (map_name, or the wildcard), or of all."""
    wanted = map_name or getattr(wildcards, "map", None)
    return [
        PATHS["point_row"].format(campaign=wildcards.campaign, map=p.map, point=p.name)
        for p in stability_points(wildcards.campaign)
        if wanted is None or p.map == wanted
    ]


def case_rows(wildcards):
    """The one-row CSVs of every rung of a case at this scale."""
    return expand(
        PATHS["run_row"], campaign=wildcards.campaign, case=wildcards.case,
        resolution=ladder(wildcards.campaign, wildcards.case),
    )


def campaign_cases(campaign):
    """The cases of a campaign that have at least one rung at this scale."""
    return [c for c in CAMPAIGNS[campaign]["cases"] if ladder(campaign, c)]


def case_tables(wildcards):
    return expand(
        PATHS["case_table"], campaign=wildcards.campaign, case=campaign_cases(wildcards.campaign)
    )


def campaign_targets():
    """What `snakemake` builds: per campaign the case figures, the summary chart, tables."""
    targets = []
    for name, block in CAMPAIGNS.items():
        if block["type"] == "stability":  # a heat map per map, one table of every point
            maps = sorted({p.map for p in stability_points(name)})
            targets += expand(PATHS["map_figure"], campaign=name, map=maps)
            targets.append(PATHS["stability_table"].format(campaign=name))
            continue
        if block["type"] == "paper":  # the runs, their analyses, tables and figures
            targets += paper_targets(name)
            continue
        cases = campaign_cases(name)
        if block["type"] == "scenes":  # their analysis comes with the atomizer campaign
            for case in cases:
                targets += expand(
                    PATHS["run_done"], campaign=name, case=case, resolution=ladder(name, case)
                )
            continue
        targets += expand(PATHS["case_figure"], campaign=name, case=cases)
        if cases:
            targets += [
                PATHS[key].format(campaign=name)
                for key in ("summary_figure", "campaign_table", "summary_table")
            ]
    return targets
