"""Verification cases of the multiphase core: Laplace pressure of a static droplet, the
square droplet relaxing to a circle, Kelvin-Helmholtz growth with surface tension, and a
liquid/gas layer at rest, each at density ratio 1 or 1000 (the second phase's density)."""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

from ..config import overlay
from ..driver import Simulation
from ..exact_solutions import kelvin_helmholtz_wave_velocity
from ..health import SimulationError
from ..particles import fluid_mask
from ..scenes import SCENES, simulation
from .shape import radius_spread

log = logging.getLogger(__name__)

# Density ratio 1: the ambient phase gets the droplet's density, sound speed and viscosity.
SAME_AS_DROPLET = ("density", "sound_speed", "viscosity")
RELAX_TIME = 0.5  # s of damped start for the static droplet (5 damping times, see docs)
RELAX_TIMESCALE = 0.05  # s, about the period / 2 pi of the droplet's acoustic breathing
# s over which the pressure jump is averaged after the damped start: the droplet keeps a
# slow shape oscillation of a few percent in dp (period of seconds); at ratio 1 steps are
# cheap (the time step is the liquid's), so its window is longer.
LAPLACE_WINDOW = {1: 2.0, 1000: 0.5}
SAMPLES = 25
# Relaxation time of the square droplet (spread below 1 %, measured at 40 across): at ratio 1
# the ambient phase is as heavy and as viscous as the droplet, which slows it down.
SQUARE_END = {1: 10.0, 1000: 4.0}


def with_density_ratio(config: dict, ratio: int) -> dict:
    """The droplet scene at density ratio 1 (the ambient phase given the droplet's properties),
    or unchanged."""
    if ratio == 1:
        config["phases"][1].update({k: config["phases"][0][k] for k in SAME_AS_DROPLET})
    return config


def _timed_samples(sim: Simulation, times, measure: Callable[[], dict]) -> tuple[list, float]:
    t0 = time.perf_counter()
    out = []
    for t in times:
        sim.advance_to(t)
        out.append(measure())
    return out, time.perf_counter() - t0


def static_droplet(ratio: int, case_config) -> Callable[[int, Path], dict]:
    """dp = sigma / R: the mean over the window of p inside (r < R - 3 dx) minus p outside
    (r > R + 3 dx), after a damped start; the spurious velocity as the capillary number
    Ca = mu_l max|u| / sigma (largest over the window)."""

    def run(resolution: int, directory: Path) -> dict:
        config = with_density_ratio(case_config("static_droplet", resolution, directory), ratio)
        config["physics"]["relaxation"] = {"duration": RELAX_TIME, "timescale": RELAX_TIMESCALE}
        window = LAPLACE_WINDOW[ratio]
        config["time"]["end"] = RELAX_TIME + window
        sim = simulation(config)
        info, dx, s = sim.setup.info, sim.setup.dx, sim.store
        (cx, cy), radius = info["centre"], info["radius"]
        mu = config["phases"][info["droplet_phase"]]["viscosity"]

        def measure() -> dict:
            r = np.hypot(s["x"] - cx, s["y"] - cy)
            dp = s["p"][r < radius - 3 * dx].mean() - s["p"][r > radius + 3 * dx].mean()
            return {"dp": dp, "u_max": float(np.hypot(s["u"], s["v"]).max())}

        times = RELAX_TIME + window * np.arange(0, SAMPLES + 1) / SAMPLES
        samples, wall = _timed_samples(sim, times, measure)
        dp = float(np.mean([m["dp"] for m in samples]))
        u_max = max(m["u_max"] for m in samples)
        return {
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "error": abs(dp / info["laplace_pressure"] - 1.0), "delta_p_pa": dp,
            "delta_p_exact_pa": info["laplace_pressure"], "radius_over_dx": radius / dx,
            "capillary_number": mu * u_max / info["sigma"],
        }  # fmt: skip

    return run


