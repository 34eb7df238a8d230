"""The vehicle document of a design vector (``best-<algo>.yaml`` of ``ride optimise``,
``design-<k>.yaml`` of ``ride pareto``): the variables set, and each nonlinear damper's
equivalent linear coefficient kept consistent with its law."""

from __future__ import annotations

import os
import re
from pathlib import Path

from ridecli import config as configuration
from ridecli.errors import ConfigError
from ridecli.studies.results import snake


def _link_node(document, group, name):
    """The document node of a link ``named_links`` yields as (group, name)."""
    return document[group] if group == "seat" else document[group][name]


def best_design(builder, values, produced_by):
    """The vehicle document of a design, consistent with its values throughout.

    Its ``name`` is the original's followed by ``produced_by``. A link's ``damping`` (the
    equivalent linear coefficient of Table 1 that goes with a nonlinear ``damper`` law, used by
    ``--damping equivalent``) is not a design variable unless the optimise config makes it
    one; where it is not, it is scaled by the ratio of the eq. (8) coefficients, at
    :data:`ridecli.config.DEFAULT_STROKE`, of the design's law to the original law:
    ``damping = damping_original * c_e(design law) / c_e(original law)``. The original design
    maps to itself exactly, and the coefficient is linear in ``c1`` as eq. (8) is.
    """
    from ridecli import dampers

    document = builder.document_of(values)
    original = configuration.validate("vehicle", builder.document, "vehicle")
    design = builder.config(values, source="best design")
    optimised = {path for path in builder.paths}
    stroke = configuration.DEFAULT_STROKE
    for (group, name, before), (_, _, after) in zip(original.named_links(),
                                                    design.named_links(), strict=True):
        path = (group,) if group == "seat" else (group, name)
        if after.damper is None or (*path, "damping") in optimised or after == before:
            continue
        ratio = (dampers.equivalent_coefficient(configuration.to_damper(after.damper),
                                                stroke["amplitude"], stroke["frequency"])
                 / dampers.equivalent_coefficient(configuration.to_damper(before.damper),
                                                  stroke["amplitude"], stroke["frequency"]))
        node = _link_node(document, group, name)
        node["damping"] = float(before.damping * ratio)
    document["name"] = ", ".join(part for part in (builder.document.get("name"), produced_by)
                                 if part)
    return document


def design_labels(sources, reserved=()):
    """Labels of compared designs: their files' stems when those give distinct snake_case
    keys outside ``reserved`` (e.g. ``best-pso``, ``best-ga``), else ``Design 1``,
    ``Design 2``, ... (the same file twice, a mapping, stems that clash)."""
    stems = [Path(source).stem if isinstance(source, str | os.PathLike) else "" for source in
             sources]
    keys = [snake(stem) for stem in stems]
    usable = (all(re.fullmatch(r"[a-z][a-z0-9_]*", key) for key in keys)
              and len(set(keys)) == len(keys) and not set(keys) & set(reserved))
    return stems if usable else [f"Design {k}" for k in range(1, len(sources) + 1)]


def compared_vehicle(original, source, purpose):
    """A compared design's numeric vehicle and its document, refused unless it has the
    original's bodies and links (:attr:`ridecli.vehicle.Vehicle.topology`).

    Parameters
    ----------
    original : Vehicle
    source : path, mapping or config
        The design (e.g. ``best-pso.yaml``).
    purpose : str
        What the command compares, for the message (``"ride frf overlays designs of one
        vehicle"``).
    """
    loaded, document = configuration.load("vehicle", source)
    vehicle = configuration.to_vehicle(loaded)
    if vehicle.topology != original.topology:
        raise ConfigError(f"{configuration.source_name('vehicle', source)}: the design's "
                          f"bodies and links differ from the original's; {purpose}")
    return vehicle, document


def at_stroke(vehicles, stroke):
    """The vehicles with each damped link's ``damping`` from eq. (8) at ``stroke`` (the run
    config's ``equivalent_at``, as ``ride simulate`` takes it); unchanged for None."""
    if stroke is None:
        return list(vehicles)
    from ridecli.vehicle import with_equivalent_damping

    return [with_equivalent_damping(v, stroke.amplitude, stroke.frequency)[0]
            for v in vehicles]
