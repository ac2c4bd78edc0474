"""``jetsph analyse ...``: spectra, delays, table3, profile, convergence, cross-curve,
snapshot, series and domain.

Every subcommand returns an exit code: 0 on success, 2 on bad input (a missing or invalid
file, an unknown probe or field, a malformed argument), with a one-line error naming it.
scipy, pandas and matplotlib are imported only when a subcommand runs.
"""

from __future__ import annotations

import argparse
import functools
import logging
from collections.abc import Callable
from pathlib import Path

from ..errors import EXIT_INPUT

log = logging.getLogger("jetsph")

Command = Callable[[argparse.Namespace], int]
CROSS_CONSTANTS = ("mu0", "mu_inf", "tau", "m")  # keywords of plotting.cross_curve_figure


def parse_pairs(text: str) -> list[tuple[str, str]]:
    """'P10:P15,P10:P20' -> [('P10', 'P15'), ('P10', 'P20')]."""
    pairs = []
    for item in text.split(","):
        names = item.strip().split(":")
        if len(names) != 2 or not all(names):
            raise ValueError(f"bad probe pair {item!r}: expected NAME:NAME, e.g. P10:P15")
        pairs.append((names[0], names[1]))
    return pairs


def parse_values(text: str, option: str) -> dict[str, float]:
    """'A=251,B=755' -> {'A': 251.0, 'B': 755.0}."""
    values = {}
    for item in filter(None, (part.strip() for part in text.split(","))):
        case, sep, number = item.partition("=")
        try:
            if not (sep and case):
                raise ValueError
            values[case] = float(number)
        except ValueError:
            raise ValueError(f"{option}: bad entry {item!r}, expected CASE=NUMBER") from None
    return values


def existing_files(paths: list[str], what: str) -> list[str]:
    """``paths``, or ValueError naming the first that is not a file."""
    for path in paths:
        if not Path(path).is_file():
            raise ValueError(f"no such {what} file: {path}")
    return paths


def _guarded(command: Command) -> Command:
    """Run ``command``; bad input (ValueError, incl. ProbeDataError, or OSError) -> one line, 2."""

    @functools.wraps(command)
    def run(args: argparse.Namespace) -> int:
        try:
            return command(args)
        except (ValueError, OSError) as exc:
            log.error("analyse %s: %s", args.analysis, exc)
            return EXIT_INPUT

    return run


def cmd_spectra(args: argparse.Namespace) -> int:
    import pandas as pd

    from ..plotting import probe_figure
    from .probe_data import load_probes
    from .spectra import csd_raw, csd_welch, find_fundamental
    from .tables import write_csv

    signals = load_probes(args.probes)
    pairs = parse_pairs(args.pairs)
    rows, spectra = [], {}
    for a, b in pairs:
        s_a, s_b = signals.signal(a, args.quantity), signals.signal(b, args.quantity)
        dt = signals.sample_interval
        if args.method == "welch":
            freqs, csd = csd_welch(s_a, s_b, dt, nperseg=args.nperseg)
        else:
            freqs, csd = csd_raw(s_a, s_b, dt, pad=args.pad)
        peak = find_fundamental(
            freqs, csd, signals.duration, f_min=args.f_min, f_max=args.f_max,
            threshold=args.threshold,
        )  # fmt: skip
        log.info("%s:%s f0 = %s Hz, f1 = %s Hz %s", a, b, peak.f0, peak.f1, peak.reason)
        spectra[f"{a}-{b}"] = (freqs, csd)
        rows.append(
            {"pair": f"{a}:{b}", "probe_i": a, "probe_j": b, "method": args.method,
             "f0": peak.f0, "f1": peak.f1, "significance": peak.significance,
             "threshold": peak.threshold, "resolution": peak.resolution, "reason": peak.reason}
        )  # fmt: skip
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write_csv(pd.DataFrame(rows).set_index("pair"), out / "spectra.csv")
    first = rows[0]
    found = [row["f0"] for row in rows if row["f0"] is not None]
    probe_figure(
        signals.time,
        {name: signals.signal(name, args.quantity) for name in pairs[0]},
        spectra,
        out / "csd",
        peaks=[f for f in (first["f0"], first["f1"]) if f is not None],
        f_max=args.plot_f_max or args.f_max or (4.0 * max(found) if found else None),
        title=f"{args.title or Path(args.probes).name}: {args.quantity}, {args.method} CSD",
    )
    return 0


