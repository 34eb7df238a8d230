"""Several algorithm runs on one problem at once, the machine's cores as lanes (issue 13).

Each run is independent of the others: its own seed, its own :class:`~.base.Evaluator`, its
batches evaluated in its lane by the serial executor. Since a design's value does not depend
on what was evaluated before it, a run's result is the one of a serial run to the bit,
whichever lane runs it and whatever runs beside it (tests/unit/test_concurrent_algorithms.py).

Lane 0 is this process, which also runs its runs with the executor it is given; the others
are spawned processes (as the process executor's: they end with this process and leave
Ctrl-C and SIGTERM to it, which kills them; every run's last checkpoint stays intact, its
writes being atomic). The runs go to the lanes longest first (LPT scheduling) by an
estimate of their cost, the budget, times :data:`SINGLE_CALL_COST` for an algorithm that
evaluates one design per call (``one_per_call``, DIRECT), which loses the batch's economy;
lane 0 takes the longest, as it starts without spawning. With one lane every run is in this
process, in the order given.
"""

from __future__ import annotations

import multiprocessing
import os
import queue as queues
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from ridecli.algorithms import executors
from ridecli.algorithms.base import CheckpointError, Journal, minimize
from ridecli.errors import RideError

#: Cost of an evaluation of a one-design-per-call algorithm over one of a batch (measured,
#: with DIRECT's rectangles evaluated in one batch each, ridecli.algorithms.direct_points:
#: DIRECT's 2000 evaluations 2.15 s of Table 3's wall time, a batched algorithm's 0.93-1.07 s).
SINGLE_CALL_COST = 2.2

#: How long the end of a spawned lane's progress messages is waited for [s]; they are only
#: progress, and a lane that ended has sent them within milliseconds.
LAST_MESSAGES = 5.0

_QUEUE = None  # a spawned lane's queue of progress messages, installed by its initializer


@dataclass
class Job:
    """One algorithm run.

    Attributes
    ----------
    name : str
        Its name in the results and in the progress messages.
    algorithm : object
        With ``run(evaluator, rng)`` (picklable).
    budget : int
    seed : int or numpy.random.SeedSequence
    replay : Journal, optional
        Its checkpoint (see :class:`~.base.Evaluator`).
    on_iteration : callable, optional
        Called with the evaluator at the end of every iteration, in the lane that runs it (to
        write its checkpoint; picklable).
    where : str, optional
        Prefixed to a :class:`~.base.CheckpointError` of this run (its checkpoint file).
    """

    name: str
    algorithm: Any
    budget: int
    seed: Any
    replay: Journal | None = None
    on_iteration: Any = None
    where: str | None = None

    @property
    def cost(self):
        """Estimated cost, in evaluations of a batch: those its budget leaves after its
        replay (a resumed run takes its checkpoint's evaluations from the journal)."""
        single = getattr(self.algorithm, "one_per_call", False)
        replayed = 0 if self.replay is None else sum(map(len, self.replay.designs))
        return max(self.budget - replayed, 0) * (SINGLE_CALL_COST if single else 1.0)


def lanes(jobs, count):
    """The jobs' indices in each of ``count`` lanes: longest first, each to the lane with the
    least estimated work (lane 0 on ties); one lane: all, in order."""
    if count <= 1:
        return [list(range(len(jobs)))]
    assigned, work = [[] for _ in range(count)], [0.0] * count
    for index in sorted(range(len(jobs)), key=lambda i: -jobs[i].cost):
        lane = min(range(count), key=lambda k: (work[k], k))
        assigned[lane].append(index)
        work[lane] += jobs[index].cost
    return assigned


def paying_lanes(jobs, most, seconds, start):
    """The most lanes, up to ``most``, in which every spawned lane's runs (by :func:`lanes`)
    are estimated at ``start`` or more, an evaluation of a batch taking ``seconds``: a lane
    is spawned only for at least as much work as its start costs (``start``: the CPU of its
    interpreter, imports and problem); 1 when no spawned lane would pay."""
    for count in range(min(most, len(jobs)), 1, -1):
        spawned = lanes(jobs, count)[1:]
        if min(sum(jobs[index].cost for index in lane) for lane in spawned) * seconds >= start:
            return count
    return 1


def _install(problem, parent, messages):
    """Initializer of a spawned lane: the process executor's (ends with ``parent``, ignores
    Ctrl-C and SIGTERM, one numba thread), and the queue of progress messages."""
    global _QUEUE
    executors._install(problem, parent)
    _QUEUE = messages


def _message(job, evaluator):
    return (job.name, evaluator.nfev, evaluator.budget, evaluator.best[1],
            evaluator.best_feasible)


def _run(job, verify_replay):
    """Run ``job`` in a spawned lane; its progress goes to the queue, then an end mark."""
    def iteration(evaluator):
        if job.on_iteration is not None:
            job.on_iteration(evaluator)
        _QUEUE.put(_message(job, evaluator))

    try:
        return _minimize(executors._PROBLEM, job, None, iteration, verify_replay)
    finally:
        _QUEUE.put(None)


