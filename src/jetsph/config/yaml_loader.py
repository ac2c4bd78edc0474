"""The YAML reader of every run config: PyYAML's safe loader with the bounds a hostile file
needs, each refusal a :class:`yaml.MarkedYAMLError` that names the line.

- nesting depth at most :data:`MAX_DEPTH` (PyYAML composes nodes recursively: 20 000 nested
  brackets would end in a RecursionError);
- at most :data:`MAX_VALUES` values once aliases are expanded (a few hundred bytes of nested
  aliases, "billion laughs", expand to 10^9 values that validation would walk for hours);
- no key twice in one mapping (PyYAML keeps the last one silently). Keys merged in with
  ``<<`` may still be overridden, as YAML's merge key intends;
- YAML 1.2 floats such as 1e-3 and 2E5 are numbers (PyYAML follows YAML 1.1, where an
  exponent needs a decimal point and a sign; a config in SI units is full of exponents).
"""

from __future__ import annotations

import re

import yaml
from yaml.nodes import MappingNode, Node, SequenceNode

#: Deepest nesting of lists and mappings (a run config needs about 6).
MAX_DEPTH = 64
#: Most values (scalars, lists, mappings) in a config with its aliases expanded.
MAX_VALUES = 100_000

_MERGE_TAG = "tag:yaml.org,2002:merge"


class YAMLLimitError(yaml.MarkedYAMLError):
    """A config beyond the loader's bounds, or with a duplicate key, at ``problem_mark``."""


class ConfigLoader(yaml.SafeLoader):
    """SafeLoader with bounded depth and alias expansion, duplicate keys refused, and YAML
    1.2 exponents; use through :func:`load_yaml`."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0
        self._values: dict[int, int] = {}  # id(node) -> values in it, aliases expanded
        self._levels: dict[int, int] = {}  # id(node) -> nesting depth, aliases expanded

    def compose_node(self, parent: Node | None, index: object) -> Node | None:
        if self.check_event(yaml.AliasEvent):  # an anchored node: already counted
            return super().compose_node(parent, index)
        mark = self.peek_event().start_mark
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise YAMLLimitError(problem=f"nested deeper than {MAX_DEPTH} levels",
                                     problem_mark=mark)  # fmt: skip
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        children: list[Node] = []
        if isinstance(node, SequenceNode):
            children = node.value
        elif isinstance(node, MappingNode):
            children = [child for pair in node.value for child in pair]
        # A child not yet counted refers to a node still being composed: a recursive alias,
        # which validation reports.
        values = 1 + sum(self._values.get(id(child), 1) for child in children)
        levels = 1 + max((self._levels.get(id(child), 1) for child in children), default=0)
        self._values[id(node)], self._levels[id(node)] = values, levels
        if values > MAX_VALUES:
            raise YAMLLimitError(problem=f"aliases expand this to {values} values, more than"
                                 f" the {MAX_VALUES} allowed", problem_mark=mark)  # fmt: skip
        if levels > MAX_DEPTH:
            raise YAMLLimitError(problem=f"aliases nest this deeper than {MAX_DEPTH} levels",
                                 problem_mark=mark)  # fmt: skip
        return node

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict:
        if isinstance(node, MappingNode):
            first: dict[object, yaml.Mark] = {}
            for key_node, _ in node.value:
                if key_node.tag == _MERGE_TAG:
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    seen = first.get(key)
                except TypeError:  # unhashable: the base class says so
                    continue
                if seen is not None:
                    raise YAMLLimitError(
                        problem=f"duplicate key {key!r} (first at line {seen.line + 1});"
                        " allowed: each key once per mapping",
                        problem_mark=key_node.start_mark,
                    )
                first[key] = key_node.start_mark
        return super().construct_mapping(node, deep)


ConfigLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def load_yaml(text: str) -> object:
    """Parse one YAML document with :class:`ConfigLoader`; raises yaml.YAMLError (a
    :class:`YAMLLimitError` for the bounds above) or ValueError (bad dates)."""
    return yaml.load(text, Loader=ConfigLoader)  # noqa: S506 (a SafeLoader subclass)
