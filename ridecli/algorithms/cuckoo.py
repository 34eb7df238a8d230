"""Cuckoo search with Mantegna Levy flights, eqs. (10)-(12) (Yang & Deb 2009).

Each generation:

1. every nest lays an egg by a Levy flight, eq. (10):
   ``x' = x + alpha * s * (x - x_best) * N(0, 1)``, the step ``s = u / |v|^(1/lambda)``
   drawn by Mantegna's algorithm, eqs. (11)-(12), with ``u ~ N(0, sigma_u^2)``,
   ``v ~ N(0, 1)``,
   ``sigma_u = [Gamma(1 + lambda) sin(pi lambda / 2) /
   (Gamma((1 + lambda) / 2) lambda 2^((lambda - 1) / 2))]^(1/lambda)``;
   the egg replaces its nest if it is better (Deb's rules);
2. discovery: each component of each nest is discovered with probability ``pa`` and moved by
   a biased random walk ``r (x_j - x_k)`` (``j, k`` random nests, ``r ~ U(0, 1)``), as in
   Yang's reference code; a changed nest is kept if better.

Only changed nests are evaluated. Positions are clipped to the bounds.

Step scale: Yang's code uses alpha = 0.01. With 2000 evaluations that leaves Sphere (5-D,
bounds +-5) at 0.1-0.7 and Rastrigin (2-D) at 0.1-1.3 over five seeds; alpha = 1 reaches
2e-4 to 3e-3 on Sphere and below 3e-4 on Rastrigin (measured; ``tests/unit/test_optimisers.py``
checks the default), so 1 is our default. The step is relative to the distance from the best
nest either way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.algorithms.base import deb_order, keep_better, uniform


def mantegna_sigma(exponent):
    """sigma_u of Mantegna's algorithm for Levy exponent lambda, eq. (12)."""
    from scipy.special import gamma  # here: the config imports this module for its defaults

    numerator = gamma(1 + exponent) * np.sin(np.pi * exponent / 2)
    denominator = gamma((1 + exponent) / 2) * exponent * 2 ** ((exponent - 1) / 2)
    return (numerator / denominator) ** (1 / exponent)


def levy_steps(rng, shape, exponent):
    """Levy-stable steps by Mantegna's algorithm, eq. (11)."""
    u = rng.normal(0.0, mantegna_sigma(exponent), shape)
    v = rng.normal(0.0, 1.0, shape)
    return u / np.abs(v) ** (1 / exponent)


@dataclass(frozen=True)
class CuckooSearch:
    """Cuckoo search.

    Parameters
    ----------
    nests : int
    discovery : float
        pa, probability that a nest is discovered and abandoned in a generation.
    step_scale : float
        alpha of eq. (10), relative to the distance to the best nest (Yang: 0.01; see above).
    levy_exponent : float
        lambda of eqs. (11)-(12).
    """

    nests: int = 25
    discovery: float = 0.25
    step_scale: float = 1.0
    levy_exponent: float = 1.5

    name = "cs"  #: its command-line name
    label = "CS"  #: how tables name it (the paper's abbreviation)
    seed_index = 0  #: its seed is the child [seed, seed_index]; never renumber
    in_paper = True  #: one of the paper's four (Table 3), run by --algo all

    def run(self, evaluator, rng):
        """Iterate until the budget is spent; returns the stop message."""
        lower, upper = evaluator.lower, evaluator.upper
        count = min(self.nests, evaluator.remaining)
        nests = uniform(rng, count, lower, upper)
        objective, violation = evaluator(nests)
        evaluator.iteration_done()
        while evaluator.remaining > 0:
            best = nests[deb_order(objective, violation)[0]]
            steps = levy_steps(rng, nests.shape, self.levy_exponent)
            eggs = nests + self.step_scale * steps * (nests - best) * rng.normal(size=nests.shape)
            keep_better(evaluator, nests, objective, violation, np.clip(eggs, lower, upper),
                        np.arange(count))
            discovered = rng.random(nests.shape) < self.discovery
            walk = rng.random(nests.shape) * (nests[rng.permutation(count)]
                                              - nests[rng.permutation(count)])
            keep_better(evaluator, nests, objective, violation,
                        np.clip(nests + walk * discovered, lower, upper),
                        np.flatnonzero(discovered.any(axis=1)))
            evaluator.iteration_done()
        return "evaluation budget used"
