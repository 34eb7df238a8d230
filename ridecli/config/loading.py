"""Reading configs: safe YAML (limits that a config never reaches but a hostile file does, no
key given twice), the built-in defaults, ``--set`` overrides and ``--equivalent-at``, and the
validation of a section's document into its schema."""

from __future__ import annotations

import copy
import os
import re
from dataclasses import dataclass
from importlib import resources

import yaml
from pydantic import ValidationError

from ridecli import reading
from ridecli.config.messages import describe, format_error, location, path_text
from ridecli.config.optimise import OptimiseConfig
from ridecli.config.pareto import ParetoConfig
from ridecli.config.road import RoadConfig
from ridecli.config.run import RunConfig, StrokeConfig
from ridecli.config.vehicle import VehicleConfig
from ridecli.errors import ConfigError
from ridecli.reading import excerpt

#: The schema of each section; a ``--set`` path starting with a section's name addresses it.
MODELS = {"vehicle": VehicleConfig, "road": RoadConfig, "run": RunConfig,
          "optimise": OptimiseConfig, "pareto": ParetoConfig}
SECTIONS = tuple(MODELS)


class Refused(yaml.MarkedYAMLError):
    """YAML that is well formed but refused: too deep, too many aliases, too large once its
    aliases are expanded, or a mapping with a key given twice."""


class _Loader(yaml.SafeLoader):
    """``yaml.safe_load`` without YAML 1.1's base-60 numbers (``30:40:10`` is a speed range, not
    the integer 110410), and with limits that a config never reaches but a hostile file does:
    a few hundred bytes of nested aliases ("billion laughs") expand to billions of values."""

    #: Most alias references (``*name``) in one document.
    MAX_ALIASES = 100
    #: Most values in a document with every alias expanded.
    MAX_VALUES = 100_000
    #: Deepest nesting of lists and mappings (Python's recursion ends near 1000).
    MAX_DEPTH = 64

    def __init__(self, stream):
        super().__init__(stream)
        self._aliases = 0
        self._depth = 0

    def compose_node(self, parent, index):
        """Compose a node, counting aliases and depth, weighing each node by its expanded size."""
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            self._aliases += 1
            if self._aliases > self.MAX_ALIASES:
                raise Refused(problem=f"more than {self.MAX_ALIASES} aliases", problem_mark=mark)
            node = super().compose_node(parent, index)
            if not hasattr(node, "weight"):  # its anchor's node is still being composed
                raise Refused(problem="an alias inside the value it refers to (a recursive "
                              "alias)", problem_mark=mark)
            return node
        mark = self.peek_event().start_mark
        self._depth += 1
        if self._depth > self.MAX_DEPTH:
            raise Refused(problem=f"nested deeper than {self.MAX_DEPTH} levels",
                          problem_mark=mark)
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        node.weight = 1 + sum(child.weight for child in _children(node))
        if node.weight > self.MAX_VALUES:
            raise Refused(problem=f"more than {self.MAX_VALUES} values once its aliases are "
                          "expanded", problem_mark=mark)
        return node

    def construct_mapping(self, node, deep=False):
        """A mapping whose keys are each given once (a repeated key is not silently dropped)."""
        if isinstance(node, yaml.MappingNode):
            seen = {}
            for key_node, _ in node.value:
                if not isinstance(key_node, yaml.ScalarNode) or key_node.tag == _MERGE:
                    continue
                key = self.construct_object(key_node)
                if key in seen:
                    raise Refused(problem=f"key {excerpt(key)} given twice (first at line "
                                  f"{seen[key] + 1})", problem_mark=key_node.start_mark)
                seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


_MERGE = "tag:yaml.org,2002:merge"


def _children(node):
    """The child nodes of a YAML node (keys and values of a mapping)."""
    if isinstance(node, yaml.SequenceNode):
        return node.value
    if isinstance(node, yaml.MappingNode):
        return [child for pair in node.value for child in pair]
    return ()


_COLON_NUMBERS = re.compile(r"^[-+]?[0-9][0-9_.]*(?::[0-9_.]*)+$")
#: Floats with an exponent that YAML 1.1 reads as strings (``1e-3``, ``4.1e5``) but YAML 1.2
#: and every user read as numbers: strict number fields would refuse the strings.
_NUMBER_STARTS = tuple("+-.0123456789")
_EXPONENT_FLOATS = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")
_Loader.yaml_implicit_resolvers = {
    first: [("tag:yaml.org,2002:str", _COLON_NUMBERS),
            *([("tag:yaml.org,2002:float", _EXPONENT_FLOATS)] if first in _NUMBER_STARTS else []),
            *resolvers]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}


