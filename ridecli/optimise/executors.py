"""Where a batch of designs is evaluated: this process, or a pool of local processes.

An executor has ``evaluate(problem, designs) -> (objectives, constraints)`` and ``close()``;
algorithms and problems do not know which one runs them, so a distributed executor can be
added here without touching either. A design's value must not depend on the other designs of
its batch (the suspension problem fixes its quadrature and roads for this): chunks of two or
more designs give bit-identical values, a one-design chunk may differ by rounding (2e-16,
numpy's 2-D code paths). The pool evaluates batches smaller than its worker count (DIRECT's
single points) in this process, so a run's result does not depend on the worker count except
through such rounding.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import numpy as np

_PROBLEM = None  # the problem of a worker process, installed once by its initializer


def _install(problem):
    """Worker initializer: keep the problem, one thread per process."""
    global _PROBLEM
    _PROBLEM = problem
    try:
        import numba

        numba.set_num_threads(1)  # the processes share the cores; no oversubscription
    except ImportError:  # pragma: no cover - numba is a dependency
        pass


def _evaluate(designs):
    """Evaluate a chunk in a worker."""
    return _PROBLEM.evaluate(designs)


class SerialExecutor:
    """Evaluates a batch in this process."""

    def evaluate(self, problem, designs):
        """Objectives and constraints of a batch: ``problem.evaluate(designs)``."""
        return problem.evaluate(designs)

    def close(self):
        """Nothing to release."""


class ProcessExecutor:
    """Splits each batch over ``workers`` local processes (spawned, so safe with numba's
    threads); the problem is sent to each process once.

    Parameters
    ----------
    problem : Problem
        Must be picklable.
    workers : int
    """

    def __init__(self, problem, workers):
        self.problem = problem
        self.workers = workers
        self.pool = ProcessPoolExecutor(
            max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
            initializer=_install, initargs=(problem,))

    def evaluate(self, problem, designs):
        """Objectives (k,) and constraints (k, m), evaluated in chunks by the pool."""
        if problem is not self.problem:
            raise ValueError("this pool was built for another problem")
        if len(designs) < self.workers:  # DIRECT's single points: no gain from shipping them
            return problem.evaluate(designs)
        chunks = [chunk for chunk in np.array_split(designs, self.workers) if len(chunk)]
        parts = list(self.pool.map(_evaluate, chunks))
        return (np.concatenate([objective for objective, _ in parts]),
                np.concatenate([constraints for _, constraints in parts]))

    def close(self):
        """Stop the worker processes."""
        self.pool.shutdown(cancel_futures=True)
