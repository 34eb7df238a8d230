"""Optimisation algorithms: pure numerics on arrays, knowing nothing of vehicles.

Each algorithm is one module with a class carrying its metadata once (``name``, ``label``,
``seed_index``, ``in_paper``; its parameters' defaults are the dataclass fields) and
``run(evaluator, rng)``; :func:`ridecli.algorithms.base.minimize` runs one on a problem with a
budget. A new algorithm is one module plus one line in :data:`ALGORITHMS`.
"""

from ridecli.algorithms.cuckoo import CuckooSearch
from ridecli.algorithms.differential import DifferentialEvolution
from ridecli.algorithms.direct import Direct
from ridecli.algorithms.genetic import GeneticAlgorithm
from ridecli.algorithms.swarm import ParticleSwarm

#: Algorithm classes by their command-line name, in the order tables list them.
ALGORITHMS = {algorithm.name: algorithm for algorithm in (
    CuckooSearch, Direct, GeneticAlgorithm, ParticleSwarm, DifferentialEvolution)}

#: The paper's four algorithms (Table 3), what ``--algo all`` runs.
PAPER_ALGORITHMS = tuple(name for name, algorithm in ALGORITHMS.items() if algorithm.in_paper)
