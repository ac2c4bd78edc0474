"""Run one stability point and write its outcome row (a failure is a result)."""

import pandas as pd
import yaml
from common import log_to

from jetsph.parallel import end_with_workflow
from jetsph.stability import run_point
from jetsph.stability.runner import outcome_row

log = log_to(snakemake)  # noqa: F821
end_with_workflow()
with open(snakemake.input[0]) as f:  # noqa: F821
    point = yaml.safe_load(f)
result = run_point(point["config"])
pd.DataFrame([outcome_row(point, result)]).to_csv(snakemake.output[0], index=False)  # noqa: F821
