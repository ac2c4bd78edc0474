"""Command line: jetsph run | validate | verify | bench | scenes | info | analyse.

Exit codes (errors.py): 0 success, 1 a verification case failed, 2 bad input (config,
arguments, checkpoint, an output directory that another live run owns, an output that cannot
be written), 3 the run went unstable, 4 an MPI run aborted (an unexpected error on one rank,
or the watchdog: a rank that waited longer than run.collective_timeout). The solver, numba
and the scenes are imported by the commands that need them, so that `jetsph analyse` and
`--help` start without them.
"""

from __future__ import annotations

import argparse
import copy
import logging
import sys
from pathlib import Path

import yaml

from .errors import (
    EXIT_FAILED,
    EXIT_INPUT,
    EXIT_UNSTABLE,
    CheckpointError,
    ConfigError,
    DirectoryLockedError,
    SimulationError,
)
from .parallel.environment import end_with_workflow, launched_ranks

log = logging.getLogger("jetsph")


class UsageError(ValueError):
    """A malformed command-line argument (exit code 2, one line)."""


def int_list(text: str, option: str) -> list[int]:
    """A comma-separated list of integers >= 1 given as `option`, or UsageError."""
    try:
        values = [int(item) for item in text.split(",")]
    except ValueError:
        values = []
    if not values or min(values) < 1:
        raise UsageError(f"{option}: expected comma-separated integers >= 1, got {text!r}")
    return values


def resolve_config_path(arg: str) -> Path:
    """A config file, or the name of a built-in scene (its default config)."""
    from .scenes import SCENES, builtin_config

    path = Path(arg)
    if path.exists() or arg not in SCENES:
        return path
    return builtin_config(arg)


def read_config(arg: str, output: str | None = None, threads: int | None = None) -> dict:
    from .config import load_config
    from .scenes import scene_schemas

    config = load_config(resolve_config_path(arg), scene_schemas())
    if output is not None:
        config["output"]["directory"] = output
    if threads is not None:
        config["run"]["threads"] = threads
    return config


def cmd_run(args: argparse.Namespace) -> int:
    from .scenes import simulation

    config = read_config(args.config, args.output, args.threads)
    sim = simulation(config)
    log.info(
        "%s: %d particles (%d fluid), dx = %.4g m, output in %s",
        config["name"], sim.store.n, sim.n_fluid, sim.setup.dx, sim.directory,
    )  # fmt: skip
    sim.run(restart=args.restart)
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    from .scenes import preflight

    config = read_config(args.config)
    preflight(config)  # every check of run before compute: scene, probes, budget, output
    sys.stdout.write(yaml.safe_dump(copy.deepcopy(config), sort_keys=False))
    return 0


def cmd_scenes(args: argparse.Namespace) -> int:
    from .scenes import SCENES, builtin_config

    for name, module in SCENES.items():
        doc = (module.__doc__ or "").strip().splitlines()[0]
        sys.stdout.write(f"{name:14s} {doc}\n    default config: {builtin_config(name)}\n")
    return 0


def cmd_info(args: argparse.Namespace) -> int:
    """The derived numbers of an atomizer case beside Table 2, and the cost of its runs
    (atomizer/cases.py: numpy and yaml only); --write-config writes its run config."""
    from .atomizer.cases import info_text, run_config

    sys.stdout.write(info_text(args.case, args.scale) + "\n")
    if args.write_config:
        from .config import validate_config
        from .scenes import scene_schemas

        config = validate_config(run_config(args.case, args.scale, args.spacing), scene_schemas())
        Path(args.write_config).write_text(yaml.safe_dump(config, sort_keys=False))
    return 0


def cmd_verify(args: argparse.Namespace) -> int:
    from .verify.runner import check_cases, run_verification

    if launched_ranks() > 1:
        raise ConfigError(
            "ranks: a verification case measures its error in one process; allowed: 1 rank"
            " (MPI runs: jetsph run)"
        )

    cases = args.cases.split(",") if args.cases else None
    try:
        check_cases(cases or ())
    except ValueError as exc:
        raise UsageError(f"--cases: {exc}") from None
    ladder = int_list(args.ladder, "--ladder") if args.ladder else None
    rows = run_verification(cases, ladder, Path(args.csv), quick=args.quick, threads=args.threads)
    failed = [r for r in rows if r["passed"] is False]
    return 1 if failed else 0


