"""Evaluate batches of designs on a Dask cluster: an existing one (a scheduler's address) or
a :class:`distributed.LocalCluster` on this machine.

The problem is sent once to every worker, by a worker plugin (:class:`ProblemPlugin`): the
scheduler keeps it and installs it on each worker that joins later, a replacement of a lost
one included, which also loads the compiled kernel there before its first task. A batch is
split into tasks of at least :data:`MINIMUM_TASK` designs (so a design's value is the serial
run's, see :mod:`ridecli.algorithms.executors`), gathered in order; a batch of one design
(DIRECT's single points) is evaluated in this process, as the serial run does. A worker
lost mid-batch costs nothing but time: the scheduler runs its tasks again on the others. A
scheduler lost mid-batch ends the run with a :class:`~ridecli.errors.RideError`; the study's
checkpoints keep every finished iteration.

Imported only when ``executor: dask`` is chosen: it imports ``distributed``.
"""

from __future__ import annotations

import logging
import os
import uuid

import numpy as np
from distributed import Client, KilledWorker, LocalCluster, WorkerPlugin

from ridecli.algorithms.executors import concatenate
from ridecli.errors import RideError

#: Each worker process's problems, name -> problem, installed by :class:`ProblemPlugin`.
PROBLEMS = {}

#: Fewest designs per task: two, so that no design is evaluated alone unless its whole batch
#: is one design (a one-design chunk may differ from the serial run by rounding, 2e-16).
MINIMUM_TASK = 2

#: Tasks per worker thread and batch: enough for a worker lost mid-batch to cost a fraction
#: of the batch, few enough for the per-task overhead (docs/scaling.md) to stay small.
TASKS_PER_THREAD = 2

#: How long a client waits for the scheduler, at the start and after losing it [s].
CONNECT_SECONDS = 10


class ProblemPlugin(WorkerPlugin):
    """Installs a problem on each worker (its ``setup`` runs on every worker, present and
    future) and loads the compiled kernel there when the problem simulates.

    Parameters
    ----------
    name : str
        The key under which the tasks find the problem (:data:`PROBLEMS`).
    problem : Problem
        Must pickle.
    """

    def __init__(self, name, problem):
        self.name = name
        self.problem = problem

    def setup(self, worker):
        """Keep the problem; one numba thread (a worker is one core); warm the kernel."""
        import numba

        numba.set_num_threads(1)
        PROBLEMS[self.name] = self.problem
        if _simulates(self.problem):
            from ridecli.solvers import time as time_solver

            time_solver.warmup()

    def teardown(self, worker):
        """Forget the problem."""
        PROBLEMS.pop(self.name, None)


def _simulates(problem):
    """Whether a problem runs the time method: its own ``settings``, or those of the problems
    it wraps (a pareto problem's ``suspension``, a robust problem's ``problems``)."""
    if getattr(getattr(problem, "settings", None), "method", None) == "time":
        return True
    inner = [getattr(problem, "suspension", None), *getattr(problem, "problems", ())]
    return any(_simulates(part) for part in inner if part is not None)


def evaluate_chunk(name, designs):
    """A task: the worker's problem ``name`` evaluated on a chunk of designs."""
    return PROBLEMS[name].evaluate(designs)


