"""Run verification cases over their resolution ladders and write one CSV row per run."""

from __future__ import annotations

import csv
import io
import logging
import math
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from ..io import atomic_write_text
from .cases import CASES, numba_threads

log = logging.getLogger(__name__)

LEADING_COLUMNS = ("case", "resolution", "particles", "steps", "wall_time_s", "particle_steps",
                   "cpu_time_s", "metric", "error", "observed_order", "tolerance",
                   "passed")  # fmt: skip


def run_case(name: str, resolution: int, directory: Path | None = None) -> dict:
    """One verification run: the case's measured quantities plus its verdict and its cost:
    wall_time_s (the case's timed loop), particle_steps (particles x steps: deterministic, the
    cost axis of the charts, which a loaded machine cannot reorder) and cpu_time_s (CPU
    seconds of the whole case in this process, all threads: set-up, stepping, measures)."""
    case = CASES[name]
    cpu0 = time.process_time()
    with tempfile.TemporaryDirectory(prefix=f"verify-{name}-") as tmp:
        out = case.run(resolution, Path(directory or tmp))
    out["particle_steps"] = int(out["particles"]) * int(out["steps"])
    out["cpu_time_s"] = time.process_time() - cpu0
    row = {"case": name, "resolution": resolution, "metric": case.metric, **out}
    row["tolerance"] = case.tolerance
    # Below the resolution the tolerance is claimed for, a rung only feeds the convergence.
    claimed = resolution >= case.claimed_from
    within = out["error"] <= case.tolerance and all(out[k] <= v for k, v in case.also)
    row["passed"] = bool(within) if claimed else ""
    verdict = ("pass" if row["passed"] else "FAIL") if claimed else "not claimed"
    log.info(
        "%s at %d: error %.4g (tolerance %g) %s, %d particles, %d steps, %.1f s",
        name, resolution, out["error"], case.tolerance, verdict,
        out["particles"], out["steps"], out["wall_time_s"],
    )  # fmt: skip
    return row


def observed_order(coarse: dict, fine: dict) -> float:
    """Convergence order between two rungs: log(e_coarse / e_fine) / log(n_fine / n_coarse)."""
    if coarse["error"] <= 0 or fine["error"] <= 0:
        return math.nan
    return math.log(coarse["error"] / fine["error"]) / math.log(
        fine["resolution"] / coarse["resolution"]
    )


def check_cases(names: Sequence[str]) -> None:
    """ValueError naming the unknown case names and the allowed ones, if any is unknown."""
    unknown = [name for name in names if name not in CASES]
    if unknown:
        raise ValueError(f"unknown case(s) {', '.join(unknown)}; allowed: {', '.join(CASES)}")


def run_verification(
    cases: Sequence[str] | None,
    ladder: Sequence[int] | None,
    csv_path: Path,
    quick: bool,
    threads: int | None = None,
) -> list[dict]:
    """Run each case at each resolution of its ladder (or `ladder`) and write the CSV,
    on `threads` numba threads (None: each scene's default)."""
    names = list(cases or CASES)
    check_cases(names)
    rows = []
    for name in names:
        case = CASES[name]
        previous = None
        for resolution in ladder or (case.quick if quick else case.ladder):
            with numba_threads(threads):
                row = run_case(name, resolution)
            row["observed_order"] = observed_order(previous, row) if previous else ""
            previous = row
            rows.append(row)
            write_csv(rows, csv_path)  # after each run: a killed ladder keeps what it did
    log.info("verification summary (%s):\n%s", csv_path, summary(rows))
    return rows


def summary(rows: list[dict]) -> str:
    """One line per run: case, resolution, error, observed order, verdict, wall and CPU time."""
    lines = [f"{'case':26s} {'n':>5s} {'error':>10s} {'order':>6s} {'verdict':>11s} {'wall s':>7s}"
             f" {'CPU s':>7s}"]  # fmt: skip
    for r in rows:
        order = f"{r['observed_order']:.2f}" if r["observed_order"] != "" else ""
        verdict = {True: "pass", False: "FAIL", "": "not claimed"}[r["passed"]]
        lines.append(
            f"{r['case']:26s} {r['resolution']:5d} {r['error']:10.3e} {order:>6s} "
            f"{verdict:>11s} {r['wall_time_s']:7.1f} {r['cpu_time_s']:7.1f}"
        )
    return "\n".join(lines)


def write_csv(rows: list[dict], path: Path) -> None:
    columns = list(LEADING_COLUMNS)
    for row in rows:
        columns.extend(k for k in row if k not in columns)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, restval="")
    writer.writeheader()
    writer.writerows(rows)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, buf.getvalue())
