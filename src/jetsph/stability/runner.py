"""One point of the stability map: a bounded run and its outcome.

A point is *stable* when its run reaches its budget (time.max_steps steps or time.end,
whichever comes first) with

- no health failure of the solver (jetsph.health: non-finite state, a particle through a
  wall, density beyond run.max_density_deviation, Mach number beyond run.max_mach),
  checked at every step (run.check_interval), and
- a clean audit: every `audit_interval` steps the runner measures the run itself (AUDIT:
  Mach number, kinetic energy against what the scene can release, particles torn out of
  their phase), so that a failure the solver misses shows up in the map as `silent_<kind>`
  instead of as stable.

The audit is the witness that the solver's detectors cover what the map finds: the first
runs of the map passed the health check at Mach numbers up to 0.86 (low sound speed, low
Weber number), for which the solver now has its Mach detector (docs/stability.md).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pandas as pd

from ..config.schema import RUN_SCHEMA
from ..driver import Simulation
from ..health import SimulationError
from ..particles import FLUID
from ..scenes import simulation

log = logging.getLogger(__name__)

#: What the map counts as a failure, measured by the runner itself (the solver's defaults
#: must be as strict, so that the solver stops such a run first).
AUDIT = {
    # max |u_a| / c_a over the fluid: past the weakly-compressible range (run.max_mach)
    "mach": RUN_SCHEMA["properties"]["run"]["properties"]["max_mach"]["default"],
    # kinetic energy over its largest admissible value (see energy_bound)
    "energy": 1.0,
    # share of a phase's particles with no particle of their own phase within the kernel
    # support: single particles torn out of their phase (an interface that disintegrates)
    "isolated": 0.01,
}
OUTCOME_STABLE = "stable"


@dataclass
class PointResult:
    """What one point gave: outcome (stable, a health code's name, or silent_<kind>),
    detected_by (solver, audit or empty), the step and time of the failure (or of the end),
    the diagnosis and the audit's measures at the end."""

    outcome: str
    detected_by: str
    step: int
    time: float
    budget_steps: int
    budget_time: float
    diagnosis: str
    max_mach: float
    energy: float
    isolated: float
    particles: int
    wall_time_s: float

    def row(self) -> dict[str, Any]:
        return asdict(self)


def mach_number(sim: Simulation) -> float:
    """max |u_a| / c_a over the fluid particles (c_a the sound speed of a's phase)."""
    s = sim.store
    f = s["kind"] == FLUID
    c = sim.phases.sound_speed[s["phase"][f]]
    return float(np.max(np.hypot(s["u"][f], s["v"][f]) / c, initial=0.0))


def kinetic_energy(sim: Simulation) -> float:
    s = sim.store
    f = s["kind"] == FLUID
    return 0.5 * float(np.sum(s["m"][f] * (s["u"][f] ** 2 + s["v"][f] ** 2)))


def isolated_share(sim: Simulation) -> float:
    """The largest share, over the phases, of fluid particles without a neighbour of their own
    phase in the kernel support (the neighbour lists of the last step)."""
    s, ns = sim.store, sim.stepper.search
    n = min(ns.n, s.n)
    nbr, count = ns.nbr[:n], ns.nbr_count[:n]
    phase, fluid = s["phase"][:n], s["kind"][:n] == FLUID
    listed = np.arange(nbr.shape[1])[None, :] < count[:, None]
    nbr = np.where(listed, nbr, np.arange(n)[:, None])  # unused slots: the particle itself
    own = (phase[nbr] == phase[:, None]) & (nbr != np.arange(n)[:, None])
    alone = fluid & ~own.any(axis=1)
    shares = [alone[phase == p].sum() / max(1, (fluid & (phase == p)).sum()) for p in
              np.unique(phase[fluid])]  # fmt: skip
    return float(max(shares, default=0.0))


def energy_bound(sim: Simulation) -> float:
    """The largest kinetic energy the run may reach without a numerical source: its initial
    kinetic energy plus the surface energy it could release (sigma times the perimeter of the
    box per pair, an upper bound for a 2D interface that shrinks) plus the work gravity can
    do on the fluid over the box height, the sum doubled for the exchange with the
    compressive energy of the artificial equation of state."""
    s, d = sim.store, sim.setup.domain
    f = s["kind"] == FLUID
    size = np.asarray(d.hi) - np.asarray(d.lo)
    surface = sum(pair.coefficient for pair in sim.config.physics.surface_tension)
    surface *= 2.0 * float(size.sum()) * 2.0  # two interfaces per box in the layer scenes
    g = float(np.hypot(*sim.config.physics.body_force))
    gravity = g * float(np.sum(s["m"][f])) * float(size[1])
    return 2.0 * (kinetic_energy(sim) + surface + gravity)


def audit(sim: Simulation, energy_scale: float) -> dict[str, float]:
    """The audit's measures (compared with AUDIT): Mach number, kinetic energy over its
    bound, share of isolated particles."""
    return {
        "mach": mach_number(sim),
        "energy": kinetic_energy(sim) / energy_scale,
        "isolated": isolated_share(sim),
    }


def run_point(config: dict, audit_interval: int = 200) -> PointResult:
    """Run `config` (validated, with time.max_steps as the step budget) and classify it."""
    budget_steps = int(config["time"].get("max_steps", 0)) or math.inf
    end = float(config["time"]["end"])
    wall0 = time.perf_counter()
    sim = simulation(config)
    sim.initialise()
    bound = max(energy_bound(sim), 1e-300)
    outcome, by, diagnosis = OUTCOME_STABLE, "", ""
    try:
        sim.checked_or_fail()
        while sim.t < end and sim.step < budget_steps:
            sim.advance_to(end, min(audit_interval, budget_steps - sim.step))
            measures = audit(sim, bound)
            silent = [k for k, v in measures.items() if v > AUDIT[k]]
            if silent:
                outcome, by = f"silent_{silent[0]}", "audit"
                diagnosis = "audit: " + ", ".join(f"{k} {v:.3g}" for k, v in measures.items())
                break
    except SimulationError as failure:
        outcome, by, diagnosis = failure.kind, "solver", str(failure)
    result = PointResult(
        outcome=outcome, detected_by=by, step=sim.step, time=sim.t,
        budget_steps=int(budget_steps) if math.isfinite(budget_steps) else 0, budget_time=end,
        diagnosis=diagnosis, **{f"max_{k}" if k == "mach" else k: v for k, v in
                                audit(sim, bound).items()},
        particles=sim.n_fluid,
        wall_time_s=time.perf_counter() - wall0,
    )  # fmt: skip
    log.info("point %s: %s at step %d, t = %.4g s", config.get("name"), outcome, sim.step, sim.t)
    return result


def outcome_row(point: dict, result: PointResult) -> dict[str, Any]:
    """One row of the map's table: the point (map, base scene, the two knobs and their
    values, every knob setting) and its result."""
    x, y = point["x"], point["y"]
    return {
        "map": point["map"], "point": point["point"], "scene": point["base"]["scene"],
        "x_knob": x, "x_value": point["settings"][x], "y_knob": y,
        "y_value": point["settings"][y],
        "settings": ";".join(f"{k}={v}" for k, v in point["settings"].items()),
        **result.row(),
    }  # fmt: skip


def outcome_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Points per map and outcome (and what detected them)."""
    return table.groupby(["map", "outcome", "detected_by"], dropna=False).size().unstack(0)
