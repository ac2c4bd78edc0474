"""Verification of the open boundaries (docs/numerics.md, "Open boundaries"): the plane
channel of scenes/open_channel.py, fed by the parabolic inflow and drained at a fixed
pressure, run for one flow-through time L/U from the steady state. Measured over the second
half of the run (SAMPLES states), on the fluid of the middle half of the channel:

- profile: relative L2 error of u(y) against plane Poiseuille flow, 6 U eta (1 - eta),
  pooled over the samples (tolerance 2 %);
- pressure drop: -dp/dx from a linear fit of p(x), averaged over the samples, against
  12 mu U / H^2 (tolerance 3 %);
- inflow mass rate: the mass that crossed the inflow line into the fluid over the run
  divided by its duration, against the prescribed rate rho_in U H (tolerance 1 %); the mass
  flux through the middle, sum m u / length of the slab, is reported beside it;
- mass balance: (mass in the domain - its initial value) - (created - removed), relative to
  the mass created (tolerance 0.1 %).

The case's `error` is the largest of the four errors as a fraction of its tolerance, so
that it passes at 1.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..scenes import simulation

SAMPLES = 20
TOLERANCES = {"profile_l2": 0.02, "pressure_drop_error": 0.03, "inflow_rate_error": 0.01,
              "mass_balance_error": 0.001}  # fmt: skip


def open_channel(case_config) -> Callable[[int, Path], dict]:
    def run(resolution: int, directory: Path) -> dict:
        config = case_config("open_channel", resolution, directory)
        sim = simulation(config)
        info = sim.setup.info
        L, G = info["length"], info["pressure_gradient"]
        end = config["time"]["end"]
        sq_err = sq_ref = 0.0
        slopes, fluxes = [], []
        t0 = time.perf_counter()
        sim.initialise()
        sim.checked_or_fail()  # the initial mass of the balance
        for t in np.linspace(0.5 * end, end, SAMPLES):
            sim.advance_to(t)
            s, f = sim.store, sim.fluid
            x, y, u, p, m = (s[k][f] for k in ("x", "y", "u", "p", "m"))
            mid = (x > 0.25 * L) & (x < 0.75 * L)
            exact = sim.setup.exact(x[mid], y[mid], t)
            sq_err += float(np.sum((u[mid] - exact) ** 2))
            sq_ref += float(np.sum(exact**2))
            slopes.append(np.polyfit(x[mid], p[mid], 1)[0])
            fluxes.append(float(np.sum(m[mid] * u[mid])) / (0.5 * L))
        sim.checked_or_fail()
        wall = time.perf_counter() - t0
        balance = sim.mass_balance.summary()
        out = {
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "reynolds": info["reynolds"],
            "profile_l2": float(np.sqrt(sq_err / sq_ref)),
            "pressure_drop_error": abs(-float(np.mean(slopes)) / G - 1.0),
            "pressure_drop_pa": -float(np.mean(slopes)) * L,
            "pressure_drop_exact_pa": G * L,
            "inflow_rate_error": abs(float(sim.open.crossed[0]) / end / info["mass_rate"] - 1.0),
            "channel_rate_error": abs(float(np.mean(fluxes)) / info["mass_rate"] - 1.0),
            "mass_balance_error": abs(float(balance["imbalance"])),
            "created": int(sim.open.ledger["created"]),
            "removed": int(sim.open.ledger["removed"]),
        }  # fmt: skip
        out["error"] = float(max(out[k] / tol for k, tol in TOLERANCES.items()))
        return out

    return run
