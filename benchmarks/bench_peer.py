"""Peer benchmark: the same Taylor-Green vortex and square droplet in PySPH 1.0b2 and in
jetsph, on one core each, compared per particle-step (docs/performance.md).

- Taylor-Green (Re 100, periodic unit square, c = 10 U, quintic spline, h = dx): jetsph's
  built-in scene (shifting on) against PySPH's own example `pysph.examples.taylor_green` with
  its EDAC scheme in transport-velocity mode (summation density, one momentum pass with the
  EDAC pressure equation, kick-drift-kick) and its TVF scheme (the same with an equation of
  state instead of EDAC; it loses the vortex at h = dx here, so EDAC is the reference).
- Square droplet at density ratio 1 (the verification case square_droplet_ratio1): jetsph's
  built-in scene with the ambient phase given the droplet's properties, against PySPH's
  Adami, Hu & Adams (2010) surface-tension equations (`get_surface_tension_equations(...,
  'adami')`, the integrator of PySPH's square-droplet example) on the same lattice, with the
  same density, viscosity, sound speed, gamma, background pressure and sigma.

Each measurement runs in a fresh child process, single-threaded (NUMBA_NUM_THREADS=1, PySPH's
serial Cython); the repetitions alternate the two codes. Only the steps after WARMUP_STEPS are
timed: no set-up, compilation or output. PySPH is an optional dependency (the `peer` extra):
it is imported only inside the functions that drive it.
"""

from __future__ import annotations

import argparse
import csv
import importlib.util
import json
import logging
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from jetsph.bench import WARMUP_STEPS, bench_config, measure
from jetsph.scenes import simulation
from jetsph.verify.multiphase import with_density_ratio
from jetsph.verify.shape import radius_spread

log = logging.getLogger(__name__)

PEER_CASES = ("taylor_green", "square_droplet")
GOALS = {"taylor_green": 3.0, "square_droplet": 5.0}  # jetsph / PySPH per core (issue 8)
# jetsph variants per case: "" is the built-in config (the headline; the droplet without
# artificial viscosity, as PySPH's), "av" the droplet with Monaghan's alpha = 0.2 (its
# built-in config before the default's regularisation held it without: docs/performance.md).
JETSPH_VARIANTS = {"taylor_green": ("",), "square_droplet": ("", "av")}
AV_ALPHA = 0.2
# PySPH schemes per case, the reference (the one that passes the physics check) first.
PYSPH_SCHEMES = {"taylor_green": ("edac", "tvf"), "square_droplet": ("adami",)}
# PySPH's fastest serial neighbour option measured here: one neighbour list per step, reused
# by every group (its default rebuilds per group; --cache-nnps was 7 % faster on Taylor-Green).
PYSPH_OPTIONS = ("--cache-nnps",)
CHECK_SIDE = {"taylor_green": 50, "square_droplet": 40}
CHECK_TIME = {"taylor_green": 0.2, "square_droplet": 1.0}  # s of simulated time
TG_KE_TOLERANCE = 0.05  # relative, of E(t)/E(0) against exp(-16 pi^2 nu t / L^2)
CSV_FIELDS = (
    "case", "code", "side", "particles", "repeat", "steps", "wall_s", "particle_steps_per_s",
    "us_per_particle_step",
)  # fmt: skip


def pysph_available() -> bool:
    """Whether PySPH can be imported (the `peer` extra is installed)."""
    return importlib.util.find_spec("pysph") is not None


def jetsph_edit(case: str, variant: str = "") -> Callable[[dict], dict] | None:
    """The config edit that makes jetsph's built-in scene the peer case: density ratio 1 for
    the droplet (the ambient phase takes the droplet's density, sound speed and viscosity);
    variant "av" also turns the artificial viscosity on (alpha = AV_ALPHA)."""
    if variant not in JETSPH_VARIANTS.get(case, ("",)):
        raise ValueError(f"jetsph variant {variant!r} for {case!r}; allowed: {JETSPH_VARIANTS}")
    if case != "square_droplet":
        return None

    def edit(config: dict) -> dict:
        config = with_density_ratio(config, 1)
        if variant == "av":
            config["physics"]["artificial_viscosity"] = AV_ALPHA
        return config

    return edit