def cmd_bench(args: argparse.Namespace) -> int:
    if args.ranks:
        from .bench_mpi import run_mpi_benchmark

        side = round(args.particles**0.5)
        ranks = int_list(args.ranks, "--ranks")
        for scene in args.scene or ("taylor_green",):
            run_mpi_benchmark(scene, side, args.steps, ranks)
        return 0
    from .bench import run_benchmarks

    threads = int_list(args.threads, "--threads")
    if args.scene:
        run_benchmarks(args.particles, threads, args.steps, tuple(args.scene))
    else:
        run_benchmarks(args.particles, threads, args.steps)
    return 0


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="jetsph", description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    parser.add_argument("-q", "--quiet", action="store_true", help="warnings and errors only")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("run", help="run a scene from its YAML config")
    p.add_argument("config", help="config file, or a built-in scene name (see 'jetsph scenes')")
    p.add_argument("--restart", action="store_true", help="continue from the latest checkpoint")
    p.add_argument("--output", help="override output.directory")
    p.add_argument("--threads", type=positive_int, help="override run.threads (numba threads)")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("validate", help="check a config and print it with defaults filled in")
    p.add_argument("config")
    p.set_defaults(func=cmd_validate)

    p = sub.add_parser("scenes", help="list the built-in scenes and their default configs")
    p.set_defaults(func=cmd_scenes)

    p = sub.add_parser("info", help="an atomizer case: derived numbers vs Table 2, cost")
    p.add_argument("case", help="case of the table (atomizer/cases.yaml), e.g. A")
    p.add_argument("--scale", default="demo", help="smoke, demo or paper (default demo)")
    p.add_argument("--spacing", type=float, help="--write-config: the spacing of the ladder")
    p.add_argument("--write-config", help="also write the case's run config to this file")
    p.set_defaults(func=cmd_info)

    p = sub.add_parser("verify", help="run the verification cases over resolution ladders")
    p.add_argument("--cases", help="comma-separated case names (default: all)")
    p.add_argument("--ladder", help="comma-separated resolutions overriding each case's ladder")
    p.add_argument("--csv", default="results/verification.csv", help="where to write the CSV")
    p.add_argument("--quick", action="store_true", help="the small sizes of the test suite")
    p.add_argument("--threads", type=positive_int, help="numba threads per run (default: 1)")
    p.set_defaults(func=cmd_verify)

    p = sub.add_parser("bench", help="particle-steps per second and memory per particle")
    p.add_argument(
        "--particles", type=positive_int, default=40000, help="Taylor-Green particle count"
    )
    p.add_argument("--threads", default="1,2", help="comma-separated numba thread counts")
    p.add_argument("--steps", type=positive_int, default=200, help="timed steps per measurement")
    p.add_argument(
        "--scene", action="append", choices=("taylor_green", "square_droplet", "atomizer"),
        help="benchmark only this scene (repeatable; default: taylor_green at --particles and"
        " square_droplet at 6400 and 40000 particles; atomizer: case D at the demo scale)",
    )  # fmt: skip
    p.add_argument(
        "--ranks", help="comma-separated MPI rank counts: time the decomposition instead (halo"
        " and migration shares per step, and the halo model for the paper's 5.83 M particles)",
    )  # fmt: skip
    p.set_defaults(func=cmd_bench)

    from .analysis.cli import add_parsers

    add_parsers(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    level = logging.DEBUG if args.verbose else logging.WARNING if args.quiet else logging.INFO
    fmt = "%(asctime)s %(levelname)s %(name)s: %(message)s"
    end_with_workflow()
    if launched_ranks() > 1:
        return _main_mpi(args, level, fmt)
    logging.basicConfig(level=level, format=fmt, force=True)
    return _dispatch(args)


def _main_mpi(args: argparse.Namespace, level: int, fmt: str) -> int:
    """Under MPI: rank 0 logs as asked, the others warnings and errors only, tagged with
    their rank. Bad input and an unstable run are seen by every rank together (the config
    and checkpoint are read by all, the health check's verdict is shared), so every rank
    leaves with the same code. A failure of one rank alone (an output it cannot write, an
    unexpected error: code 4) aborts all of them: the others would otherwise wait for it
    forever at the next collective."""
    from mpi4py import MPI

    rank = MPI.COMM_WORLD.Get_rank()
    if rank > 0:
        level, fmt = max(level, logging.WARNING), f"[rank {rank}] {fmt}"
    logging.basicConfig(level=level, format=fmt, force=True)
    try:
        return _dispatch(args, shared_io=False)
    except OSError as exc:  # perhaps on this rank only (rank 0 writes the outputs)
        log.error("cannot read or write %s: %s", exc.filename or "a file", exc.strerror or exc)
        code = EXIT_INPUT
    except BaseException:
        log.exception("rank %d failed; aborting all ranks", rank)
        code = EXIT_FAILED
    # This rank alone fails: leaving would leave the others waiting at the next collective.
    MPI.COMM_WORLD.Abort(code)
    return code


def _dispatch(args: argparse.Namespace, shared_io: bool = True) -> int:
    """Run the command; expected failures become an exit code and a one-line message
    (OSError too unless shared_io is false: then it is the caller's to handle)."""
    try:
        return args.func(args)
    except ConfigError as exc:
        log.error("config error:\n%s", exc)
        return EXIT_INPUT
    except UsageError as exc:
        log.error("jetsph %s: %s", args.command, exc)
        return EXIT_INPUT
    except (CheckpointError, DirectoryLockedError) as exc:
        log.error("%s", exc)
        return EXIT_INPUT
    except SimulationError as exc:
        log.error("simulation stopped: %s", exc)
        return EXIT_UNSTABLE
    except OSError as exc:  # e.g. an output directory that cannot be written
        if not shared_io:
            raise
        log.error("cannot read or write %s: %s", exc.filename or "a file", exc.strerror or exc)
        return EXIT_INPUT


if __name__ == "__main__":
    sys.exit(main())
