"""Write one run's full config, the simulate rule's input (content-based reruns).

verification: the run's config block, what the package says about its case and the command.
scenes: the scene's own config with the campaign's blocks merged over it, the resolution
set, output in the run's directory, validated by the package: the file `jetsph run` reads.
paper: the atomizer case's run config (jetsph.atomizer.campaign.run_config), validated."""

import copy

import yaml
from common import log_to

from jetsph.cli import resolve_config_path
from jetsph.config import load_config, overlay, validate_config
from jetsph.scenes import scene_schemas
from jetsph.verify.cases import CASES

log = log_to(snakemake)  # noqa: F821 (the object Snakemake gives a script)
run = copy.deepcopy(dict(snakemake.params.run))  # noqa: F821
if run["type"] == "verification":
    case = CASES[run["case"]]
    run["verification"] = {
        "metric": case.metric,
        "tolerance": case.tolerance,
        "claimed_from": case.claimed_from,
    }
    run["command"] = (
        f"jetsph verify --cases {run['case']} --ladder {run['resolution']}"
        f" --threads {run['threads']}"
    )
    resolved = run
elif run["type"] == "paper":  # jetsph.atomizer.campaign.run_config, validated here
    resolved = validate_config(run["config"], scene_schemas())
else:
    block, key = run["resolution_key"].split(".")
    resolved = overlay(
        load_config(resolve_config_path(run["scene"]), scene_schemas()),
        run["set"],
        {block: {key: run["resolution"]}},
        {"output": {"directory": run["output"]}, "run": {"threads": run["threads"]}},
    )
    resolved = validate_config(resolved, scene_schemas())
with open(snakemake.output[0], "w") as f:  # noqa: F821
    f.write("# resolved by the campaign's resolve_run rule; do not edit (edit config/)\n")
    yaml.safe_dump(resolved, f, sort_keys=False)
log.info("resolved %s", run)