def cmd_delays(args: argparse.Namespace) -> int:
    import pandas as pd

    from .delays import convective_velocity, time_delay
    from .probe_data import load_probes
    from .tables import write_csv
    from .velocities import dimotakis_velocity

    signals = load_probes(args.probes)
    u_d = dimotakis_velocity(*args.dimotakis) if args.dimotakis else None
    rows = []
    for a, b in parse_pairs(args.pairs):
        s_a, s_b = signals.signal(a, args.quantity), signals.signal(b, args.quantity)
        x_a, x_b = (signals.position[signals.index(name), 0] for name in (a, b))
        spacing = float(x_b - x_a)
        result = time_delay(
            s_a, s_b, signals.sample_interval, max_lag=args.max_lag, threshold=args.threshold
        )
        velocity = convective_velocity(spacing, result.delay) if result.delay else None
        log.info(
            "%s:%s delay %s s, velocity %s m/s %s", a, b, result.delay, velocity, result.reason
        )
        row = {"pair": f"{a}:{b}", "probe_i": a, "probe_j": b, "spacing": spacing,
               "delay": result.delay, "correlation": result.correlation,
               "velocity": velocity, "reason": result.reason}  # fmt: skip
        if u_d is not None:
            row["dimotakis_velocity"] = u_d
        rows.append(row)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write_csv(pd.DataFrame(rows).set_index("pair"), out / "delays.csv")
    return 0


def cmd_table3(args: argparse.Namespace) -> int:
    from .tables import table3, write_csv

    corrected = parse_values(args.corrected, "--corrected") if args.corrected else None
    table = table3(
        parse_values(args.simulated, "--simulated"),
        parse_values(args.reference, "--reference"),
        corrected=corrected,
        correction=not args.no_correction,
        factor=args.factor,
    )
    log.info("Table 3:\n%s", table.round(2).T.to_string())
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    write_csv(table, args.out)
    return 0


def cmd_profile(args: argparse.Namespace) -> int:
    import pandas as pd

    from ..plotting import profile_figure
    from .profiles import band_averaged_profile
    from .tables import write_csv

    profile = band_averaged_profile(
        existing_files(args.snapshots, "snapshot"),
        args.field,
        half_width=args.half_width,
        y0=args.y0,
        phase=args.phase,
        bins=args.bins,
        x_range=tuple(args.x_range) if args.x_range else None,
        component=args.component,
    )
    name = args.field if args.component is None else f"{args.field}{args.component}"
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    table = pd.DataFrame({"x": profile.x, "mean": profile.mean, "count": profile.count})
    write_csv(table.set_index("x"), out / f"profile_{name}.csv")
    phase = "all phases" if args.phase is None else f"phase {args.phase}"
    profile_figure(
        {f"{len(args.snapshots)} snapshots, {phase}": (profile.x, profile.mean)},
        out / f"profile_{name}",
        ylabel=name,
        title=f"|y - {args.y0:g}| < {args.half_width:g} m",
    )
    return 0


def cmd_convergence(args: argparse.Namespace) -> int:
    """Compare the outputs of `analyse spectra` / `analyse profile` of two resolutions."""
    import pandas as pd

    from .convergence import compare_frequencies, compare_profiles
    from .tables import write_csv

    ref, other = Path(args.reference), Path(args.other)
    rows = []
    if (ref / "spectra.csv").is_file() and (other / "spectra.csv").is_file():
        a, b = (pd.read_csv(d / "spectra.csv").set_index("pair") for d in (ref, other))
        for pair in a.index.intersection(b.index):
            f_ref, f_other = a.loc[pair, "f0"], b.loc[pair, "f0"]
            found = pd.notna(f_ref) and pd.notna(f_other)
            diff = compare_frequencies(float(f_ref), float(f_other)) if found else None
            missing = [name for name, f in (("reference", f_ref), ("other", f_other)) if pd.isna(f)]
            note = f"no clear peak at the {' and '.join(missing)} resolution" if missing else ""
            rows.append({"quantity": f"f0 {pair}", "reference": f_ref, "other": f_other,
                         "relative_difference": diff, "note": note})  # fmt: skip
    for path in sorted(ref.glob("profile_*.csv")):
        twin = other / path.name
        if twin.is_file():
            a, b = pd.read_csv(path), pd.read_csv(twin)
            try:
                diff, note = compare_profiles(a["x"], a["mean"], b["x"], b["mean"]), ""
            except ValueError as exc:  # e.g. no liquid in the band yet: a result, not an error
                diff, note = None, str(exc)
            rows.append({"quantity": path.stem, "reference": "", "other": "",
                         "relative_difference": diff, "note": note})  # fmt: skip
    if not rows:
        raise ValueError(
            f"nothing to compare: no spectra.csv or profile_*.csv in both {ref} and {other}"
        )
    table = pd.DataFrame(rows).set_index("quantity")
    log.info("convergence %s -> %s:\n%s", ref, other, table.to_string())
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    write_csv(table, args.out)
    return 0


