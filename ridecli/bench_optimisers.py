"""The optimiser section of ``python -m ridecli.bench`` (``--only optimisers``): every
algorithm on the default problem and on constrained test problems, equal budgets, many seeds.

Problems: ``statlin``, the default ``ride optimise`` problem (eq. 22 with eqs. 24-26, statlin at
60 km/h, budget 2000), whose best known value is the best any run of this benchmark reached;
and CEC 2006 g01, g06, g07 and g10 from pymoo (budget 5000),
with their known optima (Liang et al. 2006). Seed ``s`` of an algorithm is the child
``[s, seed_index]``, as in ``ride optimise``.

Per problem and algorithm over the seeds: the median best feasible objective (NaN when fewer
than half the seeds found a feasible design), the share of seeds feasible, the share within
0.1 % of the best known (``f <= f* + 0.001 |f*|``) and the median evaluations to get there
(over the seeds that did; resolution one iteration of the algorithm).
"""

from __future__ import annotations

import concurrent.futures
from dataclasses import dataclass, field

import numpy as np

from ridecli.algorithms import ALGORITHMS
from ridecli.algorithms.base import minimize

#: Budget of each problem [evaluations].
BUDGETS = {"statlin": 2000, "g01": 5000, "g06": 5000, "g07": 5000, "g10": 5000}

#: Share of the best known value a run must come within to count as reaching it.
WITHIN = 1e-3


class _Cec2006:
    """A pymoo CEC 2006 problem as the optimisers see one (bounds, batched evaluate)."""

    def __init__(self, name):
        from pymoo.problems import get_problem

        self.problem = get_problem(name.replace("g0", "g"))
        self.lower = np.asarray(self.problem.xl, dtype=float)
        self.upper = np.asarray(self.problem.xu, dtype=float)
        self.best_known = float(self.problem.pareto_front()[0, 0])

    def evaluate(self, designs):
        """Objectives (k,) and constraints (k, m) of designs (k, n_var)."""
        out = self.problem.evaluate(designs, return_as_dictionary=True)
        return out["F"][:, 0], out["G"]


_PROBLEMS = {}


def _problem(name):
    """The problem of that name, built once per process."""
    if name not in _PROBLEMS:
        if name == "statlin":
            from ridecli import studies
            from ridecli.studies import optimisation

            setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
            _PROBLEMS[name] = optimisation.build_problem(setup)
        else:
            _PROBLEMS[name] = _Cec2006(name)
    return _PROBLEMS[name]


def _one_run(problem_name, algorithm, seed):
    """Best feasible objective (NaN if none) and ``(nfev, best_feasible)`` per iteration."""
    budget = BUDGETS[problem_name]
    sequence = np.random.SeedSequence([seed, ALGORITHMS[algorithm].seed_index])
    result = minimize(_problem(problem_name), ALGORITHMS[algorithm](), budget, sequence)
    trace = [(entry["nfev"], entry["best_feasible"]) for entry in result.history]
    return (result.fun if result.feasible else np.nan), trace


@dataclass
class OptimiserBenchmark:
    """The optimiser table: one row per problem and algorithm.

    Attributes
    ----------
    rows : list of dict
        ``problem``, ``algorithm``, ``budget``, ``seeds``, ``best_known``, ``median_best``,
        ``feasible_share``, ``within_share``, ``median_evaluations``.
    units : dict
    """

    rows: list = field(default_factory=list)
    units: dict = field(default_factory=lambda: {
        "budget": "evaluations", "median_evaluations": "evaluations", "feasible_share": "-",
        "within_share": "-", "best_known": "-", "median_best": "-"})

    def to_dict(self):
        """The table as JSON-ready data (``schema_version``, ``rows``, ``units``)."""
        def plain(value):
            return None if isinstance(value, float) and not np.isfinite(value) else value
        return {"schema_version": 1, "units": dict(self.units),
                "rows": [{key: plain(value) for key, value in row.items()}
                         for row in self.rows]}

    def table(self):
        """The table as text, one line per row."""
        lines = [f"{'problem':8s} {'algorithm':9s} {'budget':>6s} {'best known':>12s} "
                 f"{'median best':>12s} {'feasible':>8s} {'<=0.1%':>6s} {'evals to 0.1%':>13s}"]
        for row in self.rows:
            evaluations = row["median_evaluations"]
            lines.append(
                f"{row['problem']:8s} {row['algorithm']:9s} {row['budget']:6d} "
                f"{row['best_known']:12.6g} {row['median_best']:12.6g} "
                f"{row['feasible_share']:8.0%} {row['within_share']:6.0%} "
                f"{'-' if np.isnan(evaluations) else f'{evaluations:.0f}':>13s}")
        return "\n".join(lines)


def benchmark(problems=tuple(BUDGETS), algorithms=tuple(ALGORITHMS), seeds=10, workers=1):
    """Run every algorithm on every problem over ``seeds`` seeds.

    Parameters
    ----------
    problems, algorithms : sequence of str
    seeds : int
        Seeds 0 .. seeds - 1.
    workers : int
        Processes running the runs.

    Returns
    -------
    OptimiserBenchmark
    """
    jobs = [(p, a, s) for p in problems for a in algorithms for s in range(seeds)]
    if workers > 1:
        with concurrent.futures.ProcessPoolExecutor(workers) as pool:
            outcomes = list(pool.map(_one_run, *zip(*jobs, strict=True)))
    else:
        outcomes = [_one_run(*job) for job in jobs]
    found = dict(zip(jobs, outcomes, strict=True))
    result = OptimiserBenchmark()
    for name in problems:
        runs = {job: outcome for job, outcome in found.items() if job[0] == name}
        if name == "statlin":  # best seen by any run
            best_known = float(np.nanmin([best for best, _ in runs.values()]))
        else:
            best_known = _problem(name).best_known
        threshold = best_known + WITHIN * abs(best_known)
        for algorithm in algorithms:
            bests = np.array([runs[name, algorithm, s][0] for s in range(seeds)])
            reached = [next((nfev for nfev, value in runs[name, algorithm, s][1]
                             if value <= threshold), None) for s in range(seeds)]
            reached = [nfev for nfev in reached if nfev is not None]
            feasible = np.isfinite(bests)
            median = float(np.median(bests[feasible])) if feasible.mean() >= 0.5 else np.nan
            result.rows.append({
                "problem": name, "algorithm": ALGORITHMS[algorithm].label,
                "budget": BUDGETS[name], "seeds": seeds, "best_known": best_known,
                "median_best": median, "feasible_share": float(feasible.mean()),
                "within_share": len(reached) / seeds,
                "median_evaluations": float(np.median(reached)) if reached else np.nan})
    return result