def measure_jetsph(case: str, side: int, steps: int, variant: str = "") -> dict:
    """jetsph's particle-steps per second on one thread (bench.measure)."""
    r = measure(case, side, steps, 1, jetsph_edit(case, variant))
    code = f"jetsph-{variant}" if variant else "jetsph"
    return {**_row(case, code, side, r["particles"], steps, r["wall_s"]),
            "profile_s": r["profile_s"]}  # fmt: skip


def codes_of(case: str, with_pysph: bool = True) -> list[str]:
    """The jetsph variants ("jetsph", "jetsph-<variant>") and, `with_pysph`, the PySPH ones
    ("pysph-<scheme>") of a case."""
    jet = [f"jetsph-{v}" if v else "jetsph" for v in JETSPH_VARIANTS.get(case, ("",))]
    return jet + ([f"pysph-{scheme}" for scheme in PYSPH_SCHEMES[case]] if with_pysph else [])


def measure_pysph(case: str, side: int, steps: int, scheme: str) -> dict:
    """PySPH's particle-steps per second (real particles, serial): the wall time between the
    end of warm-up step WARMUP_STEPS and the end of the last step, taken by a post-step
    callback, so set-up, compilation and the initial force evaluation are left out."""
    with tempfile.TemporaryDirectory() as tmp:
        app = pysph_app(case, side, tmp, scheme, max_steps=WARMUP_STEPS + steps)
        stamps: list[float] = []
        app.solver.add_post_step_callback(lambda solver: stamps.append(time.perf_counter()))
        app.solver.solve(show_progress=False)
        if len(stamps) != WARMUP_STEPS + steps:
            raise RuntimeError(f"PySPH ran {len(stamps)} steps, {WARMUP_STEPS + steps} asked")
        wall = stamps[-1] - stamps[WARMUP_STEPS - 1]
        n = int(app.particles[0].get_number_of_particles(real=True))
        return _row(case, f"pysph-{scheme}", side, n, steps, wall)


def _row(case: str, code: str, side: int, n: int, steps: int, wall: float) -> dict:
    return {
        "case": case, "code": code, "side": side, "particles": n, "steps": steps,
        "wall_s": wall, "particle_steps_per_s": n * steps / wall,
        "us_per_particle_step": 1e6 * wall / (n * steps),
    }  # fmt: skip


def droplet_parameters(side: int) -> dict:
    """The square droplet's parameters from jetsph's validated config at ratio 1."""
    with tempfile.TemporaryDirectory() as tmp:
        config = bench_config("square_droplet", side, 1, tmp, jetsph_edit("square_droplet"))
    ph = config["phases"][0]
    st = config["physics"]["surface_tension"][0]
    return {
        "length": config["scene"]["length"], "square_side": config["scene"]["side"],
        "density": ph["density"], "viscosity": ph["viscosity"],
        "sound_speed": ph["sound_speed"], "gamma": ph["gamma"],
        "background_pressure": config["physics"]["background_pressure"],
        "sigma": st["coefficient"], "time_factors": config["time"],
    }  # fmt: skip


def droplet_time_step(par: dict, dx: float) -> float:
    """jetsph's time-step policy at rest (docs/numerics.md): acoustic, viscous, capillary."""
    f, h = par["time_factors"], dx
    nu = par["viscosity"] / par["density"]
    return min(
        f["cfl"] * h / par["sound_speed"],
        f["viscous_factor"] * h * h / nu,
        f["capillary_factor"] * math.sqrt(par["density"] * h**3 / (2.0 * math.pi * par["sigma"])),
    )


def pysph_app(
    case: str, side: int, directory: str, scheme: str, max_steps: int, t_end: float = math.inf
):
    """A set-up (compiled) PySPH Application of the peer case with `scheme` (one of
    PYSPH_SCHEMES[case]), output disabled."""
    if scheme not in PYSPH_SCHEMES.get(case, ()):
        raise ValueError(f"PySPH scheme {scheme!r} for {case!r}; allowed: {PYSPH_SCHEMES}")
    argv = ["-q", "--disable-output", "--max-steps", str(max_steps), *PYSPH_OPTIONS]
    if case == "taylor_green":
        from pysph.examples.taylor_green import TaylorGreen

        app = TaylorGreen(output_dir=directory)
        argv += ["--scheme", scheme, "--nx", str(side), "--hdx", "1.0", "--re", "100"]
    else:
        app = _pysph_droplet_class()(output_dir=directory)
        app.peer_side, app.peer = side, droplet_parameters(side)
    app.setup(argv)
    if math.isfinite(t_end):
        app.solver.set_final_time(t_end)
    return app


