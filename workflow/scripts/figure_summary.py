"""Every case of the campaign on one accuracy-against-cost chart."""

from pathlib import Path

import pandas as pd
from common import log_to

from jetsph.plotting.cost import cost_accuracy_summary

log = log_to(snakemake)  # noqa: F821
tables = {Path(p).stem: pd.read_csv(p) for p in snakemake.input}  # noqa: F821
cost_accuracy_summary(tables, Path(snakemake.output.png).with_suffix(""))  # noqa: F821
