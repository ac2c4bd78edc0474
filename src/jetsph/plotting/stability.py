"""The stability map's heat map: one cell per point of two knobs, coloured by outcome."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.colors import ListedColormap

from .figures import _figure, save_figure

# Outcome -> colour: stable green, the solver's detections warm, the audit's (silent) grey.
OUTCOME_COLOURS = {
    "stable": "#4daf4a",
    "mach_exceeded": "#ff7f00",
    "density_runaway": "#e41a1c",
    "left_domain": "#984ea3",
    "not_finite": "#377eb8",
}
SILENT_COLOUR = "#555555"


def _order(values: pd.Series) -> list:
    """Knob values in their natural order: numbers ascending, names as first met."""
    unique = list(dict.fromkeys(values))
    try:
        return sorted(unique, key=float)
    except (TypeError, ValueError):
        return unique


def stability_map_figure(table: pd.DataFrame, base: str | os.PathLike[str]) -> tuple[Path, Path]:
    """One map (rows of one `map`: x_knob, x_value, y_knob, y_value, outcome, step,
    budget_steps): a cell per point coloured by outcome and annotated with the step of the
    failure (or 'ok' and the steps run)."""
    xs, ys = _order(table["x_value"].astype(str)), _order(table["y_value"].astype(str))
    kinds = list(dict.fromkeys([*OUTCOME_COLOURS, *sorted(set(table["outcome"]))]))
    colours = [OUTCOME_COLOURS.get(k, SILENT_COLOUR) for k in kinds]
    grid = np.full((len(ys), len(xs)), np.nan)
    fig, (ax,) = _figure(height=max(2.6, 0.55 * len(ys) + 1.6))
    for row in table.to_dict("records"):
        i, j = ys.index(str(row["y_value"])), xs.index(str(row["x_value"]))
        grid[i, j] = kinds.index(row["outcome"])
        text = "ok" if row["outcome"] == "stable" else row["outcome"].replace("_", "\n")
        ax.text(j, i, f"{text}\n{int(row['step'])} steps", ha="center", va="center",
                fontsize=6.5, color="white" if row["outcome"] != "stable" else "black")  # fmt: skip
    ax.imshow(grid, cmap=ListedColormap(colours), vmin=-0.5, vmax=len(kinds) - 0.5,
              origin="lower", aspect="auto")  # fmt: skip
    ax.set_xticks(range(len(xs)), xs)
    ax.set_yticks(range(len(ys)), ys)
    first = table.iloc[0]
    ax.set_xlabel(first["x_knob"])
    ax.set_ylabel(first["y_knob"])
    budget = int(table["budget_steps"].max())
    ax.set_title(f"{first['map']} ({first['scene']}): outcome within {budget} steps or"
                 f" {float(table['budget_time'].max()):g} s", fontsize=9)  # fmt: skip
    return save_figure(fig, base)
