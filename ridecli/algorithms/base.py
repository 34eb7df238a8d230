"""The optimisation framework: problem protocol, budgeted evaluator, result, Deb's rules.

In the style of pymoo, a run is a *problem* (bounds and a batched evaluation), an *algorithm*
(one file each in this package) and a *termination*, here a budget of model evaluations that
the :class:`Evaluator` enforces. The result carries scipy's fields (``x, fun, nfev, nit,
success, message``) and the convergence history.

Constraints are ``g(x) <= 0``; a design's violation is ``sum(max(0, g))``. Designs compare by
Deb's feasibility rules (Deb 2000): a feasible design beats an infeasible one, two feasible ones
compare by objective, two infeasible ones by violation. The evaluator keeps the best design by
these rules over every evaluation, so a run never reports an infeasible design while a feasible
one was seen, whatever the algorithm's internal bookkeeping.

Checkpoints are an evaluation journal: every batch the algorithm asked for, with its results,
saved atomically at the end of each iteration. Resuming re-runs the algorithm from its seed and
serves the journal's results instead of evaluating again; since every algorithm is
deterministic given its seed and the values it sees, this reproduces the uninterrupted run
exactly, for our algorithms and for scipy's (DIRECT, differential evolution), whose internal
state cannot be saved. A journal is trusted only if it is intact and true: its file carries a
SHA-256 digest of every array bound to the run's fingerprint (``ridecli.output.storage``), and
resuming
first re-evaluates its last batch and the batch of its best design, which must give the
recorded values to the bit (:meth:`Evaluator.verify_replay`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ridecli.algorithms.executors import SerialExecutor
from ridecli.errors import RideError


class Problem(Protocol):
    """What an algorithm needs of a problem.

    Attributes
    ----------
    lower, upper : ndarray (n_var,)
        Bounds of the design variables.
    """

    lower: np.ndarray
    upper: np.ndarray

    def evaluate(self, designs):
        """Objectives (k,) and constraint values (k, m), ``g <= 0`` feasible, of (k, n_var)."""


class BudgetExhausted(Exception):
    """Raised by the evaluator when an algorithm asks for more than its budget."""


class CheckpointError(RideError):
    """A checkpoint is damaged or was written by a different run."""


def violation(constraints):
    """Total constraint violation ``sum(max(0, g))`` of each design, (k,)."""
    constraints = np.asarray(constraints, dtype=float)
    if constraints.shape[-1] == 0:
        return np.zeros(constraints.shape[:-1])
    return np.sum(np.maximum(constraints, 0.0), axis=-1)


def deb_better(objective_a, violation_a, objective_b, violation_b):
    """Whether ``a`` beats ``b`` by Deb's feasibility rules (elementwise)."""
    objective_a, violation_a = np.asarray(objective_a), np.asarray(violation_a)
    objective_b, violation_b = np.asarray(objective_b), np.asarray(violation_b)
    both_feasible = (violation_a <= 0) & (violation_b <= 0)
    return np.where(both_feasible, objective_a < objective_b, violation_a < violation_b)


def deb_order(objective, violation_values):
    """Indices that sort designs best first by Deb's rules (feasible by objective, then
    infeasible by violation)."""
    violation_values = np.asarray(violation_values)
    objective = np.where(violation_values > 0, np.inf, np.asarray(objective))
    return np.lexsort((objective, violation_values))


@dataclass
class Result:
    """Outcome of one run, with scipy's field names.

    Attributes
    ----------
    x : ndarray (n_var,)
        The best design by Deb's rules over every evaluation.
    fun : float
        Its objective.
    violation : float
        Its total constraint violation (0: feasible).
    nfev, nit : int
        Evaluations and iterations used.
    success : bool
        Whether a feasible design was found.
    message : str
    history : list of dict
        Per iteration: ``iteration``, ``nfev``, ``best`` (objective of the Deb-best design so
        far) and ``best_feasible`` (best feasible objective so far, NaN before one is seen).
    wall_time : float
        [s]
    failed : ndarray (k, n_var)
        The evaluated designs without a result (a non-finite objective: the problem could not
        evaluate them), in evaluation order; they count as infeasible.
    """

    x: np.ndarray
    fun: float
    violation: float
    nfev: int
    nit: int
    success: bool
    message: str
    history: list = field(default_factory=list)
    wall_time: float = 0.0
    failed: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

    @property
    def feasible(self):
        """Whether the best design satisfies every constraint."""
        return self.violation <= 0


