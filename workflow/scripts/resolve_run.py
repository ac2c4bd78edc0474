"""Write one run's full config: its config block, what the package says about its case and
the command it runs. The file is the simulate rule's input (content-based reruns)."""

import yaml
from common import log_to

from jetsph.verify.cases import CASES

log = log_to(snakemake)  # noqa: F821 (the object Snakemake gives a script)
run = dict(snakemake.params.run)  # noqa: F821
case = CASES[run["case"]]
run["verification"] = {
    "metric": case.metric,
    "tolerance": case.tolerance,
    "claimed_from": case.claimed_from,
}
run["command"] = (
    f"jetsph verify --cases {run['case']} --ladder {run['resolution']} --threads {run['threads']}"
)
with open(snakemake.output[0], "w") as f:  # noqa: F821
    f.write("# resolved by the campaign's resolve_run rule; do not edit (edit config/)\n")
    yaml.safe_dump(run, f, sort_keys=False)
log.info("resolved %s", run)