def _pysph_droplet_class():
    """PySPH's square droplet with Adami's CSF at jetsph's parameters (class built lazily, so
    that importing this module does not import PySPH)."""
    from pysph.base.kernels import QuinticSpline
    from pysph.base.nnps import DomainManager
    from pysph.base.utils import get_particle_array
    from pysph.solver.application import Application
    from pysph.solver.solver import Solver
    from pysph.sph.integrator import PECIntegrator
    from pysph.sph.integrator_step import TransportVelocityStep
    from pysph.sph.surface_tension import get_surface_tension_equations

    props = [
        "V", "color", "cx", "cy", "cz", "nx", "ny", "nz", "ddelta", "kappa", "N", "wij_sum",
        "nu", "alpha", "uhat", "vhat", "what", "auhat", "avhat", "awhat", "vmag2",
    ]  # fmt: skip

    class PeerSquareDroplet(Application):
        peer_side: int
        peer: dict

        def _dx(self) -> float:
            return self.peer["length"] / self.peer_side

        def create_particles(self):
            par, dx = self.peer, self._dx()
            L = par["length"]
            x, y = np.mgrid[0.5 * dx : L : dx, 0.5 * dx : L : dx]
            x, y = x.ravel(), y.ravel()
            rho0 = par["density"]
            fluid = get_particle_array(
                name="fluid", x=x, y=y, h=dx, m=rho0 * dx * dx, rho=rho0,
                cs=par["sound_speed"], additional_props=props,
            )  # fmt: skip
            half = 0.5 * par["square_side"]
            inside = (np.abs(x - 0.5 * L) < half) & (np.abs(y - 0.5 * L) < half)
            fluid.color[:] = inside.astype(float)
            fluid.V[:] = 1.0 / (dx * dx)
            # MomentumEquationViscosityAdami reads `nu` as Hu & Adams' dynamic viscosity.
            fluid.nu[:] = par["viscosity"]
            fluid.alpha[:] = par["sigma"]
            return [fluid]

        def create_domain(self):
            L = self.peer["length"]
            return DomainManager(
                xmin=0, xmax=L, ymin=0, ymax=L, periodic_in_x=True, periodic_in_y=True
            )

        def create_solver(self):
            dt = droplet_time_step(self.peer, self._dx())
            integrator = PECIntegrator(fluid=TransportVelocityStep())
            return Solver(
                kernel=QuinticSpline(dim=2), dim=2, integrator=integrator, dt=dt, tf=1e30,
                adaptive_timestep=False,
            )  # fmt: skip

        def create_equations(self):
            par, h = self.peer, self._dx()
            return get_surface_tension_equations(
                ["fluid"], [], "adami", par["density"], par["background_pressure"],
                par["sound_speed"], 0, 0.8, 1.25, par["viscosity"], par["sigma"], 2,
                0.01 / h, par["gamma"], real=False,
            )  # fmt: skip

    return PeerSquareDroplet


# --- physics check: both codes run the intended case -------------------------------------


def check_jetsph(case: str, side: int, t_end: float, variant: str = "") -> dict:
    """jetsph to t_end: Taylor-Green kinetic energy ratio, droplet radius spread."""
    with tempfile.TemporaryDirectory() as tmp:
        sim = simulation(bench_config(case, side, 1, tmp, jetsph_edit(case, variant)))
        sim.initialise()
        s = sim.store
        if case == "taylor_green":
            e0 = _energy(s["m"], s["u"], s["v"])
            sim.advance_to(t_end)
            out = {"ke_ratio": _energy(s["m"], s["u"], s["v"]) / e0}
        else:
            drop = sim.setup.info["droplet_phase"]

            def spread() -> float:
                d = s["phase"] == drop
                return radius_spread(s["x"][d], s["y"][d], s["vol"][d])

            start = spread()
            sim.advance_to(t_end)
            out = {"spread_start": start, "spread_end": spread()}
        out["u_max"] = float(np.hypot(s["u"], s["v"]).max())
        code = f"jetsph-{variant}" if variant else "jetsph"
        return {"case": case, "code": code, "side": side, "t": sim.t, "steps": sim.step,
                **out}  # fmt: skip


