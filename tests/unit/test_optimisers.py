"""The optimisers on benchmark functions with known optima (issue 4), Deb's rules,
reproducibility, the budget, and exact resumption from a checkpoint journal.

They know nothing of vehicles: the problems here are Sphere, Rastrigin and a constrained
quadratic whose optimum lies on its constraint.
"""

import numpy as np
import pytest

from ridecli.algorithms import ALGORITHMS
from ridecli.algorithms.base import (
    CheckpointError,
    Evaluator,
    Journal,
    SerialExecutor,
    deb_better,
    deb_order,
    minimize,
)

SHIFT = 0.3  # optimum away from the centre of the box, where DIRECT samples first


class Benchmark:
    """A test problem: bounds, objective, constraints ``g <= 0``."""

    def __init__(self, objective, dimension, low, high, constraints=None):
        self.objective, self.constraints = objective, constraints
        self.lower, self.upper = np.full(dimension, low), np.full(dimension, high)
        self.calls = 0

    def evaluate(self, designs):
        self.calls += len(designs)
        g = self.constraints(designs) if self.constraints else np.zeros((len(designs), 0))
        return self.objective(designs), g


def sphere():
    return Benchmark(lambda x: np.sum((x - SHIFT) ** 2, axis=1), 5, -5.0, 5.0)


def rastrigin():
    def value(x):
        y = x - SHIFT
        return 10 * y.shape[1] + np.sum(y**2 - 10 * np.cos(2 * np.pi * y), axis=1)
    return Benchmark(value, 2, -5.12, 5.12)


def constrained():
    """min (x1 - 1)^2 + (x2 - 2)^2 s.t. x1 + x2 <= 2: optimum (0.5, 1.5), f = 0.5 (the
    projection of the unconstrained optimum onto the line)."""
    return Benchmark(lambda x: (x[:, 0] - 1) ** 2 + (x[:, 1] - 2) ** 2, 2, -5.0, 5.0,
                     lambda x: (x[:, 0] + x[:, 1] - 2)[:, None])


# Tolerances at the default budget of 2000 evaluations, over seeds 0-2, from runs of every
# algorithm with its defaults (worst excess seen, the GA's: Sphere 6.4e-3, Rastrigin 1.0e-2,
# constrained 1.5e-2; the others 1e-3 or better): about 3-5 times the worst case, far below any
# wrong basin (Rastrigin's nearest local minimum is 1.0; an unconstrained answer to the
# constrained problem scores 0 and is infeasible).
CASES = [(sphere, 0.0, 0.03), (rastrigin, 0.0, 0.05), (constrained, 0.5, 0.05)]


# CMA-ES is not asked for Rastrigin: it is a local search restarted (IPOP); in 2-D Rastrigin's
# box of ~100 local minima, 2000 evaluations allow 2-3 runs, and seed 0 ends in the neighbour
# minimum 0.995 (4 of 6 seeds find 0). Its global test is CEC 2006 g10
# (tests/unit/test_constrained_optimisers.py).
@pytest.mark.parametrize(("name", "make", "optimum", "tolerance"), [
    (name, *case) for case in CASES for name in sorted(ALGORITHMS)
    if not (name == "cmaes" and case[0] is rastrigin)])
def test_reaches_the_known_optimum(name, make, optimum, tolerance):
    for seed in range(3):
        problem = make()
        result = minimize(problem, ALGORITHMS[name](), 2000, seed)
        assert result.success and result.feasible
        assert optimum - 1e-9 <= result.fun <= optimum + tolerance, (seed, result.fun)
        assert result.nfev == problem.calls <= 2000
        assert result.history[-1]["nfev"] == result.nfev
        assert result.nit == len(result.history)


@pytest.mark.parametrize("name", sorted(ALGORITHMS))
def test_budget_is_spent_and_never_exceeded(name):
    problem = sphere()
    result = minimize(problem, ALGORITHMS[name](), 437, 1)
    assert problem.calls == result.nfev <= 437
    if name != "de":  # de runs whole generations of 20 (16 rounded up): 420 of 437
        assert result.nfev == 437
    best = [entry["best"] for entry in result.history]
    assert all(b >= a for a, b in zip(best[1:], best, strict=False))  # never worsens


@pytest.mark.parametrize("name", sorted(ALGORITHMS))
def test_same_seed_same_result_other_seed_other_path(name):
    first = minimize(rastrigin(), ALGORITHMS[name](), 600, 7)
    second = minimize(rastrigin(), ALGORITHMS[name](), 600, 7)
    assert np.array_equal(first.x, second.x) and first.fun == second.fun
    assert first.history == second.history
    if name != "direct":  # DIRECT is deterministic: the seed does not enter
        assert minimize(rastrigin(), ALGORITHMS[name](), 600, 8).fun != first.fun


def test_deb_rules():
    # feasible beats infeasible whatever the objectives; feasible by objective; else violation
    assert deb_better(10.0, 0.0, -10.0, 0.1)
    assert not deb_better(-10.0, 0.1, 10.0, 0.0)
    assert deb_better(1.0, 0.0, 2.0, 0.0) and deb_better(5.0, 0.1, 1.0, 0.2)
    order = deb_order(np.array([3.0, -1.0, 2.0, 0.0]), np.array([0.0, 0.5, 0.0, 0.2]))
    assert order.tolist() == [2, 0, 3, 1]


