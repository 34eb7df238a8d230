"""DE with Deb's rules and CMA-ES on constrained problems of CEC 2006 (issue 11).

Source of the known answers: Liang et al., "Problem definitions and evaluation criteria for the
CEC 2006 special session on constrained real-parameter optimization" (2006), g06 and g10, coded
here from its definitions (not from the code under test or a library): g06's optimum
f(14.095, 0.84296) = -6961.81387558 lies where two circle constraints cross, in a feasible
region 0.0066 % of the box; g10's f = 7049.24802052867 with six linear and nonlinear
constraints and bounds spanning four decades.
"""

import numpy as np
import pytest
from test_optimisers import Interrupting

from ridecli.algorithms import ALGORITHMS
from ridecli.algorithms.base import Journal, deb_order, minimize
from ridecli.algorithms.cmaes import deb_fitness


class Cec2006:
    """A CEC 2006 problem: bounds, objective, constraints ``g <= 0``, evaluation count."""

    def __init__(self, lower, upper, objective, constraints):
        self.lower, self.upper = np.array(lower, float), np.array(upper, float)
        self.objective, self.constraints = objective, constraints
        self.calls = 0

    def evaluate(self, x):
        self.calls += len(x)
        return self.objective(x), self.constraints(x)


def g06():
    return Cec2006([13, 0], [100, 100],
                   lambda x: (x[:, 0] - 10) ** 3 + (x[:, 1] - 20) ** 3,
                   lambda x: np.column_stack([
                       -(x[:, 0] - 5) ** 2 - (x[:, 1] - 5) ** 2 + 100,
                       (x[:, 0] - 6) ** 2 + (x[:, 1] - 5) ** 2 - 82.81]))


def g10():
    def constraints(x):
        x1, x2, x3, x4, x5, x6, x7, x8 = x.T
        return np.column_stack([
            -1 + 0.0025 * (x4 + x6), -1 + 0.0025 * (x5 + x7 - x4), -1 + 0.01 * (x8 - x5),
            -x1 * x6 + 833.33252 * x4 + 100 * x1 - 83333.333,
            -x2 * x7 + 1250 * x5 + x2 * x4 - 1250 * x4,
            -x3 * x8 + 1250000 + x3 * x5 - 2500 * x5])
    return Cec2006([100, 1000, 1000] + [10] * 5, [10000] * 3 + [1000] * 5,
                   lambda x: x[:, 0] + x[:, 1] + x[:, 2], constraints)


G06, G10 = -6961.81387558, 7049.24802052867


@pytest.mark.slow
@pytest.mark.parametrize("name", ["de", "cmaes"])
def test_g06_optimum_within_the_budget(name):
    """Worst of 3 seeds at 2000 evaluations: DE 2.0e-3, CMA-ES 1e-8 above the optimum;
    tolerance 1e-5 relative (0.07), 30x DE's worst and far below the static-penalty DE's
    shortfall (170-1350)."""
    for seed in range(3):
        problem = g06()
        result = minimize(problem, ALGORITHMS[name](), 2000, seed)
        assert result.feasible and problem.calls == result.nfev == 2000
        assert G06 - 1e-6 <= result.fun <= G06 * (1 - 1e-5), (seed, result.fun)


def test_deb_rules_beat_the_static_penalty_on_g06():
    for seed in range(3):
        deb = minimize(g06(), ALGORITHMS["de"](), 2000, seed)
        penalty = minimize(g06(), ALGORITHMS["de"](constraints="penalty"), 2000, seed)
        assert deb.fun < penalty.fun - 100, seed  # the penalty's shortfall: 166-1350


@pytest.mark.slow
def test_cmaes_reaches_the_g10_optimum():
    """Seeds 0, 1 and 2 at 10 000 evaluations end 0.13, 0.04 and 0.88 above the optimum
    (seed 0 here, to keep the suite fast); 0.1 % relative (7.0) is the benchmark's success
    threshold."""
    result = minimize(g10(), ALGORITHMS["cmaes"](), 10_000, 0)
    assert result.feasible and G10 - 1e-6 <= result.fun <= G10 * 1.001, result.fun


