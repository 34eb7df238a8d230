"""The Python API's shared steps: a command's setup from its arguments (as ``ride <command>``
builds it), the resume record, the output directory; for :mod:`ridecli.api`'s family modules.
"""

from __future__ import annotations

import numpy as np

from ridecli import studies
from ridecli.errors import ConfigError
from ridecli.studies import settings


def _integer(value):
    """A numpy integer (``np.int64(3)``) as the int the configs take; anything else as given."""
    return int(value) if isinstance(value, np.integer) else value


def _overrides(overrides):
    """``--set`` texts: one text or a sequence of them."""
    overrides = [overrides] if isinstance(overrides, str) else list(overrides)
    for text in overrides:
        if not isinstance(text, str):
            raise ConfigError(f"overrides: expected texts 'dotted.path=value', got "
                              f"{type(text).__name__} {text!r:.40}")
    return overrides


def _setup(command, configs, values, overrides=(), run_defaults=None):
    """A :class:`ridecli.studies.Setup` as ``ride <command>`` builds it.

    Parameters
    ----------
    command : str
        Whose options ``values`` are (:data:`ridecli.studies.settings.SETTINGS`).
    configs : dict
        Section -> config (None, path, mapping or loaded config); its keys are the sections
        read.
    values : dict
        The command's options by parameter name, None when not given.
    overrides : str or sequence of str
        ``dotted.path=value``.
    run_defaults : dict, optional
        The command's defaults of the built-in run config.
    """
    values = {name: _integer(value) for name, value in values.items()}
    if "speeds" in values:
        values["speeds"] = _speeds(values["speeds"])
    return studies.load_setup(
        configs.get("vehicle"), configs.get("road"), configs.get("run"), _overrides(overrides),
        run_defaults=run_defaults, optimise=configs.get("optimise"),
        options=settings.overrides(command, values), sections=tuple(configs),
        pareto=configs.get("pareto"), study=_study(command, configs))


def _study(command, configs):
    """The study whose run fields ``command`` checks (an optimisation's config section)."""
    if command in ("optimise", "pareto", "frf", "modes"):
        return command
    if command == "sensitivity":
        return "pareto" if "pareto" in configs else "optimise"
    return None


def _resumed(command, directory, manifest, values, fields=()):
    """The record of the interrupted run in ``directory`` (its ``manifest``), refusing any
    argument given beside ``resume`` (``values``: name -> value, None or ``()`` when not
    given): every setting comes from the record, as with ``--resume``."""
    from pathlib import Path

    given = [name for name, value in values.items() if value is not None and value != ()]
    if given:
        raise ConfigError(f"resume takes every setting from {Path(directory) / manifest}; "
                          f"drop {', '.join(given)}")
    return studies.check_record(directory, manifest, command, "; a finished run removes it",
                                fields)


def _with_execution(command, setup, executor, scheduler):
    """A resumed run's setup with the executor given beside ``resume`` (which may change it:
    no result depends on it)."""
    from ridecli.studies import execution

    return execution.resumed(setup, settings.execution_overrides(
        command, {"executor": executor, "scheduler": scheduler}))


def _written(directory, run, write):
    """``run(directory)``'s result, written by ``write(result, directory)`` when a directory
    is given, which is claimed (created, locked) for the run, as ``--out``."""
    if directory is None:
        return run(None)
    from ridecli.output import directories

    with directories.claimed(directory, "out") as claimed:
        result = run(claimed)
        write(result, claimed)
    return result


def _number_text(value):
    """A speed as exact text, ``40`` not ``40.0``: the run config's speeds are text."""
    text = repr(float(value))
    return text.removesuffix(".0")


def _speeds(speeds):
    """Speeds as the run config takes them: ``60``, ``"30:100:10"``, ``[40, 80]``, a numpy
    array or scalar [km/h]."""
    if speeds is None or isinstance(speeds, str):
        return speeds
    try:
        values = np.asarray(speeds, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(f"speeds={speeds!r:.60}: expected a number, a text such as "
                          "'30:100:10' or a sequence of numbers [km/h]") from None
    if values.ndim > 1:
        raise ConfigError(f"speeds: expected a number or a flat sequence of numbers [km/h], "
                          f"got an array of shape {values.shape}")
    return ",".join(_number_text(value) for value in values.ravel())