def check_pysph(case: str, side: int, t_end: float, scheme: str) -> dict:
    """PySPH to t_end, the same measures as check_jetsph (real particles only)."""
    with tempfile.TemporaryDirectory() as tmp:
        app = pysph_app(case, side, tmp, scheme, max_steps=1 << 30, t_end=t_end)
        f = app.particles[0]

        def real() -> np.ndarray:
            return np.asarray(f.tag) == 0

        if case == "taylor_green":
            e0 = _energy(f.m[real()], f.u[real()], f.v[real()])
        else:
            start = _pysph_spread(f)
        app.solver.solve(show_progress=False)
        r = real()
        if case == "taylor_green":
            out = {"ke_ratio": _energy(f.m[r], f.u[r], f.v[r]) / e0}
        else:
            out = {"spread_start": start, "spread_end": _pysph_spread(f)}
        out["u_max"] = float(np.hypot(f.u[r], f.v[r]).max())
        return {"case": case, "code": f"pysph-{scheme}", "side": side, "t": app.solver.t,
                "steps": app.solver.count, **out}  # fmt: skip


def _pysph_spread(f) -> float:
    d = (np.asarray(f.tag) == 0) & (np.asarray(f.color) > 0.5)
    # SummationDensitySourceMass gives V = rho / m = sum_b W_ab: jetsph's Eq. 6 volume.
    vol = 1.0 / np.asarray(f.V)[d] if np.all(np.asarray(f.V)[d] > 0) else None
    if vol is None:  # before the first density pass: the lattice volume
        vol = np.full(int(d.sum()), float(f.m[0] / f.rho[0]))
    return radius_spread(np.asarray(f.x)[d], np.asarray(f.y)[d], vol)


def _energy(m, u, v) -> float:
    return float(0.5 * np.sum(np.asarray(m) * (np.asarray(u) ** 2 + np.asarray(v) ** 2)))


def judge_checks(checks: list[dict]) -> list[dict]:
    """Pass/fail per case: Taylor-Green E(t)/E(0) of each code within TG_KE_TOLERANCE of the
    exact decay; the droplet: finite, and each code's radius spread has shrunk."""
    out = []
    for case in dict.fromkeys(c["case"] for c in checks):
        rows = [c for c in checks if c["case"] == case]
        for c in rows:
            ok = all(math.isfinite(v) for v in c.values() if isinstance(v, float))
            if case == "taylor_green":
                nu = 0.01  # Re 100 in both codes (U = L = 1)
                c["ke_exact"] = math.exp(-16.0 * math.pi**2 * nu * c["t"])
                c["ke_error"] = c["ke_ratio"] / c["ke_exact"] - 1.0
                ok = ok and abs(c["ke_error"]) < TG_KE_TOLERANCE
            else:
                ok = ok and c["spread_end"] < c["spread_start"]
            c["passed"] = bool(ok)
            out.append(c)
    return out


# --- driver ------------------------------------------------------------------------------