@dataclass
class Journal:
    """Every batch a run evaluated, in order: the checkpoint of that run.

    Attributes
    ----------
    designs, objectives, constraints : list of ndarray
        One entry per batch: (k, n_var), (k,), (k, m).
    seconds : float
        Wall time the live evaluations took [s].
    """

    designs: list = field(default_factory=list)
    objectives: list = field(default_factory=list)
    constraints: list = field(default_factory=list)
    seconds: float = 0.0

    def arrays(self):
        """The journal as flat arrays for saving (``sizes`` splits them into batches)."""
        sizes = np.array([len(batch) for batch in self.designs], dtype=np.int64)
        if not self.designs:
            return {"sizes": sizes, "designs": np.zeros((0, 0)), "objectives": np.zeros(0),
                    "constraints": np.zeros((0, 0)), "seconds": np.array(self.seconds)}
        return {"sizes": sizes, "designs": np.concatenate(self.designs),
                "objectives": np.concatenate(self.objectives),
                "constraints": np.concatenate(self.constraints),
                "seconds": np.array(self.seconds)}

    @classmethod
    def from_arrays(cls, arrays):
        """Inverse of :meth:`arrays`."""
        edges = np.cumsum(arrays["sizes"])[:-1]
        if arrays["sizes"].size == 0:
            return cls(seconds=float(arrays["seconds"]))
        return cls(list(np.split(arrays["designs"], edges)),
                   list(np.split(arrays["objectives"], edges)),
                   list(np.split(arrays["constraints"], edges)),
                   float(arrays["seconds"]))


class Evaluator:
    """A problem behind a budget, a journal and the Deb-best bookkeeping.

    Parameters
    ----------
    problem : Problem
    budget : int
        Model evaluations allowed.
    executor : object, optional
        With ``evaluate(problem, designs)``; default
        :class:`ridecli.algorithms.executors.SerialExecutor`.
    replay : Journal, optional
        A checkpoint to serve before evaluating anything new.
    on_iteration : callable, optional
        Called with the evaluator at the end of every iteration (to save its ``journal`` as a
        checkpoint, to show progress).
    """

    def __init__(self, problem, budget, executor=None, replay=None, on_iteration=None):
        self.problem = problem
        self.budget = int(budget)
        self.executor = executor or SerialExecutor()
        self.replay = replay or Journal()
        self.journal = Journal(seconds=self.replay.seconds)
        self.on_iteration = on_iteration
        self.nfev = 0
        self.nit = 0
        self.history = []
        self.best = None  # (x, objective, violation)
        self.best_feasible = np.nan
        self._started = time.perf_counter()
        self._prefetched = {}  # bytes of a design -> its objective and constraints

    def verify_replay(self):
        """Re-evaluate the checkpoint's last batch and the batch of its Deb-best design, and
        refuse the checkpoint unless every value is the same to the bit (evaluations are
        deterministic): an edited journal, even with a recomputed digest, or one written by
        another version of the model is not served."""
        batches = len(self.replay.designs)
        if batches == 0:
            return
        objectives = np.concatenate(self.replay.objectives)
        constraints = np.concatenate(self.replay.constraints)
        best = int(deb_order(objectives, violation(constraints))[0])
        ends = np.cumsum([len(batch) for batch in self.replay.designs])
        for index in sorted({batches - 1, int(np.searchsorted(ends, best, side="right"))}):
            designs = self.replay.designs[index]
            found, limits = self.executor.evaluate(self.problem, designs)
            found = np.asarray(found, dtype=float).reshape(len(designs))
            limits = np.asarray(limits, dtype=float).reshape(len(designs), -1)
            if not (_same_bits(found, self.replay.objectives[index])
                    and _same_bits(limits, self.replay.constraints[index])):
                raise CheckpointError(
                    f"checkpoint values do not match a re-evaluation (batch {index + 1}): "
                    "edited or from another version; delete it to start that algorithm again")

    @property
    def lower(self):
        """Lower bounds of the design variables."""
        return np.asarray(self.problem.lower, dtype=float)

    @property
    def upper(self):
        """Upper bounds of the design variables."""
        return np.asarray(self.problem.upper, dtype=float)

    @property
    def remaining(self):
        """Evaluations left in the budget."""
        return self.budget - self.nfev

    def prefetch(self, designs):
        """Evaluate, in one batch, designs the algorithm is about to ask for one at a time
        (k, n_var), without counting them: a later call with a design equal to the bit is
        served from them, and counted and journaled then as any other. Those of an earlier
        prefetch that were not asked for are dropped. Nothing is evaluated while the replay
        serves the calls, nor beyond the budget.

        Since a design's values do not depend on the batch it is evaluated in, a served
        design gets the values a call of its own would give (tests/unit/test_direct_points.py).
        """
        self._prefetched = {}
        designs = np.array(designs, dtype=float, ndmin=2)[: self.remaining]
        if len(self.journal.designs) < len(self.replay.designs) or len(designs) == 0:
            return
        objectives, constraints = self._evaluate(designs)
        for design, objective, limits in zip(designs, objectives, constraints, strict=True):
            self._prefetched[design.tobytes()] = (objective, limits)

    def _evaluate(self, designs):
        """Objectives (k,) and constraints (k, m) of ``designs`` by the executor; its wall
        time goes to the journal."""
        start = time.perf_counter()
        objectives, constraints = self.executor.evaluate(self.problem, designs)
        objectives = np.asarray(objectives, dtype=float).reshape(len(designs))
        constraints = np.asarray(constraints, dtype=float).reshape(len(designs), -1)
        self.journal.seconds += time.perf_counter() - start
        return objectives, constraints

    def _served(self, designs):
        """Objectives and constraints of ``designs`` if every one was prefetched, else None."""
        keys = [design.tobytes() for design in designs]
        if not self._prefetched or not all(key in self._prefetched for key in keys):
            return None
        found = [self._prefetched.pop(key) for key in keys]
        return (np.array([objective for objective, _ in found]),
                np.array([limits for _, limits in found]).reshape(len(designs), -1))

    def __call__(self, designs):
        """Evaluate a batch (k, n_var); returns objectives (k,) and violations (k,)."""
        designs = np.array(designs, dtype=float, ndmin=2)  # a copy: callers update theirs
        if len(designs) > self.remaining:
            raise BudgetExhausted(f"asked for {len(designs)} evaluations, "
                                  f"{self.remaining} left")
        index = len(self.journal.designs)
        if index < len(self.replay.designs):
            if not np.array_equal(self.replay.designs[index], designs):
                raise CheckpointError(
                    f"the checkpoint does not match this run at batch {index + 1}: it was "
                    "written by another version, config or seed")
            objectives = self.replay.objectives[index]
            constraints = self.replay.constraints[index]
        elif (served := self._served(designs)) is not None:
            objectives, constraints = served
        else:
            objectives, constraints = self._evaluate(designs)
        self.journal.designs.append(designs)
        self.journal.objectives.append(objectives)
        self.journal.constraints.append(constraints)
        self.nfev += len(designs)
        violations = violation(constraints)
        order = deb_order(objectives, violations)
        first = order[0]
        if self.best is None or deb_better(objectives[first], violations[first],
                                           self.best[1], self.best[2]):
            self.best = (designs[first].copy(), float(objectives[first]),
                         float(violations[first]))
        feasible = objectives[violations <= 0]
        if feasible.size:
            self.best_feasible = float(np.nanmin([self.best_feasible, feasible.min()]))
        return objectives.copy(), violations  # a copy: callers may update it in place

    def iteration_done(self):
        """Mark the end of an iteration: history entry and checkpoint."""
        self.nit += 1
        self.history.append({"iteration": self.nit, "nfev": self.nfev, "best": self.best[1],
                             "best_feasible": self.best_feasible,
                             "violation": self.best[2]})
        if self.on_iteration is not None:
            self.on_iteration(self)

    def result(self, message):
        """The run's :class:`Result`."""
        if not self.history or self.history[-1]["nfev"] != self.nfev:
            self.iteration_done()  # a final, partial iteration (also saves the checkpoint)
        x, objective, violation_value = self.best
        success = violation_value <= 0
        if not success:
            message += "; no feasible design was seen: the best is the least infeasible"
        # a resumed run: the earlier sessions' evaluation time plus this session's time
        wall = self.replay.seconds + time.perf_counter() - self._started
        journal = self.journal.arrays()
        failed = journal["designs"][~np.isfinite(journal["objectives"])]
        return Result(x=x, fun=objective, violation=violation_value, nfev=self.nfev,
                      nit=self.nit, success=bool(success), message=message,
                      history=self.history, wall_time=wall, failed=failed)