def square_droplet(ratio: int, case_config) -> Callable[[int, Path], dict]:
    """Radius spread (max - min of the outline r(theta)) / R at the end, R = side/sqrt(pi);
    also the spread at the start and the final equivalent radius against R."""

    def run(resolution: int, directory: Path) -> dict:
        config = with_density_ratio(case_config("square_droplet", resolution, directory), ratio)
        config["time"]["end"] = SQUARE_END[ratio]
        sim = simulation(config)
        info, s = sim.setup.info, sim.store

        def measure() -> dict:
            d = s["phase"] == info["droplet_phase"]
            return {"spread": radius_spread(s["x"][d], s["y"][d], s["vol"][d])}

        sim.initialise()  # volumes of the start (the store is now sorted by cell)
        start = measure()["spread"]
        (end,), wall = _timed_samples(sim, [config["time"]["end"]], measure)
        area = float(np.sum(s["vol"][s["phase"] == info["droplet_phase"]]))
        return {
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "error": end["spread"], "initial_spread": start,
            "radius_ratio": math.sqrt(area / math.pi) / info["radius"],
        }  # fmt: skip

    return run


def fit_cosh_growth(t: np.ndarray, amp: np.ndarray, s_max: float) -> float:
    """Least-squares fit of log amp = log a + log cosh(s t) over s in [0, s_max]: the
    velocity mode of an interface started from rest with a velocity perturbation grows as
    cosh(s t) in linear theory, so its log slope s tanh(s t) is below s early on."""
    log_amp = np.log(amp)

    def residual(s: float) -> float:
        model = np.log(np.cosh(s * t))
        shift = np.mean(log_amp - model)
        return float(np.sum((log_amp - model - shift) ** 2))

    grid = np.linspace(0.0, s_max, 401)
    best = grid[int(np.argmin([residual(s) for s in grid]))]
    lo, hi = max(0.0, best - s_max / 400), best + s_max / 400
    for _ in range(40):  # golden section on the bracket around the grid minimum
        a, b = lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo)
        lo, hi = (lo, b) if residual(a) < residual(b) else (a, hi)
    return 0.5 * (lo + hi)


def _mode_amplitude(sim: Simulation) -> float:
    """|v_k| weighted by mass (rho0 of the phase times the volume) over the particles within
    half a wavelength of an interface, averaged over the two interfaces. In linear theory the
    interface velocity of side i is (s cosh(s t) + i k (U_i - U_w) sinh(s t)) times the
    mode's amplitude, U_w the wave velocity (`exact_solutions.kelvin_helmholtz_wave_velocity`),
    so the mass weighting, for which sum_i rho_i (U_i - U_w) = 0, leaves the cosh(s t) of
    `fit_cosh_growth` at any density ratio (at ratio 1 it is the volume weighting)."""
    s, info = sim.store, sim.setup.info
    k = info["wavenumber"]
    rho0 = sim.phases.rho0
    amps = []
    for yi in info["interfaces"]:
        m = np.abs(s["y"] - yi) < 0.5 * 2.0 * math.pi / k
        mass = s["vol"][m] * rho0[s["phase"][m]]
        amps.append(abs(np.sum(mass * s["v"][m] * np.exp(-1j * k * s["x"][m]))) / np.sum(mass))
    return float(np.mean(amps))


KH_FIT_EFOLDS = 1.5  # the linear window: t <= 1.5 / s (before the growth saturates)
KH_STABLE_TIME = 2.0  # s that the stable case is followed

