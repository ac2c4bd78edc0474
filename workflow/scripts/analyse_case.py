"""One case's rungs -> its ladder table with the observed orders."""

import pandas as pd
from common import log_to

from jetsph.verify.ladder import fitted_order, ladder_table

log = log_to(snakemake)  # noqa: F821
table = ladder_table(pd.concat([pd.read_csv(p) for p in snakemake.input], ignore_index=True))  # noqa: F821
table.to_csv(snakemake.output[0], index=False)  # noqa: F821
log.info("%s: %d rungs, fitted order %.3g", snakemake.wildcards.case, len(table), fitted_order(table))  # noqa: F821