def test_never_reports_an_infeasible_design_while_a_feasible_one_was_seen():
    """A problem feasible only in a thin slab far from the unconstrained optimum."""
    problem = Benchmark(lambda x: np.sum(x**2, axis=1), 2, -5.0, 5.0,
                        lambda x: np.abs(x[:, :1] - 4.0) - 0.5)
    for name, algorithm in ALGORITHMS.items():
        result = minimize(problem, algorithm(), 400, 0)
        assert result.feasible, name
        assert 3.5 - 1e-12 <= result.x[0] <= 4.5 + 1e-12


def test_no_feasible_design_is_said():
    problem = Benchmark(lambda x: x[:, 0], 1, 0.0, 1.0, lambda x: np.ones((len(x), 1)))
    result = minimize(problem, ALGORITHMS["pso"](), 100, 0)
    assert not result.success and "no feasible design was seen" in result.message


class Interrupting(SerialExecutor):
    """Raises KeyboardInterrupt at the n-th batch, as Ctrl-C would."""

    def __init__(self, at):
        self.at, self.batches = at, 0

    def evaluate(self, problem, designs):
        self.batches += 1
        if self.batches == self.at:
            raise KeyboardInterrupt
        return problem.evaluate(designs)


@pytest.mark.parametrize("name", sorted(ALGORITHMS))
def test_resume_after_interruption_equals_the_uninterrupted_run(name):
    budget = 500
    reference = minimize(constrained(), ALGORITHMS[name](), budget, 3)
    for at in (2, 5, 9):  # batches: early, middle, late (a population run has 12-20)
        saved = []

        def save(evaluator, saved=saved):  # what a checkpoint file would hold
            saved.append(Journal.from_arrays(evaluator.journal.arrays()))

        with pytest.raises(KeyboardInterrupt):
            minimize(constrained(), ALGORITHMS[name](), budget, 3, executor=Interrupting(at),
                     on_iteration=save)
        checkpoint = saved[-1] if saved else Journal()
        assert sum(len(batch) for batch in checkpoint.designs) < budget
        problem = constrained()
        resumed = minimize(problem, ALGORITHMS[name](), budget, 3, replay=checkpoint)
        assert np.array_equal(resumed.x, reference.x) and resumed.fun == reference.fun
        assert resumed.history == reference.history and resumed.nfev == reference.nfev
        done = sum(len(batch) for batch in checkpoint.designs)
        assert problem.calls == reference.nfev - done  # the journal was not evaluated again


def test_a_checkpoint_of_another_run_is_refused():
    saved = {}
    minimize(sphere(), ALGORITHMS["ga"](), 200, 1,
             on_iteration=lambda evaluator: saved.update(journal=evaluator.journal))
    with pytest.raises(CheckpointError, match="does not match this run"):
        minimize(sphere(), ALGORITHMS["ga"](), 200, 2, replay=saved["journal"])


def test_evaluator_refuses_more_than_the_budget():
    evaluator = Evaluator(sphere(), 3)
    evaluator(np.zeros((3, 5)))
    from ridecli.algorithms.base import BudgetExhausted

    with pytest.raises(BudgetExhausted):
        evaluator(np.zeros((1, 5)))


def test_every_algorithm_carries_distinct_metadata():
    """Name, label and seed index live on the algorithm; the registry and ``--algo all`` are
    derived from them, so two algorithms must never share a seed stream or a label."""
    from ridecli.algorithms import ALGORITHMS, PAPER_ALGORITHMS

    assert all(name == algorithm.name for name, algorithm in ALGORITHMS.items())
    assert len({a.seed_index for a in ALGORITHMS.values()}) == len(ALGORITHMS)
    assert len({a.label for a in ALGORITHMS.values()}) == len(ALGORITHMS)
    assert PAPER_ALGORITHMS == ("cs", "direct", "ga", "pso")  # the paper's Table 3


def test_the_built_in_optimise_config_lists_each_algorithms_own_defaults():
    """The defaults live on the algorithm (its dataclass fields); the config schema and the
    built-in optimise YAML a user reads must state the same values, not a drifting copy."""
    import dataclasses

    import yaml

    from ridecli.algorithms import ALGORITHMS
    from ridecli.config import OptimiseConfig
    from ridecli.config.loading import default_document

    def plain(values):  # tuples as lists, 15 as 15.0: compare as YAML would read them
        return {key: float(value) if isinstance(value, int) and not isinstance(value, bool)
                else value for key, value in yaml.safe_load(yaml.safe_dump(values)).items()}

    listed = default_document("optimise")["algorithms"]
    schema = OptimiseConfig.model_fields["algorithms"].default_factory().model_dump()
    for name, algorithm in ALGORITHMS.items():
        own = plain({field.name: field.default for field in dataclasses.fields(algorithm)})
        assert plain(schema[name]) == own, name
        assert plain(listed[name]) == {key: own[key] for key in listed[name]}, name
