"""The starts and the measures of the surface-tension-in-motion cases (verify/capillary.py);
the cases themselves run in test_verification.py."""

import math

import pytest

from jetsph.scenes import simulation
from jetsph.verify import capillary as cap
from jetsph.verify.cases import case_config


@pytest.mark.parametrize("ratio", [1, 1000])
def test_droplet_starts_round_in_the_lamb_mode(ratio, tmp_path):
    """a(0) = 0 and da/dt(0) = a_max omega from the particles' velocities (the potential flow
    of the n = 2 mode sampled on the lattice), for the lattice disc's own second moment
    sum V r^2 in place of pi R^4 / 2 (the same factor scales a(t): the period is blind to it)."""
    config, setup, omega = cap.oscillating_droplet(ratio, 8, tmp_path, case_config)
    sim = simulation(config, setup)
    sim.initialise()
    rho0 = config["phases"][0]["density"]
    a, rate = cap.droplet_deformation(sim.store, setup.info, rho0)
    radius, s = setup.info["radius"], sim.store
    (cx, cy) = setup.info["centre"]
    d = s["phase"] == setup.info["droplet_phase"]
    moment = float(((s["x"][d] - cx) ** 2 + (s["y"][d] - cy) ** 2) @ s["m"][d]) / rho0
    expected = cap.DROPLET_AMPLITUDE * radius * omega * moment / (0.5 * math.pi * radius**4)
    print(f"\nratio {ratio}: a(0) / R = {a / setup.info['radius']:.2e}, rate / exact"
          f" = {rate / expected:.4f}")  # fmt: skip
    assert abs(a) < 1e-9 * setup.info["radius"]
    assert rate == pytest.approx(expected, rel=1e-6)


def test_droplet_stopped_by_the_health_check_is_a_failed_rung(tmp_path):
    """A rung that the health check stops is reported (error inf, the step, the diagnosis),
    not raised: the ladder goes on. Here forced at the first step by a density limit that
    the mode's own compression passes."""

    def strict(*args, **kwargs):
        config = case_config(*args, **kwargs)
        config["run"]["max_density_deviation"] = 1e-12
        return config

    row = cap.droplet_oscillation(1000, strict)(4, tmp_path)
    print(f"\n{row}")
    assert row["error"] == math.inf and row["failed_at_step"] >= 1
    assert "density" in row["failure"]


def test_wave_measure_sees_the_displacement(tmp_path):
    """The windowed area integral of the labels gives the scene's displacement a0 at t = 0
    (to the quadrature of the moved lattice), with the sign of the lower interface."""
    config = cap.wave_config(16, tmp_path, case_config)
    sim = simulation(config, cap.wave_setup(config))
    sim.initialise()
    lam = config["scene"]["wavelength"]
    a = cap.wave_amplitude(sim, 2.0 * math.pi / lam, lam)
    ratio = a / (cap.WAVE_AMPLITUDE * lam)
    print(f"\nwave amplitude at t = 0 / a0 at 16 per wavelength: {ratio:.4f}")
    assert ratio == pytest.approx(1.0, abs=0.05)