# Kelvin-Helmholtz at density ratio 1000 (issue 14; docs/numerics.md, "Kelvin-Helmholtz at
# density ratio 1000"): a liquid band (rho 1000) in a gas (rho 1), lambda = 1 mm, dU = 30
# m/s, so that water's surface tension against air (0.072 N/m) is about half the cut-off
# (sigma_c = 0.1431 N/m; the case sets sigma = sigma_c / 2 = 0.0716 N/m) and s = 4211 1/s.
KH_WAVELENGTH = 1.0e-3  # m
KH_VELOCITY_DIFFERENCE = 30.0  # m/s
# Both phases at nu = 1e-7 m^2/s: the shear layer that viscosity grows from the vortex sheet
# in the fitted window 1.5 / s, sqrt(nu t), stays at k sqrt(nu t) = 0.04, below the ratio-1
# case's 0.05 (its rate fell by 25 % at 0.12); water's nu (1e-6) gives 0.12, air's (1.5e-5)
# 0.5, where the inviscid theory no longer holds.
KH_NU = 1.0e-7  # m^2/s
KH_GAS_SOUND_SPEED = 10.0 * KH_VELOCITY_DIFFERENCE  # the gas moves at about dU in the frame
KH_PHASES = (
    # one Tait stiffness for all phases: c_l = c_g sqrt(rho_g / rho_l) (docs/numerics.md)
    {"name": "liquid", "density": 1000.0, "viscosity": 1000.0 * KH_NU,
     "sound_speed": KH_GAS_SOUND_SPEED * math.sqrt(1.0 / 1000.0)},
    {"name": "gas", "density": 1.0, "viscosity": 1.0 * KH_NU, "sound_speed": KH_GAS_SOUND_SPEED},
)  # fmt: skip
# The background pressure: the gas's dynamic pressure rho_g dU^2 / 2 = 450 Pa (3.5 % of the
# Tait stiffness 12 860 Pa; the lead of the air channels, docs/numerics.md). With the default
# p_back = 0 the mode breaks up at s t = 0.9 (measured at 32 per wavelength).
KH_BACKGROUND_PRESSURE = 0.5 * KH_PHASES[1]["density"] * KH_VELOCITY_DIFFERENCE**2
# Linear theory needs k |eta| << 1; the interface displacement reaches eta = 2.13 A dU / s at
# t = 1.5 / s from a velocity start of amplitude A dU, k eta = 95 A at ratio 1000 (the gas
# slides over the wave at dU: its perturbation k dU eta is set by the displacement).
KH_RATIO1000_AMPLITUDE = 1.0e-3


def shear_layer_config(
    ratio: int, resolution: int, directory: Path, amplitude: float, case_config
) -> dict:  # fmt: skip
    """The shear-layer scene at density ratio 1 (the built-in config) or 1000: KH_PHASES,
    the liquid in the band, KH_WAVELENGTH and KH_VELOCITY_DIFFERENCE, the default of physics
    (no artificial viscosity, no shifting) but KH_BACKGROUND_PRESSURE and surface tension, in
    the zero-momentum frame. That frame (the wave's: mean_velocity = -U_w of the +-dU/2
    frame) leaves the liquid at dU / 1001 = 0.03 m/s and the gas at -29.97 m/s; in the
    +-dU/2 frame the liquid would move at 15 m/s, Mach 1.6 in its own phase with one Tait
    stiffness, which the health check stops."""
    if ratio == 1:
        return case_config("shear_layer", resolution, directory, amplitude=amplitude)
    if ratio != 1000:
        raise ValueError(f"density ratio {ratio}: the shear layer is set up at 1 or 1000")
    liquid, gas = KH_PHASES
    du = KH_VELOCITY_DIFFERENCE
    wave = kelvin_helmholtz_wave_velocity(liquid["density"], du / 2, gas["density"], -du / 2)
    config = case_config(
        "shear_layer", resolution, directory, amplitude=amplitude, wavelength=KH_WAVELENGTH,
        velocity_difference=du, mean_velocity=-wave, layer_phase="liquid", ambient_phase="gas",
    )  # fmt: skip
    config["phases"] = [{**ph, **new} for ph, new in zip(config["phases"], KH_PHASES, strict=True)]
    config["physics"]["background_pressure"] = KH_BACKGROUND_PRESSURE
    # the coefficient is set by the case, a fraction of the cut-off
    config["physics"]["surface_tension"] = [{"phases": ["liquid", "gas"], "coefficient": 0.0}]
    return config


