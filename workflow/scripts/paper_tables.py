"""The paper campaign's tables, ours beside the paper's: Table 2 (derived numbers), Table 3
(f0, x2 corrected, experiment, deviations, the paper's own simulated values), the convective
velocities beside the Dimotakis velocity, the mean viscosity of a Cross liquid over
0 < x < 6 mm, the convergence of the cases run at two spacings and the runs with their costs;
one CSV each and all of them in one HTML page for the report."""

import json
import math
from pathlib import Path

import h5py
import pandas as pd
from common import log_to

from jetsph.analysis.compressibility import phase_compressibility
from jetsph.analysis.tables import table3
from jetsph.atomizer import campaign
from jetsph.atomizer.cases import info_rows
from jetsph.io.checkpoints import latest_checkpoint

log = log_to(snakemake)  # noqa: F821 (the object Snakemake gives a script)
sm = snakemake  # noqa: F821
block, scale = dict(sm.params.block), sm.params.scale
table = campaign.campaign_table(block)
runs = {
    (r.name, str(campaign.resolution(r.spacing))): r
    for r in campaign.campaign_runs(block, scale, table)
}
keys = [tuple(k) for k in sm.params.runs]
analysis = {k: Path(p).parent for k, p in zip(keys, sm.input.spectra, strict=True)}
done = dict(zip(keys, sm.input.done, strict=True))
outputs = dict(zip(keys, sm.params.outputs, strict=True))
cases = list(dict.fromkeys(case for case, _ in keys))
finest = {case: [k for k in keys if k[0] == case][-1] for case in cases}


def deviation(value, reference):
    """100 (value / reference - 1), NaN where either is missing."""
    ok = value is not None and reference and not pd.isna(value)
    return 100.0 * (float(value) / float(reference) - 1.0) if ok else math.nan


def spectra(key):
    return pd.read_csv(analysis[key] / "spectra.csv")


def delays(key):
    return pd.read_csv(analysis[key] / "delays.csv")


def frequency(key):
    """Simulated f0 of a run: the median of the pairs with a clear peak (the paper's CSDs
    of the three pairs "show the same peaks"), the harmonic likewise, and the verdict."""
    s = spectra(key)
    found = s["f0"].dropna()
    f1 = s["f1"].dropna()
    verdict = (
        f"{len(found)} of {len(s)} pairs with a clear peak"
        if len(found)
        else f"no clear peak in any of the {len(s)} pairs"
        f" ({s['reason'].iloc[0].removeprefix('no clear peak: ')})"
    )
    return (
        float(found.median()) if len(found) else None,
        float(f1.median()) if len(f1) else None,
        verdict,
    )


def mean_velocity(key):
    v = delays(key)["velocity"].dropna()
    return float(v.mean()) if len(v) else None


def run_cost(key):
    """Particles, steps, particle-steps (deterministic), wall and CPU seconds of a run, and
    where it stopped if a health check stopped it (failure.txt)."""
    directory = Path(outputs[key])
    last = [latest_checkpoint(directory), *sorted(directory.glob("failure_*.h5"))]
    ends = []
    for path in filter(None, last):
        with h5py.File(path, "r") as f:
            ends.append((int(f.attrs["step"]), float(f.attrs["time"])))
    steps, t_end = max(ends)
    profile = directory / "run_profile.json"
    if profile.is_file():
        particles = int(json.loads(profile.read_text())["particles"])
    else:  # stopped: the count of its last snapshot
        with h5py.File(sorted(directory.glob("snapshot_*.h5"))[-1], "r") as f:
            particles = int(f.attrs["n_particles"])
    measured = dict(
        line.split(" ", 1)
        for line in Path(done[key]).read_text().splitlines()
        if line and not line.startswith("finished")
    )
    failure = directory / "failure.txt"
    stopped = failure.read_text().splitlines()[0] if failure.is_file() else ""
    return {
        "particles": particles,
        "steps": steps,
        "particle_steps": particles * steps,
        "t_end_s": t_end,
        "wall_s": float(measured.get("wall_s", "nan")),
        "cpu_s": float(measured.get("cpu_s", "nan")),
        "continued": measured.get("restarted", "0") != "0",
        "health_stop": stopped,
        **compressibility(key, directory),
    }


def compressibility(key, directory):
    """The liquid's largest density error, its largest 99th percentile in a snapshot and its
    largest Mach number in its own phase, over the snapshots (and the failing state)."""
    snapshots = sorted(directory.glob("snapshot_*.h5")) + sorted(directory.glob("failure_*.h5"))
    liquid = phase_compressibility(snapshots, runs[key].phases())[0]
    return {"liquid_density_error": liquid.largest, "liquid_density_error_p99": liquid.p99,
            "liquid_mach": liquid.mach}  # fmt: skip


# Table 2: derived numbers beside the paper's, per case (the inputs do not depend on dx).
rows = []
for case in cases:
    for quantity, computed, paper in info_rows(runs[finest[case]]):
        rows.append(
            {
                "case": case,
                "quantity": quantity,
                "ours": computed,
                "paper": paper,
                "deviation_%": deviation(computed, paper),
            }
        )
tables = {"table2": pd.DataFrame(rows)}

# Table 3: the finest run of each case.
simulated, experiment, extra = {}, {}, []
for case in cases:
    key = finest[case]
    f0, f1, verdict = frequency(key)
    results = runs[key].entry.get("results", {})
    simulated[case], experiment[case] = f0, results.get("f_exp")
    extra.append(
        {
            "case": case,
            "spacing_um": int(key[1]),
            "f1": f1,
            "verdict": verdict,
            "paper_simulated": results.get("f0"),
            "paper_corrected": results.get("corrected"),
            "deviation_from_paper_simulated_%": deviation(f0, results.get("f0")),
        }
    )
