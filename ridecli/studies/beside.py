"""Stages of a study run in a spawned process beside this one's (issue 13): ``ride reproduce``'s
compare-damping and road stages, which depend on no other stage, while this process runs the
optimiser and the sweep, and every other speed of the sweep (:class:`Shared`).

The process is the process executor's kind (:func:`ridecli.algorithms.executors._install`):
it ends with this process, leaves Ctrl-C and SIGTERM to it, and runs numba on one thread (it
shares the cores). Its stages write their own folders, as they would in this process, and
their numbers do not depend on where they run (every evaluation is seeded by the config).
"""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

import numpy as np

from ridecli.algorithms import executors
from ridecli.errors import RideError


class Beside:
    """Runs ``stage(name)`` for each of ``names``, in order, in one spawned process; those in
    ``later`` once :meth:`start` gives them (or their result is asked for), so that work given
    to the process meanwhile (:class:`Shared`) runs before them.

    Parameters
    ----------
    stage : callable
        Picklable (a module-level function, or a :func:`functools.partial` of one).
    names : sequence of str
    later : collection of str
        Names held back.
    """

    def __init__(self, stage, names, later=()):
        self.stage, self.names = stage, list(names)
        self.pool = ProcessPoolExecutor(
            max_workers=1, mp_context=multiprocessing.get_context("spawn"),
            initializer=executors._install, initargs=(None, os.getpid()))
        self.futures = {}
        for name in self.names:
            if name not in later:
                self.start(name)

    def __contains__(self, name):
        return name in self.names

    def start(self, name=None):
        """Give ``stage(name)`` to the process, once (``None``: every name held back)."""
        for each in self.names if name is None else [name]:
            if each not in self.futures:
                self.futures[each] = self.pool.submit(self.stage, each)

    def done(self, name):
        """Whether ``stage(name)`` has ended."""
        return name in self.futures and self.futures[name].done()

    def result(self, name):
        """What ``stage(name)`` returned, once it has (its error is raised here)."""
        self.start(name)
        return _result(self.futures[name], name)

    def close(self, abort=False):
        """Stop the process; at once when every task it was given has ended (which spares the
        wait for its interpreter's teardown, 0.3-0.7 s) or ``abort`` (an interrupted run:
        the stages it did not finish run again on --resume)."""
        if abort or all(future.done() for future in self.futures.values()):
            for process in list((self.pool._processes or {}).values()):
                process.kill()
        self.pool.shutdown(wait=True, cancel_futures=True)


def _result(future, name):
    """What ``future`` of the process beside returned (its error is raised here)."""
    try:
        return future.result()
    except BrokenProcessPool:
        raise RideError(f"the process running the {name} stage died (killed, or out of "
                        "memory); continue with --resume") from None


def _evaluate(problem, rows):
    """``problem.evaluate(rows)`` in the process beside."""
    return problem.evaluate(rows)


class Shared:
    """An executor of task rows (:class:`ridecli.studies.speed_tasks.SpeedTasks`) shared by
    this process and the process of a :class:`Beside`: every other row there, after the
    stages it was given and before those it holds back, the others here meanwhile; the
    results joined in the rows' order. Each row is evaluated alone wherever it runs, so the
    values are those of this process alone to the bit.

    Parameters
    ----------
    beside : Beside
    name : str
        The stage the rows belong to (in the error if the process beside dies).
    """

    def __init__(self, beside, name):
        self.beside, self.name = beside, name

    def evaluate(self, problem, rows):
        """The results of ``problem.evaluate(rows)``: a tuple of arrays, one row each."""
        there = self.beside.pool.submit(_evaluate, problem, rows[1::2])
        self.beside.start()  # the stages held back: there while this process ends its work
        here = problem.evaluate(rows[0::2])
        theirs = _result(there, self.name)
        joined = []
        for mine, other in zip(here, theirs, strict=True):
            values = np.empty(len(rows), dtype=mine.dtype)
            values[0::2], values[1::2] = mine, other
            joined.append(values)
        return tuple(joined)

    def close(self, abort=False):
        """Nothing to release: the process beside is its :class:`Beside`'s."""
