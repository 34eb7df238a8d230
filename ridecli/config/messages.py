"""One-line errors of config validation: ``origin: [a -> b] message``, naming whoever set the
field (the file, or the ``--set`` override or option), the field path, what was expected and
what was given."""

from __future__ import annotations

from types import UnionType
from typing import Annotated, Union, get_args, get_origin

from pydantic import BaseModel

from ridecli.config.vehicle import LAW_MODELS
from ridecli.reading import EXCERPT_LIMIT, excerpt


def location(loc):
    """Field path of a pydantic error location, without union-member tags."""
    parts = []
    for item in loc:
        if isinstance(item, str) and ("[" in item or "-" in item):
            continue  # a union member's type name, e.g. 'list[float]', 'function-after'
        if parts and parts[-1] == "damper" and item in LAW_MODELS:
            continue  # the discriminator value of the damper law
        parts.append(str(item))
    return parts


def _model_at(model, loc):
    """The config model a pydantic error location points into, or None."""
    current = model
    for item in loc:
        current = _unwrap(current)
        if isinstance(current, type) and issubclass(current, BaseModel):
            field = current.model_fields.get(item)
            if field is None:
                field = next((f for f in current.model_fields.values() if f.alias == item), None)
            if field is None:
                return None
            current = field.annotation
        elif get_origin(current) is dict:
            current = get_args(current)[1]
        elif get_origin(current) in (Union, UnionType) and item in LAW_MODELS:
            current = LAW_MODELS[item]  # the damper law union, entered by its tag
        else:
            return None
    current = _unwrap(current)
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _unwrap(annotation):
    """Strip ``Annotated[X, ...]`` and ``X | None`` down to ``X``."""
    while True:
        arguments = get_args(annotation)
        if get_origin(annotation) is Annotated:
            annotation = arguments[0]
        elif (get_origin(annotation) in (Union, UnionType) and len(arguments) == 2
              and type(None) in arguments):
            annotation = next(a for a in arguments if a is not type(None))
        else:
            return annotation


def format_error(error, model, unknown=None):
    """The message of one pydantic error: what was expected and what was given.

    ``unknown`` names the unknown field when the path shown goes on beyond it (an override's).
    """
    kind = error["type"]
    given = error.get("input")
    if kind == "extra_forbidden":
        parent = _model_at(model, error["loc"][:-1])
        field = f" {excerpt(unknown)}" if unknown is not None else ""
        if parent is None:
            return f"unknown field{field} (not part of this config)"
        names = [f.alias or name for name, f in parent.model_fields.items()]
        return f"unknown field{field}; expected one of: {', '.join(names)}"
    if kind == "missing":
        return "required field is missing"
    message = error["msg"]
    if message.startswith("Value error, "):
        message = message[len("Value error, "):]
    if isinstance(given, dict) or f"got {excerpt(given)}" in message:
        return message  # a mapping is not quoted, and a quoted value not twice
    return f"{message}, got {excerpt(given)}"


def _shared(parts, path):
    """Number of leading keys two field paths share."""
    count = 0
    for mine, theirs in zip(parts, path, strict=False):
        if mine != theirs:
            break
        count += 1
    return count


def setter(overrides, parts, inside=False):
    """The last override that set the field at ``parts``: the field itself or a mapping that
    holds it, and with ``inside`` also a field inside it; None for none.

    Parameters
    ----------
    overrides : sequence of Override
        The overrides of one section, in the order they were applied.
    parts : tuple of str
        The field's path in the section.
    inside : bool
        Whether an override of a field inside ``parts`` counts (one that set an unknown
        field, or a value found wrong only where it sits in the mapping at ``parts``).
    """
    found = None
    for override in overrides:
        shared = _shared(parts, override.path)
        if shared == len(override.path) or (inside and shared == len(parts)):
            found = override
    return found


def _owner(parts, overrides, kind):
    """The last override that set the field at ``parts`` (see :func:`setter`; for an unknown
    field or a validator's error about a mapping, also one that set a field inside it);
    failing that, for one field's error, the last override of a sibling or a child of the
    field, which it may have left incomplete."""
    exact = setter(overrides, parts, inside=kind == "extra_forbidden")
    if exact is None and kind == "fields":  # a validator's verdict on a mapping: whoever set
        return setter(overrides, parts, inside=True)  # a field in it (a body --set made)
    if exact is not None or not parts:
        return exact
    nearby = [o for o in overrides if _shared(parts, o.path) >= len(parts) - 1 >= 1]
    return nearby[-1] if nearby else None


def _label(override):
    """How an error names an override: its label, an option's long value cut to an excerpt."""
    return excerpt(override.label, 4 * EXCERPT_LIMIT, quote=False)


def path_text(parts):
    """``a -> b -> c``, each key cut to an excerpt."""
    return " -> ".join(excerpt(part, quote=False) for part in parts)


def describe(error, model, section, source, overrides):
    """``origin: [path] message`` of one pydantic error.

    Parameters
    ----------
    error : dict
        One of a ``ValidationError``'s ``errors()``.
    model : type
        The section's config model.
    section : str
        The section's name, the path shown for an error about the whole document.
    source : str
        How the message names the document: its file, or ``built-in <section> config``.
    overrides : sequence of Override
        The overrides applied to the document; the one that set the failing field is named
        instead of ``source``.
    """
    parts = location(error["loc"])
    fields = getattr(error.get("ctx", {}).get("error"), "paths", ())
    if fields:
        paths = [(*parts, *field) for field in fields]
        owners = [_owner(path, overrides, "fields") for path in paths]
        origins = [_label(o) for o in owners if o is not None]
        origins += [source] if None in owners else []
        origin = " and ".join(dict.fromkeys(origins))
        return f"{origin}: [{', '.join(map(path_text, paths))}] {format_error(error, model)}"
    owner = _owner(parts, overrides, error["type"])
    origin = _label(owner) if owner is not None else source
    unknown = None
    if error["type"] == "extra_forbidden" and owner is not None and owner.path[len(parts):]:
        parts, unknown = owner.path, parts[-1]  # the whole path given, failing at ``unknown``
    path = path_text(parts) if parts else section
    message = format_error(error, model, unknown)
    if (error["type"] == "extra_forbidden" and owner is not None and section == "vehicle"
            and len(error["loc"]) == 1):  # a path without a section is the vehicle's
        message += " (or a section: road, run, optimise)"
    return f"{origin}: [{path}] {message}"

