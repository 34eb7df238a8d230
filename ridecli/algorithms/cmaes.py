"""CMA-ES (Hansen 2016) by the ``cma`` package, with Deb's feasibility rules and IPOP
restarts. Not one of the paper's algorithms.

The search runs in the box scaled to ``[0, 1]^n``, bounded by ``cma``'s own boundary handling
(``bounds``). CMA-ES uses only the order of a generation's fitness values, so Deb's
parameter-less penalty (Deb 2000, eq. 4) hands it exactly Deb's feasibility rules: a feasible
design's fitness is its objective, an infeasible one's the worst feasible objective of its
generation plus its total violation (its violation alone when none is feasible), so a feasible
design beats an infeasible one, feasible ones compare by objective and infeasible ones by
violation. pymoo's CMA-ES, by contrast, sets an infeasible design's objective to infinity (a
death penalty), which leaves CMA-ES blind where the feasible region is small.

Every normal draw comes from the run's seeded numpy Generator (``cma``'s ``randn`` option),
never from numpy's global state. When ``cma`` stops (its tolerances met) with budget left, it
restarts from a new random mean with ``restart_growth`` times the population (IPOP-CMA-ES,
Auger & Hansen 2005). The last generation is cut to the budget left, so the budget is spent
exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CovarianceMatrixAdaptation:
    """CMA-ES with Deb's rules and IPOP restarts.

    Parameters
    ----------
    population : int or None
        Designs per generation of the first run; default ``cma``'s ``4 + 3 ln n``.
    sigma : float
        Initial step size as a fraction of each variable's range.
    restart_growth : float
        Factor on the population at each restart.
    """

    population: int | None = None
    sigma: float = 0.3
    restart_growth: float = 2.0

    name = "cmaes"  #: its command-line name
    label = "CMA-ES"  #: how tables name it
    seed_index = 5  #: its seed is the child [seed, seed_index]; never renumber
    in_paper = False  #: one of the paper's four (Table 3), run by --algo all

    def run(self, evaluator, rng):
        """Run CMA-ES, restarting until the budget is spent; returns the stop message."""
        import cma  # here: the config imports this module for its defaults

        lower, upper = evaluator.lower, evaluator.upper
        population, runs, stops = self.population, 0, {}
        while evaluator.remaining > 0:
            options = {"bounds": [0.0, 1.0], "seed": np.nan, "verbose": -9, "verb_log": 0,
                       "verb_disp": 0, "randn": lambda count, n: rng.standard_normal((count, n))}
            if population is not None:
                options["popsize"] = int(population)
            strategy = cma.CMAEvolutionStrategy(rng.random(lower.size), self.sigma, options)
            population = strategy.popsize
            runs += 1
            while evaluator.remaining > 0 and not strategy.stop():
                unit = np.array(strategy.ask())
                designs = lower + unit[: evaluator.remaining] * (upper - lower)
                objectives, violations = evaluator(designs)
                if len(designs) == len(unit):
                    strategy.tell(list(unit), list(deb_fitness(objectives, violations)))
                evaluator.iteration_done()
            stops = strategy.stop() or stops
            population = int(np.ceil(population * self.restart_growth))
        reasons = ", ".join(sorted(stops)) or "none"
        return f"cma {cma.__version__}: {runs} run(s), last stop criteria {reasons}"


def deb_fitness(objectives, violations):
    """Deb's parameter-less penalty of one generation: the objective of a feasible design, the
    worst feasible objective plus the violation of an infeasible one (the violation alone when
    none is feasible); a design that could not be evaluated (non-finite) ranks last.

    Parameters
    ----------
    objectives, violations : ndarray (k,)

    Returns
    -------
    ndarray (k,)
        Fitness whose order is Deb's order of the designs.
    """
    objectives, violations = np.asarray(objectives, float), np.asarray(violations, float)
    finite = np.isfinite(objectives) & np.isfinite(violations)
    feasible = finite & (violations <= 0)
    worst = objectives[feasible].max() if feasible.any() else 0.0
    fitness = np.where(feasible, objectives, worst + violations)
    if not finite.all():
        last = fitness[finite].max() + 1.0 if finite.any() else 0.0
        fitness = np.where(finite, fitness, last)
    return fitness
