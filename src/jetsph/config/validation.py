"""Loading and validation of run configs, with one readable error line per problem.

Validation runs in levels; all problems of a level are reported together, sorted by path:

1. the document itself: mapping keys must be strings, no recursive YAML aliases, and every
   number finite (YAML ``.nan``/``.inf``);
2. the top-level schema :data:`RUN_SCHEMA` (``scene.type`` restricted to the registered scenes),
   with the rules between fields that JSON Schema can say (a phase's viscosity model, the
   output fields it allows, pairs of keys), and, when the scene block passed that, the scene
   block against its scene's schema;
3. cross-field checks that compare values, which a schema cannot express (unique phase
   names, dt <= end time, mu_inf < mu0, names of defined phases).

Non-finite numbers are reported together with level 2; level 2 is skipped only when level 1
found keys that are not strings or a recursive alias, which the schema validator cannot walk.

Unlike plain JSON schema, ``"integer"`` accepts Python ints only (not ``2.0``), so the solver
gets the type it expects.
"""

from __future__ import annotations

import copy
import logging
import math
import os
import re
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import jsonschema
import yaml
from jsonschema import Draft202012Validator, ValidationError

from jetsph.config.schema import RUN_SCHEMA
from jetsph.config.yaml_loader import load_yaml
from jetsph.errors import ConfigError

logger = logging.getLogger(__name__)

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_EXPONENT_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+")
_MAX_SHOWN = 60

_Validator = jsonschema.validators.extend(
    Draft202012Validator,
    type_checker=Draft202012Validator.TYPE_CHECKER.redefine(
        "integer", lambda _checker, value: isinstance(value, int) and not isinstance(value, bool)
    ),
)

_TYPE_NAMES = {
    "number": ("a number", "numbers"),
    "integer": ("an integer", "integers"),
    "string": ("a string", "strings"),
    "boolean": ("true or false", "booleans"),
    "object": ("a mapping", "mappings"),
    "array": ("a list", "lists"),
    "null": ("null", "nulls"),
}


@dataclass(frozen=True)
class _Issue:
    """One problem found in a config: where it is and what is wrong."""

    path: tuple[str | int, ...]
    message: str
    #: the document cannot be checked against the schema (non-string key, recursive alias)
    blocking: bool = field(default=False, compare=False)

    def line(self) -> str:
        return f"{format_path(self.path)}: {self.message}"


def format_path(path_elements: Iterable[str | int]) -> str:
    """Format a path into a config as ``phases[0].name``; the empty path is ``config``.

    Keys that are not identifiers are quoted in brackets (``scene['a b']``); at the top level
    they are prefixed by ``config`` so that every path starts with a name.
    """
    text = ""
    for element in path_elements:
        if isinstance(element, int):
            text += f"[{element}]"
        elif _IDENTIFIER.fullmatch(element):
            text += f".{element}" if text else element
        else:
            text += f"[{element!r}]" if text else f"config[{element!r}]"
    return text or "config"


def load_config(path: str | os.PathLike[str], scene_schemas: Mapping[str, dict]) -> dict:
    """Read a YAML run config from ``path`` and validate it with :func:`validate_config`.

    Raises :class:`ConfigError` naming the file when it cannot be read, is not valid YAML
    or beyond the bounds of :mod:`jetsph.config.yaml_loader` (with line and column), is
    empty or is not a mapping at the top level.
    """
    name = os.fspath(path)
    try:
        with open(name, encoding="utf-8") as stream:
            text = stream.read()
    except FileNotFoundError:
        raise ConfigError(f"{name}: config file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{name}: cannot read config file: {_one_line(exc)}") from None
    try:
        raw = load_yaml(text)
    except yaml.MarkedYAMLError as exc:
        raise ConfigError(f"{name}: invalid YAML{_yaml_problem(exc)}") from None
    except (yaml.YAMLError, ValueError) as exc:  # PyYAML raises ValueError for bad dates
        raise ConfigError(f"{name}: invalid YAML: {_one_line(exc)}") from None
    if raw is None:
        raise ConfigError(f"{name}: config file is empty")
    if not isinstance(raw, dict):
        raise ConfigError(
            f"{name}: the config must be a mapping of sections at the top level, "
            f"got {_type_name(raw)}"
        )
    logger.debug("read run config %s", name)
    return validate_config(raw, scene_schemas)


def _yaml_problem(exc: yaml.MarkedYAMLError) -> str:
    """Where and what: ' at line 7, column 1: expected ... (while parsing ... at line 6, ...)'."""

    def at(mark: yaml.Mark | None) -> str:
        return f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""

    if exc.problem is None:
        return f"{at(exc.context_mark)}: {exc.context}"
    context = f" ({exc.context}{at(exc.context_mark)})" if exc.context else ""
    return f"{at(exc.problem_mark)}: {exc.problem}{context}"