def _minimize(problem, job, executor, iteration, verify_replay):
    try:
        return minimize(problem, job.algorithm, job.budget, job.seed, executor, job.replay,
                        iteration, verify_replay=verify_replay)
    except CheckpointError as error:
        if job.where is None:
            raise
        raise CheckpointError(f"{job.where}: {error}") from None


class _Messages:
    """The spawned lanes' progress messages, passed to ``progress`` in this process."""

    def __init__(self, context, progress):
        self.queue = context.Queue()
        self.progress = progress
        self.ends = 0  # end marks read: spawned runs that sent their last message

    def drain(self, block=False):
        """Pass the waiting messages on; ``block``: wait up to :data:`LAST_MESSAGES` for one
        (False if none came)."""
        while True:
            try:
                item = (self.queue.get(timeout=LAST_MESSAGES) if block
                        else self.queue.get_nowait())
            except queues.Empty:
                return not block
            block = False
            if item is None:
                self.ends += 1
            elif self.progress is not None:
                self.progress(*item)

    def close(self, abort=False):
        """Release the queue (``abort``: without flushing it)."""
        if abort:
            self.queue.cancel_join_thread()
        self.queue.close()


def run(problem, jobs, count=1, executor=None, progress=None, verify_replay=False,
        before=None, meanwhile=None):
    """Run every job, in ``count`` lanes.

    Parameters
    ----------
    problem : Problem
        Picklable when ``count`` > 1.
    jobs : list of Job
    count : int
        Lanes: this process and ``count - 1`` spawned processes (no more than there are
        jobs).
    executor : object, optional
        Evaluates lane 0's batches (default serial); the spawned lanes' are serial.
    progress : callable, optional
        ``progress(name, nfev, budget, best, best_feasible)`` after every iteration of every
        run, called in this process.
    verify_replay : bool
        See :func:`~.base.minimize`.
    before : callable, optional
        Called in this process before its own jobs start; with spawned lanes, while they start
        and run theirs, so that its work overlaps theirs. If it raises, no job of this
        process has started and the lanes are killed at once: their runs may have made
        checkpoints meanwhile.
    meanwhile : callable, optional
        With spawned lanes: ``meanwhile(results)`` is called in this process once its own jobs
        are done, while a spawned lane still runs, with the results so far (job name ->
        :class:`~.base.Result`); it returns whether it did some work (it is then called again
        at once, with the results come meanwhile) or not (this process then waits up to 0.1 s
        for a lane), so that work needing only some of the results overlaps the rest. If it
        raises, the lanes are stopped.

    Returns
    -------
    dict
        Job name -> :class:`~.base.Result`, in the order of ``jobs``.
    """
    plan = lanes(jobs, min(count, len(jobs)))
    if len(plan) == 1:
        if before is not None:
            before()
        return {job.name: _minimize(problem, job, executor, _local(job, progress, None),
                                    verify_replay) for job in jobs}
    context = multiprocessing.get_context("spawn")
    messages = _Messages(context, progress)
    pool = ProcessPoolExecutor(max_workers=len(plan) - 1, mp_context=context,
                               initializer=_install,
                               initargs=(problem, os.getpid(), messages.queue))
    results = {}
    try:
        with executors.signals_held():  # the pool spawns its lanes as the jobs are submitted
            spawned = {pool.submit(_run, jobs[index], verify_replay): jobs[index].name
                       for lane in plan[1:] for index in lane}
        if before is not None:
            before()
        for index in plan[0]:
            job = jobs[index]
            results[job.name] = _minimize(problem, job, executor,
                                          _local(job, progress, messages), verify_replay)
        pending, busy = set(spawned), True
        while pending:
            done, pending = wait(pending, timeout=0 if busy else 0.1,
                                 return_when=FIRST_COMPLETED)
            messages.drain()
            for future in done:
                results[spawned[future]] = future.result()
            busy = bool(pending) and meanwhile is not None and bool(meanwhile(dict(results)))
        while messages.ends < len(spawned) and messages.drain(block=True):
            pass  # the spawned lanes' last progress messages
    except BrokenProcessPool:
        _stop(pool, messages)
        raise RideError("a process running an optimiser died (killed, or out of memory); "
                        "the checkpoints keep every finished iteration") from None
    except BaseException:
        _stop(pool, messages)  # Ctrl-C, SIGTERM or an error: no lane outlives it
        raise
    # every lane has sent its results and last messages: its interpreter ends (0.3-0.7 s) while
    # this process goes on, and is joined at this one's exit
    pool.shutdown(wait=False)
    messages.close()
    return {job.name: results[job.name] for job in jobs}


def _local(job, progress, messages):
    """The iteration callback of a job in this process: its own, progress, then the spawned
    lanes' waiting progress messages."""
    def iteration(evaluator):
        if job.on_iteration is not None:
            job.on_iteration(evaluator)
        if progress is not None:
            progress(*_message(job, evaluator))
        if messages is not None:
            messages.drain()

    return iteration


def _stop(pool, messages):
    """Kill the spawned lanes at once and release the queue."""
    for process in list((pool._processes or {}).values()):
        process.kill()
    pool.shutdown(wait=True, cancel_futures=True)
    messages.close(abort=True)
