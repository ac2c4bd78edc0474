"""Probe verification on a run whose answer is known: a displaced interface pattern
(wavelength L, no shear, no surface tension) advected at U past a row of probes on the
interface line. The liquid-presence signals then repeat at f = U / L, and two probes a
distance d apart see them d / U apart; the analysis must recover both."""

from __future__ import annotations

import time
from pathlib import Path

from ..analysis import convective_velocity, csd_raw, find_fundamental, load_probes, time_delay
from ..scenes import simulation

SPEED = 1.0  # m/s, the advection velocity U
PERIODS = 6.0  # record length in periods (the analysis wants at least 4 for a peak)
SAMPLES_PER_PERIOD = 400
PAIR = ("P0", "P4")  # 0.4 wavelengths apart: a delay of 160 samples
PAD = 4  # zero padding of the raw CSD: its peak to ~0.02 of a bin (analysis.spectra)


def advection_config(case_config, resolution: int, directory: Path) -> dict:
    config = case_config(
        "shear_layer", resolution, directory, velocity_difference=0.0, amplitude=0.0,
        displacement=0.02, mean_velocity=SPEED,
    )  # fmt: skip
    wavelength = config["scene"]["wavelength"]
    config["physics"]["surface_tension"] = []
    config["time"]["end"] = PERIODS * wavelength / SPEED
    config["probes"] = {
        "interval": wavelength / SPEED / SAMPLES_PER_PERIOD, "phase": config["phases"][0]["name"],
        "lines": [{"start": [0.05 * wavelength, 0.5 * wavelength], "step": [0.1, 0.0], "count": 5}],
        "points": [], "fields": [],
    }  # fmt: skip
    return config


def advection_error(config: dict) -> dict:
    """The error of a finished advection run (its probes.h5): the larger of the frequency's
    and the convective velocity's relative errors, with both measures."""
    probes = load_probes(Path(config["output"]["directory"]) / "probes.h5")
    s0, s1 = (probes.signal(name) for name in PAIR)
    freqs, csd = csd_raw(s0, s1, probes.sample_interval, pad=PAD)
    peak = find_fundamental(freqs, csd, probes.duration)
    delay = time_delay(s0, s1, probes.sample_interval)
    (x0, _), (x1, _) = (probes.position[probes.index(name)] for name in PAIR)
    f_exact = SPEED / config["scene"]["wavelength"]
    if not (peak.found and delay.found):
        raise RuntimeError(f"probe analysis failed: {peak.reason or delay.reason}")
    velocity = convective_velocity(x1 - x0, delay.delay)
    return {
        "error": max(abs(peak.f0 / f_exact - 1.0), abs(velocity / SPEED - 1.0)),
        "frequency_hz": peak.f0, "frequency_exact_hz": f_exact,
        "convective_velocity_m_s": velocity, "delay_s": delay.delay,
        "correlation": delay.correlation,
    }  # fmt: skip


def probe_advection(case_config):
    """Error: the larger of |f0 / (U/L) - 1| (raw CSD of the pair) and |u_c / U - 1|, with
    u_c = spacing / delay from the cross-correlation of the binary presence signals."""

    def run(resolution: int, directory: Path) -> dict:
        config = advection_config(case_config, resolution, directory)
        sim = simulation(config)
        t0 = time.perf_counter()
        sim.run()
        wall = time.perf_counter() - t0
        row = {"particles": sim.n_fluid, "steps": sim.step, "wall_time_s": wall}
        return row | advection_error(config)

    return run
