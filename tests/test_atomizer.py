"""The atomizer scene: geometry and layout, the separator, bad input named before compute,
the derived numbers of cases A-E against SPEC.md, `jetsph info`, the domain figure."""

from __future__ import annotations

import copy
import subprocess
import sys

import numpy as np
import pytest
import yaml
from scipy.spatial import cKDTree

from jetsph.atomizer import cases as C  # noqa: N812 (the case table)
from jetsph.atomizer import geometry as geo
from jetsph.cli import EXIT_INPUT, main
from jetsph.config import ConfigError, load_config, validate_config
from jetsph.models import ramp_integral
from jetsph.open_boundaries import profile_shape
from jetsph.particles import FLUID, WALL_FREE_SLIP, WALL_NO_SLIP
from jetsph.scenes import base, builtin_config, scene_schemas
from jetsph.scenes.atomizer import build, check_config, particles

# The paper's nozzle in a short cavity (8 mm x 6 mm, co-flow slit 2 mm).
SMOKE = {**geo.PAPER_GEOMETRY, "cavity_length": 8e-3, "cavity_height": 6e-3, "coflow_height": 2e-3}


def _config(**scene) -> dict:
    config = copy.deepcopy(C.default_scene_config())
    config["scene"].update(scene)
    return validate_config(config, scene_schemas())


def test_default_config_is_case_a_at_smoke_scale():
    shipped = yaml.safe_load(builtin_config("atomizer").read_text())
    assert shipped == C.default_scene_config()
    assert C.WALL_LAYERS == base.WALL_LAYERS


def test_layout_counts_and_positions_at_200um():
    """Half a spacing of separator: rows per band counted, positions half a spacing from
    their walls, every region where the geometry puts it."""
    dx = 2e-4
    lay = geo.layout(geo.Geometry.from_scene(SMOKE), dx, 3)
    g = lay.geometry
    x, y, r = lay.x, lay.y, lay.region
    # liquid duct: 2 x 5 rows of 10 columns; annulus: 2 x 8 rows of 60 columns
    assert lay.count(geo.LIQUID) == 2 * 5 * 10
    liquid_y = np.unique(np.round(y[r == geo.LIQUID] / dx, 9))
    assert np.array_equal(liquid_y, np.arange(-4.5, 5.0))
    annulus = (r == geo.GAS) & (x < 0) & (np.abs(y) < g.r_g)
    assert annulus.sum() == 2 * 8 * 60
    rows = np.unique(np.abs(y[annulus]))
    np.testing.assert_allclose(rows, g.r_i + (np.arange(8) + 0.5) * dx)
    assert np.all(x[r == geo.LIQUID] > -g.liquid_duct_length)
    # buffers one support (3 dx) deep at the inlets and the outlet
    for code, x0 in ((geo.INLET_LIQUID, -g.liquid_duct_length), (geo.INLET_GAS,
                     -g.gas_duct_length), (geo.INLET_COFLOW, g.x_back)):  # fmt: skip
        xs = np.unique(np.round(x[r == code] / dx, 9))
        np.testing.assert_allclose(xs, np.round(x0 / dx) - np.array([2.5, 1.5, 0.5]))
    assert np.all((x[r == geo.OUTLET] > g.x_out) & (x[r == geo.OUTLET] < g.x_out + 3 * dx))
    # the cavity's gas lies inside the side walls, slip walls outside them
    cavity = (r == geo.GAS) & (x > g.x_back)
    assert np.all(np.abs(y[cavity]) < g.side_wall(x[cavity]))
    slip = r == geo.SLIP_WALL
    assert np.all((np.abs(y[slip]) >= g.side_wall(x[slip])) | (x[slip] <= g.x_back))
    # symmetric about the axis
    upper = y > 0
    assert np.array_equal(np.sort(x[upper]), np.sort(x[~upper]))
    print(f"smoke layout at 200 um: {len(x)} points", {geo.REGION_NAMES[k]: lay.count(k)
          for k in geo.REGION_NAMES})  # fmt: skip


