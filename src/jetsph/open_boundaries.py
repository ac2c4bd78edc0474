"""Open boundaries: inflow and outflow buffers (Tafuni, Dominguez, Vacondio & Crespo 2018,
CMAME 341; the buffer idea of Federico et al. 2012, Eur. J. Mech. B 34; see
docs/numerics.md, "Open boundaries").

Each boundary is a straight line with a buffer of particles outside it (models.InflowBuffer,
models.OutflowBuffer). Two stages:
- `boundaries`, before the neighbour stage (so that a particle created or removed here
  migrates in the step it is made): inflow particles that crossed their line become fluid,
  fluid that flowed back into an inflow is removed; fluid that crossed an outflow line
  (or its extension by a depth beyond its ends) becomes an outflow particle (and back),
  outflow particles past the buffer's end are removed; then each inflow row whose last
  particle has moved a spacing on gets a new one at the upstream end. Idempotent: run
  twice at one time it changes nothing, so the evaluation of a restart leaves the state
  as it was.
- `buffers`, after the density stage: the buffer particles' pressure and velocity from the
  fluid at their ghost points (kernels/open_boundaries.py).

Particles are created in a fixed order (inflows by index, rows in order) from state that
every rank holds alike (the position of each row's last particle, advanced with the same
arithmetic as the drift), and take the ids next_id + k: every rank allocates the same ids
and keeps the particles in its box, so ids and results do not depend on the rank count.
"""

from __future__ import annotations

import csv
import logging
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from .io import atomic_write_text
from .kernels.open_boundaries import (
    INFLOW,
    OUTFLOW,
    OUTFLOW_ONLY,
    buffer_pass,
    life_cycle_candidates,
)
from .models import InflowBuffer, Model, OpenBoundary, ramp_factor
from .parallel.deep_halo import DeepHalo, DeepZone
from .particles import (
    BUFFER,
    FLUID,
    FLUID_STATE,
    MOVES,
    GlobalIds,
    ParticleStore,
    buffer_mask,
    free_fluid_mask,
)

log = logging.getLogger(__name__)

# A buffer particle carries fluid state (fluid and walls see it) and moves with its own
# velocity, which the force pass does not change.
BUFFER_KIND = FLUID_STATE | MOVES | BUFFER


def ghost_halo(models: Sequence[Model], support: float) -> DeepHalo | None:
    """Where the buffers' ghost points read (None without open boundaries): a buffer
    particle up to a depth D outside its line (or beyond the ends of an outflow's, by D)
    reads the fluid within a support of its ghost point, up to D inside, so the fluid up to
    D + support inside the line, and up to support + 2 D from the particle. Those particles
    are copied to the ranks within that reach (parallel/deep_halo.py); a spacing of margin
    covers the buffer particles not yet removed, a little past D."""
    bounds = [m for m in models if isinstance(m, OpenBoundary)]
    if not bounds:
        return None
    zones, reach = [], support
    for m in bounds:
        margin = m.spacing
        far = m.depth + support + margin
        zones.append(DeepZone(m.origin, m.normal, -(support + margin), far, -far, m.width + far))
        reach = max(reach, support + 2.0 * m.depth + margin)
    return DeepHalo(reach, tuple(zones))


def profile_shape(profile: str, eta: np.ndarray, exponent: float = 7.0) -> np.ndarray:
    """u / U of an inflow profile of mean U over eta = s / width in [0, 1] (walls at both
    ends): parabolic 6 eta (1 - eta); power_law (n+1)/n (1 - |2 eta - 1|)^(1/n), the
    turbulent mean profile of a plane channel (n = 7: the 1/7 law, Schlichting & Gersten
    2017, Sec. 17.2), whose mean over the width is 1; uniform 1."""
    eta = np.asarray(eta, dtype=float)
    if profile == "parabolic":
        return 6.0 * eta * (1.0 - eta)
    if profile == "power_law":
        return (exponent + 1.0) / exponent * (1.0 - np.abs(2.0 * eta - 1.0)) ** (1.0 / exponent)
    if profile == "uniform":
        return np.ones_like(eta)
    raise ValueError(f"unknown inflow profile {profile!r}")


def rows(model: OpenBoundary) -> np.ndarray:
    """Lateral positions s_j = (j + 1/2) dx of the rows of a boundary's buffer."""
    n = max(1, int(round(model.width / model.spacing)))
    return (np.arange(n) + 0.5) * model.spacing


