"""YAML configuration of vehicle, road, run and optimisation, validated by pydantic (the unit
boundary).

Configs use SI units except speeds (km/h) and the power-law dampers' velocity unit (mm/s by
default, as in the paper); :func:`to_vehicle`, :func:`to_road` and :func:`to_run` convert them
once into the numeric objects the solvers use.

Every error becomes a :class:`~ridecli.errors.ConfigError` with one line
``source: [a -> b] message``, naming the file (or the ``--set`` override), the field path, what
was expected and what was given.

The package by job: :mod:`~ridecli.config.fields` (finite strict numbers, their limits, speed
specs), the schemas :mod:`~ridecli.config.vehicle`, :mod:`~ridecli.config.road`,
:mod:`~ridecli.config.run` and :mod:`~ridecli.config.optimise`, :mod:`~ridecli.config.loading`
(safe YAML, ``--set``, validation), :mod:`~ridecli.config.messages` (the one-line errors),
:mod:`~ridecli.config.convert` (to the model objects) and :mod:`~ridecli.config.design`
(design vector -> vehicle). Importing it loads neither the solvers nor numba nor matplotlib.
"""

from ridecli.config.convert import to_damper, to_road, to_run, to_vehicle
from ridecli.config.design import VehicleBuilder
from ridecli.config.fields import parse_speeds
from ridecli.config.loading import (
    MODELS,
    Override,
    apply_override,
    default_document,
    load,
    option_label,
    parse_override,
    parse_stroke,
    read_yaml,
    source_name,
    study_section,
    validate,
    yaml_text,
)
from ridecli.config.messages import setter
from ridecli.config.optimise import OptimiseConfig
from ridecli.config.pareto import ParetoConfig
from ridecli.config.pareto import objective_keys as pareto_keys
from ridecli.config.pareto import objective_parts as pareto_parts
from ridecli.config.road import RoadConfig
from ridecli.config.run import DEFAULT_STROKE, RunConfig, StrokeConfig
from ridecli.config.vehicle import ConstraintConfig, VehicleConfig

__all__ = [
    "source_name",
    "study_section",
    "MODELS",
    "default_document",
    "read_yaml",
    "apply_override",
    "DEFAULT_STROKE",
    "ConstraintConfig",
    "OptimiseConfig",
    "ParetoConfig",
    "pareto_keys",
    "pareto_parts",
    "Override",
    "RoadConfig",
    "RunConfig",
    "StrokeConfig",
    "VehicleBuilder",
    "VehicleConfig",
    "load",
    "option_label",
    "parse_override",
    "parse_speeds",
    "parse_stroke",
    "setter",
    "to_damper",
    "to_road",
    "to_run",
    "to_vehicle",
    "validate",
    "yaml_text",
]
