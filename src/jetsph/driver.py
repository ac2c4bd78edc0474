"""The time loop: build a run from a validated config, step it, write outputs, check health.

Output events (snapshots and checkpoints every `interval` seconds of simulated time, and the
end time) are hit exactly: the step before an event is shortened to land on it. Checkpoints
are only taken from states that passed the health check, so a failing run keeps its last
good checkpoint; the failing state itself is written as a snapshot for inspection.
"""

from __future__ import annotations

import json
import logging
import math
import time
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path

import numba
import numpy as np
import yaml

from . import health
from .config import ConfigError
from .config.typed import RunConfig, run_config
from .errors import DirectoryLockedError
from .io import (
    RunLock,
    SnapshotWriter,
    atomic_write_text,
    latest_checkpoint,
    load_checkpoint,
    remove_checkpoints_after,
    remove_temporaries,
    save_checkpoint,
)
from .io.probe_file import PROBE_FILE
from .kernels.integration import max_speed_and_acceleration
from .kernels.quintic import SUPPORT_RADIUS
from .kernels.rheology import max_kinematic_viscosity
from .models import OpenBoundary
from .neighbours import REFERENCE_FIELDS, REFERENCE_POSITIONS, fitting_skin
from .open_boundaries import MASS_BALANCE_FILE, MassBalance, OpenBoundaries, ghost_halo
from .parallel import make_sync, threads_per_rank
from .particles import CORE_FIELDS, FLUID, FieldSpec, GlobalIds, ParticleStore, fluid_mask
from .phases import PhaseTable
from .preflight import check_output_directory, check_plan, checkpoint_interval, time_step_control
from .probe_sampler import ProbeSampler
from .scene_setup import SceneSetup
from .step import Stepper

log = logging.getLogger(__name__)

# Snapshot field name -> store fields (two names make an (N, 2) vector).
OUTPUT_FIELDS = {
    "position": ("x", "y"),
    "velocity": ("u", "v"),
    "acceleration": ("ax", "ay"),
    "pressure": ("p",),
    "density": ("rho",),
    "volume": ("vol",),
    "mass": ("m",),
    "kind": ("kind",),
    "phase": ("phase",),
    "gid": ("gid",),
    "shear_rate": ("shear_rate",),
    "viscosity": ("mu",),
}
PROFILE_FILE = "run_profile.json"
# Config blocks a restart must share with the checkpoint (the rest may change, e.g. time.end).
RESTART_INVARIANT = ("scene", "phases", "physics")
# The files a run writes atomically (io/atomic.py): their temporaries in the output directory
# are the run's own, left by an interrupted write.
OUTPUT_NAMES = r"(checkpoint|snapshot|failure)_\d+\.h5|(snapshot|failure)\.xdmf|probes\.h5|" + (
    r"run_profile\.json|failure\.txt"
)
# The rank that owns a particle: only MPI runs have it, and it is never written out.
NO_OWNER = np.zeros(0, dtype=np.int32)  # serial runs: every particle is the rank's own
OWNER = FieldSpec("owner", "int32", state=True, doc="rank that owns the particle (MPI runs)")


class _Event:
    """A periodic output event at k * interval (k = 1, 2, ...); None means never."""

    def __init__(self, interval: float | None):
        self.interval = interval
        self.k = 1

    @property
    def time(self) -> float:
        return math.inf if self.interval is None else self.k * self.interval

    def due(self, t: float) -> bool:
        return self.interval is not None and t >= self.time


# The driver's own work per step, beside the stages of the step (Simulation.profile).
LOOP_WORK = ("time_step", "health", "probes", "output")


class _LapTimer:
    """Wall seconds per kind of the loop's work: lap(name) adds the time since the last lap
    (or start) to name."""

    def __init__(self, names: tuple[str, ...]):
        self.seconds = dict.fromkeys(names, 0.0)
        self._t = time.perf_counter()

    def start(self) -> None:
        self._t = time.perf_counter()

    def lap(self, name: str) -> None:
        now = time.perf_counter()
        self.seconds[name] += now - self._t
        self._t = now


