"""The stability map: knobs onto configs, the classification of a bounded run (stable, each
failure kind the map finds, caught by the solver's own detector; the audit that would see a
silent one), clear errors for a bad campaign block, and the campaign through the workflow."""

from __future__ import annotations

import pytest
import yaml

from jetsph.config import ConfigError
from jetsph.regularisation import PAPERS_METHOD
from jetsph.stability import KNOBS, campaign_points, check_campaign, point_config, run_point
from jetsph.stability.knobs import stiffness

KH = {"scene": "shear_layer", "heavy_phase": "upper", "steps": 200, "end": 2.0,
      "set": {"scene": {"particles_across": 16}}}  # fmt: skip
LAYER = {"scene": "stratified_layer", "heavy_phase": "liquid", "steps": 6000, "end": 1.0,
         "set": {"scene": {"particles_across": 16}}}  # fmt: skip


def campaign(**maps) -> dict:
    return {
        "type": "stability",
        "bases": {"kh": KH},
        "knobs": {"density_ratio": {"smoke": [1, 1000], "demo": [1], "full": [1]},
                  "weber": {"smoke": [25], "demo": [25], "full": [25]}},
        "maps": maps or {"m": {"base": "kh", "knobs": ["density_ratio", "weber"]}},
    }  # fmt: skip


def test_unknown_knob_is_an_error_naming_the_allowed_knobs():
    block = campaign()
    block["knobs"]["gravity"] = {"smoke": [1], "demo": [1], "full": [1]}
    with pytest.raises(ConfigError) as err:
        check_campaign("stab", block)
    assert "campaigns.stab.knobs: unknown knob 'gravity'" in str(err.value)
    for name in KNOBS:
        assert name in str(err.value)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda b: b["knobs"]["density_ratio"].update(smoke=[0.5]),
         "knobs.density_ratio.smoke: 0.5 is not allowed; allowed: a number 1 <= value <= 10000"),
        (lambda b: b["knobs"].update(cfl={"smoke": [2.0], "demo": [], "full": []}),
         "knobs.cfl.smoke: 2.0 is not allowed; allowed: a number 0 < value <= 1"),
        (lambda b: b["maps"]["m"].update(knobs=["density_ratio"]),
         "maps.m.knobs: ['density_ratio']; allowed: two different knobs"),
        (lambda b: b["maps"]["m"].update(base="nope"), "maps.m.base: 'nope'; allowed: ['kh']"),
        (lambda b: b["knobs"].update(resolution={"smoke": [20.5], "demo": [], "full": []}),
         "knobs.resolution.smoke: 20.5 is not allowed; allowed: an integer 4 <= value <= 4096"),
        (lambda b: b["knobs"].update(regularisation={"smoke": ["on"], "demo": [], "full": []}),
         "knobs.regularisation.smoke: 'on' is not allowed; allowed: one of ['auto', 'none']"),
    ],
    ids=["range", "schema-range", "one-knob", "unknown-base", "integer", "choices"],
)  # fmt: skip
def test_bad_campaign_blocks_name_the_field_and_what_is_allowed(edit, message):
    block = campaign()
    edit(block)
    with pytest.raises(ConfigError) as err:
        check_campaign("stab", block)
    assert message in str(err.value)


