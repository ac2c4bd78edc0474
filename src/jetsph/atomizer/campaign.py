"""The paper campaign's runs, from the case table (cases.yaml) and the campaign's config block
(config/config.yaml, campaigns.paper): which case runs at which spacing, the full run config
of each, and what the analysis of a run needs (probe pairs on both interfaces, the Dimotakis
inputs, the viscosity band of Fig. 17, the paper's figure numbers and reference values).

Plain functions over dicts (no Snakemake here): the workflow's rules call them, tests too.

Where a user adds a case: an entry under ``campaigns.paper.atomizer_cases`` in
config/config.yaml (the form of a cases.yaml entry) adds a case, or, under a name the table
has, is merged over that case key by key. The shipped cases A-E live in cases.yaml.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from typing import Any

from ..config import ConfigError, overlay
from .cases import WALL_LAYERS, Case, cases, check_table, load_table

# The campaign's scales (config/schema.yaml) and the case table's scale each runs at.
TABLE_SCALES = {"smoke": "smoke", "demo": "demo", "full": "paper"}
SPACING_CHOICES = ("coarsest", "all")
# The paper's pairs (Figs. 8-10): P10 with the probes 0.5, 1.0 and 1.5 mm downstream.
DEFAULT_PAIRS = (("P10", "P15"), ("P10", "P20"), ("P10", "P25"))
LOWER = "_low"  # the probes on y = -D_l/2 (cases.probes_block)
# A run's figures and the paper figure each answers unless the case's `figures` says
# otherwise: liquid snapshot (Figs. 6, 11, 14), probe signals and CSD (Figs. 8-10, 13, 15,
# 16), shear-rate and viscosity close-up of a Cross liquid (Fig. 12).
DEFAULT_FIGURES = {"liquid": 6, "csd": 8}
CROSS_FIGURES = {"closeup": 12}
FIGURE_KINDS = ("liquid", "csd", "closeup", "series")
VISCOSITY_RANGE = (0.0, 6.0e-3)  # the paper's mean viscosity over 0 < x < 6 mm (Fig. 17)


def campaign_table(block: Mapping[str, Any], table: Mapping | None = None) -> dict:
    """The case table with the campaign's own `cases` merged over it (a new name adds a case,
    a known one is overlaid key by key), checked (cases.check_table)."""
    table = copy.deepcopy(dict(table or load_table()))
    for name, entry in (block.get("atomizer_cases") or {}).items():
        known = table["cases"].get(name, {})
        table["cases"][name] = overlay(known, entry)
    for name in block.get("skip") or ():
        if name not in table["cases"]:
            raise ConfigError(
                f"campaigns.paper.skip: {name!r} is not a case;"
                f" allowed: {', '.join(table['cases'])}"
            )
    check_table(table, source="campaigns.paper.atomizer_cases")
    return table


def resolution(spacing: float) -> int:
    """A run's name on disk: its spacing in whole micrometres (n50 is 50 um)."""
    um = spacing * 1e6
    if not math.isclose(um, round(um), rel_tol=1e-9) or round(um) < 1:
        raise ConfigError(
            f"spacing {spacing:g} m is not a whole number of micrometres (runs are named by it);"
            " allowed: spacings x the scale's spacing_factor in whole um"
        )
    return int(round(um))


def campaign_runs(block: Mapping[str, Any], scale: str, table: Mapping) -> list[Case]:
    """Every run of the campaign at `scale` (smoke, demo, full), in table order: each case
    not in `skip` at its coarsest spacing, and with spacings = all at each of its spacings."""
    if scale not in TABLE_SCALES:
        raise ConfigError(f"scale: {scale!r}; allowed: {', '.join(TABLE_SCALES)}")
    choice = (block.get("spacings") or {}).get(scale, "coarsest")
    if choice not in SPACING_CHOICES:
        raise ConfigError(
            f"campaigns.paper.spacings.{scale}: {choice!r}; allowed: {', '.join(SPACING_CHOICES)}"
        )
    skip = set(block.get("skip") or ())
    runs = []
    for name in table["cases"]:
        if name not in skip:
            runs += cases(name, TABLE_SCALES[scale], table, coarsest_only=choice == "coarsest")
    for run in runs:
        resolution(run.spacing)
    return runs


