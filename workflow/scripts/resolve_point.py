"""Write one stability point's file: its block and its full, validated run config."""

import copy

import yaml
from common import log_to

from jetsph.stability import point_config

log = log_to(snakemake)  # noqa: F821 (the object Snakemake gives a script)
point = copy.deepcopy(dict(snakemake.params.point))  # noqa: F821
point["config"] = point_config(point["base"], point["settings"], point["output"], point["threads"])
with open(snakemake.output[0], "w") as f:  # noqa: F821
    f.write("# resolved by the campaign's resolve_point rule; do not edit (edit config/)\n")
    yaml.safe_dump(point, f, sort_keys=False)
log.info("resolved %s %s", point["map"], point["point"])
