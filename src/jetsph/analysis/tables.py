"""The paper's Table 3 (measured and computed frequencies) and CSV output."""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from ..io import atomic_write_text

__all__ = ["table3", "write_csv"]

logger = logging.getLogger(__name__)

Frequencies = Mapping[str, float | None]


def _deviation(value: float, reference: float) -> float:
    """100 (value - reference) / reference, NaN where either is missing."""
    return 100.0 * (value - reference) / reference if reference else math.nan


def table3(
    simulated: Frequencies,
    experiment: Frequencies,
    *,
    corrected: Frequencies | None = None,
    correction: bool = True,
    factor: float = 2.0,
) -> pd.DataFrame:
    """Table 3 of the paper, one row per case (``.T`` gives the paper's layout).

    Columns: simulated, corrected, experiment [Hz], deviation and deviation_corrected
    [%] = 100 (f - f_exp) / f_exp. The corrected frequency accounts for the 2D flapping
    (alternating) KH mode, which halves the frequency of the 3D pulsating mode ("Results
    and discussion"): it is ``corrected[case]`` where given (the paper reports the first
    harmonic for cases B and C, 1486 and 1991 Hz) and ``factor`` x simulated otherwise.
    With ``correction=False`` the corrected columns are left out. Cases are listed in the
    order they first appear in ``simulated`` then ``experiment``; missing values are NaN.
    """
    if corrected and not correction:
        raise ValueError("corrected frequencies were given but the correction is off")
    cases = list(dict.fromkeys([*simulated, *experiment, *(corrected or {})]))

    def value(table: Frequencies, case: str) -> float:
        found = table.get(case)
        return math.nan if found is None else float(found)

    rows = []
    for case in cases:
        sim, exp = value(simulated, case), value(experiment, case)
        row = {"case": case, "simulated": sim}
        if correction:
            given = value(corrected or {}, case)
            row["corrected"] = given if not math.isnan(given) else factor * sim
        row["experiment"] = exp
        row["deviation"] = _deviation(sim, exp)
        if correction:
            row["deviation_corrected"] = _deviation(row["corrected"], exp)
        rows.append(row)
    return pd.DataFrame(rows).set_index("case")


def write_csv(table: pd.DataFrame, path: str | os.PathLike[str]) -> Path:
    """Write ``table`` (with its index) to ``path`` as CSV, atomically."""
    path = Path(path)
    atomic_write_text(path, table.to_csv())
    logger.info("wrote %s", path)
    return path