def row_speeds(model: InflowBuffer) -> np.ndarray:
    """Speed of each inflow row: the profile at the rows, scaled so that the mass created
    per unit time, mass * sum_j u_j / dx, is exactly model.mass_rate."""
    shape = profile_shape(model.profile, rows(model) / model.width, model.exponent)
    return shape * (model.mass_rate * model.spacing / (model.mass * shape.sum()))


def buffer_lattice(model: OpenBoundary) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions (x, y) and row index of a full buffer: rows s_j, layers at depths
    (l + 1/2) dx outside the line, l = 0 .. depth/dx - 1 (the initial buffer of a scene)."""
    s = rows(model)
    layers = max(1, int(round(model.depth / model.spacing)))
    depth = (np.arange(layers) + 0.5) * model.spacing
    S, D = np.meshgrid(s, depth)
    (ox, oy), (nx, ny), (tx, ty) = model.origin, model.normal, model.tangent
    x = ox + S.ravel() * tx - D.ravel() * nx
    y = oy + S.ravel() * ty - D.ravel() * ny
    return x, y, np.tile(np.arange(s.size), layers)


def initial_buffer(model: OpenBoundary, velocity: np.ndarray | None = None) -> dict:
    """The particles of a full buffer for a scene: an inflow's at its row speeds at t = 0
    (at rest when it is ramped), an outflow's at `velocity` (an (N, 2) array; default at rest)."""
    x, y, row = buffer_lattice(model)
    if isinstance(model, InflowBuffer):
        speed = ramp_factor(0.0, model.ramp) * row_speeds(model)[row]
        u, v = speed * model.normal[0], speed * model.normal[1]
        mass = model.mass
    else:
        velocity = np.zeros((x.size, 2)) if velocity is None else velocity
        u, v = velocity[:, 0], velocity[:, 1]
        mass = np.nan  # set by the scene (the fluid's mass)
    n = x.size
    return {
        "x": x, "y": y, "u": np.asarray(u, float), "v": np.asarray(v, float),
        "m": np.full(n, mass), "kind": np.full(n, BUFFER_KIND, dtype=np.int8),
        "phase": np.full(n, model.phase, dtype=np.int8),
        "buffer": np.full(n, model.index, dtype=np.int8),
    }  # fmt: skip


