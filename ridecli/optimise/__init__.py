"""Optimisation algorithms: pure numerics on arrays, knowing nothing of vehicles.

Each algorithm is one module with a class exposing ``name`` and ``run(evaluator, rng)``;
:func:`ridecli.optimise.base.minimize` runs one on a problem with a budget.
"""

from ridecli.optimise.cuckoo import CuckooSearch
from ridecli.optimise.differential import DifferentialEvolution
from ridecli.optimise.direct import Direct
from ridecli.optimise.genetic import GeneticAlgorithm
from ridecli.optimise.swarm import ParticleSwarm

#: Algorithm classes by their command-line name; ``all`` runs the paper's four, in this order.
ALGORITHMS = {
    "cs": CuckooSearch,
    "direct": Direct,
    "ga": GeneticAlgorithm,
    "pso": ParticleSwarm,
    "de": DifferentialEvolution,
}

#: The paper's four algorithms (Table 3).
PAPER_ALGORITHMS = ("cs", "direct", "ga", "pso")
