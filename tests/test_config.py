"""Tests of run-config loading and validation (jetsph.config)."""

from __future__ import annotations

import copy
import math
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jetsph.config import RUN_SCHEMA, ConfigError, load_config, overlay, validate_config
from jetsph.config.validation import format_path

SCENES = {
    "taylor_green": {
        "type": "object",
        "additionalProperties": False,
        "required": ["type", "particles_across"],
        "properties": {
            "type": {"const": "taylor_green"},
            "particles_across": {
                "type": "integer",
                "minimum": 8,
                "maximum": 4000,
                "description": "particles along one side",
            },
            "length": {"type": "number", "exclusiveMinimum": 0, "default": 1.0},
            "phase": {"type": "string"},
        },
    },
    "couette": {"type": "object", "properties": {"type": {"const": "couette"}}},
}

VALID = {
    "scene": {"type": "taylor_green", "particles_across": 32, "phase": "water"},
    "phases": [
        {"name": "water", "density": 1000.0, "viscosity": 1.0e-3, "sound_speed": 20.0},
        {"name": "air", "density": 1.2, "viscosity": 1.8e-5, "sound_speed": 20.0, "gamma": 1.4},
    ],
    "physics": {"body_force": [0.0, -9.81]},
    "time": {"end": 1.0, "dt": 1.0e-4},
    "output": {"directory": "results/tg", "snapshot_interval": 0.1},
}

VALID_YAML = """\
scene: {type: taylor_green, particles_across: 32}
phases:
  - {name: water, density: 1000.0, viscosity: 1.0e-3, sound_speed: 20.0}
time: {end: 1.0}
output: {directory: out}
"""

# A line starts with the path of the field: a name (``time.cfl``) or ``config``.
PATH_LINE = re.compile(r"^(config|[A-Za-z_][A-Za-z0-9_]*)[^\n]*: \S")


def errors_of(raw: object) -> str:
    with pytest.raises(ConfigError) as info:
        validate_config(raw, SCENES)
    return str(info.value)


def with_change(path: tuple, value: object) -> dict:
    """A deep copy of VALID with the item at ``path`` set to ``value``."""
    raw = copy.deepcopy(VALID)
    node = raw
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return raw


def without(path: tuple) -> dict:
    raw = copy.deepcopy(VALID)
    node = raw
    for key in path[:-1]:
        node = node[key]
    del node[path[-1]]
    return raw


def test_valid_config_gets_defaults_and_input_is_not_mutated():
    before = copy.deepcopy(VALID)
    config = validate_config(VALID, SCENES)
    assert before == VALID
    assert config["name"] == "taylor_green"
    assert config["phases"][0]["gamma"] == 7.0
    assert config["phases"][1]["gamma"] == 1.4
    assert config["physics"] == {
        "body_force": [0.0, -9.81],
        "background_pressure": 0.0,
        "body_force_ramp": 0.0,
        "density": "summation",
        "density_diffusion": 0.1,
        "viscous_operator": "morris",
        "interface_viscosity": "harmonic",
        "pressure_operator": "sum",
        "riemann_dissipation": "none",
        "riemann_reconstruction": False,
        "wall_pressure": "auto",
        "artificial_viscosity": 0.0,
        "artificial_viscosity_switch": "none",
        "hyperviscosity": "auto",
        "surface_tension": [],
        "relaxation": {"duration": 0.0, "timescale": 0.01},
        "shifting": {"enabled": "auto", "coefficient": 0.5, "max_shift": 0.1},
        "transport_velocity": {"enabled": False},
        "slice_corrections": {
            "curvature": {"enabled": False},
            "cylindrical_viscosity": {"enabled": False},
            "radial_velocity": {"enabled": False, "converging": False},
        },
    }
    assert config["time"] == {
        "end": 1.0,
        "dt": 1.0e-4,
        "cfl": 0.25,
        "viscous_factor": 0.125,
        "force_factor": 0.25,
        "capillary_factor": 0.25,
    }
    assert config["output"]["fields"] == ["position", "velocity", "pressure", "density", "kind"]
    assert config["run"] == {
        "threads": 1,
        "neighbour_skin": 0.5,
        "neighbour_candidates": "slots",
        "decomposition": {
            "method": "rcb",
            "rebalance_interval": 100,
            "imbalance": 0.05,
            "balance": "cost",
        },
        "progress_interval": 2.0,
        "max_density_deviation": 0.2,
        "max_mach": 0.3,
        "check_interval": 1,
        "collective_timeout": 300.0,
    }
    assert config["scene"]["length"] == 1.0
    config["physics"]["body_force"][1] = 0.0
    assert VALID["physics"]["body_force"][1] == -9.81
    assert validate_config(config, SCENES) == config


