"""A design without a result never counts as feasible in the Pareto search (review of issue 11):
pymoo is told one extra constraint that only such a design violates, so a problem with no
constraints of its own (the quarter car's config keeps none) cannot rank a failure as feasible
nor let its placeholder values into NSGA-III's normalisation."""

import numpy as np
from pymoo.core.problem import Problem

from ridecli.algorithms.pareto import _told


def test_a_failed_design_is_infeasible_even_without_constraints():
    shape = Problem(n_var=2, n_obj=2, n_ieq_constr=1, xl=np.zeros(2), xu=np.ones(2))
    X = np.array([[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]])
    F = np.array([[1.0, 2.0], [np.nan, 3.0], [2.0, 1.0]])  # the second has no result
    population = _told(shape, X, F, np.empty((3, 0)))
    violation = population.get("CV")[:, 0]
    # pymoo's CV is the sum of the positive constraint values: 0 exactly when feasible
    assert violation[0] == 0.0 and violation[2] == 0.0
    assert violation[1] > 0.0
    assert np.array_equal(population.get("F")[[0, 2]], F[[0, 2]])  # results untouched