def validate_config(raw: object, scene_schemas: Mapping[str, dict]) -> dict:
    """Validate a parsed run config and return a new dict with all defaults filled in.

    ``scene_schemas`` maps each scene type to the JSON schema of its ``scene`` block. The input
    is not modified. Raises :class:`ConfigError` listing every problem of the first level that
    has any (see the module docstring).
    """
    if not isinstance(raw, dict):
        raise ConfigError(
            f"config: expected a mapping of config sections, got {_type_name(raw)} {_show(raw)}"
        )
    document_issues = list(_document_issues(raw, (), frozenset()))
    if any(issue.blocking for issue in document_issues):
        _raise(document_issues)
    non_finite = {issue.path for issue in document_issues}
    schema_issues = _schema_issues(raw, scene_schemas)
    _raise(document_issues + [issue for issue in schema_issues if issue.path not in non_finite])

    config = copy.deepcopy(raw)
    _fill_defaults(config, RUN_SCHEMA)
    config.setdefault("name", config["scene"]["type"])
    _fill_defaults(config["scene"], scene_schemas[config["scene"]["type"]])
    _raise(_cross_field_issues(config))
    return config


def _raise(issues: Iterable[_Issue]) -> None:
    """Raise one ConfigError listing ``issues`` sorted by path; do nothing if there are none."""
    unique = set(issues)
    if unique:
        ordered = sorted(unique, key=lambda issue: (_path_key(issue.path), issue.message))
        raise ConfigError("\n".join(issue.line() for issue in ordered))


def _path_key(path: tuple[str | int, ...]) -> tuple[tuple[int, int | str], ...]:
    return tuple((0, element) if isinstance(element, int) else (1, element) for element in path)


def _document_issues(
    value: object, path: tuple[str | int, ...], parents: frozenset[int]
) -> Iterator[_Issue]:
    """Non-string keys, recursive aliases and non-finite numbers anywhere in ``value``."""
    if isinstance(value, float) and not math.isfinite(value):
        yield _Issue(path, f"must be a finite number, got {value!r}")
    if not isinstance(value, (dict, list)):
        return
    if id(value) in parents:
        yield _Issue(path, "refers to itself (recursive YAML alias); not allowed", blocking=True)
        return
    parents = parents | {id(value)}
    if isinstance(value, list):
        for index, item in enumerate(value):
            yield from _document_issues(item, (*path, index), parents)
        return
    for key, item in value.items():
        if isinstance(key, str):
            yield from _document_issues(item, (*path, key), parents)
        else:
            message = f"keys must be strings, got {_type_name(key)} key {_show(key)}"
            yield _Issue(path, message, blocking=True)


def _schema_issues(raw: dict, scene_schemas: Mapping[str, dict]) -> list[_Issue]:
    """Errors of the top-level schema and, if the scene block passed it, of the scene schema."""
    schema = copy.deepcopy(RUN_SCHEMA)
    schema["properties"]["scene"]["properties"]["type"]["enum"] = sorted(scene_schemas)
    issues = [issue for error in _Validator(schema).iter_errors(raw) for issue in _issues(error)]
    if any(issue.path[:1] == ("scene",) for issue in issues) or "scene" not in raw:
        return issues
    scene = raw["scene"]
    validator = _Validator(scene_schemas[scene["type"]])
    return issues + [
        issue for error in validator.iter_errors(scene) for issue in _issues(error, ("scene",))
    ]