def _same_bits(a, b):
    """Whether two float arrays are identical bit for bit (NaN included)."""
    a, b = np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def keep_better(evaluator, store, objective, violation, candidates, which):
    """Evaluate ``candidates[which]`` (as many as the budget allows) and, where a candidate
    beats the design held in its slot by Deb's rules, put it in ``store``, ``objective`` and
    ``violation`` (in place): a nest's egg, a particle's personal best."""
    which = which[: evaluator.remaining]
    if which.size == 0:
        return
    new_objective, new_violation = evaluator(candidates[which])
    better = deb_better(new_objective, new_violation, objective[which], violation[which])
    chosen = which[better]
    store[chosen] = candidates[chosen]
    objective[chosen] = new_objective[better]
    violation[chosen] = new_violation[better]


def uniform(rng, count, lower, upper):
    """``count`` designs uniformly inside the bounds."""
    return lower + rng.random((count, lower.size)) * (upper - lower)


def minimize(problem, algorithm, budget, seed, executor=None, replay=None, on_iteration=None,
             verify_replay=False):
    """Run one algorithm on a problem with a budget of evaluations.

    Parameters
    ----------
    problem : Problem
    algorithm : object
        With ``run(evaluator, rng)`` returning a message.
    budget : int
    seed : int or numpy.random.SeedSequence
    executor, replay, on_iteration
        See :class:`Evaluator`.
    verify_replay : bool
        Re-evaluate some of the replay's batches first and refuse it unless they agree to the
        bit (:meth:`Evaluator.verify_replay`; ``ride optimise --resume`` does).

    Returns
    -------
    Result
    """
    evaluator = Evaluator(problem, budget, executor, replay, on_iteration)
    if verify_replay:
        evaluator.verify_replay()
    rng = np.random.default_rng(seed)
    try:
        message = algorithm.run(evaluator, rng)
    except BudgetExhausted:
        message = "evaluation budget used"
    if evaluator.best is None:
        raise RideError(f"{algorithm.name}: the budget ({budget}) allowed no evaluation")
    return evaluator.result(message)
