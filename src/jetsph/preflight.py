"""The checks a run makes before compute starts, shared by `jetsph run` and `jetsph validate`
(so that validate says no wherever run would; `jetsph.scenes.preflight` builds the scene and
makes them all).

- the scene: its build checks the geometry (e.g. a droplet wider than half the box) and
  refuses a lattice too large for this machine before allocating it (scenes/base.py);
- the probes: every probe inside the fluid region;
- the budget: the steps the run takes at least, the snapshot files, checkpoint writes and
  probe samples it makes, each below a bound far beyond any real run (a time step or an
  output interval of 1e-300 s would otherwise run for ever);
- the output directory: it is, or can be created as, a writable directory.
"""

from __future__ import annotations

import logging
import math
import os
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from .config import ConfigError
from .config.typed import RunConfig, run_config
from .phases import PhaseTable
from .probe_sampler import check_probe_points
from .regularisation import hyperviscosity_coefficients
from .scene_setup import SceneSetup
from .time_step import TimeStepControl, hyperviscous_nu

log = logging.getLogger(__name__)

#: Most time steps of one run: 1e9 steps of even a small scene take days.
MAX_STEPS = 10**9
#: Most snapshot files of one run (each an HDF5 file in output.directory).
MAX_SNAPSHOTS = 100_000
#: Most checkpoint writes of one run (each gathers and writes the whole state).
MAX_CHECKPOINTS = 100_000
#: Most probe samples of one run (all held in memory until written).
MAX_PROBE_SAMPLES = 10**7
#: Checkpoints per run when output.checkpoint_interval is absent.
DEFAULT_CHECKPOINTS = 10


@dataclass(frozen=True)
class RunPlan:
    """What a run will take at least, estimated before it starts (floats: they may be huge).

    ``steps`` is a lower bound: the step at rest (``dt_rest``) is the largest the limits
    allow, and every output event shortens a step to land on it.
    """

    dt_rest: float
    steps: float
    snapshots: float
    checkpoints: float
    probe_samples: float


def time_step_control(config: RunConfig, dx: float, phases: PhaseTable) -> TimeStepControl:
    """The run's time-step limits (time_step.py) from the time block, h = dx, with the
    hyperviscosity's per phase (regularisation.py)."""
    tc = config.time
    coefficients = hyperviscosity_coefficients(config.to_dict(), phases, dx)
    return TimeStepControl(
        h=dx, c_max=phases.c_max, nu_max=phases.nu_max, cfl=tc.cfl,
        viscous_factor=tc.viscous_factor, force_factor=tc.force_factor,
        capillary_factor=tc.capillary_factor,
        capillary_pairs=tuple(phases.capillary_pairs()), fixed_dt=tc.dt,
        hyper_nu=hyperviscous_nu(phases.mu / phases.rho0, coefficients),
    )  # fmt: skip


def checkpoint_interval(config: RunConfig) -> float:
    """output.checkpoint_interval, by default time.end / DEFAULT_CHECKPOINTS."""
    interval = config.output.checkpoint_interval
    return config.time.end / DEFAULT_CHECKPOINTS if interval is None else interval


def run_plan(config: RunConfig, dx: float) -> RunPlan:
    """Estimate the steps and outputs of a run of `config` at spacing `dx`."""
    plain = config.to_dict()
    phases = PhaseTable.from_config(plain["phases"], plain["physics"]["surface_tension"])
    dt_rest = time_step_control(config, dx, phases).dt(0.0, 0.0)
    end, snapshot_interval = config.time.end, config.output.snapshot_interval

    def events(interval: float | None) -> float:
        return 0.0 if interval is None else math.floor(end / interval)

    snapshots = events(snapshot_interval)
    checkpoints = events(checkpoint_interval(config))
    samples = events(config.probes.interval) if config.probes else 0.0
    steps = max(end / dt_rest, snapshots, checkpoints, samples)
    if config.time.max_steps is not None:
        steps = min(steps, float(config.time.max_steps))
    return RunPlan(
        dt_rest=dt_rest,
        steps=steps,
        # the initial state too; the end state is always written
        snapshots=min(snapshots, steps) + 2.0 if snapshot_interval is not None else 1.0,
        checkpoints=min(checkpoints, steps) + 1.0,
        probe_samples=min(samples, steps) + 1.0 if config.probes else 0.0,
    )