def test_run_schema_is_a_valid_draft_2020_12_schema_with_plain_scene_type():
    from jsonschema import Draft202012Validator

    Draft202012Validator.check_schema(RUN_SCHEMA)
    assert RUN_SCHEMA["properties"]["scene"]["properties"]["type"] == {
        "type": "string",
        "description": "scene type",
    }


def test_format_path():
    assert format_path([]) == "config"
    assert format_path(["time", "cfl"]) == "time.cfl"
    assert format_path(["phases", 0, "density"]) == "phases[0].density"
    assert format_path(["scene", "a b"]) == "scene['a b']"
    assert format_path(["a.b"]) == "config['a.b']"


def test_unknown_key_names_path_and_allowed_keys():
    raw = copy.deepcopy(VALID)
    raw["phases"][0]["densty"] = raw["phases"][0].pop("density")
    assert errors_of(raw).splitlines() == [
        "phases[0]: missing required key 'density' (reference density in kg/m^3, density > 0)",
        "phases[0].densty: unknown key; allowed keys: cross, density, gamma, name, sound_speed,"
        " viscosity, viscosity_model",
    ]


def test_unknown_top_level_key():
    message = errors_of(with_change(("outptu",), {}))
    assert message.startswith("outptu: unknown key; allowed keys: name, output, phases, physics")


def test_missing_required_key():
    assert errors_of(without(("output", "directory"))) == (
        "output: missing required key 'directory' (output directory for snapshots and checkpoints)"
    )
    assert errors_of(without(("time",))).startswith("config: missing required key 'time'")


def test_wrong_type():
    assert errors_of(with_change(("physics", "body_force"), "abc")) == (
        "physics.body_force: expected a list of 2 numbers "
        "(body force per unit mass [x, y] in m/s^2), got 'abc'"
    )
    assert errors_of(with_change(("physics", "body_force"), [1.0])).startswith(
        "physics.body_force: expected a list of 2 numbers"
    )


def test_booleans_and_integral_floats_are_not_numbers_or_integers():
    assert errors_of(with_change(("time", "cfl"), True)).startswith(
        "time.cfl: expected a number (acoustic CFL factor, 0 < cfl <= 1), got True"
    )
    assert errors_of(with_change(("run",), {"threads": 2.0})).startswith(
        "run.threads: 2.0 is not allowed; allowed: numba threads per rank: 1 <= threads <= 256,"
    )


def test_exponent_without_decimal_point_gets_a_hint():
    message = errors_of(with_change(("time", "end"), "1e-3"))
    assert message.startswith("time.end: expected a number")
    assert "1.0e-3" in message


def test_out_of_range():
    assert errors_of(with_change(("time", "cfl"), 1.5)) == (
        "time.cfl: 1.5 is out of range; allowed: 0 < cfl <= 1"
    )
    assert errors_of(with_change(("time", "end"), 0)) == (
        "time.end: 0 is out of range; allowed: end > 0"
    )
    assert errors_of(with_change(("phases", 1, "gamma"), 0.5)) == (
        "phases[1].gamma: 0.5 is out of range; allowed: 1 <= gamma <= 10"
    )


def test_bad_enum_value():
    message = errors_of(with_change(("output", "fields"), ["position", "vorticity"]))
    assert message == (
        "output.fields[1]: 'vorticity' is not an allowed value; allowed: position, velocity, "
        "acceleration, pressure, density, volume, mass, kind, phase, gid, shear_rate, viscosity"
    )

    message = errors_of(with_change(("physics", "interface_viscosity"), "arithmetic"))
    assert message == (
        "physics.interface_viscosity: 'arithmetic' is not an allowed value; allowed: harmonic, eq10"
    )


def test_repeated_output_field():
    message = errors_of(with_change(("output", "fields"), ["position", "mass", "mass"]))
    assert message.startswith("output.fields: items must be unique")
    assert message.endswith("repeated: 'mass'")