def chunks(designs, threads):
    """The tasks of a batch: as many as ``TASKS_PER_THREAD`` per worker thread, each of at
    least :data:`MINIMUM_TASK` designs (a batch of one design is one task)."""
    count = max(1, min(len(designs) // MINIMUM_TASK, TASKS_PER_THREAD * max(threads, 1)))
    return np.array_split(designs, count)


class DaskExecutor:
    """Evaluates each batch as tasks on a Dask cluster.

    Parameters
    ----------
    problem : Problem
        Must pickle; ``evaluate(designs)`` returns a tuple of arrays, one row per design.
    scheduler : str, optional
        The address of a running scheduler (``tcp://head-node:8786``); None: start a local
        cluster of ``workers`` processes, one thread each.
    workers : int, optional
        Processes of the local cluster; default the machine's cores.
    """

    def __init__(self, problem, scheduler=None, workers=None):
        self.problem = problem
        self.scheduler = scheduler
        self.cluster = None
        self.name = f"ride-problem-{uuid.uuid4().hex}"
        # the run reports a lost scheduler in one line (RideError), not dask's log records
        logging.getLogger("distributed").setLevel(logging.CRITICAL)
        try:
            if scheduler is None:
                # no dashboard; the scheduler's HTTP routes (which it serves even so) on a
                # free port: on its default, 8787, a second cluster on this host (another
                # run's, or its dashboard) made distributed warn on stderr
                self.cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1,
                                            threads_per_worker=1, processes=True,
                                            host="127.0.0.1", dashboard_address=None,
                                            scheduler_kwargs={"dashboard_address": ":0"},
                                            silence_logs=logging.CRITICAL)
                address = self.cluster.scheduler_address
            else:
                address = scheduler
            self.client = Client(address, timeout=CONNECT_SECONDS, set_as_default=False)
        except (OSError, TimeoutError) as error:
            self.close()
            raise RideError(f"dask scheduler {scheduler}: no answer within {CONNECT_SECONDS} "
                            f"s ({type(error).__name__}); start it, give another --scheduler, "
                            "or --executor serial") from None
        try:
            self.client.register_plugin(ProblemPlugin(self.name, problem), name=self.name)
        except Exception as error:  # noqa: BLE001 - any failure of a worker to take it
            self.close()
            raise RideError(f"the dask workers {self._where()} cannot take the problem "
                            f"({type(error).__name__}: {error}); every worker needs ride "
                            "installed, in the version of this run") from None

    def threads(self):
        """Worker threads of the cluster now (0 while it has no worker)."""
        return sum(self.client.nthreads().values())

    def evaluate(self, problem, designs):
        """The problem's results of a batch, its chunks evaluated by the cluster, in order.

        Raises
        ------
        RideError
            The scheduler went away (or the cluster lost every worker for good).
        """
        if problem is not self.problem:
            raise ValueError("this cluster was given another problem")
        designs = np.atleast_2d(designs)
        if len(designs) < MINIMUM_TASK:  # DIRECT's single points: one design, here
            return problem.evaluate(designs)
        try:
            parts = chunks(designs, self.threads())
            futures = self.client.map(evaluate_chunk, [self.name] * len(parts), parts,
                                      pure=False)
            return concatenate(self.client.gather(futures))
        except RideError:
            raise
        except KilledWorker:
            raise RideError(f"a task killed each dask worker {self._where()} that ran it "
                            "(out of memory?); with --out the checkpoints keep every finished "
                            "iteration") from None
        except Exception as error:
            if self.client.status == "running" and not _lost(error):
                raise
            raise RideError(f"the dask scheduler {self._where()} went away mid-run "
                            f"({type(error).__name__}); with --out the checkpoints keep every "
                            "finished iteration: continue with --resume and another "
                            "--scheduler, or --executor serial") from None

    def _where(self):
        """The cluster, as messages name it."""
        return f"at {self.scheduler}" if self.scheduler else "of the local cluster"

    def close(self, abort=False):
        """Forget the problem on the workers, disconnect, stop a local cluster (pending tasks
        are cancelled). ``abort``: the run was interrupted mid-gather, whose cancelled wait
        the client's event loop would report as a stray traceback: that report is dropped."""
        if abort:
            logging.getLogger("asyncio").setLevel(logging.CRITICAL)
        client = getattr(self, "client", None)
        if client is not None:
            try:
                if client.status == "running":
                    client.unregister_worker_plugin(self.name)
            except Exception:  # noqa: BLE001 - a scheduler gone already: nothing to forget
                pass
            client.close(timeout=CONNECT_SECONDS)
        if self.cluster is not None:
            self.cluster.close(timeout=CONNECT_SECONDS)
            self.cluster = None


def _lost(error):
    """Whether an exception is the scheduler's connection lost, not a task's own error."""
    from distributed.comm import CommClosedError

    cancelled = type(error).__name__ in ("CancelledError", "FutureCancelledError")
    return cancelled or isinstance(error, CommClosedError | OSError | TimeoutError)
