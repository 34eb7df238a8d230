"""Time-domain evaluations of ``sweep`` and ``compare-damping`` spread over an executor, one
task row per (evaluation, speed): every speed of a run drives over the same road profiles
(drawn here, for all speeds, as :func:`ridecli.responses.evaluate` draws them), and each
system's simulation is independent of the others of its call, so a speed evaluated alone
gives the values it has in the whole run (tests/cli/test_dask.py compares them to the bit).

The statlin and frequency methods stay in this process: their quadrature depends on every
speed of the call, and they cost milliseconds.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ridecli.responses import Evaluation, evaluate, frozen_profiles
from ridecli.studies import execution

#: Keys of ``Evaluation.info`` that hold one entry per speed (axis 1), joined over the speeds.
PER_SPEED = ("seat_psd",)


class SpeedTasks:
    """Time-domain evaluations as a problem of the executors: ``evaluate(rows)`` evaluates
    row ``(job, speed)`` alone and returns the Evaluations (an object array).

    Parameters
    ----------
    jobs : list of (list of Vehicle, RunSettings, dict)
        Each evaluation's designs, settings (method ``time``) and keyword arguments of
        :func:`ridecli.responses.evaluate` (``profiles`` included).
    road : road model
    """

    def __init__(self, jobs, road):
        self.jobs = jobs
        self.road = road
        self.settings = jobs[0][1]  # method time: a worker loads the compiled kernel

    def rows(self):
        """Every (job, speed) of the evaluations, in order (n, 2)."""
        return np.array([(j, s) for j, (_, settings, _) in enumerate(self.jobs)
                         for s in range(settings.speeds.size)], dtype=float)

    def evaluate(self, rows):
        """The Evaluation of each row, alone at its speed, as a one-element tuple."""
        found = np.empty(len(rows), dtype=object)
        for k, (job, speed) in enumerate(np.asarray(rows, dtype=int)):
            vehicles, settings, keywords = self.jobs[job]
            one = replace(settings, speeds=settings.speeds[speed:speed + 1])
            found[k] = evaluate(vehicles, self.road, one, **keywords)
        return (found,)


def _realisation_major(values):
    """``values`` (D, S, R, ...) laid out as :func:`ridecli.responses.evaluate` lays them out,
    realisation-major ((D, R, S, ...) in memory), so that a mean over the realisations sums in
    the same order (numpy's pairwise sum follows the memory layout) and rounds alike."""
    return np.moveaxis(np.ascontiguousarray(np.moveaxis(values, 1, 2)), 2, 1)


def join(parts, speeds):
    """One Evaluation of the per-speed Evaluations ``parts`` (in speed order) at ``speeds``."""
    samples = {key: _realisation_major(np.concatenate([part.samples[key] for part in parts],
                                                      axis=1))
               for key in parts[0].samples}
    info = dict(parts[0].info)
    for key in PER_SPEED:
        if key in info:
            info[key] = _realisation_major(np.concatenate([part.info[key] for part in parts],
                                                          axis=1))
    return Evaluation(speeds, samples, info)


def evaluate_all(setup, jobs, road, executor=None):
    """The Evaluations of ``jobs`` (each ``(vehicles, settings, keywords)``, as
    :func:`ridecli.responses.evaluate` takes them), by the setup's executor or ``executor``.

    With the serial executor (the default) every job is one call of ``evaluate``, as
    without this module; otherwise the time-method jobs are spread, a task row per speed,
    over their profiles drawn here once (unless a job has them), and the others are
    evaluated in this process. ``executor`` (optional; not closed here) spreads them instead
    of the setup's (``ride reproduce``'s sweep: :class:`ridecli.studies.beside.Shared`).
    """
    local = (executor is None and setup.run.executor in (None, "serial")
             and setup.run.scheduler is None)
    spread = {}
    for j, (vehicles, settings, keywords) in enumerate(jobs):
        if not local and settings.method == "time":
            if keywords.get("profiles") is None:
                keywords = {**keywords, "profiles": frozen_profiles(
                    vehicles, road, settings, keywords.get("dx", 0.01), keywords.get("length"))}
            spread[j] = (vehicles, settings, keywords)
    found = {j: evaluate(vehicles, road, settings, **keywords)
             for j, (vehicles, settings, keywords) in enumerate(jobs) if j not in spread}
    if spread:
        tasks = SpeedTasks(list(spread.values()), road)
        if executor is not None:
            (parts,) = executor.evaluate(tasks, tasks.rows())
        else:
            executor = execution.executor(setup, tasks)
            try:
                (parts,) = executor.evaluate(tasks, tasks.rows())
            except BaseException:
                executor.close(abort=True)
                raise
            executor.close()
        start = 0
        for j, (_, settings, _) in spread.items():
            count = settings.speeds.size
            found[j] = join(list(parts[start:start + count]), settings.speeds)
            start += count
    return [found[j] for j in range(len(jobs))]