def test_walls_cover_the_kernel_support_at_an_aligned_spacing():
    """At 100 um (separator = 1 dx) every fluid point has the full lattice disc of 3 dx
    (29 points with itself) among fluid, buffer and wall points: no hole, no overlap."""
    dx = 1e-4
    lay = geo.layout(geo.Geometry.from_scene(SMOKE), dx, 3)
    pts = np.column_stack([lay.x, lay.y])
    tree = cKDTree(pts)
    assert len(tree.query_pairs(0.5 * dx)) == 0  # no two points on top of each other
    fluid = np.isin(lay.region, (geo.LIQUID, geo.GAS))
    counts = np.array([len(n) for n in tree.query_ball_point(pts[fluid], 3 * dx * (1 + 1e-9))])
    assert counts.min() == counts.max() == 29


@pytest.mark.parametrize(("dx", "rows"), [(2e-4, 1), (2e-5, 5)])
def test_separator_rows(dx, rows):
    """The lip: `rows` rows filling e_s = 0.1 mm (one row at half a spacing), along the gas
    duct and its inlet buffer, no fluid inside it; its rows serve the nearer fluid."""
    scene = {**SMOKE, "gas_duct_length": 3e-3, "liquid_duct_length": 1e-3,
             "cavity_length": 3e-3, "cavity_height": 5e-3, "coflow_height": 1e-3}  # fmt: skip
    lay = geo.layout(geo.Geometry.from_scene(scene), dx, 3)
    g = lay.geometry
    lip = lay.region == geo.LIP
    ys = np.unique(np.round(lay.y[lip] / g.separator_thickness, 9))
    expected = 10.0 + (np.arange(rows) + 0.5) / rows
    np.testing.assert_allclose(ys, np.concatenate([-expected[::-1], expected]))
    assert lay.x[lip].max() == pytest.approx(-0.5 * dx)
    assert lay.x[lip].min() == pytest.approx(-g.gas_duct_length - 2.5 * dx)
    fluid = np.isin(lay.region, (geo.LIQUID, geo.GAS))
    inside = (np.abs(lay.y) > g.r_l) & (np.abs(lay.y) < g.r_i) & (lay.x < 0)
    assert not (fluid & inside).any()
    # beside the liquid duct (away from the tip, whose end face also sees the cavity's gas)
    # a row off the middle serves the fluid on its side
    middle = g.r_l + 0.5 * g.separator_thickness
    off = np.abs(np.abs(lay.y) - middle) > 1e-9
    pick = lip & off & (lay.x > -g.liquid_duct_length) & (lay.x < -3 * dx)
    assert pick.sum() == (rows - 1) * 2 * (round(g.liquid_duct_length / dx) - 3)
    served = geo.nearest_fluid(lay, np.column_stack([lay.x[pick], np.abs(lay.y[pick])]))
    assert np.all((served == geo.LIQUID) == (np.abs(lay.y[pick]) < middle))


def test_particles_kinds_phases_and_primed_ducts():
    config = _config()
    g, liquid, gas = check_config(config)
    lay = geo.layout(g, config["scene"]["spacing"], 3)
    p = particles(config, lay, liquid, gas)
    kind, phase, x, y, u = p["kind"], p["phase"], p["x"], p["y"], p["u"]
    assert set(np.unique(kind)) == {FLUID, WALL_NO_SLIP, WALL_FREE_SLIP}
    gl = lay.geometry
    duct = (kind == FLUID) & (phase == liquid)
    assert duct.sum() == lay.count(geo.LIQUID)
    np.testing.assert_allclose(
        u[duct], 0.8574 * profile_shape("parabolic", (y[duct] + gl.r_l) / (2 * gl.r_l))
    )
    annulus = (kind == FLUID) & (x < 0) & (np.abs(y) > gl.r_i) & (np.abs(y) < gl.r_g)
    assert config["scene"]["inflow_ramp"] > 0 and np.all(u[annulus] == 0.0)  # ramped: at rest
    config["scene"]["inflow_ramp"] = 0.0  # an impulsive start: the annulus primed
    u = particles(config, lay, liquid, gas)["u"]
    eta = (np.abs(y[annulus]) - gl.r_i) / gl.gas_height
    np.testing.assert_allclose(u[annulus], 58.3 * profile_shape("power_law", eta, 7.0))
    assert np.all(u[(kind == FLUID) & (x > 0)] == 0.0)  # the cavity at rest
    slip = kind == WALL_FREE_SLIP
    assert np.all(phase[slip] == gas)  # the cavity's walls serve the gas
    nozzle = (kind == WALL_NO_SLIP) & (np.abs(y) > gl.r_g)
    assert np.all(phase[nozzle] == gas)
    rho0 = np.array([ph["density"] for ph in config["phases"]])
    np.testing.assert_allclose(
        p["m"], rho0[phase] * base.lattice_volume(config["scene"]["spacing"])
    )