def _child(kind: str, code: str, case: str, side: int, n: float) -> dict:
    env = {**os.environ, "NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "JETSPH_THREADS": "1"}
    cmd = [sys.executable, __file__, "child", kind, code, case, str(side), repr(n)]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stderr[-4000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def steps_for(particles: int, particle_steps: float) -> int:
    """Timed steps for about `particle_steps` particle-steps (at least 10)."""
    return max(10, round(particle_steps / particles))


def run_peer(
    sides: Sequence[int],
    particle_steps: float,
    repeats: int,
    cases: Sequence[str] = PEER_CASES,
    with_pysph: bool = True,
) -> list[dict]:
    """Timed rows for each case, side and repetition; the codes alternate, and their order
    reverses every repetition, so that all see the same machine load."""
    rows = []
    for case in cases:
        codes = codes_of(case, with_pysph)
        for side in sides:
            steps = steps_for(side * side, particle_steps)
            for rep in range(repeats):
                for code in codes if rep % 2 == 0 else codes[::-1]:
                    r = _child("time", code, case, side, steps)
                    r["repeat"] = rep
                    rows.append(r)
                    log.info(
                        "%s %s %d particles, repetition %d: %.3f M particle-steps/s",
                        case, code, r["particles"], rep + 1, r["particle_steps_per_s"] / 1e6,
                    )  # fmt: skip
    return rows


def run_checks(
    cases: Sequence[str] = PEER_CASES, with_pysph: bool = True, scale: float = 1.0
) -> list[dict]:
    """Each code to CHECK_TIME (times `scale`) at CHECK_SIDE, judged by judge_checks."""
    checks = []
    for case in cases:
        for code in codes_of(case, with_pysph):
            checks.append(_child("check", code, case, CHECK_SIDE[case], scale * CHECK_TIME[case]))
            log.info("check %s %s done", case, code)
    return judge_checks(checks)


def summarise(rows: list[dict]) -> list[dict]:
    """Per case, side and PySPH variant: best (fastest repetition) and median particle-steps/s
    of both codes, and jetsph / PySPH of both (the goal is judged on the medians)."""
    out = []
    for case, side in dict.fromkeys((r["case"], r["side"]) for r in rows):
        sel = [r for r in rows if (r["case"], r["side"]) == (case, side)]
        rates: dict[str, list[float]] = {}
        for r in sel:
            rates.setdefault(r["code"], []).append(r["particle_steps_per_s"])
        jets = [c for c in rates if c.startswith("jetsph")] or ["-"]
        peers = [c for c in rates if c.startswith("pysph")] or ["-"]
        for jcode, code in ((j, p) for j in jets for p in peers):
            s: dict = {"case": case, "side": side, "particles": sel[0]["particles"],
                       "jetsph": jcode, "pysph": code}  # fmt: skip
            jet = rates.get(jcode)
            if jet:
                s.update(jetsph_best=max(jet), jetsph_median=statistics.median(jet))
            if code in rates:
                s.update(pysph_best=max(rates[code]), pysph_median=statistics.median(rates[code]))
            if jet and code in rates:
                s["ratio_best"] = s["jetsph_best"] / s["pysph_best"]
                s["ratio_median"] = s["jetsph_median"] / s["pysph_median"]
                s["goal"] = GOALS[case]
                s["met"] = s["ratio_median"] >= GOALS[case]
            out.append(s)
    return out


def machine() -> dict:
    """Where and under what load the numbers were taken."""
    import numba

    versions = {"python": platform.python_version(), "numpy": np.__version__,
                "numba": numba.__version__}  # fmt: skip
    if pysph_available():
        import pysph

        versions["pysph"] = pysph.__version__
        if importlib.util.find_spec("Cython") is not None:
            import Cython

            versions["cython"] = Cython.__version__
    load = os.getloadavg() if hasattr(os, "getloadavg") else (math.nan,) * 3
    return {"cpu": platform.processor() or platform.machine(), "cpus": os.cpu_count(),
            "load_1_5_15": list(load), **versions}  # fmt: skip


def write_results(path: Path, rows: list[dict], doc: dict) -> None:
    """The timed rows as CSV at `path`, `doc` (summary, checks, machine) as JSON beside it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    path.with_suffix(".json").write_text(json.dumps({**doc, "rows": rows}, indent=1) + "\n")


def report(summary: list[dict], checks: list[dict], before: dict, after: dict) -> str:
    """The printed table: per case, size and PySPH variant the M particle-steps/s per core."""
    lines = [
        f"machine: {before['cpus']} CPUs ({before['cpu']}), load average (1/5/15 min)"
        f" {_load(before)} before, {_load(after)} after; " + ", ".join(
            f"{k} {v}" for k, v in before.items() if k not in ("cpu", "cpus", "load_1_5_15")
        ),
        f"{'case':<15} {'particles':>9} {'jetsph':<11} {'PySPH':<11} {'jetsph best/med':>16}"
        f" {'PySPH best/med':>16} {'ratio best/med':>15}  goal",
    ]  # fmt: skip
    for s in summary:
        j = _pair(s, "jetsph")
        p = _pair(s, "pysph")
        ratio = f"{s['ratio_best']:.2f}/{s['ratio_median']:.2f}" if "ratio_best" in s else "-"
        goal = (f"{s['goal']:.0f}x {'met' if s['met'] else 'missed'}" if "goal" in s
                else "")  # fmt: skip
        lines.append(
            f"{s['case']:<15} {s['particles']:>9} {s['jetsph']:<11} {s['pysph']:<11} {j:>16}"
            f" {p:>16}"
            f" {ratio:>15}  {goal}"
        )
    lines.append("(M particle-steps/s per core; best = fastest repetition, med = median)")
    for c in checks:
        if c["case"] == "taylor_green":
            what = (f"E/E0 {c['ke_ratio']:.4f}, exact {c['ke_exact']:.4f}"
                    f" ({100 * c['ke_error']:+.1f} %)")  # fmt: skip
        else:
            what = f"radius spread/R {c['spread_start']:.3f} -> {c['spread_end']:.3f}"
        lines.append(
            f"check {c['case']} {c['code']} {c['side']}x{c['side']} to t = {c['t']:.3g} s"
            f" ({c['steps']} steps): {what}, max|u| {c['u_max']:.3g}:"
            f" {'ok' if c['passed'] else 'FAILED'}"
        )
    return "\n".join(lines)


def run_peer_benchmark(
    sides: Sequence[int],
    particle_steps: float,
    repeats: int,
    csv_path: Path,
    cases: Sequence[str] = PEER_CASES,
    check: bool = True,
) -> tuple[str, bool]:
    """The whole peer benchmark: timings, physics checks, results files; returns the report
    and whether every reference run (jetsph and each case's first PySPH scheme) checked ok.
    Without PySPH only jetsph's side runs."""
    with_pysph = pysph_available()
    if not with_pysph:
        log.warning("PySPH is not installed (pip install -e '.[peer]'): jetsph's side only")
    before = machine()
    rows = run_peer(sides, particle_steps, repeats, cases, with_pysph)
    checks = run_checks(cases, with_pysph) if check else []
    after = machine()
    summary = summarise(rows)
    write_results(csv_path, rows, {"machine_before": before, "machine_after": after,
                                   "summary": summary, "checks": checks})  # fmt: skip
    log.info("wrote %s and %s", csv_path, csv_path.with_suffix(".json"))
    references = {f"pysph-{s[0]}" for s in PYSPH_SCHEMES.values()}
    ok = all(c["passed"] for c in checks if c["code"] in references or c["code"][0] == "j")
    return report(summary, checks, before, after), ok


def _pair(s: dict, code: str) -> str:
    if f"{code}_best" not in s:
        return "-"
    return f"{s[f'{code}_best'] / 1e6:.3f}/{s[f'{code}_median'] / 1e6:.3f}"


def _load(m: dict) -> str:
    return "/".join(f"{v:.2f}" for v in m["load_1_5_15"])


def child(kind: str, code: str, case: str, side_text: str, n: str) -> dict:
    """One child measurement: kind 'time' (n timed steps) or 'check' (to end time n), CODE
    jetsph[-variant] or pysph-<scheme>."""
    side = int(side_text)
    jet = code.startswith("jetsph")
    variant = code.removeprefix("jetsph").removeprefix("-") if jet else code.removeprefix("pysph-")
    if kind == "time":
        return (measure_jetsph(case, side, int(float(n)), variant) if jet
                else measure_pysph(case, side, int(float(n)), variant))  # fmt: skip
    return (check_jetsph(case, side, float(n), variant) if jet
            else check_pysph(case, side, float(n), variant))  # fmt: skip


def main(argv: Sequence[str] | None = None) -> int:
    """`python benchmarks/bench_peer.py [options]`: the benchmark (exit 1 if a reference run's
    physics check failed); `... child time|check CODE CASE SIDE N`: one child measurement."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["child"]:
        sys.stdout.write(json.dumps(child(*argv[1:6])) + "\n")
        return 0
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sides", default="100,200", help="comma-separated particles across")
    parser.add_argument(
        "--particle-steps", type=float, default=2e6,
        help="particle-steps per timed run (steps = this / particles, at least 10)",
    )  # fmt: skip
    parser.add_argument("--repeats", type=int, default=3, help="repetitions")
    parser.add_argument("--csv", default="results/bench_peer.csv", help="results CSV (+ .json)")
    parser.add_argument("--case", action="append", choices=PEER_CASES, help="repeatable")
    parser.add_argument("--no-check", action="store_true", help="skip the physics checks")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s")
    try:
        sides = [int(n) for n in args.sides.split(",")]
    except ValueError:
        parser.error(f"--sides: comma-separated integers, got {args.sides!r}")
    text, ok = run_peer_benchmark(
        sides, args.particle_steps, args.repeats, Path(args.csv),
        tuple(args.case or PEER_CASES), check=not args.no_check,
    )  # fmt: skip
    sys.stdout.write(text + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