def test_de_finds_g10_feasible_where_the_static_penalty_does_not():
    """The issue's finding: penalty 1000 x violation ends infeasible on g10 (seen at 20 000
    evaluations for seeds 0-2); Deb's rules are feasible and near the optimum (seeds 0-2 at
    20 000: 1.8-3.6 % above; 5 % leaves room, while the penalty's designs are 35 %+ off)."""
    deb = minimize(g10(), ALGORITHMS["de"](), 20_000, 0)
    assert deb.feasible and G10 <= deb.fun <= G10 * 1.05
    assert not minimize(g10(), ALGORITHMS["de"](constraints="penalty"), 5000, 0).feasible


@pytest.mark.parametrize("name", ["de", "cmaes"])
def test_resume_on_a_constrained_problem_gives_the_same_bits(name):
    """Mostly infeasible trials on g06: DE's served objectives and CMA-ES's Deb fitness must
    replay exactly from the journal."""
    reference = minimize(g06(), ALGORITHMS[name](), 600, 5)
    saved = []
    with pytest.raises(KeyboardInterrupt):
        minimize(g06(), ALGORITHMS[name](), 600, 5, executor=Interrupting(7),
                 on_iteration=lambda evaluator: saved.append(
                     Journal.from_arrays(evaluator.journal.arrays())))
    problem = g06()
    resumed = minimize(problem, ALGORITHMS[name](), 600, 5, replay=saved[-1])
    assert resumed.x.tobytes() == reference.x.tobytes() and resumed.fun == reference.fun
    assert resumed.history == reference.history
    assert problem.calls == reference.nfev - sum(len(batch) for batch in saved[-1].designs)


def test_deb_fitness_orders_as_debs_rules():
    """Against base.deb_order on random generations with feasible, infeasible and failed
    designs (objective and violation ``+inf``, as the suspension problem reports them; other
    ties have probability 0)."""
    rng = np.random.default_rng(0)
    for _ in range(200):
        objectives = rng.normal(size=12) * 10
        violations = np.where(rng.random(12) < 0.5, 0.0, rng.random(12))
        failed = rng.random(12) < 0.1
        objectives[failed], violations[failed] = np.inf, np.inf
        fitness = deb_fitness(objectives, violations)
        expected = deb_order(objectives, violations)
        assert np.argsort(fitness, kind="stable").tolist() == expected.tolist()


@pytest.mark.parametrize("name", ["de", "cmaes"])
def test_numpys_global_random_state_is_left_alone(name):
    """Every draw comes from the run's seeded Generator (cma's ``randn`` option): numpy's
    legacy global state is the same before and after a run."""
    # the legacy state is what this test watches, so it reads it (NPY002 on purpose)
    _, key, position, *_ = np.random.get_state()  # noqa: NPY002
    minimize(g06(), ALGORITHMS[name](), 300, 0)
    _, key_after, position_after, *_ = np.random.get_state()  # noqa: NPY002
    assert np.array_equal(key_after, key) and position_after == position


def test_the_static_penalty_is_the_earlier_de_bit_for_bit():
    """``constraints="penalty"`` with the earlier population of 40 is the DE of commit
    b8e16a6: its result on the constrained quadratic of test_optimisers, recorded from that
    commit (float.hex of x and fun)."""
    from test_optimisers import constrained

    result = minimize(constrained(), ALGORITHMS["de"](population=40, constraints="penalty"),
                      800, 3)
    assert [value.hex() for value in result.x] == ["0x1.f6c349a4c4aa0p-2",
                                                   "0x1.820c4407f2f7dp+0"]
    assert result.fun.hex() == "0x1.0098e0d1e9d3ep-1" and result.nfev == 800