def _safe_load(text):
    """Parse YAML text with :class:`_Loader`.

    Raises
    ------
    yaml.YAMLError
        Malformed or refused YAML; also for an integer beyond Python's 4300 digits.
    """
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 - a SafeLoader subclass
    except ValueError as error:  # an integer of too many digits, a date such as 2001-13-45
        raise Refused(problem=excerpt(str(error).split(";")[0], 100, quote=False)) from None


def default_document(section):
    """The built-in default YAML of a section, as a dict."""
    text = resources.files("ridecli").joinpath("defaults", f"{section}.yaml").read_text()
    return _safe_load(text)


def yaml_text(document, header=""):
    """YAML text of a document (block style, keys in order), after ``header`` comment lines."""
    comments = "".join(f"# {line}\n" for line in header.splitlines())
    return comments + yaml.safe_dump(document, sort_keys=False, default_flow_style=None,
                                     width=100)


def read_yaml(path):
    """Read a YAML mapping from ``path`` (see :func:`ridecli.reading.read_text`); errors name
    the file."""
    text = reading.read_text(path)
    try:
        data = _safe_load(text)
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: {_yaml_problem(error)}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of fields, got {type(data).__name__}")
    return data


def _yaml_problem(error):
    """What is wrong with a YAML text, and where."""
    mark = getattr(error, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
    problem = getattr(error, "problem", None) or "invalid YAML"
    kind = "refused" if isinstance(error, Refused) else "malformed"
    return f"{kind} YAML{where}: {problem}"


def option_label(key, value):
    """How errors name a command-line option of a run field: ``--time-step 0.002``,
    ``--duration 2`` (an integral float without ``.0``, as it was most likely typed)."""
    text = repr(value) if isinstance(value, float) else str(value)
    return f"--{key.replace('_', '-')} {text.removesuffix('.0')}"


@dataclass
class Override:
    """One override of a config field, from ``--set section.path=value`` or an option.

    Attributes
    ----------
    label : str
        How errors name it, e.g. ``--set road.class=B`` or ``--speeds 100:30:10``.
    section : str
        The config it overrides: ``vehicle``, ``road``, ``run`` or ``optimise``.
    path : tuple of str
        The field's keys inside that config.
    value : object
        The value to set, as YAML read it.
    """

    label: str
    section: str
    path: tuple
    value: object


def parse_override(text):
    """Parse ``dotted.path=value``; the value is read as YAML (numbers, lists, strings).

    Paths starting with ``road.``, ``run.`` or ``optimise.`` address those configs; any other
    path (optionally starting with ``vehicle.``) addresses the vehicle.

    Raises
    ------
    ConfigError
        One line naming the ``--set``: no ``=``, an empty key, no field after the section, or
        a value that YAML refuses (a malformed one is kept as text).
    """
    key, equals, raw = text.partition("=")
    label = f"--set {excerpt(key, quote=False)}{equals}{excerpt(raw, quote=False)}"
    if not equals:
        raise ConfigError(f"{label}: expected dotted.path=value")
    parts = tuple(p for p in key.strip().split("."))
    if not parts or any(not p for p in parts):
        raise ConfigError(f"{label}: malformed path {excerpt(key)}")
    section = parts[0] if parts[0] in SECTIONS else "vehicle"
    path = parts[1:] if parts[0] in SECTIONS else parts
    if not path:
        raise ConfigError(f"{label}: give a field inside {section!r}")
    if any("[" in part or "]" in part for part in path):
        raise ConfigError(f"{label}: [{' -> '.join(path)}] expected field names; a list is set "
                          f"whole, e.g. run.speeds=[30, 60]")
    try:
        value = _safe_load(raw) if raw.strip() else ""
    except Refused as error:
        raise ConfigError(f"{label}: {_yaml_problem(error)}") from None
    except yaml.YAMLError:
        value = raw
    return Override(label=label, section=section, path=path, value=value)


def apply_override(document, override):
    """Set one override in a document (a nested dict)."""
    node = document
    for depth, key in enumerate(override.path[:-1]):
        child = node.get(key) if isinstance(node, dict) else None
        if child is None:
            child = {}
            node[key] = child
        if not isinstance(child, dict):
            where = ".".join(override.path[: depth + 1])
            raise ConfigError(f"{override.label}: {where} is not a mapping")
        node = child
    node[override.path[-1]] = override.value


def validate(section, document, source, overrides=()):
    """Validate a section's document; raise ConfigError naming the source and field path.

    Parameters
    ----------
    section : str
        ``vehicle``, ``road``, ``run`` or ``optimise``.
    document : dict
        The section's fields, overrides applied.
    source : str
        How errors name the document (its file), unless an override set the failing field.
    overrides : sequence of Override
        The section's overrides applied to ``document``.

    Returns
    -------
    pydantic model
        The validated config of the section (see :data:`MODELS`).
    """
    model = MODELS[section]
    try:
        return model.model_validate(document)
    except ValidationError as failure:
        errors = failure.errors()
        more = len(errors) - 1
        suffix = f" (and {more} more error{'s' if more > 1 else ''})" if more else ""
        # an unknown field first: a misspelt name (stifness) also makes its field missing,
        # and the misspelling is what the user must see
        errors.sort(key=lambda error: error["type"] != "extra_forbidden")
        message = describe(errors[0], model, section, source, overrides)
        raise ConfigError(f"{message}{suffix}") from None


def source_name(section, source):
    """How errors name where a section came from: its file, ``built-in <section> config`` or
    ``<section> argument`` (a mapping or a loaded config given to the Python API)."""
    if source is None:
        return f"built-in {section} config"
    if isinstance(source, str | os.PathLike):
        return str(source)
    return f"{section} argument"


def _document(section, source):
    """The document of a section given as None (the built-in default), a path to YAML, a
    mapping (a config document) or a loaded config (a validated model)."""
    if source is None:
        return default_document(section)
    if isinstance(source, str | os.PathLike):
        return read_yaml(source)
    if isinstance(source, dict):
        return source
    if isinstance(source, MODELS[section]):
        return source.model_dump(mode="json", by_alias=True, exclude_none=True)
    raise ConfigError(f"{section} argument: expected a path, a mapping or a loaded {section} "
                      f"config, got {type(source).__name__}")


def study_section(source):
    """Which study a config of ``ride sensitivity`` is: ``pareto`` for a pareto config (it
    names ``objectives``), else ``optimise`` (the built-in one when ``source`` is None)."""
    if source is None or isinstance(source, MODELS["optimise"]):
        return "optimise"
    if isinstance(source, MODELS["pareto"]):
        return "pareto"
    document = _document("optimise", source)
    return "pareto" if isinstance(document, dict) and "objectives" in document else "optimise"


def load(section, source=None, overrides=()):
    """Load a section with overrides applied.

    Parameters
    ----------
    section : str
        ``vehicle``, ``road``, ``run`` or ``optimise``.
    source : path-like, mapping, config model or None
        The section's YAML file, a config document, a validated config, or None for the
        built-in default (``ridecli/defaults``).
    overrides : sequence of Override
        Overrides of any section; those of ``section`` are applied, in order.

    Returns
    -------
    (pydantic model, dict)
        The validated config and its fully resolved document.
    """
    document = copy.deepcopy(_document(section, source))
    mine = [o for o in overrides if o.section == section]
    for override in mine:
        apply_override(document, override)
    config = validate(section, document, source_name(section, source), mine)
    return config, config.model_dump(mode="json", by_alias=True, exclude_none=True)


def parse_stroke(text, label="--equivalent-at"):
    """Parse ``amplitude=0.01,frequency=1.5`` ([m], [Hz]) into a validated StrokeConfig."""
    document = {}
    label = f"{label} {excerpt(text, quote=False)}"
    for item in text.split(","):
        key, equals, value = item.partition("=")
        if not equals or not key.strip():
            raise ConfigError(f"{label}: expected amplitude=<m>,frequency=<Hz>, "
                              f"got {excerpt(item)}")
        document[key.strip()] = _float_or_text(value.strip())
    try:
        return StrokeConfig.model_validate(document)
    except ValidationError as failure:
        first = failure.errors()[0]
        path = path_text(location(first["loc"])) or "stroke"
        message = format_error(first, StrokeConfig)
        raise ConfigError(f"{label}: [{path}] {message}") from None


def _float_or_text(text):
    """The number a command-line value spells, else the text (for the error to quote)."""
    try:
        return float(text)
    except ValueError:
        return text
