"""One map: the outcome of every point as a heat map over its two knobs."""

from pathlib import Path

import pandas as pd
from common import log_to

from jetsph.plotting.stability import stability_map_figure

log = log_to(snakemake)  # noqa: F821
table = pd.concat([pd.read_csv(p) for p in snakemake.input], ignore_index=True)  # noqa: F821
stability_map_figure(table, Path(snakemake.output.png).with_suffix(""))  # noqa: F821
