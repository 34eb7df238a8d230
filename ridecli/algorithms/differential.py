"""Differential evolution by ``scipy.optimize.differential_evolution`` (vectorised): the
baseline a user might pick. Not one of the paper's algorithms.

Constraints enter as a static penalty, as for DIRECT; the evaluator keeps the best design by
Deb's rules. The generations are chosen so that ``population x (generations + 1)`` fits the
budget; scipy's early convergence stop and final polish are off so every algorithm spends its
budget the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.errors import RideError


@dataclass(frozen=True)
class DifferentialEvolution:
    """scipy's DE, best1bin.

    Parameters
    ----------
    population : int
        Designs per generation (scipy's ``popsize`` times n_var, rounded up).
    mutation : tuple of float
        Dithering range of the differential weight.
    recombination : float
    penalty : float
        Weight of the total violation added to the objective.
    """

    population: int = 40
    mutation: tuple = (0.5, 1.0)
    recombination: float = 0.7
    penalty: float = 1000.0

    name = "de"  #: its command-line name
    label = "DE"  #: how tables name it (the paper's abbreviation)
    seed_index = 4  #: its seed is the child [seed, seed_index]; never renumber
    in_paper = False  #: one of the paper's four (Table 3), run by --algo all

    def run(self, evaluator, rng):
        """Run DE for the generations the budget allows; returns the stop message."""
        variables = evaluator.lower.size
        multiplier = max(1, -(-self.population // variables))  # scipy's popsize
        size = multiplier * variables
        generations = evaluator.remaining // size - 1
        if generations < 1:
            raise RideError(f"de: a budget of {evaluator.remaining} evaluations allows no "
                            f"generation after the first of {size} designs")

        def penalised(x):
            objective, violation = evaluator(x.T)
            return objective + self.penalty * violation

        from scipy import optimize  # here: the config imports this module for its defaults

        outcome = optimize.differential_evolution(
            penalised, list(zip(evaluator.lower, evaluator.upper, strict=True)),
            maxiter=generations, popsize=multiplier, tol=0.0, atol=0.0, mutation=self.mutation,
            recombination=self.recombination, rng=np.random.default_rng(rng.integers(2**63)),
            polish=False, vectorized=True, updating="deferred",
            callback=lambda *_: evaluator.iteration_done())
        return f"scipy.optimize.differential_evolution: {outcome.message}"