def test_pattern():
    message = errors_of(with_change(("phases", 0, "name"), "1water"))
    assert message.startswith("phases[0].name: '1water' does not match the pattern")
    assert "a letter followed by letters, digits or '_'" in message


@pytest.mark.parametrize(
    ("path", "value", "shown"),
    [
        (("time", "end"), math.nan, "nan"),
        (("time", "cfl"), math.inf, "inf"),
        (("physics", "body_force"), [0.0, -math.inf], "-inf"),
        (("scene", "length"), math.nan, "nan"),
    ],
)
def test_non_finite_numbers(path, value, shown):
    where = format_path(path + ((1,) if isinstance(value, list) else ()))
    assert errors_of(with_change(path, value)) == f"{where}: must be a finite number, got {shown}"


def test_all_errors_of_a_level_are_reported_sorted_by_path():
    raw = with_change(("time", "cfl"), 2.0)
    raw["phases"][1]["density"] = -1.0
    raw["output"]["directory"] = ""
    raw["physics"]["body_force"] = [0.0, math.nan]
    lines = errors_of(raw).splitlines()
    assert [line.split(":")[0] for line in lines] == [
        "output.directory",
        "phases[1].density",
        "physics.body_force[1]",
        "time.cfl",
    ]


def test_duplicate_phase_name():
    assert errors_of(with_change(("phases", 1, "name"), "water")) == (
        "phases[1].name: duplicate phase name 'water', already used by phases[0]; "
        "phase names must be unique"
    )


def test_time_step_longer_than_end_time():
    raw = with_change(("time", "dt"), 2.0)
    raw["output"]["checkpoint_interval"] = 3.0  # allowed: the end state is always written
    assert errors_of(raw).splitlines() == [
        "time.dt: 2.0 is longer than time.end = 1.0; allowed: 0 < dt <= time.end",
    ]


def test_scene_phase_must_name_a_phase():
    assert errors_of(with_change(("scene", "phase"), "oil")) == (
        "scene.phase: 'oil' is not a defined phase; allowed: air, water"
    )


def test_unknown_scene_type():
    assert errors_of(with_change(("scene", "type"), "poiseulle")) == (
        "scene.type: 'poiseulle' is not a known scene; allowed: couette, taylor_green"
    )


def test_scene_schema_errors_inside_scene_block():
    raw = with_change(("scene", "particles_across"), 4)
    raw["scene"]["spacing"] = 0.1
    assert errors_of(raw).splitlines() == [
        "scene.particles_across: 4 is out of range; allowed: 8 <= particles_across <= 4000",
        "scene.spacing: unknown key; allowed keys: length, particles_across, phase, type",
    ]
    assert errors_of(without(("scene", "particles_across"))) == (
        "scene: missing required key 'particles_across' (particles along one side)"
    )


def test_scene_errors_are_reported_with_top_level_errors():
    raw = with_change(("scene", "particles_across"), 4)
    raw["time"]["cfl"] = 0
    lines = errors_of(raw).splitlines()
    assert [line.split(":")[0] for line in lines] == ["scene.particles_across", "time.cfl"]


def test_not_a_mapping_and_non_string_keys():
    assert errors_of([1, 2]) == "config: expected a mapping of config sections, got a list [1, 2]"
    assert errors_of(with_change(("time", 3), 1.0)) == (
        "time: keys must be strings, got an integer key 3"
    )


def test_load_valid_yaml(tmp_path):
    path = tmp_path / "run.yaml"
    path.write_text(VALID_YAML)
    config = load_config(path, SCENES)
    assert config["name"] == "taylor_green"
    assert config["phases"][0]["viscosity"] == 1.0e-3


def load_errors(tmp_path, text: str | bytes) -> str:
    path = tmp_path / "run.yaml"
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_config(path, SCENES)
    return str(info.value)


def test_yaml_syntax_error_names_file_line_and_column(tmp_path):
    message = load_errors(tmp_path, VALID_YAML + "physics: {body_force: [1.0, 2.0}\n")
    assert message == (
        f"{tmp_path / 'run.yaml'}: invalid YAML at line 6, column 32: expected ',' or ']', "
        "but got '}' (while parsing a flow sequence at line 6, column 23)"
    )
    message = load_errors(tmp_path, VALID_YAML.replace("time: {end: 1.0}", "time: end: 1.0"))
    assert message.endswith(
        "run.yaml: invalid YAML at line 4, column 10: mapping values are not allowed here"
    )