def test_points_and_their_configs(tmp_path):
    """One point per value pair, named by its knobs; the knobs land in the config: the light
    phase at rho_heavy / ratio with the heavy phase's Tait stiffness and its own kinematic
    viscosity, sigma from the Weber number, the step budget."""
    block = campaign()
    check_campaign("stab", block)
    points = campaign_points(block, "smoke")
    assert [p.name for p in points] == ["density_ratio-1_weber-25", "density_ratio-1000_weber-25"]
    config = point_config(KH, points[1].settings, str(tmp_path))
    heavy, light = config["phases"]
    assert light["density"] == pytest.approx(heavy["density"] / 1000)
    assert stiffness(light) == pytest.approx(stiffness(heavy))
    assert light["viscosity"] / light["density"] == pytest.approx(1e-4)
    sigma = config["physics"]["surface_tension"][0]["coefficient"]
    assert sigma == pytest.approx(light["density"] * 1.0**2 * 1.0 / 25)
    assert config["time"]["max_steps"] == 200 and config["output"]["directory"] == str(tmp_path)
    both = point_config(
        LAYER, {"background_pressure": 0.01, "slice_corrections": "radial_velocity"}, "o"
    )
    assert both["physics"]["background_pressure"] == pytest.approx(
        0.01 * max(map(stiffness, both["phases"]))
    )
    on = {k: v["enabled"] for k, v in both["physics"]["slice_corrections"].items()}
    assert on == {"curvature": False, "cylindrical_viscosity": False, "radial_velocity": True}


def test_stable_point(tmp_path):
    """The Kelvin-Helmholtz layer at its default settings: 200 steps, no failure."""
    r = run_point(point_config(KH, {"density_ratio": 1000, "weber": 25}, str(tmp_path)))
    assert (r.outcome, r.detected_by, r.step) == ("stable", "", 200)
    assert r.max_mach < 0.1 and r.isolated == 0.0 and r.energy < 1.0


def test_low_sound_speed_is_caught_by_the_mach_detector(tmp_path):
    """c at 0.1 of the layer's (Mach 0.5 at the start): the map's silent failure (the run went
    on with velocities 70 % above the physical ones and densities within 20 %) that the
    solver's Mach detector now stops at the first check, with its diagnosis."""
    config = point_config(KH, {"sound_speed_factor": 0.1}, str(tmp_path))
    r = run_point(config)
    assert (r.outcome, r.detected_by) == ("mach_exceeded", "solver")
    # at the check of the start or the next one: the detector's own interval, not a step
    assert r.step <= config["run"]["check_interval"]
    assert "run.max_mach = 0.3" in r.diagnosis and "Raise the phase's sound_speed" in r.diagnosis
    assert (tmp_path / "failure.txt").read_text().strip() == r.diagnosis


def test_the_audit_sees_a_failure_the_solver_is_told_to_miss(tmp_path):
    """The same point with the solver's Mach limit out of the way: the audit's own measure
    names it silent_mach (what the map showed before the detector existed)."""
    config = point_config(KH, {"sound_speed_factor": 0.1}, str(tmp_path))
    config["run"]["max_mach"] = 100.0
    audit = 20
    r = run_point(config, audit_interval=audit)
    assert (r.outcome, r.detected_by) == ("silent_mach", "audit")
    # at one of the first audits (it runs every `audit` steps), not at an exact step
    assert r.step % audit == 0 and 0 < r.step <= 2 * audit


def test_low_weber_number_is_caught_by_the_mach_detector(tmp_path):
    """We = 0.1 (sigma 130 times the cut-off) at the map's resolution and capillary factor
    1: the capillary currents pass Mach 0.3 at step 504 (the map's point), before any
    density runaway (which came at step 557 without the Mach detector)."""
    base = {**KH, "steps": 700, "set": {"scene": {"particles_across": 32}}}
    r = run_point(point_config(base, {"weber": 0.1, "capillary_factor": 1.0}, str(tmp_path)))
    assert (r.outcome, r.detected_by) == ("mach_exceeded", "solver"), r.diagnosis
    assert 300 < r.step < 700