def format_duration(seconds: float) -> str:
    """A wall-clock duration for the progress line: '42 s', '12 min 05 s', '6 h 12 min',
    '3 d 06 h'; '?' when unknown (not finite), '> 100 years' beyond that."""
    if not math.isfinite(seconds):
        return "?"
    if seconds >= 100 * 365.25 * 86400:
        return "> 100 years"
    whole = int(round(max(seconds, 0.0)))
    days, rest = divmod(whole, 86400)
    hours, rest = divmod(rest, 3600)
    minutes, secs = divmod(rest, 60)
    if days:
        return f"{days} d {hours:02d} h"
    if hours:
        return f"{hours} h {minutes:02d} min"
    if minutes:
        return f"{minutes} min {secs:02d} s"
    return f"{secs} s"


class Simulation:
    """One run of one scene, from its validated config and the scene's setup (build both with
    `jetsph.scenes.simulation(config)`). Use `run()` for a whole run, `advance_to(t)` to
    drive it.

    Under MPI every rank builds the same scene and keeps the particles of its box; outputs
    are gathered to rank 0 in global-id order, so that they do not depend on the ranks.
    """

    def __init__(self, config: Mapping | RunConfig, scene_setup: SceneSetup):
        #: the validated config, frozen and read by attribute; .to_dict() for the plain one
        self.config = run_config(config)
        plain = self.config.to_dict()  # for the readers of the plain dict (phases, probes)
        self.setup = scene_setup
        self.plan = check_plan(self.config, self.setup.dx)  # before anything is allocated
        models = self.setup.models
        run = self.config.run
        is_open = any(isinstance(m, OpenBoundary) for m in models)
        if is_open and self.config.physics.density == "continuity":
            raise ConfigError(
                "physics.density: continuity is not implemented with open boundaries (the"
                " particles they create and convert have no integrated density); allowed"
                " here: summation"
            )
        # The open boundaries' passes find the particles by the cells of the last sort
        # (buffers, ghost points): their scenes sort and build the lists every step.
        skin = 0.0 if is_open else run.neighbour_skin * self.setup.dx
        if is_open and run.neighbour_skin > 0.0:
            log.info("open boundaries: the neighbour lists are built every step (no skin)")
        fitted = fitting_skin(self.setup.domain, SUPPORT_RADIUS * self.setup.dx, skin)
        if fitted < skin:
            log.info(
                "run.neighbour_skin: %.3g spacings fit the periodic box (%.3g asked)",
                fitted / self.setup.dx, run.neighbour_skin,
            )  # fmt: skip
            skin = fitted
        support = SUPPORT_RADIUS * self.setup.dx
        positions = REFERENCE_POSITIONS if skin > 0.0 else ("x", "y")
        self.sync = make_sync(
            self.setup.domain, support + skin, plain["run"]["decomposition"],
            run.collective_timeout, positions, ghost_halo(models, support),
        )  # fmt: skip
        specs = list(CORE_FIELDS) + ([OWNER] if self.sync.size > 1 else [])
        specs += list(REFERENCE_FIELDS) if skin > 0.0 else []
        core = {f.name: k for k, f in enumerate(CORE_FIELDS)}
        for model in models:
            for f in model.fields():
                if f.name in core:  # a model may redeclare a core field (rho as state)
                    specs[core[f.name]] = f
                elif f not in specs:  # shared by models
                    specs.append(f)
        # The scene's particles are read on the root only (under MPI the other ranks may
        # hold a setup without them: parallel.build_on_root); distribute sends each its own.
        particles, counts = None, None
        if self.sync.is_root:
            particles = dict(self.setup.particles)
            particles.setdefault("gid", np.arange(len(particles["x"]), dtype=np.int64))
            counts = (len(particles["x"]), int(particles["gid"].max(initial=-1)) + 1)
            if skin > 0.0:  # ranks are cut by the references: the scene's positions
                particles["x_ref"], particles["y_ref"] = particles["x"], particles["y"]
        self.n_initial, next_id = self.sync.bcast(counts)
        self.ids = GlobalIds(next_id)
        particles = self.sync.distribute(particles)
        self.store = ParticleStore(len(particles["x"]), specs)
        self.store.load(particles)
        self.phases = PhaseTable.from_config(plain["phases"], plain["physics"]["surface_tension"])
        self.open = OpenBoundaries(models, self.store, self.sync, self.ids)
        self.mass_balance = MassBalance(self.open, self.config.time.end) if is_open else None
        self.stepper = Stepper(
            self.store, self.setup.domain, self.setup.dx, self.phases, models,
            self.config.physics.background_pressure, self.sync, self.open or None, skin,
            run.neighbour_candidates == "offsets",
        )  # fmt: skip
        self.options = self.stepper.options
        self.control = time_step_control(self.config, self.setup.dx, self.phases)
        self.max_dev = run.max_density_deviation
        self.max_mach = health.mach_limits(run.max_mach, self.phases)
        self.check_interval = run.check_interval
        self.progress_interval = run.progress_interval
        self.directory = Path(self.config.output.directory)
        self.snapshot_event = _Event(self.config.output.snapshot_interval)
        # Default: ten checkpoints per run, so that a failing run keeps a recent good state.
        self.checkpoint_event = _Event(checkpoint_interval(self.config))
        self.probes: ProbeSampler | None = None
        if self.config.probes is not None:
            self.probes = ProbeSampler(
                plain["probes"], self.store, self.stepper.search, self.setup.domain,
                self.phases, self.directory, self.sync,
            )  # fmt: skip
        self.probe_event = _Event(self.probes.interval if self.probes else None)
        self._writer: SnapshotWriter | None = None
        self._checkpoint_step = -1
        self.n_fluid = self._count_fluid()
        self.t = 0.0
        self.step = 0
        self.u_max = 0.0
        n_phases = len(config["phases"])
        self._phase_speed = np.zeros(n_phases)  # max |u| per phase, each step
        self._phase_sums = np.zeros(2 * n_phases)  # sum |u|^2 and count per phase
        self._ready = False
        self._snapshot_step = -1
        self._loop = _LapTimer(LOOP_WORK)
        numba.set_num_threads(threads_per_rank(run.threads, numba.config.NUMBA_NUM_THREADS))

    # -- state ----------------------------------------------------------------------------
    @property
    def fluid(self) -> np.ndarray:
        """The fluid particles (buffer particles excluded)."""
        return self.store["kind"] == FLUID

    @property
    def n_total(self) -> int:
        """Particles of the run now: the scene's, plus those created, minus those removed."""
        ledger = self.open.ledger
        return self.n_initial + int(ledger["created"]) - int(ledger["removed"])

    def _count_fluid(self) -> int:
        """Fluid particles over all ranks (a collective)."""
        own = self.sync.owned(self.store)
        return self.sync.sum(int(np.count_nonzero(self.store["kind"][own] == FLUID)))

    def mass_in_domain(self) -> float:
        """Mass of the particles with fluid state (fluid and buffers) over all ranks."""
        s = self.store
        own = self.sync.owned(s)
        return float(self.sync.sum(float(s["m"][own][fluid_mask(s["kind"][own])].sum())))

    def initialise(self) -> None:
        """Evaluate the accelerations of the initial state (once, before the first step)."""
        if not self._ready:
            self._maxima(0.0)
            self.stepper.evaluate(self.t)
            self._ready = True

    def _maxima(self, nu: float) -> tuple[float, float, float]:
        """(largest speed, largest acceleration, nu) over the ranks, the largest speed per
        phase into _phase_speed, and the regularisation switched by each phase's rms speed
        (a maximum and a sum over the ranks)."""
        s, speeds, sums = self.store, self._phase_speed, self._phase_sums
        u_max, a_max = max_speed_and_acceleration(
            s["kind"], s["phase"], s["u"], s["v"], s["ax"], s["ay"], s.get("owner", NO_OWNER),
            self.sync.rank, speeds, sums,
        )  # fmt: skip
        u_max, a_max, nu, *over_ranks = self.sync.max(u_max, a_max, nu, *speeds)
        speeds[:] = over_ranks
        self.sync.sum_array(sums)
        n = speeds.size
        self.stepper.regularise(np.sqrt(sums[:n] / np.maximum(sums[n:], 1.0)))
        return u_max, a_max, nu

    def restore(self, path: str | Path) -> None:
        """Continue from a checkpoint: same particles, time, step and output counters."""
        # The root reads the checkpoint and sends each rank its particles; the other ranks
        # get the rest (time, counters, the open boundaries' rows) without them.
        ck, arrays = None, None
        if self.sync.is_root:
            ck = load_checkpoint(path)
            arrays = {k: ck.arrays[k] for k in ck.arrays if k in self.store}
            ck = replace(ck, arrays={k: v for k, v in ck.arrays.items() if k not in arrays})
            if "x_ref" in self.store and "x_ref" not in arrays:  # saved without a skin
                arrays["x_ref"], arrays["y_ref"] = arrays["x"], arrays["y"]
        ck = self.sync.bcast(ck)
        saved = yaml.safe_load(ck.config_text)
        plain = self.config.to_dict()
        for block in RESTART_INVARIANT:
            if saved.get(block) != plain.get(block):
                raise ConfigError(
                    f"{block}: differs from the checkpoint {path}; a restart may only change"
                    f" the time, output and run blocks"
                )
        arrays = self.sync.distribute(arrays)
        self.store.resize(len(arrays["x"]))
        self.store.load(arrays)
        self.t, self.step = ck.time, ck.step
        self.ids.next_id = int(ck.scalars.get("next_gid", self.ids.next_id))
        if self.open:
            self.open.restore(ck.scalars, ck.arrays, ck.time)
        if self.mass_balance is not None:
            self.mass_balance.resume(self.directory, ck.scalars, self.step)
        self.snapshot_event.k = int(ck.scalars["next_snapshot"])
        self.checkpoint_event.k = int(ck.scalars["next_checkpoint"])
        if self.probes is not None:
            self.probe_event.k = int(ck.scalars.get("next_probe", 1))
            self.probes.recorder.resume(ck.time)
        # Sorting is by (cell, global id), a function of the positions alone (with a skin:
        # of the saved reference positions, where the lists were built), so refreshing the
        # derived fields without the force stage leaves the restart state bit-identical.
        self.stepper.search.resume()
        self.stepper.evaluate(self.t, forces=False)
        self._ready = True
        if self.sync.is_root:
            self.writer.truncate_after(self.step)
        written = self.sync.is_root and self.step in self.writer.steps
        self._snapshot_step = self.step if self.sync.bcast(written) else -1
        log.info("restarted from %s at step %d, t = %.6g s", path, self.step, self.t)

    # -- outputs --------------------------------------------------------------------------
    @property
    def writer(self) -> SnapshotWriter:
        if self._writer is None:
            self._writer = SnapshotWriter(self.directory)
        return self._writer

    def snapshot_fields(self, names=None) -> dict[str, np.ndarray] | None:
        """The output fields of all particles in global-id order (on rank 0; None elsewhere).

        A collective under MPI: every rank must call it."""
        names = list(names or self.config.output.fields)
        columns = {c for name in {*names, "position"} for c in OUTPUT_FIELDS[name]}
        s = self.sync.gather(self.store, sorted(columns))
        if s is None:
            return None
        out = {}
        for name in names:
            cols = OUTPUT_FIELDS[name]
            out[name] = np.column_stack([s[c] for c in cols]) if len(cols) == 2 else s[cols[0]]
        out.setdefault("position", np.column_stack([s["x"], s["y"]]))
        return out

    def fields(self, names=("position", "velocity")) -> dict[str, np.ndarray] | None:
        """Output fields (names of OUTPUT_FIELDS) of every particle by global id: "gid" in
        increasing order and each field in that order. On rank 0 (None on the others; under
        MPI a collective that every rank must call)."""
        return self.snapshot_fields([*dict.fromkeys([*names, "gid"])])

    def write_snapshot(self) -> Path | None:
        attrs = {"scene": self.config.scene.type, "name": self.config.name}
        fields = self.snapshot_fields()
        self._snapshot_step = self.step
        if fields is None:
            return None
        return self.writer.write(self.step, self.t, fields, attrs)

    def write_checkpoint(self) -> Path | None:
        s = self.store
        self.write_probes()
        self._checkpoint_step = self.step
        self.write_mass_balance()
        arrays = self.sync.gather(s, [k for k in s.state_fields if k not in ("owner", "gid")])
        if arrays is None:
            return None
        scalars = {
            "next_snapshot": self.snapshot_event.k, "next_checkpoint": self.checkpoint_event.k,
            "next_probe": self.probe_event.k, "next_gid": self.ids.next_id,
        }  # fmt: skip
        if self.open:
            open_scalars, open_arrays = self.open.state()
            scalars.update(open_scalars)
            arrays.update(open_arrays)
        if self.mass_balance is not None and self.mass_balance.initial is not None:
            scalars["mass_initial"] = self.mass_balance.initial
        return save_checkpoint(
            self.directory, self.step, self.t, arrays, scalars,
            yaml.safe_dump(self.config.to_dict(), sort_keys=True),
        )  # fmt: skip

    def write_mass_balance(self) -> None:
        """Rewrite mass_balance.csv with every row so far (scenes with open boundaries)."""
        if self.mass_balance is not None and self.sync.is_root:
            self.mass_balance.write(self.directory)

    def write_probes(self) -> None:
        """Rewrite probes.h5 with every sample so far (it always matches a checkpoint)."""
        if self.probes is not None and self.sync.is_root:
            self.probes.recorder.write()

    # -- the loop -------------------------------------------------------------------------
    def check_health(self) -> None:
        """Raise SimulationError on every rank if the particles of any rank are unhealthy
        (the diagnosis of the lowest such rank)."""
        d = self.setup.domain
        lo = tuple(-math.inf if d.periodic[a] else d.lo[a] for a in range(2))
        hi = tuple(math.inf if d.periodic[a] else d.hi[a] for a in range(2))
        self.sync.check_count(self.store, self.n_total)
        self.n_fluid = self._count_fluid()
        if self.mass_balance is not None:
            self.mass_balance.record(self.step, self.t, self.mass_in_domain(), self.n_total)
        try:
            health.check(
                self.store,
                self.phases,
                self.max_dev,
                (lo, hi),
                self.step,
                self.t,
                self.u_max,
                self.max_mach,
            )
            failure = None
        except health.SimulationError as exc:
            failure = exc
        failure = self.sync.first_failure(failure)
        if failure is not None:
            raise failure

    def advance_to(self, t_stop: float, max_steps: int | None = None) -> None:
        """Step until t == t_stop exactly (or max_steps steps), writing due outputs."""
        self.initialise()
        s = self.store
        cross = self.options.cross
        wall0 = last = time.perf_counter()
        step0, t0 = self.step, self.t
        loop = self._loop
        while self.t < t_stop and (max_steps is None or self.step - step0 < max_steps):
            loop.start()
            # Cross phases: the viscous limit follows the current viscosity (Eq. 1).
            nu = max_kinematic_viscosity(s["kind"], s["mu"], s["rho"]) if cross else 0.0
            self.u_max, a_max, nu = self._maxima(nu)
            dt = self.control.dt(self.u_max, a_max, nu if cross else None)
            target = min(
                t_stop, self.snapshot_event.time, self.checkpoint_event.time, self.probe_event.time
            )
            land = self.t + dt >= target
            if land:
                dt = target - self.t
            loop.lap("time_step")
            # its own profile (Stepper.profile)
            self.stepper.advance(self.t, dt, self._phase_speed)
            self.t = target if land else self.t + dt
            self.step += 1
            loop.start()
            if land or self.step % self.check_interval == 0:
                self.checked_or_fail()
            loop.lap("health")
            if self.probe_event.due(self.t):
                self.probe_event.k += 1
                self.probes.sample(self.t)
            loop.lap("probes")
            if self.snapshot_event.due(self.t):
                self.snapshot_event.k += 1
                self.write_snapshot()
            if self.checkpoint_event.due(self.t):
                self.checkpoint_event.k += 1
                self.write_checkpoint()
            now = time.perf_counter()
            if self.progress_interval and now - last >= self.progress_interval:
                last = now
                self._progress(now - wall0, self.step - step0, t0, t_stop, dt)
            loop.lap("output")

    def profile(self) -> dict[str, float]:
        """Wall seconds since the start per stage of the step (Stepper.profile) and per kind
        of the loop's own work (LOOP_WORK: the time step's reductions, health checks with
        the mass balance, probe samples, snapshots, checkpoints and progress lines)."""
        return {**self.stepper.profile(), **self._loop.seconds}

    def checked_or_fail(self) -> None:
        """check_health; on a failure also write failure.txt and the failing state."""
        try:
            self.check_health()
        except health.SimulationError as failure:
            if self.config.output.directory:
                present = [k for k, cols in OUTPUT_FIELDS.items() if cols[0] in self.store]
                fields = self.snapshot_fields(present)
                if self.sync.is_root:
                    log.error("run stopped: %s", failure)
                    self.directory.mkdir(parents=True, exist_ok=True)
                    atomic_write_text(self.directory / "failure.txt", str(failure) + "\n")
                    self.write_probes()
                    SnapshotWriter(self.directory, prefix="failure").write(
                        self.step, self.t, fields
                    )
            raise

    def _progress(self, wall: float, steps: int, t0: float, t_stop: float, dt: float) -> None:
        rate = steps * self.n_fluid / wall if wall > 0 else 0.0
        sim_rate = (self.t - t0) / wall if wall > 0 else 0.0
        eta = (t_stop - self.t) / sim_rate if sim_rate > 0 else math.inf
        log.info(
            "step %d  t = %.6g s (%.1f%%)  dt = %.3g s  %.3f M particle-steps/s  ETA %s",
            self.step, self.t, 100.0 * self.t / t_stop, dt, rate / 1e6, format_duration(eta),
        )  # fmt: skip

    def _clear_previous_outputs(self) -> None:
        """A run from t = 0 owns its directory: outputs of an earlier run there would mix
        into its XDMF series and its restarts."""
        if not self.directory.is_dir():
            return
        self.writer.truncate_after(-1)
        stale = remove_checkpoints_after(self.directory, -1)
        owned = [self.directory / PROBE_FILE, self.directory / MASS_BALANCE_FILE]
        for path in [*self.directory.glob("failure*"), *owned]:
            if path.exists():  # failure .txt, .xdmf and state; the probe signals
                path.unlink()
                stale += 1
        if stale:
            log.warning("removed %d outputs of an earlier run in %s", stale, self.directory)

    def run(self, restart: bool = False) -> None:
        """The whole run: from t = 0 (or the latest checkpoint) to time.end."""
        lock = RunLock(self.directory) if self.sync.is_root else None
        failure = None
        if lock is not None:
            try:  # a bad path fails first
                check_output_directory(self.directory)
                self.directory.mkdir(parents=True, exist_ok=True)
                lock.acquire()  # before anything in the directory is touched
                self._remove_temporaries()
            except (ConfigError, OSError, DirectoryLockedError) as exc:
                failure = exc
        failure = self.sync.first_failure(failure)
        if failure is not None:
            raise failure
        try:
            self._run(restart)
        finally:
            if lock is not None:
                lock.release()

    def _remove_temporaries(self) -> None:
        """Remove what interrupted writes of an earlier run here left (this run owns the
        directory now: it holds the lock)."""
        removed = remove_temporaries(self.directory, OUTPUT_NAMES)
        if removed:
            log.warning(
                "removed %d temporary files of interrupted writes in %s (%s)",
                len(removed), self.directory, ", ".join(p.name for p in removed[:3]),
            )  # fmt: skip

    def _run(self, restart: bool) -> None:
        if restart:
            path = latest_checkpoint(self.directory)
            if path is None:
                log.warning("no checkpoint in %s: starting from t = 0", self.directory)
            else:
                self.restore(path)
        if self.step == 0:
            if self.sync.is_root:
                self._clear_previous_outputs()
            self.initialise()
            if self.probes is not None:
                self.probes.sample(self.t)
            self.checked_or_fail()
            if self.snapshot_event.interval is not None:
                self.write_snapshot()
        wall0 = time.perf_counter()
        step0 = self.step
        self.advance_to(self.config.time.end, self.config.time.max_steps)
        wall = time.perf_counter() - wall0
        if self._snapshot_step != self.step:
            self.write_snapshot()
        if self._checkpoint_step != self.step:
            self.write_checkpoint()
        if self.mass_balance is not None:
            self.write_mass_balance()
            log.info("mass balance: %s", self.mass_balance.summary())
        steps = self.step - step0
        rate = steps * self.n_fluid / max(wall, 1e-12)
        log.info(
            "done: %d steps to t = %.6g s in %.2f s wall, %.3f M particle-steps/s (%d fluid)",
            steps, self.t, wall, rate / 1e6, self.n_fluid,
        )  # fmt: skip
        self.write_profile(steps, wall, rate)

    def write_profile(self, steps: int, wall: float, rate: float) -> None:
        """run_profile.json: where this run's wall time went, by stage and (MPI) by rank."""
        ranks = self.sync.stats(self.store)
        if not self.sync.is_root:
            return
        search = self.stepper.search
        profile = {
            "ranks": self.sync.size, "steps": steps, "wall_s": wall,
            "fluid_particles": self.n_fluid, "particles": self.n_total,
            "particle_steps_per_s": rate, "neighbour_builds": search.builds,
            # the halo's depth (a support and the skin; deeper in an open boundary's zones)
            "halo_spacings": (search.support + search.skin) / self.setup.dx,
            "neighbour_sort_s": search.sort_seconds,
            "stages_s": self.profile(), "parallel": ranks,
        }  # fmt: skip
        if self.mass_balance is not None:
            profile["mass_balance"] = self.mass_balance.summary()
        atomic_write_text(self.directory / PROFILE_FILE, json.dumps(profile, indent=1) + "\n")