def test_yaml_nan_is_rejected(tmp_path):
    message = load_errors(tmp_path, VALID_YAML.replace("end: 1.0", "end: .nan"))
    assert message == "time.end: must be a finite number, got nan"


def test_recursive_alias_is_rejected(tmp_path):
    message = load_errors(tmp_path, VALID_YAML + "physics: {body_force: &a [1.0, *a]}\n")
    assert message == "physics.body_force[1]: refers to itself (recursive YAML alias); not allowed"


def billion_laughs(levels: int = 9) -> str:
    """Nested aliases: level k is a list of ten level k-1, 10^levels values from ~700 bytes."""
    lines = ['a0: &a0 "lol"']
    for k in range(1, levels + 1):
        lines.append(f"a{k}: &a{k} [{', '.join([f'*a{k - 1}'] * 10)}]")
    return VALID_YAML + "\n".join(lines) + "\n"


def test_yaml_alias_bomb_is_refused_at_its_line(tmp_path):
    """Issue 18.4: validation walked the 10^9 expanded values for hours."""
    text = billion_laughs()
    assert len(text.encode()) < 900
    message = load_errors(tmp_path, text)
    assert "\n" not in message
    assert message == (
        f"{tmp_path / 'run.yaml'}: invalid YAML at line 11, column 5: aliases expand this to"
        " 111111 values, more than the 100000 allowed"
    )


def test_yaml_deep_nesting_is_refused_at_its_line(tmp_path):
    """Issue 18.4: 20 000 nested brackets ended in a RecursionError traceback."""
    message = load_errors(tmp_path, VALID_YAML + "physics: {body_force: " + "[" * 20000 + "\n")
    assert message == (
        f"{tmp_path / 'run.yaml'}: invalid YAML at line 6, column 85: nested deeper than 64 levels"
    )
    deep = "[" * 40 + "1" + "]" * 40
    text = VALID_YAML + f"x: &x {deep}\ny: {'[' * 30}*x{']' * 30}\n"  # each 40 deep, 70 with x
    message = load_errors(tmp_path, text)
    assert "aliases nest this deeper than 64 levels" in message  # aliases do not evade it


def test_yaml_duplicate_key_is_refused_at_its_line(tmp_path):
    """Issue 18.4: a repeated key was silently accepted, the last one winning."""
    message = load_errors(tmp_path, VALID_YAML + "time: {end: 2.0}\n")
    assert message == (
        f"{tmp_path / 'run.yaml'}: invalid YAML at line 6, column 1: duplicate key 'time'"
        " (first at line 4); allowed: each key once per mapping"
    )
    nested = VALID_YAML.replace("{end: 1.0}", "{end: 1.0, cfl: 0.2, end: 2.0}")
    assert "duplicate key 'end' (first at line 4)" in load_errors(tmp_path, nested)
    merged = VALID_YAML + "base: &b {cfl: 0.2}\nother: {<<: *b, cfl: 0.3}\n"
    assert "duplicate" not in load_errors(tmp_path, merged)  # merge keys may be overridden


def test_missing_file(tmp_path):
    path = tmp_path / "absent.yaml"
    with pytest.raises(ConfigError, match=re.escape(f"{path}: config file not found")):
        load_config(path, SCENES)


def test_unreadable_files(tmp_path):
    with pytest.raises(ConfigError, match=re.escape(f"{tmp_path}: cannot read config file")):
        load_config(tmp_path, SCENES)
    assert "cannot read config file" in load_errors(tmp_path, b"time: \xff\n")


def test_empty_file(tmp_path):
    assert load_errors(tmp_path, "# nothing\n").endswith("run.yaml: config file is empty")


def test_top_level_list(tmp_path):
    assert load_errors(tmp_path, "- time\n- output\n").endswith(
        "run.yaml: the config must be a mapping of sections at the top level, got a list"
    )


# ----------------------------------------------------------------------------- properties

FUZZ = settings(derandomize=True, max_examples=200, deadline=None, database=None)