def test_sided_separator_has_a_support_of_layers_on_each_side():
    """scene.separator: sided: on each half a body along the lip's mid-line, three layers
    per column on the gas side over the gas duct and its buffer, on the liquid side from the
    liquid inlet buffer on, each serving its side's phase; the rows are gone."""
    from jetsph.scenes.atomizer import separated

    config = _config(separator="sided")
    g, liquid, gas = check_config(config)
    dx = config["scene"]["spacing"]
    lay = geo.layout(g, dx, 3)
    parts, (sided,) = separated(config, lay, liquid, gas)
    gl = lay.geometry
    lip = parts["body"] >= 0
    assert len(parts["x"]) - lip.sum() == len(lay.x) - lay.count(geo.LIP, *geo.BUFFER_REGIONS)
    assert np.all(parts["kind"][lip] == WALL_NO_SLIP)
    columns_gas = round(gl.gas_duct_length / dx) + 3
    columns_liquid = round(gl.liquid_duct_length / dx) + 3
    for body, sign in ((0, 1.0), (1, -1.0)):
        mine = lip & (parts["body"] == body)
        to_gas = mine & (parts["phase"] == gas)
        to_liquid = mine & (parts["phase"] == liquid)
        assert to_gas.sum() == 3 * columns_gas and to_liquid.sum() == 3 * columns_liquid
        layers = (np.arange(3) + 0.5) * dx
        np.testing.assert_allclose(np.unique(sign * parts["y"][to_gas]), np.sort(gl.r_i - layers))
        np.testing.assert_allclose(np.unique(sign * parts["y"][to_liquid]), gl.r_l + layers)
        (x0, y0), (x1, y1) = sided.bodies[body].points
        assert (x0, x1) == (pytest.approx(-gl.gas_duct_length - 3 * dx), 0.0)
        assert y0 == y1 == pytest.approx(sign * (gl.r_l + 0.5 * gl.separator_thickness))


# Fluid at rest at t = 0 around the end of a sided separator of e_s = 0.1 mm: the worst
# summation density (Eq. 6) within 3 dx of the end; 1 % where e_s >= dx. At half a spacing a
# layer lies on the lip's far face, half a spacing from the other side's first row, and the
# end keeps +3.6 % (+21.4 % before the rule for particles beyond a body's end).
LIP_END = {5e-5: 0.01, 1e-4: 0.01, 2e-4: 0.04}


@pytest.mark.parametrize("dx", sorted(LIP_END))
def test_sided_separator_counts_the_space_round_its_end_once(dx, tmp_path):
    from jetsph.scenes import simulation

    config = copy.deepcopy(C.default_scene_config())
    config["scene"].update(spacing=dx, separator="sided")
    config["output"]["directory"] = str(tmp_path)
    sim = simulation(validate_config(config, scene_schemas()))
    sim.initialise()
    s, g = sim.store, sim.setup.info["geometry"]
    mid = g.r_l + 0.5 * g.separator_thickness
    near = (s["kind"] == FLUID) & (np.hypot(s["x"], np.abs(s["y"]) - mid) < 3 * dx)
    deviation = s["rho"][near] / sim.phases.rho0[s["phase"][near]] - 1.0
    worst = deviation[np.argmax(np.abs(deviation))]
    print(f"e_s = {g.separator_thickness / dx:g} dx: {near.sum()} fluid round the end, worst"
          f" rho/rho0 - 1 = {worst:+.4f}, mean {deviation.mean():+.5f}")  # fmt: skip
    assert near.sum() > 40 and abs(worst) < LIP_END[dx]


