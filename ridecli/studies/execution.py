"""Where a study's batches are evaluated: the run config's ``executor`` and ``scheduler``
(``--executor``, ``--scheduler``, ``RIDE_SCHEDULER``) with the study's local ``workers``.

Every executor gives a design the serial run's value to the bit (tests/cli/test_dask.py), so
these two fields are no setting of the result: a checkpoint's fingerprint leaves them out
(:func:`settled`) and ``--resume`` may change them (:func:`resumed`), to continue a run on
another cluster or in this process after its scheduler went away.
"""

from __future__ import annotations

from dataclasses import replace

from ridecli.errors import ConfigError, RideError

#: The run config's fields choosing the executor, which a ``--resume`` may change.
FIELDS = ("executor", "scheduler")


def executor(setup, problem, workers=1, section=None):
    """The executor of ``setup`` for ``problem``.

    Parameters
    ----------
    setup : Setup
    problem : Problem
        What the executor evaluates (must pickle unless serial).
    workers : int
        The study's local processes (``optimise.workers``, ``pareto.workers``).
    section : str, optional
        The config holding ``workers`` (for errors); None: the study has no such field.

    With a scheduler the local ``workers`` are unused: a config's or a resumed run's record's
    value is left aside (a run started on local processes continues on a cluster), one given
    in the same command (``--workers``, ``--set``) is refused.

    Raises
    ------
    ConfigError
        ``workers`` > 1 given beside a scheduler (the cluster's workers evaluate).
    RideError
        ``dask`` asked for without ``distributed`` installed.
    """
    from ridecli.algorithms.executors import make_executor

    run = setup.run
    given = any(override.section == section and override.path == ("workers",)
                for override in setup.overrides)
    if run.scheduler is not None and workers > 1 and given:  # both asked for at once
        raise ConfigError(f"{setup.source_of(section, 'workers')}: [workers] expected 1 with a "
                          f"scheduler (the cluster's workers evaluate), got {workers}")
    try:
        return make_executor(problem, run.executor, workers, run.scheduler)
    except ModuleNotFoundError as error:
        if (error.name or "").split(".")[0] not in ("dask", "distributed"):
            raise
        chosen = "scheduler" if run.executor is None else "executor"
        raise RideError(f"{setup.source_of('run', chosen)}: the dask executor needs "
                        "dask.distributed, which is not installed (pip install "
                        "'ridecli[dask]')") from None


def settled(record):
    """A run's record without the executor fields of its run config and the optimise
    config's ``lanes`` (where the runs go, never what they compute): what a checkpoint's
    fingerprint is taken of, so that a run resumes whatever those are now (and whether its
    record, from before ``lanes`` existed, has it)."""
    config = record.get("config", {})
    run = {key: value for key, value in config.get("run", {}).items() if key not in FIELDS}
    settled_config = {**config, "run": run}
    if isinstance(config.get("optimise"), dict):
        settled_config["optimise"] = {key: value for key, value in config["optimise"].items()
                                      if key != "lanes"}
    return {**record, "config": settled_config}


def resumed(setup, options):
    """The setup of a resumed run with the executor options given beside ``--resume``: they
    replace the recorded executor and scheduler together (``--executor serial`` continues a
    run of a lost cluster here); none given: the recorded ones.

    Parameters
    ----------
    setup : Setup
        From the run's record.
    options : sequence of (label, section, path, value)
        :func:`ridecli.studies.settings.overrides` of the executor options.
    """
    from ridecli import config as configuration

    if not options:
        return setup
    document = {key: value for key, value in setup.documents["run"].items()
                if key not in FIELDS}
    parsed = [configuration.Override(label, section, tuple(path), value)
              for label, section, path, value in options]
    model, document = configuration.load("run", document, parsed)
    return replace(setup, run=model, documents={**setup.documents, "run": document},
                   overrides=setup.overrides + tuple(parsed))