random_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers()
    | st.floats()
    | st.text(max_size=8)
    | st.sampled_from([0, -1, 0.0, 1.0e300, "", "1e-3", "taylor_green", "water"]),
    lambda children: (
        st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=6), children, max_size=3)
    ),
    max_leaves=6,
)
unknown_keys = st.text(min_size=1, max_size=10) | st.sampled_from(["gama", "typ", "end_time"])


def nodes(value: object, path: tuple = ()) -> list[tuple]:
    """Paths of all items below ``value`` (dict values and list items), depth first."""
    children = value.items() if isinstance(value, dict) else enumerate(value)
    found = []
    for key, child in children:
        found.append((*path, key))
        if isinstance(child, (dict, list)):
            found.extend(nodes(child, (*path, key)))
    return found


def item(raw: dict, path: tuple) -> object:
    node = raw
    for key in path:
        node = node[key]
    return node


@st.composite
def mutated_configs(draw) -> dict:
    """VALID with one to three random mutations at random depths."""
    raw = copy.deepcopy(VALID)
    for _ in range(draw(st.integers(1, 3))):
        paths = nodes(raw)
        kind = draw(st.sampled_from(["delete", "add", "replace", "out_of_range"]))
        if kind == "add":
            containers = [()] + [p for p in paths if isinstance(item(raw, p), dict)]
            target = item(raw, draw(st.sampled_from(containers)))
            target[draw(unknown_keys)] = draw(random_values)
            continue
        if kind == "out_of_range":
            numeric = [p for p in paths if type(item(raw, p)) in (int, float)]
            paths = numeric or paths
        if not paths:
            continue
        path = draw(st.sampled_from(paths))
        parent = item(raw, path[:-1])
        if kind == "delete":
            del parent[path[-1]]
        elif kind == "replace":
            old_type = type(parent[path[-1]])
            parent[path[-1]] = draw(random_values.filter(lambda v, t=old_type: type(v) is not t))
        else:
            parent[path[-1]] = draw(
                st.floats().filter(lambda x: not 0 < x <= 1)
                | st.sampled_from([-1.0, 0.0, 1.0e9, 257])
            )
    return raw


def check_message(error: ConfigError) -> None:
    message = str(error)
    assert message
    for line in message.splitlines():
        assert PATH_LINE.match(line), line


@FUZZ
@given(mutated_configs())
def test_mutated_configs_are_accepted_or_rejected_with_config_error(raw):
    before = repr(raw)
    try:
        config = validate_config(raw, SCENES)
    except ConfigError as error:
        check_message(error)
    else:
        assert validate_config(config, SCENES) == config
    assert repr(raw) == before


yaml_fragments = st.sampled_from(
    [": ", "- ", " ", "\n", "  ", "[", "]", "{", "}", ",", "'", '"', "#", "&a ", "*a", "!!set ",
     "!!binary ", "!!python/object ", "? ", "|\n", ".nan", ".inf", "1e-3", "2020-13-45", "~",
     "time", "end", "scene", "type", "taylor_green", "phases", "1", "-3", "0.5", "yes", "\t"]
)  # fmt: skip
yaml_texts = st.text(max_size=40) | st.lists(yaml_fragments, max_size=25).map("".join)


@FUZZ
@given(text=yaml_texts | st.integers(0, len(VALID_YAML)).map(lambda n: VALID_YAML[:n]))
def test_random_text_through_load_config_raises_only_config_error(tmp_path_factory, text):
    path = tmp_path_factory.getbasetemp() / "fuzz.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        load_config(path, SCENES)
    except ConfigError as error:
        assert str(error)


def test_overlay_merges_at_every_depth():
    """Issue 13: an overlay of physics.shifting.max_shift keeps the rest of physics.shifting
    (a one-level update replaced the block, and the defaults then disabled shifting)."""
    base = validate_config(
        overlay(VALID, {"physics": {"shifting": {"enabled": True, "coefficient": 5.0}}}), SCENES
    )
    layer = {"physics": {"shifting": {"max_shift": 0.05}}, "phases": [VALID["phases"][0]]}
    merged = validate_config(overlay(base, layer), SCENES)
    assert merged["physics"]["shifting"] == {"enabled": True, "coefficient": 5.0, "max_shift": 0.05}
    assert merged["physics"]["body_force"] == [0.0, -9.81]
    assert [p["name"] for p in merged["phases"]] == ["water"]  # a list replaces a list
    assert base["physics"]["shifting"]["max_shift"] == 0.1  # the base is not modified
    assert len(base["phases"]) == 2


