"""Accuracy against cost: a verification case's error against particle-steps and CPU time
(wall time beside them) over its resolution ladder (log-log, rungs labelled, observed orders
written on the segments), and one summary chart of every case with the error scaled by its
tolerance."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib import colormaps

from .figures import _figure, save_figure

__all__ = ["cost_accuracy_figure", "cost_accuracy_summary", "cost_curve_figure"]

FLOOR = 1e-12  # errors of exactly zero are drawn here (as open markers) on a log axis


def _shown(error: pd.Series) -> np.ndarray:
    return np.where(error > 0, error, FLOOR)


# The cost axes of the accuracy charts: particle-steps first (deterministic: a loaded
# machine cannot put a coarse rung to the right of a finer one), then CPU seconds.
COST_AXES = (("particle_steps", "particle-steps"), ("cpu_time_s", "CPU time [s]"))


def cost_accuracy_figure(
    table: pd.DataFrame, base: str | os.PathLike[str], *, order: float = math.nan
) -> tuple[Path, Path]:
    """One case (rows sorted by resolution, with `observed_order`): error against cost,
    log-log, against particle-steps (top) and CPU seconds (bottom), each rung labelled with its
    resolution and wall time; the tolerance as a dashed line; `order` (the fitted order) in
    the title."""
    fig, axes = _figure(rows=2, height=3.2)
    t = table.sort_values("resolution")
    err = _shown(t["error"])
    zero = t["error"] <= 0
    rows = t.to_dict("records")
    tol = float(t["tolerance"].iloc[0])
    for ax, (column, label) in zip(axes, COST_AXES, strict=True):
        cost = t[column]
        ax.loglog(cost, err, "o-", color="C0")
        if zero.any():
            ax.loglog(cost[zero], err[zero], "o", mfc="white", color="C3",
                      label="error 0 (drawn at 1e-12)")  # fmt: skip
        for c, e, n, wall in zip(cost, err, t["resolution"], t["wall_time_s"], strict=True):
            ax.annotate(f"n = {int(n)}, {wall:.3g} s wall", (c, e), textcoords="offset points",
                        xytext=(5, 5), fontsize=7)  # fmt: skip
        for coarse, fine in zip(rows, rows[1:], strict=False):
            p = fine.get("observed_order")
            if p is None or not np.isfinite(p):
                continue
            x = math.sqrt(coarse[column] * fine[column])
            y = math.sqrt(max(coarse["error"], FLOOR) * max(fine["error"], FLOOR))
            ax.annotate(f"p = {p:.2f}", (x, y), textcoords="offset points", xytext=(-10, -14),
                        fontsize=8, color="C1")  # fmt: skip
        if tol > 0:
            ax.axhline(tol, ls="--", color="0.5", label=f"tolerance {tol:g}")
        ax.set_xlabel(label)
        ax.set_ylabel("error")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    fitted = f"fitted order {order:.2f}" if np.isfinite(order) else "no fitted order"
    axes[0].set_title(f"{t['case'].iloc[0]}: {fitted}", fontsize=10)
    axes[1].text(0.01, 0.01, str(t["metric"].iloc[0]), transform=axes[1].transAxes,
                 fontsize=7, color="0.3")  # fmt: skip
    return save_figure(fig, base)


def cost_accuracy_summary(
    tables: Mapping[str, pd.DataFrame], base: str | os.PathLike[str]
) -> tuple[Path, Path]:
    """Every case on one chart: error / tolerance against particle-steps (log-log; the
    deterministic cost), one line per case over its ladder; below 1 the case meets its
    tolerance. Rungs with an error of zero cannot sit on a log axis: they are listed under
    the chart instead."""
    fig, (ax,) = _figure(height=4.2)
    fig.set_figwidth(8.4)
    colours = colormaps["tab20"]
    exact = []
    for i, (case, table) in enumerate(tables.items()):
        t = table.sort_values("resolution")
        exact += [f"{case} (n = {int(n)})" for n in t["resolution"][t["error"] <= 0]]
        t = t[t["error"] > 0]
        tol = t["tolerance"].where(t["tolerance"] > 0, 1.0)  # tolerance 0: the raw error
        ax.loglog(t["particle_steps"], t["error"] / tol, marker="osD^v<>ph*X"[i % 11], ls="-",
                  color=colours(i % 20), label=case)  # fmt: skip
    ax.axhline(1.0, ls="--", color="0.4")
    ax.set_xlabel("particle-steps" + ("\nerror 0: " + ", ".join(exact) if exact else ""))
    ax.set_ylabel("error / tolerance")
    ax.set_title("verification: accuracy against cost over each resolution ladder", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return save_figure(fig, base)


def cost_curve_figure(rows: list[Mapping], base: str | os.PathLike[str]) -> tuple[Path, Path]:
    """Cost per particle-step against the particle count (log x), one line per scene: flat
    is what cell-sorted neighbour passes promise."""
    fig, (ax,) = _figure()
    for k, scene in enumerate(dict.fromkeys(r["scene"] for r in rows)):
        mine = sorted((r for r in rows if r["scene"] == scene), key=lambda r: r["particles"])
        ax.semilogx([r["particles"] for r in mine], [r["us_per_particle_step"] for r in mine],
                    "o-", color=f"C{k}", label=scene)  # fmt: skip
    ax.set_xlabel("particles")
    ax.set_ylabel("wall time per particle-step [us], one thread")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return save_figure(fig, base)