t3 = table3(simulated, experiment).reset_index()
tables["table3"] = t3.merge(pd.DataFrame(extra), on="case")

# Convective velocities: per pair, the paper's delay and velocity of the same spacing.
rows = []
for case in cases:
    key = finest[case]
    d = delays(key)
    results = runs[key].entry.get("results", {})
    n_upper = len(d) // 2
    for k, row in d.iterrows():
        j = k % n_upper if n_upper else 0
        paper_delays, paper_v = results.get("delays") or [], results.get("velocities") or []
        rows.append(
            {
                "case": case,
                "spacing_um": int(key[1]),
                "pair": row["pair"],
                "interface": "upper" if k < n_upper else "lower",
                "probe_spacing_m": row["spacing"],
                "delay_s": row["delay"],
                "velocity": row["velocity"],
                "correlation": row["correlation"],
                "reason": row["reason"],
                "dimotakis": row.get("dimotakis_velocity"),
                "paper_delay_s": paper_delays[j] if j < len(paper_delays) else None,
                "paper_velocity": paper_v[j] if j < len(paper_v) else None,
                "paper_dimotakis": runs[key].entry.get("paper", {}).get("U_D"),
            }
        )
tables["velocities"] = pd.DataFrame(rows)

# Mean viscosity of a Cross liquid over 0 < x < 6 mm (count-weighted over the bins: the
# pooled mean of every liquid sample of the band, as the paper's average of Fig. 17).
rows = []
for path in sm.input.profiles:
    key = next(k for k, d in analysis.items() if Path(path).parent == d)
    p = pd.read_csv(path)
    n = int(p["count"].sum())
    mean = float((p["mean"].fillna(0.0) * p["count"]).sum() / n) if n else None
    results = runs[key].entry.get("results", {})
    rows.append(
        {
            "case": key[0],
            "spacing_um": int(key[1]),
            "mean_viscosity": mean,
            "samples": n,
            "note": ""
            if n
            else "no liquid in the band over 0 < x < 6 mm (the jet has not got there)",
            "paper": results.get("mean_viscosity"),
            "experiment": results.get("mean_viscosity_exp"),
            "deviation_paper_%": deviation(mean, results.get("mean_viscosity")),
            "deviation_experiment_%": deviation(mean, results.get("mean_viscosity_exp")),
        }
    )
tables["viscosity"] = pd.DataFrame(
    rows,
    columns=[
        "case",
        "spacing_um",
        "mean_viscosity",
        "samples",
        "note",
        "paper",
        "experiment",
        "deviation_paper_%",
        "deviation_experiment_%",
    ],
)

# Convergence: each case with two spacings, finest against the next coarser.
frames = []
for case, path in zip(sm.params.multi, sm.input.convergence, strict=True):
    c = pd.read_csv(path)
    c.insert(0, "case", case)
    frames.append(c)
columns = ["case", "quantity", "reference", "other", "relative_difference", "note"]
tables["convergence"] = pd.concat(frames) if frames else pd.DataFrame(columns=columns)

# The runs: cost (particle-steps deterministic, CPU and wall seconds measured) and what the
# recorded time holds: periods of the paper's simulated f0 (or the experiment's half).
rows = []
for key in keys:
    results = runs[key].entry.get("results", {})
    f0, _, verdict = frequency(key)
    cost = run_cost(key)
    reference = results.get("f0") or (0.5 * results["f_exp"] if results.get("f_exp") else None)
    rows.append(
        {
            "case": key[0],
            "spacing_um": int(key[1]),
            **cost,
            "f0": f0,
            "mean_velocity": mean_velocity(key),
            "spectra": verdict,
            "paper_periods_recorded": cost["t_end_s"] * reference if reference else None,
            "paper_f0": results.get("f0"),
            "paper_mean_velocity": (
                sum(results["velocities"]) / len(results["velocities"])
                if results.get("velocities")
                else None
            ),
        }
    )
tables["runs"] = pd.DataFrame(rows)

CAPTIONS = {
    "table2": "Table 2: the derived numbers of each case beside the paper's, deviation in %.",
    "table3": "Table 3: simulated f0 (median of the pairs with a clear peak, finest run), x2 "
    "corrected, experiment, deviations in %, and the paper's own simulated values.",
    "velocities": "Delays and convective velocities per probe pair (both interfaces) beside "
    "the Dimotakis velocity (Eq. 17) and the paper's delays and velocities.",
    "viscosity": "Mean liquid viscosity over 0 < x < 6 mm, |y| < D_l/2, later half of the run "
    "(Pa s), beside the paper (0.122, case D) and the experiment (0.151).",
    "convergence": "The cases at two spacings: relative difference of f0 per pair and of the "
    "viscosity profile (relative L2), finest against the next coarser.",
    "runs": "Every run: particles, steps, particle-steps, wall and CPU seconds, its health stop "
    "if one stopped it (a result: where and why), the liquid's largest density error (and its "
    "99th percentile) and Mach number in its own phase over the snapshots, f0, mean "
    "convective velocity, and the periods of the paper's f0 the run records.",
}
html = [f"<h1>The paper campaign at scale {scale}</h1>"]
for name, frame in tables.items():
    frame.to_csv(sm.output[name], index=False)
    html += [
        f"<h2>{name}</h2>",
        f"<p>{CAPTIONS[name]}</p>",
        frame.to_html(index=False, na_rep="-", float_format=lambda v: f"{v:.4g}"),
    ]
    log.info("%s:\n%s", name, frame.to_string(index=False))
Path(sm.output.html).write_text("\n".join(html) + "\n", encoding="utf-8")