def kelvin_helmholtz(
    sigma_over_cutoff: float, amplitude: float, case_config, ratio: int = 1,
    physics: Mapping | None = None,
) -> Callable[[int, Path], dict]:  # fmt: skip
    """Growth rate of the interface velocity mode fitted in the linear window against
    the inviscid theory (`exact_solutions.kelvin_helmholtz_growth_rate`) at density ratio
    1 or 1000 (`shear_layer_config`); above the cut-off (s = 0) the error is the growth of
    the largest amplitude over the initial one, (max |v_k| / |v_k(0)|) - 1, which a growing
    mode at the rate without surface tension would make e^(k dU t / 2) - 1 = 530 in 2 s. The
    stable case starts with a larger perturbation (amplitude, in dU) so that its mode
    stands above the particle noise of the sheared interface (about 0.2 % of dU). `physics`
    is merged over the case's physics (the measured variants). A health stop ends the run
    with its step and message and an infinite error."""

    def run(resolution: int, directory: Path) -> dict:
        config = shear_layer_config(ratio, resolution, directory, amplitude, case_config)
        config["physics"] = overlay(config["physics"], physics or {})
        cutoff = SCENES["shear_layer"].build(config).info["sigma_cutoff"]
        pair = config["physics"]["surface_tension"][0]
        pair["coefficient"] = sigma_over_cutoff * cutoff
        sim = simulation(config)
        info = sim.setup.info
        s_exact = info["growth_rate"]
        end = KH_FIT_EFOLDS / s_exact if s_exact > 0 else KH_STABLE_TIME
        times = np.linspace(0.0, end, 31)
        sim.initialise()
        amps = [_mode_amplitude(sim)]
        out = {}
        t0 = time.perf_counter()
        try:
            for t in times[1:]:
                sim.advance_to(t)
                amps.append(_mode_amplitude(sim))
        except SimulationError as failure:
            out.update(failed_at_step=sim.step, failed_at_time=sim.t,
                       failure=str(failure).splitlines()[0])  # fmt: skip
        amps = np.array(amps)
        log.debug("KH mode |v_k| at t = %s: %s", times[: len(amps)].tolist(), amps.tolist())
        out.update(particles=sim.n_fluid, steps=sim.step, wall_time_s=time.perf_counter() - t0,
                   sigma=pair["coefficient"], growth_rate_exact=s_exact,
                   amplitude_growth=float(amps[-1] / amps[0]))  # fmt: skip
        if s_exact > 0:
            n = len(amps)
            fit = fit_cosh_growth(times[:n], amps, 4.0 * s_exact) if n > 3 else math.nan
            out.update(growth_rate=fit, error=abs(fit / s_exact - 1.0))
        else:
            out.update(error=float(amps.max() / amps[0] - 1.0))
        if "failure" in out:
            out["error"] = math.inf
        return out

    return run


LAYER_STEPS = 20000
# Issue 14's wall gas layer: the layer at rest without the artificial viscosity that damps
# the instability of its gas between the top wall and the liquid (docs/numerics.md).
WALL_GAS_PHYSICS = {"artificial_viscosity": 0.0}
# Its start on the staggered lattice: without a damper the square lattice's gas rearranges
# into it, the rows sliding by dx / 2, and that release of the lattice's energy (4.8 x the
# random start's at 20 across) is not the instability the case is for (docs/numerics.md).
WALL_GAS_SCENE = {"lattice": "staggered"}
WALL_GAS_STEPS = 100_000
WALL_GAS_SAMPLES = 100  # the kinetic energy every 1000 steps