BAD = [
    ({"separator_thickness": 2e-3}, "scene.separator_thickness"),
    ({"cavity_length": 4e-4}, "scene.cavity_length"),  # the outlet inside the nozzle
    ({"coflow_height": 6e-3}, "scene.coflow_height"),  # wider than the cavity
    ({"gas_velocity": 100.0}, r"phases\[1\].sound_speed"),
    ({"liquid_velocity": 2.0}, r"phases\[0\].sound_speed"),
    ({"spacing": 1e-3}, "scene.spacing"),
    ({"nozzle_protrusion": 2e-4}, "scene.nozzle_protrusion"),  # shorter than the chamfer
    ({"tip_land": 2e-3}, "scene.tip_land"),
    ({"liquid_duct_length": 2e-2}, "scene.liquid_duct_length"),
]


@pytest.mark.parametrize(("scene", "field"), BAD)
def test_bad_geometry_and_conditions_name_the_field(scene, field):
    with pytest.raises(ConfigError, match=f"^{field}: ") as info:
        build(_config(**scene))
    print(info.value)


@pytest.mark.parametrize("key", ["cavity_length", "gas_height", "spacing", "separator_thickness"])
@pytest.mark.parametrize("value", [0.0, -1e-3])
def test_zero_and_negative_lengths_are_refused_by_the_schema(key, value):
    config = copy.deepcopy(C.default_scene_config())
    config["scene"][key] = value
    with pytest.raises(ConfigError, match=f"scene.{key}: .* out of range"):
        validate_config(config, scene_schemas())


@pytest.mark.parametrize("start", [[2.0e-2, 1e-3], [-1e-3, 3e-3], [-1e-3, 1.05e-3]])
def test_probes_outside_the_fluid_are_refused(start):
    """Beyond the outlet, in the nozzle wall, in the separator."""
    config = copy.deepcopy(C.default_scene_config())
    config["probes"]["lines"][0]["start"] = start
    with pytest.raises(ConfigError, match="^probes: P0 at .* not in the fluid"):
        build(validate_config(config, scene_schemas()))


def test_typed_potential_core_is_refused():
    config = copy.deepcopy(C.default_scene_config())
    config["physics"]["slice_corrections"]["curvature"].update(
        jet_diameter=2e-3, momentum_flux_ratio=4.5
    )
    with pytest.raises(ConfigError, match="curvature.jet_diameter: the atomizer computes L_c"):
        build(validate_config(config, scene_schemas()))


