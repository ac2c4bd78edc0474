"""A case's ladder table (observed and fitted orders, summary) and its accuracy-vs-cost
figures, from made-up rows."""

import math

import pandas as pd
import pytest

from jetsph.plotting.cost import cost_accuracy_figure, cost_accuracy_summary
from jetsph.verify.ladder import fitted_order, ladder_summary, ladder_table


def rows(errors: dict[int, float], passed=("", True, True)) -> pd.DataFrame:
    n = sorted(errors, reverse=True)  # out of order on purpose
    return pd.DataFrame(
        {
            "case": "demo", "resolution": n, "particles": [r * r for r in n],
            "steps": [10 * r for r in n], "wall_time_s": [r**3 / 1e3 for r in n],
            "particle_steps": [10 * r**3 for r in n], "cpu_time_s": [r**3 / 9e2 for r in n],
            "metric": "relative error", "error": [errors[r] for r in n],
            "tolerance": 0.02, "passed": list(passed)[::-1][: len(n)],
        }
    )  # fmt: skip


def test_orders_of_a_second_order_ladder():
    table = ladder_table(rows({10: 0.04, 20: 0.01, 40: 0.0025}))
    assert list(table["resolution"]) == [10, 20, 40]
    assert math.isnan(table["observed_order"][0])
    assert table["observed_order"][1:].tolist() == pytest.approx([2.0, 2.0])
    assert fitted_order(table) == pytest.approx(2.0)
    assert list(table.columns[:5]) == ["case", "resolution", "particles", "steps", "wall_time_s"]


def test_zero_error_and_single_rung_have_no_order():
    table = ladder_table(rows({10: 0.0, 20: 0.0}, passed=(True, True)))
    assert table["observed_order"].isna().all()
    assert math.isnan(fitted_order(table))
    assert math.isnan(fitted_order(ladder_table(rows({10: 0.1}, passed=(True,)))))


def test_summary_reads_verdicts_back_from_csv(tmp_path):
    path = tmp_path / "demo.csv"
    ladder_table(rows({10: 0.04, 20: 0.03, 40: 0.01}, passed=("", False, True))).to_csv(path)
    read = pd.read_csv(path)
    assert ladder_table(read)["passed"].tolist() == ["", False, True]
    ones = read.assign(passed=[math.nan, 1.0, 1.0])  # True beside blanks reads back as 1.0
    assert ladder_table(ones)["passed"].tolist() == ["", True, True]
    s = ladder_summary(read)
    assert s["finest_resolution"] == 40 and s["finest_verdict"] == "pass"
    assert s["failed_rungs"] == 1 and s["rungs"] == 3 and s["resolutions"] == "10 20 40"
    assert s["particle_steps"] == 10 * (10**3 + 20**3 + 40**3)


def test_figures_are_written(tmp_path):
    table = ladder_table(rows({10: 0.04, 20: 0.01, 40: 0.0}))
    png, pdf = cost_accuracy_figure(table, tmp_path / "case", order=fitted_order(table))
    assert png.stat().st_size > 0 and pdf.stat().st_size > 0
    png, pdf = cost_accuracy_summary({"a": table, "b": table}, tmp_path / "summary")
    assert png.stat().st_size > 0 and pdf.stat().st_size > 0
