"""A case's resolution ladder as a table: observed orders between rungs, the fitted order
and a one-line summary per case (what the campaign's charts and tables are made of)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .runner import LEADING_COLUMNS, observed_order

__all__ = ["fitted_order", "ladder_summary", "ladder_table"]


def ladder_table(rows: pd.DataFrame) -> pd.DataFrame:
    """The rows of one case sorted by resolution, `observed_order` between consecutive rungs
    (NaN on the coarsest rung and where an error is not positive)."""
    table = rows.sort_values("resolution", kind="stable").reset_index(drop=True)
    orders = [math.nan]
    records = table.to_dict("records")
    for coarse, fine in zip(records, records[1:], strict=False):
        orders.append(observed_order(coarse, fine))
    table["observed_order"] = orders
    table["passed"] = pd.Series([_passed(p) for p in table["passed"]], dtype=object)
    leading = [c for c in LEADING_COLUMNS if c in table.columns]
    return table[leading + [c for c in table.columns if c not in leading]]


def fitted_order(table: pd.DataFrame) -> float:
    """Least-squares slope of -log(error) against log(resolution) over the rungs with a
    positive error: the convergence order of the whole ladder (NaN below two rungs)."""
    good = table[table["error"] > 0]
    if good["resolution"].nunique() < 2:
        return math.nan
    slope = np.polyfit(np.log(good["resolution"]), np.log(good["error"]), 1)[0]
    return float(-slope)


def _passed(value) -> bool | str:
    """A `passed` cell as read back from CSV (True/False, 1.0/0.0 beside blanks, "True")
    as the runner writes it: True, False or "" (below the resolution that is claimed)."""
    if isinstance(value, str):
        return {"True": True, "False": False}.get(value, "")
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    return bool(value)


def _verdict(passed) -> str:
    return {True: "pass", False: "FAIL"}.get(_passed(passed), "not claimed")


def ladder_summary(table: pd.DataFrame) -> dict:
    """One case: its finest rung's error and verdict, the fitted order, the total cost (wall,
    particle-steps, CPU)."""
    finest = table.sort_values("resolution").iloc[-1]
    return {
        "case": finest["case"],
        "metric": finest["metric"],
        "rungs": len(table),
        "resolutions": " ".join(str(int(n)) for n in sorted(table["resolution"])),
        "finest_resolution": int(finest["resolution"]),
        "finest_error": float(finest["error"]),
        "tolerance": float(finest["tolerance"]),
        "finest_verdict": _verdict(finest["passed"]),
        "fitted_order": fitted_order(table),
        "failed_rungs": int(sum(_verdict(p) == "FAIL" for p in table["passed"])),
        "wall_time_s": float(table["wall_time_s"].sum()),
        "particle_steps": int(table["particle_steps"].sum()),
        "cpu_time_s": float(table["cpu_time_s"].sum()),
    }
