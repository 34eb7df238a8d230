"""Real-coded genetic algorithm (Deb & Agrawal 1995; Deb 2000).

Each generation breeds ``population - elites`` children: parents by binary tournaments under
Deb's feasibility rules, simulated binary crossover (SBX, distribution index ``eta_c``, applied
to a pair with probability ``crossover``, each variable swapped between the children with
probability 1/2), polynomial mutation (index ``eta_m``, each variable with probability
``mutation``, default 1/n_var); children are clipped to the bounds. The ``elites`` best of the
parents (Deb's rules) pass unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.algorithms.base import deb_better, deb_order, uniform


def sbx(rng, first, second, eta):
    """Simulated binary crossover of parent pairs (k, n); two children (k, n) each."""
    u = rng.random(first.shape)
    beta = np.where(u <= 0.5, (2 * u) ** (1 / (eta + 1)),
                    (1 / (2 * (1 - u))) ** (1 / (eta + 1)))
    mean, half = (first + second) / 2, (second - first) / 2
    child_a, child_b = mean - beta * half, mean + beta * half
    swap = rng.random(first.shape) < 0.5
    return np.where(swap, child_b, child_a), np.where(swap, child_a, child_b)


def polynomial_mutation(rng, designs, lower, upper, eta, probability):
    """Polynomial mutation of each variable with ``probability``; returns new designs."""
    u = rng.random(designs.shape)
    delta = np.where(u < 0.5, (2 * u) ** (1 / (eta + 1)) - 1,
                     1 - (2 * (1 - u)) ** (1 / (eta + 1)))
    mutate = rng.random(designs.shape) < probability
    return np.where(mutate, designs + delta * (upper - lower), designs)


@dataclass(frozen=True)
class GeneticAlgorithm:
    """Real-coded GA.

    Parameters
    ----------
    population : int
    crossover : float
        Probability that a parent pair is crossed.
    eta_c, eta_m : float
        Distribution indices of SBX and polynomial mutation.
    mutation : float or None
        Per-variable mutation probability; None: 1 / n_var.
    elites : int
        Best parents kept unchanged.
    """

    population: int = 40
    crossover: float = 0.9
    eta_c: float = 15.0
    eta_m: float = 20.0
    mutation: float | None = None
    elites: int = 2

    name = "ga"  #: its command-line name
    label = "GA"  #: how tables name it (the paper's abbreviation)
    seed_index = 2  #: its seed is the child [seed, seed_index]; never renumber
    in_paper = True  #: one of the paper's four (Table 3), run by --algo all

    def _tournament(self, rng, objective, violation, count):
        """Indices of ``count`` parents, each the winner of a random pair."""
        a = rng.integers(0, objective.size, count)
        b = rng.integers(0, objective.size, count)
        return np.where(deb_better(objective[a], violation[a], objective[b], violation[b]), a, b)

    def run(self, evaluator, rng):
        """Iterate until the budget is spent; returns the stop message."""
        lower, upper = evaluator.lower, evaluator.upper
        probability = self.mutation if self.mutation is not None else 1.0 / lower.size
        size = min(self.population, evaluator.remaining)
        designs = uniform(rng, size, lower, upper)
        objective, violation = evaluator(designs)
        evaluator.iteration_done()
        children_count = size - min(self.elites, size - 1)
        while evaluator.remaining > 0:
            pairs = (children_count + 1) // 2
            first = designs[self._tournament(rng, objective, violation, pairs)]
            second = designs[self._tournament(rng, objective, violation, pairs)]
            child_a, child_b = sbx(rng, first, second, self.eta_c)
            crossed = rng.random(pairs) < self.crossover
            child_a = np.where(crossed[:, None], child_a, first)
            child_b = np.where(crossed[:, None], child_b, second)
            children = np.concatenate([child_a, child_b])[:children_count]
            children = np.clip(polynomial_mutation(rng, children, lower, upper, self.eta_m,
                                                   probability), lower, upper)
            children = children[: evaluator.remaining]
            child_objective, child_violation = evaluator(children)
            elite = deb_order(objective, violation)[: size - len(children)]
            designs = np.concatenate([designs[elite], children])
            objective = np.concatenate([objective[elite], child_objective])
            violation = np.concatenate([violation[elite], child_violation])
            evaluator.iteration_done()
        return "evaluation budget used"
