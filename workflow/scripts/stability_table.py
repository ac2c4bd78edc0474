"""Every point of the stability campaign in one CSV."""

import pandas as pd
from common import log_to

from jetsph.stability.runner import outcome_summary

log = log_to(snakemake)  # noqa: F821
table = pd.concat([pd.read_csv(p) for p in snakemake.input], ignore_index=True)  # noqa: F821
table.insert(0, "scale", snakemake.params.scale)  # noqa: F821
table.to_csv(snakemake.output[0], index=False)  # noqa: F821
log.info("stability campaign:\n%s", outcome_summary(table).to_string())
