"""One case: error against wall time over its ladder, with the observed orders."""

from pathlib import Path

import pandas as pd
from common import log_to

from jetsph.plotting.cost import cost_accuracy_figure
from jetsph.verify.ladder import fitted_order

log = log_to(snakemake)  # noqa: F821
table = pd.read_csv(snakemake.input[0])  # noqa: F821
base = Path(snakemake.output.png).with_suffix("")  # noqa: F821
cost_accuracy_figure(table, base, order=fitted_order(table))
