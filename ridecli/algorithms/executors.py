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

import contextlib
import multiprocessing
import os
import signal
import sys
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

import numpy as np

from ridecli.errors import RideError

_PROBLEM = None  # the problem of a worker process, installed once by its initializer

#: prctl option: the signal this process receives when its parent dies (linux/prctl.h).
PR_SET_PDEATHSIG = 1


def _die_with(parent):
    """Make this process end when ``parent`` does (Linux: ``PR_SET_PDEATHSIG``); elsewhere
    the pool's own shutdown is the only guard."""
    if sys.platform.startswith("linux"):
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)  # a worker holds nothing worth saving
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)


def _install(problem, parent=None):
    """Worker initializer: end with the main process, leave Ctrl-C and SIGTERM to it (it
    checkpoints and stops the pool), keep the problem, one thread per process."""
    global _PROBLEM
    if parent is not None:
        _die_with(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    _PROBLEM = problem
    # the processes share the cores, no oversubscription: numba takes its thread count from
    # the variable when it is imported, so that a process that never simulates in the time
    # domain (a statlin problem's) does not import it (0.13-0.18 s of CPU)
    if "numba" in sys.modules:
        sys.modules["numba"].set_num_threads(1)
    else:
        os.environ["NUMBA_NUM_THREADS"] = "1"


@contextlib.contextmanager
def signals_held():
    """Block Ctrl-C and SIGTERM in this thread for the ``with`` block, so that the processes
    spawned in it (a pool's workers, :mod:`ridecli.algorithms.concurrent`'s lanes) start with
    them blocked, until their initializer ignores them: a Ctrl-C reaching the whole process
    group while a spawned interpreter starts stopped it with a traceback of its imports
    ("Fatal Python error: init_import_site"). This process receives a signal sent meanwhile
    when the block ends (as multiprocessing's resource tracker is started)."""
    held = (signal.SIGINT, signal.SIGTERM)
    if not hasattr(signal, "pthread_sigmask"):  # pragma: no cover - not on this platform
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _evaluate(designs):
    """Evaluate a chunk in a worker."""
    return _PROBLEM.evaluate(designs)


def concatenate(parts):
    """Join the chunks' results, each a tuple of arrays (one row per design), element by
    element, in order."""
    return tuple(np.concatenate(pieces) for pieces in zip(*parts, strict=True))


class SerialExecutor:
    """Evaluates a batch in this process."""

    def evaluate(self, problem, designs):
        """Objectives and constraints of a batch: ``problem.evaluate(designs)``."""
        return problem.evaluate(designs)

    def close(self, abort=False):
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
            initializer=_install, initargs=(problem, os.getpid()))

    def evaluate(self, problem, designs):
        """Objectives (k,) and constraints (k, m), evaluated in chunks by the pool."""
        if problem is not self.problem:
            raise ValueError("this pool was built for another problem")
        if len(designs) < self.workers:  # DIRECT's single points: no gain from shipping them
            return problem.evaluate(designs)
        chunks = [chunk for chunk in np.array_split(designs, self.workers) if len(chunk)]
        try:
            with signals_held():  # the pool spawns its workers as the first chunks are submitted
                pending = self.pool.map(_evaluate, chunks)
            parts = list(pending)
        except BrokenProcessPool:
            raise RideError("a worker process of --workers died (killed, or out of memory); "
                            "the checkpoints keep every finished iteration") from None
        return concatenate(parts)

    def close(self, abort=False):
        """Stop the worker processes; ``abort``: at once, without finishing their chunks
        (an interrupted run; their results would be discarded anyway)."""
        if abort:
            for process in list((self.pool._processes or {}).values()):
                process.kill()
        self.pool.shutdown(wait=True, cancel_futures=True)


#: The executors by name (the run config's ``executor``).
EXECUTORS = ("serial", "processes", "dask")


def make_executor(problem, executor=None, workers=1, scheduler=None):
    """The executor of a study.

    Parameters
    ----------
    problem : Problem
    executor : {"serial", "processes", "dask"}, optional
        Default: ``dask`` with a scheduler, ``processes`` with ``workers`` > 1, else serial.
    workers : int
        Local processes of ``processes`` and of a local Dask cluster; 1: the machine's cores
        (``serial`` and a scheduler's cluster ignore it).
    scheduler : str, optional
        A Dask scheduler's address; None with ``dask``: a cluster on this machine.

    Raises
    ------
    ModuleNotFoundError
        ``dask`` without ``distributed`` installed.
    """
    if executor is None:
        executor = "dask" if scheduler else "processes" if workers > 1 else "serial"
    if executor == "serial":
        return SerialExecutor()
    local = workers if workers > 1 else os.cpu_count() or 1
    if executor == "processes":
        return ProcessExecutor(problem, local)
    from ridecli.algorithms.dask_executor import DaskExecutor  # imports distributed

    return DaskExecutor(problem, scheduler, None if scheduler else local)