def test_resolution_gas_speed_and_regularisation_knobs_set_the_point(tmp_path):
    """The issue-14 knobs: particles across, the KH layer's velocity jump, and the default's
    regularisation against the paper's method (each phase's models follow)."""
    from jetsph.models import HyperViscosity, ParticleShifting
    from jetsph.scenes import preflight

    settings = {"resolution": 24, "gas_speed": 8.0, "regularisation": "none"}
    config = point_config(KH, settings, str(tmp_path))
    assert config["scene"]["particles_across"] == 24
    assert config["scene"]["velocity_difference"] == 8.0
    assert config["physics"]["hyperviscosity"] == 0.0
    assert config["physics"]["shifting"]["enabled"] is False
    models = preflight(config).models
    assert not any(isinstance(m, HyperViscosity | ParticleShifting) for m in models)
    auto = point_config(KH, {**settings, "regularisation": "auto"}, str(tmp_path))
    assert any(isinstance(m, HyperViscosity) for m in preflight(auto).models)
    with pytest.raises(ConfigError, match="stability knob 'gas_speed': needs scene type"):
        point_config(LAYER, {"gas_speed": 8.0}, str(tmp_path))


def test_gas_layer_without_artificial_viscosity_is_caught_leaving_the_domain(tmp_path):
    """Ratio 1000, alpha = 0, the paper's method: the gas layer between the wall and the
    liquid goes unstable (docs/numerics.md) and a gas particle goes through the wall:
    left_domain, with the diagnosis naming the cure."""
    papers = {**LAYER, "set": {**LAYER["set"], "physics": PAPERS_METHOD}}
    r = run_point(point_config(papers, {"artificial_viscosity": 0.0}, str(tmp_path)))
    assert (r.outcome, r.detected_by) == ("left_domain", "solver"), r.diagnosis
    assert "physics.artificial_viscosity" in r.diagnosis and r.step < 6000


def test_density_runaway_is_classified(tmp_path):
    """The density detector's kind, by its health code (a tight run.max_density_deviation:
    the map itself finds no density runaway that the Mach detector does not stop first)."""
    config = point_config(KH, {}, str(tmp_path))
    config["run"]["max_density_deviation"] = 1e-4
    r = run_point(config)
    assert (r.outcome, r.detected_by) == ("density_runaway", "solver")
    assert 0 < r.step < 200 and "max_density_deviation" in r.diagnosis


def test_stability_campaign_through_the_workflow(tmp_path):
    """Two points of one map end to end (resolve, simulate, table, heat map); a new knob value
    adds only its point."""
    pytest.importorskip("snakemake")
    from test_workflow import CONFIG, copy_workflow, job_count, snakemake

    config = yaml.safe_load(yaml.safe_dump(CONFIG))
    config["scale"] = "smoke"
    config["campaigns"] = {"stab": {**campaign(), "threads": 1}}
    config["campaigns"]["stab"]["bases"]["kh"] = {**KH, "steps": 20}
    config["campaigns"]["stab"]["knobs"]["weber"]["smoke"] = [25]
    wf = copy_workflow(tmp_path, config)
    snakemake(wf, "--cores", "2")
    table = (wf / "results" / "stab" / "points.csv").read_text().splitlines()
    assert len(table) == 3 and table[0].startswith("scale,map,point")
    assert all(",stable," in line for line in table[1:])
    for ext in ("png", "pdf"):
        assert (wf / "results" / "stab" / "maps" / f"m.{ext}").stat().st_size > 0
    config["campaigns"]["stab"]["knobs"]["weber"]["smoke"] = [25, 0.3]
    (wf / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    out = snakemake(wf, "-n").stdout
    assert job_count(out, "simulate_point") == 2 and "weber-0.3" in out


def test_workflow_config_error_for_an_unknown_knob(tmp_path):
    """The campaign stops before any job with the knob's place and the allowed knobs."""
    pytest.importorskip("snakemake")
    from test_workflow import CONFIG, copy_workflow, snakemake

    config = yaml.safe_load(yaml.safe_dump(CONFIG))
    config["campaigns"]["stability"]["enabled"] = True
    config["campaigns"]["stability"]["maps"]["kh_ratio_weber"]["knobs"] = ["ratio", "weber"]
    proc = snakemake(copy_workflow(tmp_path, config), "-n", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "campaigns.stability.maps.kh_ratio_weber.knobs: unknown knob 'ratio'" in out
    assert "allowed knobs: resolution, density_ratio, viscosity_ratio" in out
