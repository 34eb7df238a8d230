"""ride pareto's machinery against known fronts: pymoo's ZDT1 and DTLZ2 through the driver
(ridecli.algorithms.pareto.search), and the quarter car with linear damping by the frequency
method against a brute-force grid of its exact stationary response computed here."""

import numpy as np
import pytest
from pymoo.problems import get_problem
from quarter_car_exact import exact_objectives

from ridecli import studies
from ridecli.algorithms import pareto as moo
from ridecli.studies import pareto as study
from tests.conftest import CONFIGS


class Benchmark:
    """A pymoo test problem in the driver's problem protocol (no constraints)."""

    def __init__(self, name):
        self.problem = get_problem(name)
        self.lower, self.upper = self.problem.xl, self.problem.xu

    def evaluate(self, designs):
        return (self.problem.evaluate(designs, return_values_of=["F"]),
                np.empty((len(designs), 0)))


@pytest.mark.slow
def test_zdt1_front_against_its_known_front():
    """ZDT1's front f2 = 1 - sqrt(f1): its exact hypervolume to (1.1, 1.1) is
    0.1 + 2/3 + 0.11 (the integral of 1.1 - f2 over f1 in [0, 1], plus the strip f1 in
    [1, 1.1]); pymoo's sampled pareto_front() gives 99.4 % of it."""
    run = moo.search(Benchmark("zdt1"), 2, 0, 15000, seed=1, population=60)
    assert len(run.X) == 15000 and run.algorithm == "nsga2"  # the budget exactly
    front = run.F[moo.nondominated(run.F)]
    reference = np.array([1.1, 1.1])
    exact = 0.1 + 2 / 3 + 0.11
    known = moo.hypervolume(get_problem("zdt1").pareto_front(), reference)
    found = moo.hypervolume(front, reference)
    # NSGA-II at 250 generations of 60 reaches 99.5 % of the exact value (seeds 1, 2); 1 % is
    # the tolerance; no finite set can exceed the exact front's hypervolume
    assert 0.99 * exact < found <= exact
    assert found == pytest.approx(known, rel=0.01)


@pytest.mark.slow
def test_dtlz2_front_against_the_sphere():
    """DTLZ2 (3 objectives, NSGA-III): the front is the positive octant of the unit sphere, so
    the hypervolume to (1.1, 1.1, 1.1) is 1.1^3 - pi/6 exactly."""
    run = moo.search(Benchmark("dtlz2"), 3, 0, 10000, seed=1, population=92)
    assert len(run.X) == 10000 and run.algorithm == "nsga3"
    front = run.F[moo.nondominated(run.F)]
    exact = 1.1**3 - np.pi / 6
    found = moo.hypervolume(front, np.full(3, 1.1))
    # a finite front of a curved surface misses the hollows between its points: NSGA-III's 91
    # reference directions with its archive reach 97.2 % at 10000 evaluations (seeds 1, 2);
    # 96 % leaves a margin for pymoo's versions, and nothing may exceed the exact value
    assert 0.96 * exact < found <= exact
    # every point lies on the sphere once converged: the median radius within 1 %
    assert np.median(np.linalg.norm(front, axis=1)) == pytest.approx(1.0, rel=0.01)


def test_same_seed_same_run_and_exact_budget():
    a = moo.search(Benchmark("zdt1"), 2, 0, 130, seed=3, population=20)
    b = moo.search(Benchmark("zdt1"), 2, 0, 130, seed=3, population=20)
    assert a.generations == [20, 40, 60, 80, 100, 120, 130]  # the last generation cut to 10
    assert np.array_equal(a.X, b.X) and np.array_equal(a.F, b.F)


def test_replay_reproduces_the_uninterrupted_run():
    whole = moo.search(Benchmark("zdt1"), 2, 0, 100, seed=4, population=20)
    part = moo.ParetoRun(whole.X[:60], whole.F[:60], whole.G[:60])
    counted = []

    class Counting(Benchmark):
        def evaluate(self, designs):
            counted.append(len(designs))
            return super().evaluate(designs)

    resumed = moo.search(Counting("zdt1"), 2, 0, 100, seed=4, population=20, replay=part)
    assert sum(counted) == 40  # only what the journal did not hold
    assert np.array_equal(resumed.X, whole.X) and np.array_equal(resumed.F, whole.F)


@pytest.mark.slow
def test_quarter_car_front_against_a_brute_force_grid():
    setup = studies.load_setup(CONFIGS / "quarter-car.yaml", sections=(
        "vehicle", "road", "run", "pareto"), pareto=CONFIGS / "pareto-quarter-car.yaml")
    result = study.pareto(setup)
    speed = 60 / 3.6
    # the closed form reproduces ride's values at the original design (ks 205 kN/m, 6 kN s/m)
    aw, dtl = exact_objectives([205000.0], [6000.0], speed)
    # ride's adaptive quadrature against the 8001-point grids: 1e-4 covers both
    assert result.original["aw_seat"] == pytest.approx(aw[0], rel=1e-4)
    assert result.original["dtl_front"] == pytest.approx(dtl[0], rel=1e-4)
    stiffness, damping = np.meshgrid(np.linspace(1e5, 4e5, 16), np.linspace(1e3, 12e3, 221))
    aw, dtl = np.concatenate([exact_objectives(k, c, speed) for k, c in
                              zip(stiffness, damping, strict=True)], axis=1)
    grid = np.column_stack([aw, dtl])
    grid = grid[moo.nondominated(grid)]
    front = np.array([[row["aw_seat"], row["dtl_front"]] for row in result.rows])
    ideal, nadir = grid.min(axis=0), grid.max(axis=0)
    reference = np.full(2, 1.1)
    found = moo.hypervolume((front - ideal) / (nadir - ideal), reference)
    brute = moo.hypervolume((grid - ideal) / (nadir - ideal), reference)
    print(f"quarter car hypervolume ratio {found / brute:.5f}")
    # within 1 %, the tolerance. The front runs along the lowest stiffness, so the
    # grid's 50 N s/m damping steps set its resolution: NSGA-II's front is 0.37 % above the
    # grid's (a 61-point stiffness axis moves the ratio by 5e-5, 111 damping points by 0.23 %)
    assert found / brute == pytest.approx(1.0, abs=0.01)