def test_smoke_atomizer_runs_with_its_inflows_and_outflow(tmp_path):
    """The smoke scale (case A, 50 um, a nozzle of D_l = 1 mm, every feature on) to its end:
    mass balance, the mass through the gas and co-flow inlets against the prescribed rates,
    the bulk velocity at the gas exit against the inlet's, the probe signals. The gas
    inflows are ramped over a quarter of an acoustic crossing (1.7 us, the smoke scene),
    a fast start that rings in the gas duct (quarter-wave period 4 L_g / c = 6 us), and the
    exit's three columns are noisy (+-15 % from one 25-step sample to the next), so the
    exit bulk is the mean of the snapshots of the second half (its profile's L2 error
    printed: the no-slip walls reshape the power law in a duct of 1 mm). (In 10 us the
    liquid moves 9 um, less than the half spacing it takes to cross its inlet: its rate is
    the open channel's test.)"""
    import h5py

    from jetsph.io import read_snapshot
    from jetsph.scenes import simulation

    config = copy.deepcopy(C.default_scene_config())
    end = config["time"]["end"]
    config["output"].update(directory=str(tmp_path), snapshot_interval=end / 20)
    config["run"] = {"progress_interval": 0.0}
    sim = simulation(validate_config(config, scene_schemas()))
    sim.run()
    t = sim.t
    assert t == pytest.approx(end)
    balance = sim.mass_balance.summary()
    assert abs(balance["imbalance"]) < 1e-3
    for model, crossed in zip(sim.open.boundaries, sim.open.crossed, strict=True):
        rate = getattr(model, "mass_rate", None)
        if rate and model.phase == 1:
            assert model.ramp > 0.0
            expected = rate * ramp_integral(t, model.ramp)
            error = crossed / expected - 1.0
            # Mass crosses a layer of rows at a time: the co-flow, 1.3 layers in 10 us, is
            # judged to half a layer, the gas inlets (10.6 layers) to 2 %.
            layer = model.mass * round(model.width / model.spacing) / expected
            print(f"inlet {model.index} ({model.profile}): mass {crossed:.6g} kg/m, {error:+.2%}"
                  f" (a layer is {layer:.1%})")  # fmt: skip
            assert abs(error) < max(0.02, 0.5 * layer)
    g = sim.setup.info["geometry"]
    dx = sim.setup.dx
    bulks, l2s = [], []
    for step in sim.writer.steps[len(sim.writer.steps) // 2 :]:
        s, _ = read_snapshot(sim.writer.path_for(step))
        x, y = s["position"][:, 0], s["position"][:, 1]
        near_exit = (s["kind"] == FLUID) & (x > -4 * dx) & (x < -dx)
        annulus = near_exit & (y > g.r_i) & (y < g.r_g)
        eta = (y[annulus] - g.r_i) / g.gas_height
        prescribed = 58.3 * profile_shape("power_law", eta, 7.0)
        u = s["velocity"][annulus, 0]
        l2s.append(np.linalg.norm(u - prescribed) / np.linalg.norm(prescribed))
        bulks.append(u.mean() / prescribed.mean() - 1.0)
    bulk = float(np.mean(bulks))
    print(f"gas exit vs the inlet's power law over {len(bulks)} snapshots: bulk {bulk:+.2%}"
          f" (each {min(bulks):+.1%} to {max(bulks):+.1%}), profile L2 {np.mean(l2s):.3f};"
          f" {balance}")  # fmt: skip
    assert len(bulks) >= 10 and abs(bulk) < 0.05
    with h5py.File(tmp_path / "probes.h5") as f:
        assert len(f["probes"].attrs["names"]) == 60
        assert f["probes"]["time"].shape[0] == round(t / config["probes"]["interval"]) + 1


# SPEC.md, "The physical setup": computed from the inputs, to the digits given there.
SPEC_WE = {"A": 125, "B": 874, "C": 1375, "D": 180, "E": 1269}
SPEC_UD = {"A": 2.60, "B": 5.25, "C": 6.26, "D": 3.28, "E": 6.76}
SPEC_GLR = {"A": (0.40, 0.005), "E": (5.5, 0.05)}


@pytest.mark.parametrize("name", sorted(SPEC_WE))
def test_derived_numbers_reproduce_spec(name):
    case = C.cases(name, "paper")[0]
    n = case.numbers()
    print(name, {k: round(v, 4) for k, v in n.as_dict().items()})
    assert abs(n.U_l - 0.86) <= 0.02  # "about 0.86 m/s in every case"
    assert abs(n.We - SPEC_WE[name]) <= 0.5
    assert abs(n.U_D - SPEC_UD[name]) <= 0.005
    if name in SPEC_GLR:
        value, half_digit = SPEC_GLR[name]
        assert abs(n.GLR - value) <= half_digit
    assert n.L_c == pytest.approx(6 * 2e-3 / np.sqrt(n.M), rel=1e-12)
    # M is computed from U_l, not read: Table 2's M to its two digits
    assert abs(n.M / case.entry["paper"]["M"] - 1.0) <= 0.02


def test_potential_core_from_the_scene():
    from jetsph.models import SliceCurvature
    from jetsph.scenes.atomizer import potential_core

    config = _config()
    m, l_c = potential_core(config, 0, 1)
    assert m == pytest.approx(1.2 * 58.3**2 / (1233 * 0.8574**2), rel=1e-12)
    assert l_c == pytest.approx(6 * 1e-3 / np.sqrt(m), rel=1e-12)  # the smoke nozzle: D_l 1 mm
    assert SliceCurvature(l_c).potential_core_length == l_c


def test_sound_speeds_follow_the_inflow():
    case = C.cases("A", "smoke")[0]
    c_l, c_g = case.sound_speeds()
    assert c_g == pytest.approx(10 * 58.3 * 8 / 7)
    assert c_l == pytest.approx(c_g * np.sqrt(1.2 / 1233))  # one Tait stiffness
    assert 1233 * c_l**2 == pytest.approx(1.2 * c_g**2)


@pytest.mark.parametrize("name", ["A", "B", "C", "D", "E"])
def test_the_liquid_may_move_as_fast_as_the_gas_may(name):
    """run.max_mach of a case: the gas at the default, the liquid at MAX_MACH c_g / c_l."""
    case = C.cases(name, "demo")[0]
    c_l, c_g = case.sound_speeds()
    limits = case.config()["run"]["max_mach"]
    assert set(limits) == {C.LIQUID}
    assert limits[C.LIQUID] * c_l == pytest.approx(0.3 * c_g, rel=1e-3)


def test_info_prints_numbers_beside_table_2(capsys):
    assert main(["-q", "info", "A", "--scale", "smoke"]) == 0
    out = capsys.readouterr().out
    we = next(line for line in out.splitlines() if line.startswith("We "))
    assert we.split()[1:3] == ["124.5", "125"] and we.split()[3] == "-0.4%"
    case = C.cases("A", "smoke")[0]
    count = len(geo.layout(case.geometry, case.spacing, 3).x)
    assert f" {count} " in out
    assert main(["-q", "info", "Z"]) == EXIT_INPUT


def test_info_writes_a_valid_run_config(tmp_path):
    path = tmp_path / "E.yaml"
    assert main(["-q", "info", "E", "--scale", "demo", "--write-config", str(path)]) == 0
    config = load_config(path, scene_schemas())
    assert config["phases"][0]["viscosity_model"] == "cross"
    assert {"shear_rate", "viscosity"} <= set(config["output"]["fields"])
    assert config["scene"]["spacing"] == pytest.approx(1e-4)  # 5 x 20 um
    assert config["scene"]["separator"] == "sided"  # one spacing thick at demo scale
    finer = tmp_path / "E67.yaml"  # the demo's second spacing (scales.demo.refinement)
    args = ["-q", "info", "E", "--scale", "demo", "--spacing", "6.7e-5", "--write-config"]
    assert main([*args, str(finer)]) == 0
    assert load_config(finer, scene_schemas())["scene"]["spacing"] == pytest.approx(6.7e-5)


def test_info_does_not_import_numba():
    code = (
        "import sys, jetsph.cli; jetsph.cli.main(['-q', 'info', 'B', '--scale', 'smoke']);"
        " print(sorted(m for m in ('numba', 'jetsph.scenes', 'jetsph.driver') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"


def test_domain_figure_is_written(tmp_path):
    assert main(["-q", "analyse", "domain", "A", "--scale", "smoke", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "domain.png").stat().st_size > 10_000
    assert (tmp_path / "domain.pdf").is_file()
    bad = tmp_path / "c.yaml"
    bad.write_text(builtin_config("couette").read_text())
    assert main(["-q", "analyse", "domain", str(bad), "--out", str(tmp_path)]) == EXIT_INPUT


def test_the_slice_corrections_and_the_reconstructed_dissipation_share_the_gradient():
    """The cylindrical viscosity (Eq. 15), the Riemann reconstruction and the Balsara switch
    all read the velocity gradient of Eq. 13: the store holds each component once (it
    refused the combination before: 'field dudy declared twice')."""
    from jetsph.scenes import simulation

    config = copy.deepcopy(C.default_scene_config())
    config["physics"].update(
        riemann_dissipation="limited", riemann_reconstruction=True,
        artificial_viscosity=0.1, artificial_viscosity_switch="balsara",
    )  # fmt: skip
    sim = simulation(validate_config(config, scene_schemas()))
    assert {"dudx", "dudy", "dvdx", "dvdy"} <= set(sim.store.specs)


@pytest.mark.parametrize(
    ("dx", "thickness"),
    [(1.0e-4, 1.0e-4), (6.7e-5, 6.7e-5), (5.0e-5, 1.0e-4), (4.0e-5, 8.0e-5), (2.0e-4, 1.0e-4)],
    ids=["one-spacing", "1.5-spacings", "two-spacings", "2.5-spacings", "half-a-spacing"],
)
def test_the_separator_is_snapped_to_whole_spacings_unless_thinner_than_one(dx, thickness):
    """0.1 mm at dx: whole spacings where it is one spacing or more (round half to even, as
    every length), as given where thinner (a wall with sides; scene.separator: sided)."""
    g = geo.Geometry.from_scene(geo.PAPER_GEOMETRY).snapped(dx)
    assert g.separator_thickness == pytest.approx(thickness, rel=1e-12)
    assert g.r_i - g.r_l == pytest.approx(thickness, rel=1e-9)
