"""The paper campaign's figures over runs: the viscosity of every Cross run against x (the
paper's Fig. 17: D and both resolutions of E) and the accuracy-versus-cost chart of the
paper's observables (f0 and the mean convective velocity of each run against its cost:
particle-steps, deterministic, and CPU seconds; wall time written beside each point; the
paper's value of each case dashed)."""

from pathlib import Path

import pandas as pd
from common import log_to
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from jetsph.plotting import profile_figure, save_figure

log = log_to(snakemake)  # noqa: F821 (the object Snakemake gives a script)
sm = snakemake  # noqa: F821

profiles = {}
for (case, resolution), path in zip(sm.params.cross_runs, sm.input.profiles, strict=True):
    p = pd.read_csv(path)
    profiles[f"{case}, {resolution} um ({int(p['count'].sum())} samples)"] = (p["x"], p["mean"])
base = Path(sm.output.viscosity).with_suffix("")
if profiles:
    profile_figure(
        profiles,
        base,
        ylabel="viscosity [Pa s]",
        title="liquid in |y| < D_l/2, later half of each run (paper: D 0.122 Pa s)",
    )
else:  # no Cross liquid among the runs: an empty chart that says so
    fig = Figure(figsize=(6.4, 3.6))
    FigureCanvasAgg(fig)
    fig.text(0.5, 0.5, "no run with a Cross liquid", ha="center")
    save_figure(fig, base)

runs = pd.read_csv(sm.input.runs)
fig = Figure(figsize=(10.0, 6.4), layout="constrained")
FigureCanvasAgg(fig)
axes = [[fig.add_subplot(2, 2, 2 * r + c + 1) for c in range(2)] for r in range(2)]
observables = (("f0", "f0 [Hz]"), ("mean_velocity", "mean convective velocity [m/s]"))
costs = (("particle_steps", "particle-steps"), ("cpu_s", "CPU seconds"))
for r, (column, ylabel) in enumerate(observables):
    for c, (cost, xlabel) in enumerate(costs):
        ax = axes[r][c]
        shown = 0
        for k, (case, rows) in enumerate(runs.groupby("case", sort=False)):
            rows = rows.dropna(subset=[column, cost]).sort_values(cost)
            if rows.empty:
                continue
            shown += 1
            ax.semilogx(rows[cost], rows[column], "o-", color=f"C{k}", label=case)
            paper = rows[f"paper_{column}"].dropna()
            if len(paper):  # the paper's value of this case (its 20 or 10 um run)
                ax.axhline(paper.iloc[0], color=f"C{k}", ls="--", lw=0.8)
            for _, row in rows.iterrows():
                ax.annotate(
                    f"{row['spacing_um']} um, {row['wall_s']:.0f} s wall",
                    (row[cost], row[column]),
                    textcoords="offset points",
                    xytext=(4, 4),
                    fontsize=7,
                )
        if shown:
            ax.legend(fontsize=7)
        else:
            ax.text(
                0.5,
                0.5,
                f"no run with a {column} (see the tables)",
                ha="center",
                transform=ax.transAxes,
                fontsize=8,
            )
        ax.set(xlabel=xlabel, ylabel=ylabel)
        ax.grid(True, which="both", alpha=0.3)
fig.suptitle("the paper's observables against the cost of each run", fontsize=10)
save_figure(fig, Path(sm.output.cost).with_suffix(""))
log.info("wrote %s and %s", sm.output.viscosity, sm.output.cost)