def test_scene_defaults_are_filled_at_every_depth():
    """Scene schemas get their defaults inside nested objects too (not the top level only)."""
    scenes = {
        **SCENES,
        "taylor_green": {
            **SCENES["taylor_green"],
            "properties": {
                **SCENES["taylor_green"]["properties"],
                "perturbation": {
                    "type": "object",
                    "default": {},
                    "properties": {"amplitude": {"type": "number", "default": 0.01}},
                },
            },
        },
    }
    config = validate_config(VALID, scenes)
    assert config["scene"]["perturbation"] == {"amplitude": 0.01}


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            {"phases": [{"name": "l", "density": 1.0, "sound_speed": 1.0,
                         "viscosity_model": "cross"}]},
            "phases[0]: missing required key 'cross' (the constants mu0, mu_inf, tau, m of"
            " Eq. 1, needed by viscosity_model 'cross')",
        ),
        (
            {"phases": [{**VALID["phases"][0], "cross": {"mu0": 1.0, "mu_inf": 0.1}}]},
            "phases[0].cross: only for a Cross phase; allowed: remove it or set"
            " viscosity_model: cross",
        ),
        (
            {"output": {"fields": ["position", "viscosity"]}},
            "output.fields: 'viscosity' needs a phase with viscosity_model: cross; allowed"
            " without one: the other fields",
        ),
        (
            {"physics": {"slice_corrections": {"curvature": {"jet_diameter": 1.0e-3}}}},
            "physics.slice_corrections.curvature: 'jet_diameter' without its partner"
            " momentum_flux_ratio; allowed: both or neither",
        ),
        (
            {"physics": {"slice_corrections": {"curvature": {"enabled": True}}}},
            "physics.slice_corrections.curvature.enabled: the curvature force of Eq. 14 needs a"
            " surface-tension pair; allowed: false, or add physics.surface_tension",
        ),
    ],
    ids=["cross-without-constants", "newtonian-with-constants", "cross-field", "lone-D_l",
         "curvature-without-sigma"],
)  # fmt: skip
def test_rules_between_fields_are_in_the_schema(change, message):
    """Issue 13: the rules JSON Schema can say (if/then, dependentRequired) are in RUN_SCHEMA
    itself, so any JSON Schema validator enforces them; the messages keep path and values."""
    import jsonschema

    raw = overlay(VALID, change)
    schema = copy.deepcopy(RUN_SCHEMA)
    assert not jsonschema.Draft202012Validator(schema).is_valid(raw)
    assert errors_of(raw) == message


def test_run_config_is_frozen_typed_and_gives_the_plain_dict_back(tmp_path):
    """Issue 13: after validation the run config is frozen and read by attribute, the scene
    block as its scene's parameter dataclass; to_dict() is the validated dict again (what
    checkpoints and resolved-config files store)."""
    import dataclasses

    from conftest import scene_config
    from jetsph.config.typed import RunConfig, run_config
    from jetsph.scenes import SCENES

    for name in SCENES:
        plain = scene_config(name, tmp_path)
        typed = run_config(plain, SCENES[name].SCHEMA)
        assert isinstance(typed, RunConfig) and typed.to_dict() == plain
        assert run_config(plain).to_dict() == plain  # the core's view, without the schema
        assert typed.scene.type == name
        for key, value in plain["scene"].items():  # every scene parameter, by attribute
            if isinstance(value, (int, float, str)):
                assert getattr(typed.scene, key) == value, (name, key)
    typed = run_config(scene_config("taylor_green", tmp_path, time={"dt": 1.0e-3}))
    assert typed.physics.shifting.enabled and typed.physics.shifting.coefficient == 5.0
    assert typed.time.dt == 1.0e-3 and typed.time.max_steps is None  # absent: None
    assert "max_steps" not in typed.to_dict()["time"]
    assert typed.output.fields == ("position", "velocity", "pressure", "density", "kind")
    assert type(typed.scene).__name__ == "TaylorGreenParameters"
    with pytest.raises(dataclasses.FrozenInstanceError):
        typed.time.end = 2.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        typed.scene.particles_across = 10
    assert run_config(typed) is typed