def cmd_cross_curve(args: argparse.Namespace) -> int:
    from ..plotting import cross_curve_figure

    constants = {key: getattr(args, key) for key in CROSS_CONSTANTS}
    given = {key: value for key, value in constants.items() if value is not None}
    cross_curve_figure(Path(args.out) / "cross_curve", **given)
    return 0


def cmd_snapshot(args: argparse.Namespace) -> int:
    from ..io import read_snapshot
    from ..plotting import snapshot_figure

    fields, attrs = read_snapshot(existing_files([args.snapshot], "snapshot")[0])
    stem = Path(args.snapshot).stem
    title = f"{stem}, t = {attrs.get('time', float('nan')):.6g} s"
    snapshot_figure(
        fields, Path(args.out) / f"{stem}_{args.color}", color=args.color, title=title,
        window=args.window,
    )  # fmt: skip
    return 0


def cmd_series(args: argparse.Namespace) -> int:
    """Snapshots side by side in time order (the paper's Fig. 18) -> series.png."""
    from ..io import read_snapshot
    from ..plotting import snapshot_series_figure

    frames = []
    for path in existing_files(args.snapshots, "snapshot"):
        fields, attrs = read_snapshot(path)
        frames.append((float(attrs.get("time", float("nan"))), fields))
    snapshot_series_figure(
        sorted(frames, key=lambda frame: frame[0]), Path(args.out) / "series",
        color=args.color, window=args.window, columns=args.columns,
    )  # fmt: skip
    return 0


def cmd_domain(args: argparse.Namespace) -> int:
    """The atomizer's domain with walls, inlets, outlet and probes (paper Fig. 5)."""
    from ..atomizer.cases import WALL_LAYERS, load_table, run_config
    from ..atomizer.geometry import Geometry, layout
    from ..cli import read_config
    from ..config import validate_config
    from ..plotting import domain_figure
    from ..probe_sampler import probe_points
    from ..scenes import scene_schemas

    if args.config in load_table()["cases"]:
        config = validate_config(run_config(args.config, args.scale), scene_schemas())
    else:
        config = read_config(args.config)
    if config["scene"]["type"] != "atomizer":
        raise ValueError(f"{args.config}: scene {config['scene']['type']!r}, not an atomizer")
    scene = config["scene"]
    dx = args.spacing or scene["spacing"]
    lay = layout(Geometry.from_scene(scene), dx, WALL_LAYERS)
    points = probe_points(config["probes"])[1] if "probes" in config else None
    title = f"{config['name']}: {len(lay.x)} points at dx = {dx * 1e6:g} um"
    domain_figure(lay, Path(args.out) / "domain", probes=points, title=title)
    return 0


