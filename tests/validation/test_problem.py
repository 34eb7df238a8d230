"""The suspension optimisation problem (issue 4) against independent evaluations of the same
designs, and the optimisers on the paper's truck.

- The raw eq. (22) objective and eqs. (24)-(26) of the original design against
  `studies.simulate` of that design (its own quadrature and path through the code) and
  against the constraints by hand.
- A design's value does not depend on the rest of its batch, nor on the executor.
- The time-method problem drives the roads `ride simulate` drives with the same seed.
- Every algorithm finds a feasible design better than the original at a small budget.
"""

from dataclasses import replace

import numpy as np
import pytest

from ridecli import studies
from ridecli.algorithms import ALGORITHMS
from ridecli.algorithms.base import minimize
from ridecli.algorithms.executors import ProcessExecutor
from ridecli.studies import optimisation
from ridecli.studies.problem import TERMS


def optimise_setup(*overrides, **run_options):
    return studies.load_setup(overrides=overrides, run_options=run_options,
                            sections=("vehicle", "road", "run", "optimise"))


@pytest.fixture(scope="module")
def problem():
    return optimisation.build_problem(optimise_setup())


def _simulated(speeds, method, **options):
    setup = studies.load_setup(run_options={"speeds": speeds, "method": method, **options})
    return studies.simulate(setup)


def test_raw_objective_and_constraints_of_the_original_match_simulate():
    raw = optimisation.build_problem(optimise_setup("optimise.objective.mode=raw",
                                                    "optimise.objective.speeds=[40, 80]"))
    details = raw.details(raw.original[None])
    document = _simulated("40,80", "statlin")
    expected = np.mean([sum(row[key] * factor for key, factor in TERMS.values())
                        for row in document.rows])
    # simulate places its quadrature panels by the statlin start's damping, the problem by the
    # equivalent model's: both grids are within 1.5e-4 of a 20-times finer one (measured; the
    # benchmark reports 1.4e-4), so they agree within 3e-4
    assert details["objective"][0] == pytest.approx(expected, rel=3e-4)
    by_name = {c.name: c for c in details["constraints"][0]}
    for reference in document.constraints:
        name = reference["constraint"]
        assert by_name[name].value == pytest.approx(reference["value"], rel=3e-4)
    rear = by_name["dtl_rear@80km/h"]
    assert rear.normalised == pytest.approx((rear.value - 1 / 3) / (1 / 3), rel=1e-12)
    ratio = by_name["stiffness_ratio"]  # 410000/1476000 within [0.6, 0.8] * 4000/11188
    assert ratio.normalised == pytest.approx(
        -min(ratio.value - ratio.lower, ratio.upper - ratio.value) / (ratio.upper - ratio.lower))


def test_normalised_objective_is_relative_to_the_original(problem):
    objective, _ = problem.evaluate(problem.original[None])
    assert objective[0] == pytest.approx(5.0, rel=1e-12)  # five terms of weight 1, each 1
    weighted = optimisation.build_problem(optimise_setup("optimise.objective.weights={f1: 3}"))
    assert weighted.evaluate(weighted.original[None])[0][0] == pytest.approx(7.0, rel=1e-12)


@pytest.mark.slow
def test_a_design_value_does_not_depend_on_its_batch_or_executor(problem):
    designs = np.random.default_rng(2).uniform(problem.lower, problem.upper, (7, 8))
    together = problem.evaluate(designs)
    alone = [problem.evaluate(design[None]) for design in designs]
    # alone: a one-system batch takes numpy's 2-D paths, rounding differently (2e-16 seen)
    assert np.allclose(together[0], np.concatenate([a[0] for a in alone]), rtol=1e-13, atol=0)
    assert np.allclose(together[1], np.concatenate([a[1] for a in alone]), rtol=1e-12,
                       atol=1e-15)
    pairs = [problem.evaluate(designs[i:i + 2]) for i in range(0, 6, 2)]
    assert np.array_equal(together[0][:6], np.concatenate([a[0] for a in pairs]))
    pool = ProcessExecutor(problem, 2)
    try:
        pooled = pool.evaluate(problem, designs)
    finally:
        pool.close()
    assert np.array_equal(pooled[0], together[0]) and np.array_equal(pooled[1], together[1])


def test_time_problem_drives_the_roads_of_simulate():
    setup = optimise_setup("optimise.objective.method=time", "optimise.objective.realisations=2",
                           "optimise.objective.speeds=[50]", "optimise.objective.mode=raw",
                           duration=8.0, transient=2.0, seed=4)
    timed = optimisation.build_problem(setup)
    details = timed.details(timed.original[None])
    document = _simulated("50", "time", realisations=2, duration=8.0, transient=2.0, seed=4)
    row = document.rows[0]
    for index, (key, factor) in enumerate(TERMS.values()):
        assert details["terms"][0, 0, index] == row[key] * factor  # same roads: exact


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(ALGORITHMS))
def test_every_algorithm_improves_on_the_original_feasibly(problem, name):
    """At 300 evaluations (the default budget is 2000) each algorithm already returns a
    feasible design below the original's objective of 5."""
    setup = optimise_setup()
    algorithm = optimisation.make_algorithm(name, setup.optimise.algorithms)
    result = minimize(problem, algorithm, 300, 1)
    assert result.feasible and result.fun < 4.5
    assert np.all(result.x >= problem.lower) and np.all(result.x <= problem.upper)


@pytest.mark.slow
def test_the_optimum_lies_at_soft_springs_and_strong_dampers(problem):
    """The paper reports stiffness at the lower bounds and damper parameters near the upper
    bounds for all four algorithms; PSO at the default budget finds the same corner."""
    result = minimize(problem, ALGORITHMS["pso"](), 2000, 0)
    position = (result.x - problem.lower) / (problem.upper - problem.lower)
    assert np.all(position[:2] < 0.05) and np.all(position[2:] > 0.95), position
    corner = np.concatenate([problem.lower[:2], problem.upper[2:]])
    # no design in the box beats the corner by more than the PSO's convergence tolerance
    assert result.fun <= problem.evaluate(corner[None])[0][0] + 1e-3


def test_final_check_uses_independent_roads_of_the_run_seed():
    setup = optimise_setup(duration=8.0, transient=2.0)
    final = optimisation.build_problem(setup, method="time", realisations=3)
    assert final.settings.realisations == 3 and final.profiles.shape[0] == 3
    assert replace(final.settings, method="statlin") != final.settings
