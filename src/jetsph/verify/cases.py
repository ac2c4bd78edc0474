"""The verification cases: each runs a built-in scene at one resolution and measures its
error against an exact solution. The test suite runs them small; `jetsph verify` runs the
whole resolution ladder and writes error and wall time per run to a CSV."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import load_config, overlay
from ..driver import Simulation
from ..exact_solutions import relative_l2
from ..kernels.interpolation import interpolate_at_particles
from ..scenes import builtin_config, scene_schemas, simulation
from . import air
from . import capillary as cap
from . import gas_liquid as gl
from . import multiphase as mp
from . import slice as sl
from .open_channel import open_channel
from .probe_advection import probe_advection

MORRIS_TIMES = (0.0225, 0.1125, 0.225)  # Morris, Fox & Zhu (1997), Fig. 3 and 4
STEADY_TIME = 1.0  # L^2/nu = 1 s: the slowest mode has decayed to e^{-pi^2} = 5e-5
_THREADS: ContextVar[int | None] = ContextVar("verify_threads", default=None)


@contextmanager
def numba_threads(threads: int | None) -> Iterator[None]:
    """Run the cases inside on `threads` numba threads (None: each scene's default)."""
    token = _THREADS.set(threads)
    try:
        yield
    finally:
        _THREADS.reset(token)


def case_config(scene: str, resolution: int, directory: Path, **scene_overrides) -> dict:
    """The built-in config of a scene at `resolution`, with outputs only at the end."""
    config = overlay(
        load_config(builtin_config(scene), scene_schemas()),
        {"scene": {"particles_across": resolution, **scene_overrides}},
        # verification runs are not restarted
        {"output": {"directory": str(directory), "checkpoint_interval": math.inf}},
        {"run": {"progress_interval": 0.0}},
        {"run": {"threads": _THREADS.get()}} if _THREADS.get() is not None else {},
    )
    config["output"].pop("snapshot_interval", None)
    return config


def _timed(sim: Simulation, times) -> tuple[list[dict], float]:
    """Advance to each time, recording the fluid state; returns (states, wall seconds)."""
    s, states = sim.store, []
    t0 = time.perf_counter()
    for t in times:
        sim.advance_to(t)
        f = sim.fluid
        states.append({k: s[k][f].copy() for k in ("x", "y", "u", "v", "p", "m")})
    return states, time.perf_counter() - t0


def channel_startup(scene: str) -> Callable[[int, Path], dict]:
    """Poiseuille or Couette start-up: worst relative L2 error of u(y) over the Morris
    times and the steady state."""

    def run(resolution: int, directory: Path) -> dict:
        sim = simulation(case_config(scene, resolution, directory))
        times = (*MORRIS_TIMES, STEADY_TIME)
        states, wall = _timed(sim, times)
        out = {"particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall}
        errors = []
        for t, st in zip(times, states, strict=True):
            err = relative_l2(st["u"], sim.setup.exact(st["x"], st["y"], t))
            out[f"l2_t{t:g}"] = err
            errors.append(err)
        out["error"] = max(errors)
        return out

    return run


def taylor_green(resolution: int, directory: Path) -> dict:
    """Decay of the vortex to t = 1, fitted by exp(-b t) and b compared with 8 pi^2 / Re,
    for three measures of the maximum velocity:
    - the amplitude of the Taylor-Green mode in the particle velocities (least-squares
      projection; the maximum of the fitted field): the error that is claimed;
    - the largest speed of the SPH velocity field (Eq. 4 interpolation at the particles);
    - the largest speed of a single particle, which carries the particle-scale noise."""
    sim = simulation(case_config("taylor_green", resolution, directory))
    times = np.linspace(0.05, 1.0, 20)
    rate = -sim.setup.info["decay_rate"]
    s, ns = sim.store, sim.stepper.search
    smooth_u, smooth_v = np.empty(s.n), np.empty(s.n)
    amps, fields, peaks = [], [], []
    t0 = time.perf_counter()
    for t in times:
        sim.advance_to(t)
        for src, dst in (("u", smooth_u), ("v", smooth_v)):
            interpolate_at_particles(
                s["x"], s["y"], s["vol"], s[src], ns.nbr, ns.nbr_count, 1.0 / sim.setup.dx,
                ns.period_x, ns.period_y, dst,
            )  # fmt: skip
        ue, ve = sim.setup.exact(s["x"], s["y"], 0.0)
        amps.append(np.sum(s["u"] * ue + s["v"] * ve) / np.sum(ue**2 + ve**2))
        fields.append(np.hypot(smooth_u, smooth_v).max())
        peaks.append(np.hypot(s["u"], s["v"]).max())
    wall = time.perf_counter() - t0
    exact = np.exp(-rate * times)
    out = {"particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall}
    for name, series in (("mode", amps), ("field_peak", fields), ("particle_peak", peaks)):
        fit = -np.polyfit(times, np.log(series), 1)[0]
        out[f"{name}_rate_error"] = abs(fit / rate - 1.0)
        out[f"{name}_max_deviation"] = float(np.max(np.abs(np.array(series) / exact - 1.0)))
    out["error"] = out["mode_rate_error"]
    return out


def hydrostatic(resolution: int, directory: Path) -> dict:
    """Settled column: p(0) - p(H) from a linear fit of p(y) over the fluid, against
    rho0 |g| H; the largest speed left, as a fraction of sqrt(g H), is the spurious velocity."""
    config = case_config("hydrostatic", resolution, directory)
    sim = simulation(config)
    (st,), wall = _timed(sim, (config["time"]["end"],))
    info = sim.setup.info
    slope = np.polyfit(st["y"], st["p"], 1)[0]
    dp = -slope * info["height"]
    return {
        "particles": sim.n_fluid,
        "steps": sim.step,
        "wall_time_s": wall,
        "error": abs(dp / info["delta_p_exact"] - 1.0),
        "delta_p_pa": dp,
        "spurious_velocity": float(
            np.hypot(st["u"], st["v"]).max() / math.sqrt(info["g"] * info["height"])
        ),
    }


@dataclass(frozen=True)
class Case:
    name: str
    metric: str
    tolerance: float
    claimed_from: int  # the tolerance is claimed from this resolution up (the size)
    ladder: tuple[int, ...]  # resolutions of the verification suite
    quick: tuple[int, ...]  # resolutions of the test suite
    run: Callable[[int, Path], dict]
    # further measured quantities judged with the error: name -> largest allowed value
    also: tuple[tuple[str, float], ...] = ()


CASES = {
    c.name: c
    for c in (
        Case("poiseuille", "max relative L2 error of u(y) at t = 0.0225, 0.1125, 0.225, 1 s",
             0.02, 40, (10, 20, 40, 80), (20, 40), channel_startup("poiseuille")),
        Case("couette", "max relative L2 error of u(y) at t = 0.0225, 0.1125, 0.225, 1 s",
             0.02, 40, (10, 20, 40, 80), (20, 40), channel_startup("couette")),
        Case("taylor_green", "relative error of the decay rate 8 pi^2/Re to t = 1 (Re = 100)",
             0.05, 25, (25, 50, 100), (25,), taylor_green),
        Case("hydrostatic", "relative error of p(0) - p(H) against rho g H after settling",
             0.02, 10, (10, 20, 40), (10, 20), hydrostatic),
        # Droplets: resolution = particles across the box; R = resolution / 4 dx.
        Case("laplace_ratio1", "relative error of the Laplace pressure sigma/R, density ratio 1",
             0.05, 80, (40, 80), (40,), mp.static_droplet(1, case_config)),
        Case("laplace_ratio1000", "relative error of the Laplace pressure sigma/R, ratio 1000",
             0.10, 80, (40, 80), (40,), mp.static_droplet(1000, case_config)),
        Case("square_droplet_ratio1", "radius spread / R of the relaxed square droplet, ratio 1",
             0.05, 40, (40, 80), (40,), mp.square_droplet(1, case_config)),
        Case("square_droplet_ratio1000", "radius spread / R of the relaxed square droplet, 1000",
             0.05, 40, (40,), (), mp.square_droplet(1000, case_config)),
        # Shear layer: resolution = particles per wavelength.
        Case("kelvin_helmholtz", "relative error of the KH growth rate, sigma = sigma_c / 2",
             0.15, 64, (32, 64, 128), (64,), mp.kelvin_helmholtz(0.5, 0.01, case_config)),
        Case("kelvin_helmholtz_stable", "growth of the KH mode amplitude, sigma = 2 sigma_c",
             0.5, 32, (32, 64), (32,), mp.kelvin_helmholtz(2.0, 0.05, case_config)),
        # Ratio 1000 (issue 14): water-like liquid under gas at 30 m/s, lambda = 1 mm, the
        # default of physics (its regularisation, no artificial viscosity); the quick rung
        # at 32 (4.2 %, 33 s here), the claimed one at 64 (7.0 %, 5.5 min).
        Case("kelvin_helmholtz_ratio1000", "relative error of the KH growth rate at density"
             " ratio 1000, sigma = sigma_c / 2 (4211 1/s)", 0.15, 64, (32, 64), (32,),
             mp.kelvin_helmholtz(0.5, mp.KH_RATIO1000_AMPLITUDE, case_config, ratio=1000)),
        Case("layer_at_rest", "largest crossing of the interface in dx over 20 000 steps",
             0.0, 40, (40,), (), mp.stratified_layer(mp.LAYER_STEPS, case_config)),
        # Issue 14: the same layer without artificial viscosity (the instability of its gas
        # between the wall and the liquid, docs/numerics.md); 1e5 steps at 40 across.
        Case("wall_gas_layer", "largest kinetic energy of the second half of 1e5 steps over"
             " that of the random start, layer at rest (ratio 1000, gravity), no artificial"
             " viscosity",
             1.0, 40, (20, 40), (), mp.stratified_layer(
                 mp.WALL_GAS_STEPS, case_config, mp.WALL_GAS_PHYSICS, "energy",
                 mp.WALL_GAS_SAMPLES, mp.WALL_GAS_SCENE)),
        # Surface tension in motion (issue 14): droplet resolution = R / dx; capillary wave
        # resolution = particles per wavelength.
        # No quick rungs: their smallest rungs miss the tolerance (docs/numerics.md, "Surface
        # tension in motion"); tests/test_capillary.py checks their starts and measures.
        Case("droplet_oscillation", "relative error of the period of the n = 2 mode of a 2D"
             " droplet against Lamb's, density ratio 1", 0.05, 20, (10, 20), (),
             cap.droplet_oscillation(1, case_config)),
        Case("droplet_oscillation_ratio1000", "same at density ratio 1000", 0.05, 20,
             (10, 20), (), cap.droplet_oscillation(1000, case_config)),
        Case("capillary_wave", "rms of a(t)/a(0) against Prosperetti (1981) over omega0 t in"
             " [0, 25], density ratio 1, La = 3000", 0.05, 64, (16, 32, 64), (),
             cap.capillary_wave(case_config)),
        # Cross viscosity (Eq. 1, 11-13) and the 2D-slice corrections (Eq. 14-16).
        Case("cross_channel", "relative L2 error of the steady u(y) of liquid L2 (Cross)",
             0.03, 40, (20, 40), (20,), sl.cross_channel(case_config)),
        Case("hagen_poiseuille", "relative error of the steady centreline u, F R^2/(4 nu)",
             0.03, 40, (20, 40, 80), (40,), sl.hagen_poiseuille(True, case_config)),
        Case("slice_plane_channel", "same without Eq. 15, against F R^2/(2 nu)",
             0.03, 40, (20, 40), (40,), sl.hagen_poiseuille(False, case_config)),
        Case("liquid_sheet_ratio1", "relative error of the sheet's jump against sigma/R (Eq. 14)",
             0.05, 40, (40, 80), (40,), sl.liquid_sheet(True, 1, case_config)),
        Case("liquid_sheet_ratio1000", "same at density ratio 1000",
             0.05, 80, (40, 80), (), sl.liquid_sheet(True, 1000, case_config)),
        Case("liquid_sheet_off", "|jump| / (sigma/R) of the sheet without Eq. 14 (exact: 0)",
             1e-6, 40, (40,), (40,), sl.liquid_sheet(False, 1, case_config)),
        Case("radial_flux", "change of the radial flux y v along tracer paths (Eq. 16)",
             2e-3, 4, (4,), (4,), sl.radial_flux(True)),
        # Air at atomizer speeds in the 1.6 mm gas annulus (issue 14): resolution = particles
        # across; the fitted viscosity is judged beside the profile error.
        Case("air_poiseuille", "max relative L2 error of u(y) at t = 0.5, 1, 1.5, 2 ms of an"
             " air Poiseuille start-up (centreline 58 m/s); |nu_fit/nu_air - 1| <= 0.1 beside",
             0.03, 32, (16, 32), (), air.air_channel("poiseuille"),
             (("nu_ratio_error", 0.10),)),
        Case("air_couette", "max relative L2 error of u(y) at t = 0.5, 1, 1.5, 2 ms of an air"
             " Couette start-up (lid 58 m/s, 1e5 steps at 32); |nu_fit/nu_air - 1| <= 0.1",
             0.03, 32, (16, 32), (), air.air_channel("couette"), (("nu_ratio_error", 0.10),)),
        Case("air_shear_wave", "max relative L2 error of u(y) at t = 0.5, 1, 1.5, 2 ms of a"
             " decaying shear wave of air without walls (58 m/s, wavelength 1.6 mm, periodic"
             " box 0.8 mm wide: scene shear_wave);"
             " |nu_fit/nu_air - 1| <= 0.1 beside", 0.03, 32, (16, 32), (), air.air_shear_wave(),
             (("nu_ratio_error", 0.10),)),
        # Liquid L1 in air at 58 m/s (issue 14), under the default of physics. The droplet:
        # resolution = particles across the box, R = resolution / 8 dx; the liquid's sound
        # speed by one Tait stiffness (the default rule) or from its own speed range.
        Case("droplet_in_stream", "largest |rho/rho0 - 1| of the fastest tenth of an L1"
             " droplet in air at 58 m/s over 3000 steps, one Tait stiffness (c_l 18 m/s)",
             gl.DENSITY_TOLERANCE, 96, (96,), (), gl.droplet_in_stream("one_stiffness")),
        Case("droplet_in_stream_own_range", "same with the liquid's sound speed 10 x 58 m/s",
             gl.DENSITY_TOLERANCE, 96, (96,), (), gl.droplet_in_stream("own_range")),
        # Two-layer channel, lid at 58 m/s: resolution = particles across both layers; 1e5
        # steps at 40 across (the claim), 4000 below (the screen, the quick rung).
        Case("gas_over_liquid", "max relative L2 error of u(y) in either layer against the"
             " steady two-layer profile; interface crossing <= 1 dx beside",
             0.03, gl.CLAIMED_ACROSS, (16, gl.CLAIMED_ACROSS), (16,), gl.gas_over_liquid(),
             (("crossing_dx", 1.0),)),
        # Open boundaries: a plane channel with a parabolic inflow and an outflow at fixed
        # pressure; the four errors of verify/open_channel.py over their tolerances.
        Case("open_channel", "largest of profile L2 / 2 %, pressure drop / 3 %, inflow rate"
             " / 1 %, mass balance / 0.1 % (pass at 1)",
             1.0, 40, (10, 20, 40), (12,), open_channel(case_config)),
        # Probes: an interface pattern advected at 1 m/s past a row of probes.
        Case("probe_advection", "error of the frequency and velocity found from probe signals",
             0.02, 32, (32, 64), (32,), probe_advection(case_config)),
    )
}  # fmt: skip
