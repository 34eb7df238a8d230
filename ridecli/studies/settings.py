"""Which config field each option of a study sets: the one table from which the command line
and the Python API derive their config overrides, and ``--resume`` its refusals.

A command's parameter (``speeds``, ``time_step``, ``budget``) maps to a config path
(``run.speeds``, ``optimise.budget``) or to :data:`RECORDED` (an input the run's record holds
that is no single field). Errors name a given option by its command-line flag
(``--time-step 0.002``), in the CLI and the API alike, so that one message reads the same from
both.
"""

from __future__ import annotations

import os

#: A setting the run's record holds that is no single config field: an input file, ``--set``,
#: ``--algo``, ``--quick``; refused with ``--resume`` but not turned into an override.
RECORDED = None

#: The run-settings fields every simulating command takes as options of the same name.
_RUN = {name: f"run.{name}" for name in ("speeds", "duration", "transient", "time_step",
                                         "seed", "realisations", "method", "damping")}
_INPUTS = {"vehicle": RECORDED, "road": RECORDED, "config": RECORDED, "set_": RECORDED}

#: Where a command's batches are evaluated (``ridecli.studies.execution``): options a
#: ``--resume`` may change, since no result depends on them.
EXECUTION = {"executor": "run.executor", "scheduler": "run.scheduler"}

#: Command -> {parameter name: "section.dotted.path" or RECORDED}, in the order errors list them.
#: A command without ``--resume`` lists only its options that are config fields.
SETTINGS = {
    "simulate": {**_INPUTS, **_RUN},
    "compare-damping": {**_INPUTS, **{name: _RUN[name] for name in (
        "speeds", "duration", "transient", "time_step", "seed", "realisations")},
        **EXECUTION},
    "sweep": {**_INPUTS, **_RUN, **EXECUTION},
    "optimise": {
        "algo": RECORDED, **_INPUTS, "run": RECORDED,
        "speeds": "optimise.objective.speeds", "objective": "optimise.objective.mode",
        "method": "optimise.objective.method",
        "realisations": "optimise.objective.realisations", "budget": "optimise.budget",
        "final_realisations": "optimise.final_realisations", "workers": "optimise.workers",
        "seed": "run.seed", "out": RECORDED, **EXECUTION},
    "reproduce": {
        **_INPUTS, "budget": "optimise.budget", "realisations": "run.realisations",
        "seed": "run.seed", "workers": "optimise.workers", "quick": RECORDED, **EXECUTION},
    "pareto": {
        **_INPUTS, "run": RECORDED, "objectives": "pareto.objectives",
        "speeds": "pareto.speeds", "method": "pareto.method", "damping": "pareto.damping",
        "realisations": "pareto.realisations", "budget": "pareto.budget",
        "population": "pareto.population", "algorithm": "pareto.algorithm",
        "workers": "pareto.workers", "seed": "run.seed", "compare": RECORDED,
        "out": RECORDED, **EXECUTION},
    "road": {"road_file": RECORDED, "set_": RECORDED, "seed": "run.seed",
             "road_class": "road.class", "dx": "road.dx", "length": "road.length",
             "method": "road.method"},
    "sensitivity": {**_INPUTS, "run": RECORDED, "method": RECORDED, "samples": RECORDED,
                    "design": RECORDED, "seed": "run.seed", "out": RECORDED, **EXECUTION},
    "frf": {**_INPUTS, "speed": "run.speeds", "damping": "run.damping"},
    "modes": {**_INPUTS, "speed": "run.speeds", "damping": "run.damping"},
}

#: The environment variable naming a Dask scheduler for ``--scheduler`` (README: Running on a
#: cluster); an explicit ``--executor serial`` or ``processes`` leaves it unused.
SCHEDULER_VARIABLE = "RIDE_SCHEDULER"

#: Parameters whose flag is not ``--`` + the name with dashes.
_FLAGS = {"set_": "--set", "road_file": "--road", "road_class": "--class"}


def flag(name):
    """The command-line flag of a parameter, e.g. ``time_step`` -> ``--time-step``."""
    return _FLAGS.get(name, "--" + name.replace("_", "-"))


def _given(value):
    """Whether an option was given (a value of 0 counts; an unset option is None, False or
    empty)."""
    return value is not None and value is not False and value != [] and value != ()


def _plain(value):
    """An option's value as the config takes it (an enum choice by its value)."""
    return getattr(value, "value", value)


def label(name, value):
    """How errors name a given option: ``--time-step 0.002``, ``--duration 2`` (an integral
    float without ``.0``, as it was most likely typed)."""
    value = _plain(value)
    text = repr(value) if isinstance(value, float) else str(value)
    return f"{flag(name)} {text.removesuffix('.0')}"


def overrides(command, values):
    """The config overrides of the options given to ``command``.

    Parameters
    ----------
    command : str
    values : mapping
        Parameter name -> value, the command's arguments.

    Returns
    -------
    list of (str, str, tuple of str, object)
        ``(label, section, path, value)`` for :func:`ridecli.studies.load_setup`.
    """
    found = []
    for name, target in SETTINGS[command].items():
        if target is not RECORDED and _given(values.get(name)):
            section, *path = target.split(".")
            found.append((label(name, values[name]), section, tuple(path), _plain(values[name])))
    environment = os.environ.get(SCHEDULER_VARIABLE)
    if ("scheduler" in SETTINGS[command] and environment and values.get("scheduler") is None
            and _plain(values.get("executor")) in (None, "dask")):
        # the environment's scheduler, unless --executor says to evaluate locally
        found.append((f"{SCHEDULER_VARIABLE}={environment}", "run", ("scheduler",),
                      environment))
    return found


def given_settings(command, values):
    """The flags of the options given to ``command`` that a ``--resume`` takes from the run's
    record instead (every one in :data:`SETTINGS` but :data:`EXECUTION`'s)."""
    return [flag(name) for name in SETTINGS[command]
            if name not in EXECUTION and _given(values.get(name))]


def execution_overrides(command, values):
    """The config overrides of the :data:`EXECUTION` options given to ``command`` (those a
    ``--resume`` applies over the run's record)."""
    return overrides(command, {name: values.get(name) for name in EXECUTION})