def _issues(error: ValidationError, prefix: tuple[str | int, ...] = ()) -> Iterator[_Issue]:
    """Turn one jsonschema error into readable issues (one per unknown or missing key)."""
    path = (*prefix, *error.absolute_path)
    kind, schema, value, bound = (
        error.validator,
        error.schema,
        error.instance,
        error.validator_value,
    )
    description = f" ({schema['description']})" if "description" in schema else ""
    if kind == "additionalProperties":
        allowed = sorted(schema.get("properties", {}))
        patterns = list(schema.get("patternProperties", {}))
        for key in value:
            if key not in allowed and not any(re.search(p, key) for p in patterns):
                listed = ", ".join(allowed) or "(none)"
                yield _Issue((*path, key), f"unknown key; allowed keys: {listed}")
    elif kind == "required":
        for key in bound:
            if key not in value:
                about = schema.get("properties", {}).get(key, {}).get("description")
                yield _Issue(
                    path, f"missing required key {key!r}" + (f" ({about})" if about else "")
                )
    elif kind in ("type", "minItems", "maxItems"):
        hint = _number_hint(value) if _expects_number(schema) else ""
        yield _Issue(path, f"expected {_expected(schema)}{description}, got {_show(value)}{hint}")
    elif kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        yield _Issue(path, f"{_show(value)} is out of range; allowed: {_range(schema, path)}")
    elif kind == "enum":
        allowed = ", ".join(str(option) for option in bound) or "(none registered)"
        what = "a known scene" if path == ("scene", "type") else "an allowed value"
        yield _Issue(path, f"{_show(value)} is not {what}; allowed: {allowed}")
    elif kind == "const":
        yield _Issue(path, f"must be {bound!r}, got {_show(value)}")
    elif kind == "anyOf":  # the alternatives are spelled out in the description
        yield _Issue(path, f"{_show(value)} is not allowed; allowed: {schema['description']}")
    elif kind == "not" and "description" in schema:  # a rule between fields (schema.py)
        yield _Issue(path, schema["description"])
    elif kind == "dependentRequired":
        for key, partners in bound.items():
            missing = [partner for partner in partners if partner not in value]
            if key in value and missing:
                listed = ", ".join(missing)
                yield _Issue(
                    path, f"{key!r} without its partner {listed}; allowed: both or neither"
                )
    elif kind == "pattern":
        yield _Issue(path, f"{_show(value)} does not match the pattern {bound}{description}")
    elif kind == "minLength" and bound == 1:
        yield _Issue(path, f"must not be empty{description}")
    elif kind == "uniqueItems":
        repeated = [item for index, item in enumerate(value) if item in value[:index]]
        listed = ", ".join(_show(item) for item in repeated)
        yield _Issue(path, f"items must be unique{description}; repeated: {listed}")
    else:
        yield _Issue(path, error.message + description)


def _expected(schema: Mapping[str, Any]) -> str:
    """Describe what ``schema`` accepts: 'a number', 'a list of 2 numbers', ..."""
    if "type" not in schema:
        if "enum" in schema:
            return "one of " + ", ".join(str(option) for option in schema["enum"])
        return "a valid value"
    types = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
    if types != ["array"]:
        return " or ".join(_TYPE_NAMES.get(name, (name, name))[0] for name in types)
    item_type = schema.get("items", {}).get("type")
    items = _TYPE_NAMES.get(item_type, ("", "items"))[1] if isinstance(item_type, str) else "items"
    low, high = schema.get("minItems"), schema.get("maxItems")
    if low is not None and low == high:
        return f"a list of {low} {items}"
    if low is not None and high is not None:
        return f"a list of {low} to {high} {items}"
    if low is not None:
        return f"a list of at least {low} {items}"
    if high is not None:
        return f"a list of at most {high} {items}"
    return f"a list of {items}"


def _expects_number(schema: Mapping[str, Any]) -> bool:
    types = schema.get("type")
    return bool({"number", "integer"} & set(types if isinstance(types, list) else [types]))


def _number_hint(value: object) -> str:
    """Explain that PyYAML reads ``1e-3`` and ``1.0e3`` as text (YAML 1.1 floats)."""
    if isinstance(value, str) and _EXPONENT_NUMBER.fullmatch(value.strip()):
        return " (read as text: write exponents with a decimal point and a sign, e.g. 1.0e-3)"
    return ""


def _range(schema: Mapping[str, Any], path: tuple[str | int, ...]) -> str:
    """The allowed range of a number as ``0 < cfl <= 1`` or ``end > 0``."""
    name = path[-1] if path and isinstance(path[-1], str) else "value"
    lower = next((k for k in ("exclusiveMinimum", "minimum") if k in schema), None)
    upper = next((k for k in ("exclusiveMaximum", "maximum") if k in schema), None)
    below = {"exclusiveMinimum": "<", "minimum": "<=", "exclusiveMaximum": "<", "maximum": "<="}
    if lower and upper:
        return f"{schema[lower]} {below[lower]} {name} {below[upper]} {schema[upper]}"
    if lower:
        return f"{name} {below[lower].replace('<', '>')} {schema[lower]}"
    return f"{name} {below[upper]} {schema[upper]}"


def _fill_defaults(instance: object, schema: Mapping[str, Any]) -> None:
    """Insert the ``default`` of every absent property, at every depth: nested objects (a
    default itself gets the defaults of its properties) and list items too."""
    if isinstance(instance, dict):
        for key, subschema in schema.get("properties", {}).items():
            if key not in instance and "default" in subschema:
                instance[key] = copy.deepcopy(subschema["default"])
            if key in instance:
                _fill_defaults(instance[key], subschema)
    elif isinstance(instance, list) and isinstance(schema.get("items"), dict):
        for item in instance:
            _fill_defaults(item, schema["items"])


