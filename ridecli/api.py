"""The Python API: the commands as functions with the CLI's defaults, returning typed results.

Every argument defaults to the built-in paper setup, as the command line does. A config is a
path to a YAML file, a mapping (a config document) or a config :func:`load_vehicle` /
:func:`load_road` returned; ``overrides`` are ``--set`` texts (``"road.class=B"``). Bad input
raises :class:`ridecli.errors.ConfigError` with the command line's one-line message.

The functions live by family (:mod:`ridecli.api_simulation`, :mod:`ridecli.api_optimisation`,
:mod:`ridecli.api_analysis`; their shared steps :mod:`ridecli.api_setup`); this module is
their one public place, as ``ridecli`` and ``docs/api.md`` name them.
"""

from ridecli.api_analysis import (
    damper_fit,
    damper_plot,
    frf,
    modes,
)
from ridecli.api_optimisation import (
    Problem,
    optimise,
    pareto,
    sensitivity,
    suspension_problem,
)
from ridecli.api_simulation import (
    compare_damping,
    load_road,
    load_vehicle,
    simulate,
    sweep,
)

__all__ = [
    "load_vehicle",
    "load_road",
    "simulate",
    "compare_damping",
    "sweep",
    "optimise",
    "pareto",
    "Problem",
    "suspension_problem",
    "sensitivity",
    "frf",
    "modes",
    "damper_fit",
    "damper_plot",
]
