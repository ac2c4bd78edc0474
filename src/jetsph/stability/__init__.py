"""The stability map: where the weakly-compressible multiphase method fails.

A campaign of points (jetsph.stability.spec), each a small liquid/gas scene with some knobs
set (jetsph.stability.knobs), run for a bounded number of steps and classified
(jetsph.stability.runner): stable, or the failure and the detector that caught it.
docs/stability.md has the measured maps and the safe region.
"""

from .knobs import KNOBS, apply_knobs
from .runner import AUDIT, OUTCOME_STABLE, PointResult, run_point
from .spec import Point, campaign_points, check_campaign, point_config

__all__ = [
    "AUDIT",
    "KNOBS",
    "OUTCOME_STABLE",
    "Point",
    "PointResult",
    "apply_knobs",
    "campaign_points",
    "check_campaign",
    "point_config",
    "run_point",
]