def run_config(run: Case, directory: str, overrides: Mapping | None, threads: int) -> dict:
    """The raw run config of `run` (validate with the scene schemas): the case's config with
    output in `directory`, the campaign's `set` blocks merged over it and the threads set."""
    return overlay(
        run.config(directory),
        overrides or {},
        {"output": {"directory": directory}, "run": {"threads": threads}},
    )


def is_cross(run: Case) -> bool:
    """The liquid is shear-thinning (Cross, Eq. 1): the run writes shear rate and viscosity."""
    return "cross" in run.liquid


def probe_pairs(run: Case) -> list[tuple[str, str]]:
    """The case's pairs (`probe_pairs` of the case, else of the table, else the paper's) on
    the upper interface, then the same pairs on the lower one."""
    pairs = run.entry.get("probe_pairs") or run.table.get("probe_pairs") or DEFAULT_PAIRS
    upper = [(str(a), str(b)) for a, b in pairs]
    return upper + [(a + LOWER, b + LOWER) for a, b in upper]


def pairs_argument(pairs: Sequence[tuple[str, str]]) -> str:
    """The --pairs argument of `jetsph analyse spectra|delays`: 'P10:P15,P10:P20'."""
    return ",".join(f"{a}:{b}" for a, b in pairs)


def dimotakis_inputs(run: Case) -> tuple[float, float, float, float]:
    """(rho_l, U_l, rho_g, U_g) of Eq. 17 (`jetsph analyse delays --dimotakis`)."""
    e = run.entry
    return (run.liquid["density"], e["liquid_velocity"], e["gas_density"], e["gas_velocity"])


def figures(run: Case) -> dict[str, int]:
    """kind -> the paper figure a run's figure answers (DEFAULT_FIGURES, CROSS_FIGURES for a
    Cross liquid, overridden or extended by the case's `figures`, e.g. series: 18)."""
    found = {**DEFAULT_FIGURES, **(CROSS_FIGURES if is_cross(run) else {})}
    found.update({k: int(v) for k, v in (run.entry.get("figures") or {}).items()})
    unknown = sorted(set(found) - set(FIGURE_KINDS))
    if unknown:
        raise ConfigError(
            f"cases.{run.name}.figures: {unknown}; allowed: {', '.join(FIGURE_KINDS)}"
        )
    return found


def viscosity_band(run: Case) -> dict[str, float]:
    """The band of Fig. 17's profile: the liquid jet |y| < D_l / 2 over 0 < x < 6 mm (or to
    the outlet where the cavity is shorter)."""
    g = run.geometry
    return {
        "half_width": 0.5 * g.liquid_diameter,
        "x_lo": VISCOSITY_RANGE[0],
        "x_hi": min(VISCOSITY_RANGE[1], g.x_out),
    }


# The walltime a cluster job asks for: the run's steps (Case.estimate) times the step of one
# rank in the halo model (parallel/model.py, docs/parallel.md; support WALL_LAYERS = 3
# spacings, the kernel's) with c_p = 1 / the table's
# measured `speed` and a copy at COPY_COST particle-steps (docs/parallel.md: c_h / c_p is
# 1.4-2.1 in the two-rank fits), the threads of a rank taken as sharing its work evenly,
# times a margin, plus the start-up (numba compilation, the layout).
COPY_COST = 2.0
BYTES_PER_COPY = 8 * 30  # 30 float64 per copy and step (bench_mpi's fit)
WALLTIME_MARGIN = 1.5
STARTUP_MINUTES = 10


def walltime_minutes(run: Case, end: float, ranks: int, threads: int) -> int:
    """Minutes of a run's cluster job (see COPY_COST): ranks > 1 pay the halo."""
    from ..parallel.model import HaloModel

    particles, _, steps, _ = run.estimate(end)
    compute = 1.0 / run.table["speed"]
    model = HaloModel(support_spacings=WALL_LAYERS, compute_s=compute,
                      copy_s=COPY_COST * compute, bytes_per_copy=BYTES_PER_COPY)  # fmt: skip
    step = compute * particles if ranks == 1 else model.step(particles, ranks)["step_s"]
    seconds = steps * step / threads
    return math.ceil(WALLTIME_MARGIN * seconds / 60.0) + STARTUP_MINUTES