def add_parsers(subparsers: argparse._SubParsersAction) -> None:
    """Register ``analyse`` and its subcommands on the top-level ``jetsph`` subparsers."""
    analyse = subparsers.add_parser("analyse", help="spectra, delays, tables and figures")
    sub = analyse.add_subparsers(dest="analysis", required=True)

    def probe_command(name: str, summary: str, command: Command) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=summary)
        p.add_argument("probes", help="probes.h5 written by a run")
        p.add_argument("--pairs", required=True, help="probe pairs, e.g. P10:P15,P10:P20")
        p.add_argument("--quantity", default="liquid", help="liquid, liquid_fraction or a field")
        p.add_argument("--out", required=True, help="output directory")
        p.set_defaults(func=_guarded(command))
        return p

    p = probe_command(
        "spectra", "CSD of probe pairs, f0 and f1 -> spectra.csv, csd.png", cmd_spectra
    )
    p.add_argument("--method", choices=("raw", "welch"), default="raw", help="CSD estimate")
    p.add_argument("--pad", type=int, default=1, help="zero-padding factor of the raw CSD")
    p.add_argument("--nperseg", type=int, help="Welch segment length (default: T / 4)")
    p.add_argument("--f-min", type=float, help="lowest frequency searched (default 2 / duration)")
    p.add_argument("--f-max", type=float, help="highest frequency searched (default Nyquist)")
    p.add_argument("--threshold", type=float, help="peak over noise floor (default: from bins)")
    p.add_argument("--title", help="the figure's title (default: the probe file's name)")
    p.add_argument("--plot-f-max", type=float, help="the figure's frequency axis up to this [Hz]")

    p = probe_command("delays", "cross-correlation delays, velocities -> delays.csv", cmd_delays)
    p.add_argument("--max-lag", type=float, help="largest |delay| searched [s] (default T / 2)")
    p.add_argument("--threshold", type=float, default=0.3, help="least peak correlation")
    p.add_argument(
        "--dimotakis", type=float, nargs=4, metavar=("RHO_L", "U_L", "RHO_G", "U_G"),
        help="add the Dimotakis velocity (Eq. 17) of these densities and velocities",
    )  # fmt: skip

    p = sub.add_parser("convergence", help="two resolutions: f0 and profile differences -> a CSV")
    p.add_argument("reference", help="analysis directory of the reference (finer) run")
    p.add_argument("other", help="analysis directory of the other run")
    p.add_argument("--out", required=True, help="CSV file")
    p.set_defaults(func=_guarded(cmd_convergence))

    p = sub.add_parser("table3", help="Table 3: simulated, corrected, experiment, deviations")
    p.add_argument("--simulated", required=True, help="e.g. A=251,B=755")
    p.add_argument("--reference", required=True, help="experiment, e.g. A=524,B=1479")
    p.add_argument("--corrected", help="explicit corrected values, e.g. B=1486 (default: x2)")
    p.add_argument("--no-correction", action="store_true", help="leave out the corrected columns")
    p.add_argument("--factor", type=float, default=2.0, help="correction factor (2D flapping)")
    p.add_argument("--out", required=True, help="CSV file")
    p.set_defaults(func=_guarded(cmd_table3))

    p = sub.add_parser("profile", help="time- and band-averaged field against x (Fig. 17)")
    p.add_argument("snapshots", nargs="+", help="snapshot files")
    p.add_argument("--field", required=True, help="e.g. pressure, viscosity, velocity")
    p.add_argument("--component", type=int, choices=(0, 1), help="component of a vector field")
    p.add_argument("--phase", type=int, help="only particles of this phase id")
    p.add_argument("--y0", type=float, default=0.0, help="band centre [m]")
    p.add_argument("--half-width", type=float, required=True, help="band half-width [m]")
    p.add_argument("--bins", type=int, default=30, help="number of x bins")
    p.add_argument("--x-range", type=float, nargs=2, metavar=("LO", "HI"), help="x range [m]")
    p.add_argument("--out", required=True, help="output directory")
    p.set_defaults(func=_guarded(cmd_profile))

    p = sub.add_parser("cross-curve", help="Cross-model viscosity against shear rate (Fig. 2)")
    for key in CROSS_CONSTANTS:
        p.add_argument(f"--{key.replace('_', '-')}", type=float, help="default: liquid L2")
    p.add_argument("--out", required=True, help="output directory")
    p.set_defaults(func=_guarded(cmd_cross_curve))

    p = sub.add_parser("domain", help="atomizer domain: walls, inlets, outlet, probes (Fig. 5)")
    p.add_argument("config", help="an atomizer config file, or a case of the table (e.g. A)")
    p.add_argument("--scale", default="demo", help="a case's scale (default demo)")
    p.add_argument("--spacing", type=float, help="draw at this spacing instead [m]")
    p.add_argument("--out", required=True, help="output directory")
    p.set_defaults(func=_guarded(cmd_domain))

    window = {"type": float, "nargs": 4, "metavar": ("X0", "X1", "Y0", "Y1"),
              "help": "draw only the particles inside this window [m] (a close-up)"}  # fmt: skip
    p = sub.add_parser("snapshot", help="particles of a snapshot coloured by phase or a field")
    p.add_argument("snapshot", help="snapshot file")
    p.add_argument("--color", default="phase", help="phase or any field")
    p.add_argument("--window", **window)
    p.add_argument("--out", required=True, help="output directory")
    p.set_defaults(func=_guarded(cmd_snapshot))

    p = sub.add_parser("series", help="snapshots in time order on one page (Fig. 18)")
    p.add_argument("snapshots", nargs="+", help="snapshot files")
    p.add_argument("--color", default="phase", help="phase or any field")
    p.add_argument("--window", **window)
    p.add_argument("--columns", type=int, default=4, help="frames per row")
    p.add_argument("--out", required=True, help="output directory")
    p.set_defaults(func=_guarded(cmd_series))
