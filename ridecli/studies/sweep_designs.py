"""The compared designs of ``ride sweep``: any number of vehicle files (or documents) against
the original, each checked to be a design of the original's vehicle and given a label."""

from __future__ import annotations

import os
from dataclasses import dataclass

from ridecli import config as configuration
from ridecli.errors import ConfigError
from ridecli.studies.designs import compared_vehicle, design_labels

#: The label of the one compared design (the paper's Table 4 row).
OPTIMIZED = "Optimized"

#: Snake keys a compared design's label may not take: the original's and the PSD's frequency.
RESERVED_KEYS = ("original", "frequency")


@dataclass(frozen=True)
class ComparedDesign:
    """One compared design of a sweep.

    Attributes
    ----------
    label : str
        Its row label: ``Optimized`` when it is the only one, else its file's stem
        (``best-pso``) or ``Design k``.
    vehicle : Vehicle
        The numeric model.
    document : dict
        Its fully resolved vehicle config.
    file : str or None
        Its file, None for a document given to the Python API.
    """

    label: str
    vehicle: object
    document: dict
    file: str | None


def as_list(design):
    """The compared designs as a list: None -> [], one path, document or config -> [it]."""
    if design is None:
        return []
    if isinstance(design, list | tuple):
        return list(design)
    return [design]


def _labels(sources):
    """Row labels: ``Optimized`` for one design (the paper's), else :func:`design_labels`."""
    return [OPTIMIZED] if len(sources) == 1 else design_labels(sources, RESERVED_KEYS)


def compared_designs(original, design, damping="nonlinear"):
    """Load and check the compared designs.

    Parameters
    ----------
    original : Vehicle
        The original design's numeric model.
    design : path, mapping, config, a list of them, or None
    damping : {"nonlinear", "equivalent"}
        The run's damping model: with ``nonlinear`` every design needs a damper law on the
        links the original has one on (the designs share one batch of one model).

    Returns
    -------
    list of ComparedDesign

    Raises
    ------
    ConfigError
        A design that cannot be read, is invalid, is not a design of the original's vehicle
        (other bodies or links), or, with ``nonlinear`` damping, has a damper law where the
        original has none or none where it has one, naming its file and the link.
    """
    sources = as_list(design)
    found = []
    for label, source in zip(_labels(sources), sources, strict=True):
        vehicle, document = compared_vehicle(original, source,
                                             "Table 4 compares designs of one vehicle")
        for mine, theirs in zip(original.links, vehicle.links, strict=True):
            if damping == "nonlinear" and (mine.damper is None) != (theirs.damper is None):
                raise ConfigError(
                    f"{configuration.source_name('vehicle', source)}: "
                    f"[{mine.name.replace('.', ' -> ')} -> damper] expected "
                    f"{'a damper law' if theirs.damper is None else 'no damper law'}, as the "
                    "original has, for a sweep with nonlinear damping (its designs drive one "
                    "model in one batch); compare it with --damping equivalent, or ride frf")
        file = str(source) if isinstance(source, str | os.PathLike) else None
        found.append(ComparedDesign(label, vehicle, document, file))
    return found
