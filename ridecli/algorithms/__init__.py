"""Optimisation algorithms: pure numerics on arrays, knowing nothing of vehicles.

Each algorithm is one module with a class carrying its metadata once (``name``, ``label``,
``seed_index``, ``in_paper``; its parameters' defaults are the dataclass fields) and
``run(evaluator, rng)``; :func:`ridecli.algorithms.base.minimize` runs one on a problem with a
budget. A new algorithm is one module plus one line in :data:`ALGORITHMS`.
"""

from ridecli.algorithms.cmaes import CovarianceMatrixAdaptation
from ridecli.algorithms.cuckoo import CuckooSearch
from ridecli.algorithms.differential import DifferentialEvolution
from ridecli.algorithms.direct import Direct
from ridecli.algorithms.genetic import GeneticAlgorithm
from ridecli.algorithms.swarm import ParticleSwarm

#: Algorithm classes by their command-line name, in the order tables list them.
ALGORITHMS = {algorithm.name: algorithm for algorithm in (
    CuckooSearch, Direct, GeneticAlgorithm, ParticleSwarm, DifferentialEvolution,
    CovarianceMatrixAdaptation)}

#: The paper's four algorithms (Table 3), what ``--algo all`` runs.
PAPER_ALGORITHMS = tuple(name for name, algorithm in ALGORITHMS.items() if algorithm.in_paper)


def algorithm_names(algo):
    """The algorithms ``algo`` asks for: ``all`` (the paper's four), a name, a comma list or a
    sequence of names, each once in the order given (``pso,pso`` runs PSO once).

    Raises
    ------
    ValueError
        An unknown name, or none; the message lists the choices.
    """
    if isinstance(algo, str):
        algo = algo.split(",")
    if not isinstance(algo, list | tuple) or not all(isinstance(a, str) for a in algo):
        raise ValueError(f"expected 'all', a name or a comma list of names, got {algo!r:.40}")
    names = list(dict.fromkeys(name.strip() for name in algo))
    if names == ["all"]:
        return list(PAPER_ALGORITHMS)
    unknown = [name for name in names if name not in ALGORITHMS]
    if unknown or not names or names == [""]:
        raise ValueError(f"unknown algorithm {', '.join(map(repr, unknown)) or repr(algo)}; "
                         f"choose from {', '.join(ALGORITHMS)} or all")
    return names