class _Inflow:
    """An inflow's rows: their speed and the position of each row's last-created particle,
    advanced with the drift's arithmetic (x + dt u), so equal to that particle's."""

    def __init__(self, model: InflowBuffer):
        self.model = model
        self.speed = row_speeds(model)
        x, y, _ = buffer_lattice(model)
        # The deepest layer (the last in buffer_lattice's order) is the upstream-most.
        self.last_x = x[-self.speed.size :].copy()
        self.last_y = y[-self.speed.size :].copy()
        (ox, oy), (nx, ny) = model.origin, model.normal
        self.start_x = ox - model.depth * nx  # the upstream end of the buffer
        self.start_y = oy - model.depth * ny
        self.u, self.v = self.velocity(0.0)

    def velocity(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(u, v) of each row at time t: the row speeds times the ramp's factor."""
        speed = ramp_factor(t, self.model.ramp) * self.speed
        return speed * self.model.normal[0], speed * self.model.normal[1]

    def set_time(self, t: float) -> None:
        """The rows' velocity at t, which the particles of the rows are given and which the
        next drift advances the rows with."""
        self.u, self.v = self.velocity(t)

    def row_of(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Row index of buffer particles at (x, y) (their lateral position (j + 1/2) dx)."""
        (ox, oy), (tx, ty) = self.model.origin, self.model.tangent
        lateral = (x - ox) * tx + (y - oy) * ty
        j = np.floor(lateral / self.model.spacing).astype(np.int64)
        return np.clip(j, 0, self.speed.size - 1)

    def drift(self, dt: float) -> None:
        self.last_x = self.last_x + dt * self.u
        self.last_y = self.last_y + dt * self.v

    def due(self) -> np.ndarray:
        """Rows whose last particle is 1.5 spacings or more from the upstream end: a new
        one fits at half a spacing from it."""
        nx, ny = self.model.normal
        moved = (self.last_x - self.start_x) * nx + (self.last_y - self.start_y) * ny
        return np.flatnonzero(moved >= 1.5 * self.model.spacing)

    def create(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(x, y, row) of the particles due, one per row per round, rows in order."""
        xs, ys, rs = [], [], []
        nx, ny = self.model.normal
        dx = self.model.spacing
        while (due := self.due()).size:
            self.last_x[due] = self.last_x[due] - dx * nx
            self.last_y[due] = self.last_y[due] - dx * ny
            xs.append(self.last_x[due].copy())
            ys.append(self.last_y[due].copy())
            rs.append(due)
        if not xs:
            return np.zeros(0), np.zeros(0), np.zeros(0, dtype=np.int64)
        return np.concatenate(xs), np.concatenate(ys), np.concatenate(rs)


# Ledger entries, all over the run (summed over the ranks where counted locally).
LEDGER = ("created", "removed", "mass_created", "mass_removed")


class OpenBoundaries:
    """The life cycle of the particles of a scene's open boundaries (module doc)."""

    def __init__(self, models: Sequence[Model], store: ParticleStore, sync, ids: GlobalIds):
        bounds = sorted((m for m in models if isinstance(m, OpenBoundary)), key=lambda m: m.index)
        if [m.index for m in bounds] != list(range(len(bounds))):
            raise ValueError("open boundaries must have the indices 0, 1, ...")
        self.boundaries = bounds
        self.store = store
        self.sync = sync
        self.ids = ids
        self.inflows = [_Inflow(m) for m in bounds if isinstance(m, InflowBuffer)]
        self.line_x = np.array([m.origin[0] for m in bounds])
        self.line_y = np.array([m.origin[1] for m in bounds])
        self.normal_x = np.array([m.normal[0] for m in bounds])
        self.normal_y = np.array([m.normal[1] for m in bounds])
        self.tangent_x = np.array([m.tangent[0] for m in bounds])
        self.tangent_y = np.array([m.tangent[1] for m in bounds])
        self.width = np.array([m.width for m in bounds], dtype=float)
        self.depth = np.array([m.depth for m in bounds], dtype=float)
        self.mode = np.array(
            [
                INFLOW
                if isinstance(m, InflowBuffer)
                else OUTFLOW
                if getattr(m, "backflow", True)
                else OUTFLOW_ONLY
                for m in bounds
            ],
            dtype=np.int64,
        )
        self.pressure = np.array([getattr(m, "pressure", 0.0) for m in bounds])
        self.slope = np.array([getattr(m, "pressure_slope", 0.0) for m in bounds])
        self.shepard = np.array([getattr(m, "shepard_velocity", False) for m in bounds])
        self.ledger = dict.fromkeys(LEDGER, 0.0)
        # Mass that crossed each line into the fluid (inflows) or out of it (outflows, net).
        self.crossed = np.zeros(len(bounds))

    def __bool__(self) -> bool:
        return bool(self.boundaries)

    # -- the stages -----------------------------------------------------------------------
    def drift(self, dt: float) -> None:
        """Advance the inflow rows as the drift advances their particles."""
        for inflow in self.inflows:
            inflow.drift(dt)

    def update(self, t: float) -> None:
        """The `boundaries` stage: conversions, removals and creations (module doc)."""
        s = self.store
        # The rules run on the candidates alone (a superset of the particles they change, in
        # store order, so every sum below adds the same masses in the same order as over all
        # particles): numpy over the buffers, not over the whole store, every step.
        idx = life_cycle_candidates(
            s["kind"], s["x"], s["y"], self.line_x, self.line_y, self.normal_x, self.normal_y,
            self.tangent_x, self.tangent_y, self.width, self.depth,
        )  # fmt: skip
        own = np.zeros(s.n, dtype=bool)
        own[self.sync.owned(s)] = True
        own = own[idx]
        kind, x, y, buf, m = (s[f][idx] for f in ("kind", "x", "y", "buffer", "m"))
        free = free_fluid_mask(kind) & own
        buffered = buffer_mask(kind) & own
        drop = np.zeros(idx.size, dtype=bool)
        local = np.zeros(2 + len(self.boundaries))  # removed count, mass, crossed per line
        inflows = iter(self.inflows)
        refills = []
        for b, model in enumerate(self.boundaries):
            (ox, oy), (nx, ny), (tx, ty) = model.origin, model.normal, model.tangent
            inward = (x - ox) * nx + (y - oy) * ny  # < 0 outside the line
            lateral = (x - ox) * tx + (y - oy) * ty
            band = (lateral >= 0.0) & (lateral <= model.width) & (inward >= -model.depth)
            mine = buffered & (buf == b)
            if isinstance(model, InflowBuffer):
                enter = mine & (inward >= 0.0)
                back = free & band & (inward < 0.0)  # flowed back into the inflow: removed
                local[2 + b] += m[enter].sum() - m[back].sum()
                kind[enter] = FLUID
                buf[enter] = -1
                drop |= back
                inflow = next(inflows)
                if model.ramp > 0.0:  # the rows' velocity at t (constant without a ramp)
                    inflow.set_time(t)
                    stay = mine & ~enter
                    row = inflow.row_of(x[stay], y[stay])
                    s["u"][idx[stay]] = inflow.u[row]
                    s["v"][idx[stay]] = inflow.v[row]
            else:
                # Past the line is out, also beside the segment's ends (within a depth): a
                # particle pressed into the corner of a side wall and the outlet leaves.
                wide = (lateral >= -model.depth) & (lateral <= model.width + model.depth)
                leave = free & wide & (inward < 0.0) & (inward >= -model.depth)
                ret = mine & (inward >= 0.0)
                local[2 + b] += m[leave].sum() - m[ret].sum()
                kind[leave] = BUFFER_KIND
                buf[leave] = b
                kind[ret] = FLUID
                buf[ret] = -1
                drop |= mine & (inward < -model.depth)
                if model.mass > 0.0:
                    stay = mine & ~ret & (inward >= -model.depth)
                    refills.append((model, self._refill(model, x[stay], y[stay])))
        s["kind"][idx] = kind
        s["buffer"][idx] = buf
        local[0] = np.count_nonzero(drop)
        local[1] = m[drop].sum()
        if local[0]:
            removed = np.zeros(s.n, dtype=bool)
            removed[idx[drop]] = True
            s.remove(removed)
        self.sync.sum_array(local)
        self.ledger["removed"] += float(local[0])
        self.ledger["mass_removed"] += float(local[1])
        self.crossed += local[2:]
        for inflow in self.inflows:
            x, y, row = inflow.create()
            self._insert(inflow.model, x, y, inflow.u[row], inflow.v[row])
        for model, (x, y) in refills:
            self._insert(model, x, y, np.zeros(x.size), np.zeros(x.size))

    def _refill(self, model: OpenBoundary, x: np.ndarray, y: np.ndarray) -> tuple:
        """Positions of the particles that refill an outflow's buffer, given its particles
        (x, y) on this rank: the sites of its outermost layer, half a spacing inside the
        buffer's end at the rows' lateral positions, that no buffer particle of any rank
        is within a spacing of (the particles there moved inward). Their velocity and
        pressure are the buffer pass's, as every buffer particle's."""
        (ox, oy), (nx, ny), (tx, ty) = model.origin, model.normal, model.tangent
        dx = model.spacing
        centres = rows(model)
        sx = ox + centres * tx - (model.depth - 0.5 * dx) * nx
        sy = oy + centres * ty - (model.depth - 0.5 * dx) * ny
        near_end = -((x - ox) * nx + (y - oy) * ny) > model.depth - 2.0 * dx
        px, py = x[near_end], y[near_end]
        d2 = np.full(centres.size, np.inf)
        if px.size:
            d2 = ((sx[:, None] - px[None, :]) ** 2 + (sy[:, None] - py[None, :]) ** 2).min(axis=1)
        nearest = -np.array(self.sync.max(*(-d2)))  # the minimum over the ranks
        due = nearest > dx * dx
        return sx[due], sy[due]

    def _insert(self, model: OpenBoundary, x, y, u, v) -> None:
        """New buffer particles of `model` at (x, y) with velocity (u, v): ids from the
        run's counter, the same on every rank, each kept by the rank whose box holds it."""
        if not x.size:
            return
        gid = self.ids.allocate(x.size)  # the same on every rank
        self.ledger["created"] += x.size
        self.ledger["mass_created"] += model.mass * x.size
        mine = self.sync.mine(x, y)
        k = int(np.count_nonzero(mine))
        new = {
            "x": x[mine], "y": y[mine], "u": u[mine], "v": v[mine],
            "m": np.full(k, model.mass), "kind": np.full(k, BUFFER_KIND, dtype=np.int8),
            "phase": np.full(k, model.phase, dtype=np.int8), "gid": gid[mine],
            "buffer": np.full(k, model.index, dtype=np.int8),
        }  # fmt: skip
        if "owner" in self.store:
            new["owner"] = np.full(k, self.sync.rank, dtype=np.int32)
        self.store.insert(new)

    def buffers(self, search, phases, p_back: float, active: np.ndarray) -> None:
        """The `buffers` stage: fields of the buffer particles from their ghost points (of
        the slots `active` marks; empty: all)."""
        s, g = self.store, search.grid
        buffer_pass(
            s["kind"], s["m"], s["x"], s["y"], s["u"], s["v"], s["rho"], s["p"], s["vol"],
            s["phase"], s["buffer"], self.line_x, self.line_y, self.normal_x, self.normal_y,
            self.mode, self.pressure, self.slope, self.shepard, search.cell_start, g.origin[0],
            g.origin[1], 1.0 / g.cell[0], 1.0 / g.cell[1], g.shape[0], g.shape[1], search.period_x,
            search.period_y, 1.0 / search.h, search.support, phases.rho0, phases.sound_speed,
            phases.gamma, p_back, active,
        )  # fmt: skip

    # -- restart state --------------------------------------------------------------------
    def state(self) -> tuple[dict[str, float], dict[str, np.ndarray]]:
        """(scalars, arrays) to checkpoint: the ledger and each inflow's row positions."""
        scalars = {f"open_{k}": float(v) for k, v in self.ledger.items()}
        arrays = {"open_crossed": self.crossed.copy()}
        for i, inflow in enumerate(self.inflows):
            arrays[f"open_inflow{i}_last_x"] = inflow.last_x.copy()
            arrays[f"open_inflow{i}_last_y"] = inflow.last_y.copy()
        return scalars, arrays

    def restore(self, scalars: Mapping, arrays: Mapping[str, np.ndarray], t: float) -> None:
        """The state of `state` at time t (the rows' velocity follows from t)."""
        for k in self.ledger:
            self.ledger[k] = float(scalars[f"open_{k}"])
        self.crossed = np.array(arrays["open_crossed"], dtype=float)
        for i, inflow in enumerate(self.inflows):
            inflow.last_x = np.array(arrays[f"open_inflow{i}_last_x"], dtype=float)
            inflow.last_y = np.array(arrays[f"open_inflow{i}_last_y"], dtype=float)
            inflow.set_time(t)


MASS_BALANCE_FILE = "mass_balance.csv"
MASS_BALANCE_COLUMNS = ("step", "time", "particles", "mass_domain", "mass_created",
                        "mass_removed", "imbalance")  # fmt: skip
MASS_BALANCE_ROWS = 100  # rows per run (one at each health check past the next 1/100 of it)


class MassBalance:
    """Mass created, removed and in the domain over a run with open boundaries; the
    imbalance (M - M_0) - (created - removed) is exactly zero for a bookkeeping without a
    lost or doubled particle (masses are constant), and relative to the mass created it is
    the check of the life cycle. Written to mass_balance.csv and run_profile.json."""

    def __init__(self, boundaries: OpenBoundaries, end: float):
        self.boundaries = boundaries
        self.interval = end / MASS_BALANCE_ROWS
        self.initial: float | None = None
        self.rows: list[dict] = []
        self.latest: dict | None = None

    def record(self, step: int, t: float, mass: float, particles: int) -> None:
        """The state at a health check (every rank: the numbers are global)."""
        if self.initial is None:
            self.initial = mass
        ledger = self.boundaries.ledger
        change = mass - self.initial
        net = ledger["mass_created"] - ledger["mass_removed"]
        created = ledger["mass_created"]
        self.latest = {
            "step": int(step), "time": float(t), "particles": int(particles),
            "mass_domain": float(mass), "mass_created": float(created),
            "mass_removed": float(ledger["mass_removed"]),
            "imbalance": float((change - net) / created) if created > 0 else 0.0,
        }  # fmt: skip
        if not self.rows or t >= self.rows[-1]["time"] + self.interval:
            self.rows.append(self.latest)

    def summary(self) -> dict:
        return dict(self.latest or {})

    def write(self, directory: Path) -> None:
        rows = list(self.rows)
        if self.latest is not None and (not rows or rows[-1] is not self.latest):
            rows.append(self.latest)
        lines = [",".join(MASS_BALANCE_COLUMNS)]
        lines += [",".join(repr(r[c]) for c in MASS_BALANCE_COLUMNS) for r in rows]
        atomic_write_text(Path(directory) / MASS_BALANCE_FILE, "\n".join(lines) + "\n")

    def resume(self, directory: Path, scalars: Mapping, step: int) -> None:
        """After a restart: the initial mass from the checkpoint, the rows up to its step."""
        self.initial = scalars.get("mass_initial")
        path = Path(directory) / MASS_BALANCE_FILE
        self.rows = []
        if path.exists():
            with path.open() as f:
                for row in csv.DictReader(f):
                    if int(row["step"]) <= step:
                        self.rows.append(
                            {c: (int if c in ("step", "particles") else float)(row[c])
                             for c in MASS_BALANCE_COLUMNS}
                        )  # fmt: skip
        self.latest = self.rows[-1] if self.rows else None
