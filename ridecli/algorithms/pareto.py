"""Multi-objective search by pymoo's NSGA-II and NSGA-III, batched, with an exact evaluation
budget, seeded, and resumable from an evaluation journal.

pymoo runs in its ask-and-tell mode: it proposes a generation, the problem evaluates it as one
batch (through an executor, so that worker processes can share it) and pymoo is told the
objectives and constraint values. The last generation is cut to the budget's remainder, so a
run makes exactly ``budget`` evaluations. pymoo draws every random number from one
``numpy.random.Generator`` seeded by the run's seed, so a run is a function of its seed and of
the values it is told: resuming re-runs it and serves the journal's values instead of
evaluating again, which reproduces the uninterrupted run exactly.

The problem knows nothing of the algorithm and the algorithm nothing of vehicles: a problem
has ``lower``, ``upper`` and ``evaluate(designs) -> (F (k, M), G (k, m))``, ``G <= 0``
feasible, a design without a result carrying ``+inf`` objectives and constraints.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from math import comb

import numpy as np

from ridecli.algorithms.executors import SerialExecutor
from ridecli.errors import RideError

#: Stand-in objective value pymoo is told for a design without a result (it is infeasible, so
#: its objectives do not rank it; a finite value keeps pymoo's crowding arithmetic finite).
FAILED = 1e300


@dataclass
class ParetoRun:
    """Every evaluation of a multi-objective run, in order.

    Attributes
    ----------
    X : ndarray (n, n_var)
    F : ndarray (n, M)
        Objectives (``inf`` for a design without a result).
    G : ndarray (n, m)
        Constraint values, ``<= 0`` feasible.
    generations : list of int
        Evaluations made after each generation (cumulative).
    algorithm : str
        ``nsga2`` or ``nsga3``.
    """

    X: np.ndarray
    F: np.ndarray
    G: np.ndarray
    generations: list = field(default_factory=list)
    algorithm: str = "nsga2"

    @property
    def feasible(self):
        """Designs with a result that satisfy every constraint, (n,) bool."""
        return np.all(self.G <= 0, axis=1) & np.all(np.isfinite(self.F), axis=1)


def nondominated(F):
    """Indices of the rows of ``F`` (n, M) that no other row dominates (minimisation), each
    set of identical rows once, in increasing order (pymoo's non-dominated sorting)."""
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    F = np.asarray(F, dtype=float)
    if not len(F):
        return np.array([], dtype=int)
    front = np.sort(NonDominatedSorting().do(F, only_non_dominated_front=True))
    _, first = np.unique(F[front], axis=0, return_index=True)
    return front[np.sort(first)]


def hypervolume(F, reference):
    """Hypervolume of the points ``F`` (n, M): the volume they dominate up to ``reference``
    (M,), by pymoo's exact algorithm (points beyond the reference count nothing)."""
    from pymoo.indicators.hv import HV

    F = np.asarray(F, dtype=float).reshape(-1, len(reference))
    F = F[np.all(F < reference, axis=1)]
    return float(HV(ref_point=np.asarray(reference, dtype=float))(F)) if len(F) else 0.0


def knee(F):
    """Index of the knee of a front ``F`` (n, M): the point nearest the ideal point once every
    objective is scaled to [0, 1] between its best and worst on the front."""
    F = np.asarray(F, dtype=float)
    span = np.ptp(F, axis=0)
    scaled = (F - F.min(axis=0)) / np.where(span > 0, span, 1.0)
    return int(np.argmin(np.linalg.norm(scaled, axis=1)))


def make_algorithm(name, objectives, population, seed):
    """pymoo's NSGA-II or NSGA-III (``auto``: NSGA-III for three or more objectives), the
    latter with as many Das-Dennis reference directions as the population holds (H partitions
    give C(H + M - 1, M - 1) directions)."""
    if name == "auto":
        name = "nsga3" if objectives >= 3 else "nsga2"
    if name == "nsga3":
        from pymoo.algorithms.moo.nsga3 import NSGA3
        from pymoo.util.ref_dirs import get_reference_directions

        if objectives < 2:
            raise ValueError("NSGA-III needs at least two objectives")
        partitions = 1  # the most Das-Dennis partitions whose directions fit the population
        while comb(partitions + objectives, objectives - 1) <= population:
            partitions += 1
        directions = get_reference_directions("das-dennis", objectives,
                                              n_partitions=partitions)
        return name, NSGA3(ref_dirs=directions, pop_size=population, seed=seed)
    from pymoo.algorithms.moo.nsga2 import NSGA2

    return name, NSGA2(pop_size=population, seed=seed)


def _told(shape, X, F, G):
    """A pymoo population of ``X`` with its values, as pymoo's evaluator would set them."""
    from pymoo.core.evaluator import Evaluator
    from pymoo.core.population import Population
    from pymoo.problems.static import StaticProblem

    failed = ~np.all(np.isfinite(F), axis=1)
    F = np.where(failed[:, None], FAILED, F)
    # one more constraint, violated only by a design without a result: without it, a failed
    # design of a problem with no constraints would count as feasible, and its FAILED values
    # could enter NSGA-III's ideal and nadir points (-1 elsewhere: no violation, no change)
    G = np.where(np.isfinite(G), G, FAILED)
    values = {"G": np.column_stack([G, np.where(failed, FAILED, -1.0)]), "F": F}
    population = Population.new(X=X)
    Evaluator().eval(StaticProblem(shape, **values), population)
    return population


def search(problem, objectives, constraints, budget, seed, algorithm="auto", population=40,
           executor=None, replay=None, on_generation=None):
    """Minimise ``objectives`` objectives of ``problem`` within exactly ``budget`` evaluations.

    Parameters
    ----------
    problem : object
        ``lower``, ``upper`` (n_var,) and ``evaluate(designs) -> (F, G)``.
    objectives, constraints : int
        M and m, the columns of F and G.
    budget : int
        Evaluations, exactly.
    seed : int
        Seed of pymoo's random generator.
    algorithm : {"auto", "nsga2", "nsga3"}
    population : int
    executor : optional
        Evaluates a batch (:class:`~ridecli.algorithms.executors.SerialExecutor` by default).
    replay : ParetoRun, optional
        The evaluations of an interrupted run of the same settings: served instead of
        evaluated; a proposed design differing from the journal's is an error.
    on_generation : callable, optional
        ``on_generation(run)`` after each generation (a checkpoint, progress).

    Returns
    -------
    ParetoRun
    """
    from pymoo.core.problem import Problem

    executor = executor or SerialExecutor()
    lower, upper = np.asarray(problem.lower, float), np.asarray(problem.upper, float)
    shape = Problem(n_var=len(lower), n_obj=objectives, n_ieq_constr=constraints + 1, xl=lower,
                    xu=upper)
    name, method = make_algorithm(algorithm, objectives, population, seed)
    method.setup(shape, termination=("n_eval", budget), verbose=False)
    run = ParetoRun(np.empty((0, len(lower))), np.empty((0, objectives)),
                    np.empty((0, constraints)), [], name)
    while len(run.X) < budget:
        asked = method.ask()
        X = np.asarray(asked.get("X"), dtype=float)[:budget - len(run.X)]
        done = len(run.X)
        served = 0 if replay is None else max(0, min(len(X), len(replay.X) - done))
        if served and not np.array_equal(replay.X[done:done + served], X[:served]):
            raise RideError("the checkpoint's designs differ from the ones this run proposes "
                            "(another pymoo version or settings); start the run again")
        F = np.empty((len(X), objectives))
        G = np.empty((len(X), constraints))
        if served:
            F[:served], G[:served] = replay.F[done:done + served], replay.G[done:done + served]
        if served < len(X):
            F[served:], G[served:] = executor.evaluate(problem, X[served:])
        run.X, run.F, run.G = (np.vstack([run.X, X]), np.vstack([run.F, F]),
                               np.vstack([run.G, G]))
        run.generations.append(len(run.X))
        method.tell(infills=_told(shape, X, F, G))
        if on_generation is not None:
            on_generation(run)
    return run
