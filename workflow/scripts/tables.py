"""Every run of the campaign in one CSV, and one summary line per case."""

import pandas as pd
from common import log_to

from jetsph.verify.ladder import ladder_summary

log = log_to(snakemake)  # noqa: F821
tables = [pd.read_csv(p) for p in snakemake.input]  # noqa: F821
runs = pd.concat(tables, ignore_index=True)
runs.insert(0, "scale", snakemake.params.scale)  # noqa: F821
runs.to_csv(snakemake.output.runs, index=False)  # noqa: F821
summary = pd.DataFrame([ladder_summary(t) for t in tables])
summary.to_csv(snakemake.output.summary, index=False)  # noqa: F821
log.info("campaign summary:\n%s", summary.to_string(index=False))