def _cross_field_issues(config: dict) -> list[_Issue]:
    """Checks between fields of a schema-valid config with defaults filled in."""
    issues = []
    first_use: dict[str, int] = {}
    for index, phase in enumerate(config["phases"]):
        name = phase["name"]
        if name in first_use:
            issues.append(
                _Issue(
                    ("phases", index, "name"),
                    f"duplicate phase name {name!r}, already used by phases[{first_use[name]}]; "
                    "phase names must be unique",
                )
            )
        first_use.setdefault(name, index)
    end = config["time"]["end"]
    # Output intervals longer than the run are allowed (the end state is always written).
    for section, key in (("time", "dt"),):
        value = config[section].get(key)
        if value is not None and value > end:
            issues.append(
                _Issue(
                    (section, key),
                    f"{value!r} is longer than time.end = {end!r}; allowed: 0 < {key} <= time.end",
                )
            )
    scene, names = config["scene"], sorted(first_use)
    if "phase" in scene and scene["phase"] not in names:
        issues.append(
            _Issue(
                ("scene", "phase"),
                f"{_show(scene['phase'])} is not a defined phase; allowed: {', '.join(names)}",
            )
        )
    max_mach = config["run"]["max_mach"]
    if isinstance(max_mach, dict):
        issues.extend(
            _Issue(("run", "max_mach", name), f"not a defined phase; allowed: {', '.join(names)}")
            for name in max_mach
            if name not in names
        )
    issues.extend(_surface_tension_issues(config["physics"]["surface_tension"], names))
    issues.extend(_probe_issues(config.get("probes"), names))
    issues.extend(_viscosity_issues(config))
    return issues


def _viscosity_issues(config: dict) -> list[_Issue]:
    """A Cross phase has mu_inf < mu0 (which of the two fields exist is the schema's)."""
    issues = []
    for index, phase in enumerate(config["phases"]):
        c = phase.get("cross")
        if phase["viscosity_model"] == "cross" and c["mu_inf"] >= c["mu0"]:
            issues.append(
                _Issue(("phases", index, "cross", "mu_inf"), f"{_show(c['mu_inf'])} is not"
                       f" below mu0 = {_show(c['mu0'])}; allowed: 0 <= mu_inf < mu0")
            )  # fmt: skip
    return issues


def _probe_issues(block: dict | None, names: list[str]) -> list[_Issue]:
    """The signal phase is defined; names, when given, are one per probe."""
    if block is None:
        return []
    issues = []
    if block["phase"] not in names:
        issues.append(
            _Issue(
                ("probes", "phase"),
                f"{_show(block['phase'])} is not a defined phase; allowed: {', '.join(names)}",
            )
        )
    count = len(block["points"]) + sum(line["count"] for line in block["lines"])
    if count == 0:
        issues.append(_Issue(("probes",), "no probe: give points or lines"))
    if "names" in block and len(block["names"]) != count:
        issues.append(
            _Issue(
                ("probes", "names"),
                f"{len(block['names'])} names for {count} probes; allowed: one per probe"
                " (points first, then lines)",
            )
        )
    return issues


def _surface_tension_issues(pairs: list[dict], names: list[str]) -> list[_Issue]:
    """Each pair names two different defined phases; a phase is in at most one pair."""
    issues, used = [], {}
    for index, pair in enumerate(pairs):
        path = ("physics", "surface_tension", index, "phases")
        a, b = pair["phases"]
        for slot, name in enumerate((a, b)):
            if name not in names:
                issues.append(
                    _Issue(
                        (*path, slot),
                        f"{_show(name)} is not a defined phase; allowed: {', '.join(names)}",
                    )
                )
            elif name in used:
                issues.append(
                    _Issue(
                        (*path, slot),
                        f"phase {name!r} is already in physics.surface_tension[{used[name]}];"
                        " allowed: each phase in at most one surface-tension pair",
                    )
                )
        if a == b:
            issues.append(_Issue(path, f"the two phases must differ, got {a!r} twice"))
        used.setdefault(a, index)
        used.setdefault(b, index)
    return issues


def _show(value: object) -> str:
    """A short one-line repr of a value for messages."""
    text = repr(value)
    return text if len(text) <= _MAX_SHOWN else text[: _MAX_SHOWN - 3] + "..."


def _type_name(value: object) -> str:
    if isinstance(value, bool):
        return "a boolean"
    for python_type, name in ((dict, "object"), (list, "array"), (str, "string"), (int, "integer")):
        if isinstance(value, python_type):
            return _TYPE_NAMES[name][0]
    if isinstance(value, float):
        return "a number"
    return "null" if value is None else f"a {type(value).__name__}"


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__