def check_plan(config: RunConfig, dx: float) -> RunPlan:
    """run_plan, with one ConfigError line per count beyond its bound, naming the field to
    change and the value that would do."""
    plan = run_plan(config, dx)
    end = config.time.end
    issues = []
    for count, limit, field, what in (
        (plan.snapshots, MAX_SNAPSHOTS, "output.snapshot_interval", "snapshot files"),
        (plan.checkpoints, MAX_CHECKPOINTS, "output.checkpoint_interval", "checkpoint writes"),
        (plan.probe_samples, MAX_PROBE_SAMPLES, "probes.interval", "probe samples"),
    ):
        if count > limit:
            section, key = field.split(".")  # set: the defaults make few of them
            value = getattr(getattr(config, section), key)
            issues.append(
                f"{field}: {value!r} s makes {count:.3g} {what} (and as many"
                f" steps) to time.end = {end!r} s, more than {limit:g}; allowed: {key} >="
                f" {end / limit:.3g} s (or a shorter time.end, or time.max_steps)"
            )
    if plan.steps > MAX_STEPS:
        if config.time.dt is not None:
            issues.append(
                f"time.dt: {config.time.dt!r} s makes {plan.steps:.3g} steps to time.end ="
                f" {end!r} s, more than {MAX_STEPS:g}; allowed: dt >= {end / MAX_STEPS:.3g} s"
                " (or a shorter time.end, or time.max_steps)"
            )
        elif not issues:
            issues.append(
                f"time.end: {end!r} s takes at least {plan.steps:.3g} steps of at most"
                f" {plan.dt_rest:.3g} s (the stable step at rest), more than {MAX_STEPS:g};"
                f" allowed: end <= {MAX_STEPS * plan.dt_rest:.3g} s, or time.max_steps"
            )
    if issues:
        raise ConfigError("\n".join(issues))
    log.debug("run plan: %s", plan)
    return plan


def check_output_directory(directory: str | os.PathLike[str]) -> None:
    """Raise ConfigError at output.directory unless it is a writable directory or can be
    created as one. Nothing is left behind: writing is tried with a temporary file (or
    directory, where the output directory does not exist yet) that is removed at once."""
    text = os.fspath(directory)
    where = f"output.directory: {text!r}"
    if "\0" in text:
        raise ConfigError(f"{where} contains a NUL character; allowed: a path without one")
    path = Path(text).absolute()
    existing = path
    while not os.path.lexists(existing) and existing != existing.parent:
        existing = existing.parent
    if os.path.islink(existing) and not existing.exists():
        raise ConfigError(f"{where}: {existing} is a broken symbolic link; allowed: a path to"
                          " a directory, or one that can be created")  # fmt: skip
    if not existing.is_dir():
        what = "is a file" if existing == path else f"lies inside the file {existing}"
        raise ConfigError(f"{where} {what}; allowed: a directory, or a path where one can be"
                          " created")  # fmt: skip
    name_max = _path_limit(existing, "PC_NAME_MAX", 255)
    for part in path.relative_to(existing).parts:
        if len(os.fsencode(part)) > name_max:
            raise ConfigError(f"{where}: the name {part[:40]!r}... is longer than {name_max}"
                              " bytes; allowed: shorter names")  # fmt: skip
    path_max = _path_limit(existing, "PC_PATH_MAX", 4096)
    if len(os.fsencode(str(path))) >= path_max:
        raise ConfigError(f"{where} is longer than {path_max} bytes; allowed: a shorter path")
    try:
        if existing == path:
            descriptor, probe = tempfile.mkstemp(dir=path, prefix=".jetsph-write-test-")
            os.close(descriptor)
            os.unlink(probe)
        else:
            os.rmdir(tempfile.mkdtemp(dir=existing, prefix=".jetsph-write-test-"))
    except OSError as exc:
        action = "cannot write in it" if existing == path else f"cannot create it in {existing}"
        raise ConfigError(f"{where}: {action} ({exc.strerror or exc}); allowed: a directory"
                          " this user can write") from None  # fmt: skip


def _path_limit(path: Path, name: str, default: int) -> int:
    try:
        return os.pathconf(path, name)
    except (OSError, ValueError):
        return default


def check_before_compute(config: Mapping | RunConfig, setup: SceneSetup) -> RunPlan:
    """The checks of a run of `config` on a built scene before compute: the probes, the
    budget and the output directory (the scene's own checks ran when it was built)."""
    typed = run_config(config)
    if typed.probes is not None:
        check_probe_points(typed.to_dict()["probes"], setup.domain)
    plan = check_plan(typed, setup.dx)
    check_output_directory(typed.output.directory)
    return plan