def layer_config(
    case_config, resolution: int, directory: Path, steps: int, physics: Mapping | None = None,
    scene: Mapping | None = None,
) -> dict:  # fmt: skip
    """The stratified layer's config at `resolution` with `physics` over its physics block
    and `scene` over its scene block, bounded by `steps` steps rather than by a time (the
    run budget needs one of them)."""
    config = case_config("stratified_layer", resolution, directory)
    config["physics"] = overlay(config["physics"], physics or {})
    config["scene"] = overlay(config["scene"], scene or {})
    config["time"]["end"] = 1.0e9
    config["time"]["max_steps"] = steps
    return config


def stratified_layer(
    steps: int, case_config, physics: Mapping | None = None, judge: str = "crossing",
    samples: int = 20, scene: Mapping | None = None,
) -> Callable[[int, Path], dict]:  # fmt: skip
    """A liquid layer under gas at rest for `steps` steps, `physics` and `scene` over the
    scene's config, measured `samples` times. Reported: the largest distance any particle
    got to the other side of the interface, in dx (0 when none crossed), the largest speed
    (also per layer, 'lower' the liquid), and the kinetic energy against that of the
    scene's random start: its largest value in the second half of the run
    ('kinetic_energy_growth') and over the whole run ('kinetic_energy_max_ratio', at step
    'kinetic_energy_max_step', which includes the hydrostatic start's transient;
    'kinetic_energy_lower_share' the lower layer's part of it).
    The error is the crossing (judge 'crossing') or the second half's energy ratio
    ('energy'); a health stop ends the run, is recorded ('failed_at_step') and makes the
    error inf."""

    def run(resolution: int, directory: Path) -> dict:
        sim = simulation(layer_config(case_config, resolution, directory, steps, physics, scene))
        info, s, dx = sim.setup.info, sim.store, sim.setup.dx
        yi = info["interface"]
        out: dict = {}
        crossed, u_max, energies, lower = 0.0, {"lower": 0.0, "upper": 0.0}, [], [math.nan]
        t0 = time.perf_counter()
        sim.initialise()
        f = fluid_mask(s["kind"])
        energies.append(0.5 * float(np.sum(s["m"][f] * (s["u"][f] ** 2 + s["v"][f] ** 2))))
        for _ in range(samples):
            try:
                sim.advance_to(math.inf, max_steps=steps // samples)
            except SimulationError as failure:
                out.update(failed_at_step=sim.step, failed_at_time=sim.t,
                           failure=str(failure).splitlines()[0])  # fmt: skip
                break
            f = fluid_mask(s["kind"])
            low = (s["phase"] == info["lower_phase"]) & f
            up = (s["phase"] == info["upper_phase"]) & f
            crossed = max(crossed, (s["y"][low].max() - yi) / dx, (yi - s["y"][up].min()) / dx)
            for side, mask in (("lower", low), ("upper", up)):
                u_max[side] = max(u_max[side], float(np.hypot(s["u"][mask], s["v"][mask]).max()))
            e = 0.5 * s["m"] * (s["u"] ** 2 + s["v"] ** 2)
            energies.append(float(np.sum(e[f])))
            lower.append(float(np.sum(e[low])))
        wall = time.perf_counter() - t0
        half = len(energies) // 2
        later = energies[1:] or [math.nan]
        peak = int(np.argmax(later))
        out.update({
            "particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall,
            "crossing_dx": max(0.0, crossed), "largest_speed_m_s": max(u_max.values()),
            "largest_speed_lower_m_s": u_max["lower"], "largest_speed_upper_m_s": u_max["upper"],
            "kinetic_energy_growth": max(energies[half:]) / energies[0],
            "kinetic_energy_max_ratio": later[peak] / energies[0],
            "kinetic_energy_max_step": (peak + 1) * (steps // samples),
            "kinetic_energy_lower_share": lower[peak + 1] / later[peak] if lower[1:] else math.nan,
        })  # fmt: skip
        measured = out["crossing_dx"] if judge == "crossing" else out["kinetic_energy_growth"]
        out["error"] = math.inf if "failure" in out else measured
        return out

    return run
