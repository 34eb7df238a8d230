"""DIRECT's rectangles predicted from its requests, and the evaluator's prefetch (issue 13).

The source of truth is scipy's DIRECT itself: the designs it requests, in order, on analytic
functions. Each prediction must be the requests that follow, to the bit, and a run with the
prefetch must give the journal of the plain run (DIRECT's calls, one design each, with no
prefetch: the code before the prefetch, written out here).
"""

import numpy as np
import pytest
from scipy import optimize

from ridecli.algorithms.base import BudgetExhausted, Evaluator, Journal
from ridecli.algorithms.direct import Direct
from ridecli.algorithms.direct_points import DirectPoints

# bounds of unequal widths and offsets, so that the unit-cube scaling is exercised
LOWER = np.array([1.0e3, 2.0e4, 0.1, 5.0, 300.0, 7.0e5, 0.3])
UPPER = LOWER * np.array([3.0, 7.0, 11.0, 2.0, 5.0, 1.5, 9.0])


def _smooth(unit):
    return float(np.sum((unit - 0.3) ** 2 * np.arange(1, unit.size + 1)) + np.sin(7 * unit).sum())


def _plateaus(unit):
    """Piecewise constant: many equal values, so DIRDivide's ties decide the side lengths."""
    return float(np.floor(4 * unit).sum())


def _undefined_beyond(unit):
    """NaN on part of the box: DIRDivide's MIN and its list's comparisons meet NaN."""
    return float("nan") if unit[0] > 0.7 else float(np.sum((unit - 0.6) ** 2))


def _follow(function, budget, locally_biased):
    """Run scipy's DIRECT on ``function`` of the unit coordinates with a tracker beside it;
    returns the requests, the predicted batches with the request index of their first
    design, and the tracker."""
    points = DirectPoints(LOWER, UPPER)
    requests, batches = [], []

    def wrapped(x):
        batch = points.request(x)
        if batch is not None:
            batches.append((len(requests), batch))
        requests.append(np.array(x, dtype=float))
        value = function((x - LOWER) / (UPPER - LOWER))
        points.record(value)
        return value

    optimize.direct(wrapped, list(zip(LOWER, UPPER, strict=True)), maxfun=budget,
                    maxiter=10**6, locally_biased=locally_biased, eps=1e-4, vol_tol=0.0,
                    len_tol=0.0)
    return requests, batches, points


@pytest.mark.parametrize("function", [_smooth, _plateaus, _undefined_beyond])
@pytest.mark.parametrize("locally_biased", [True, False])
def test_every_rectangle_is_predicted_to_the_bit(function, locally_biased):
    requests, batches, points = _follow(function, 600, locally_biased)
    assert not points.lost
    for start, batch in batches:  # each batch is the requests that follow, bit for bit
        following = np.array(requests[start:start + len(batch)])
        assert following.tobytes() == batch[: len(following)].tobytes()
    # every request but DIRECT's first point (the centre, alone) is in a predicted batch, and
    # every one but each batch's first was known before it was asked for
    assert sum(len(batch) for _, batch in batches) >= len(requests) - 1
    assert points.predicted == len(requests) - 1 - len(batches)
    assert points.predicted > len(requests) // 2  # rectangles of 2 or more points


class _Counting:
    """A problem of the unit coordinates, counting its batches."""

    def __init__(self, function):
        self.function, self.lower, self.upper = function, LOWER, UPPER
        self.batches = []

    def evaluate(self, designs):
        self.batches.append(len(designs))
        units = (designs - LOWER) / (UPPER - LOWER)
        objectives = np.array([self.function(unit) for unit in units])
        return objectives, (units[:, :1] - 0.8)  # one constraint: x1 <= 0.8 of its range


def _plain_direct(evaluator):
    """DIRECT without the prefetch: its ``run`` before the prefetch."""
    algorithm = Direct()
    def penalised(x):
        objective, violation = evaluator(x[None, :])
        return float(objective[0] + algorithm.penalty * violation[0])

    optimize.direct(penalised, list(zip(evaluator.lower, evaluator.upper, strict=True)),
                    maxfun=evaluator.budget + 1, maxiter=10**6, locally_biased=True,
                    eps=algorithm.eps, vol_tol=0.0, len_tol=0.0,
                    callback=lambda _: evaluator.iteration_done())


def _run(runner, problem, budget, replay=None):
    evaluator = Evaluator(problem, budget, replay=replay)
    try:
        runner(evaluator)
    except BudgetExhausted:
        pass
    return evaluator


def _same_journal(a, b):
    first, second = a.journal.arrays(), b.journal.arrays()
    return all(first[key].tobytes() == second[key].tobytes()
               for key in ("sizes", "designs", "objectives", "constraints"))


@pytest.mark.parametrize("function", [_smooth, _plateaus])
def test_the_prefetch_keeps_every_call_count_and_value(function):
    budget = 301  # ends inside a rectangle: the prefetch must stop at the budget
    plain_problem, batched_problem = _Counting(function), _Counting(function)
    plain = _run(_plain_direct, plain_problem, budget)
    batched = _run(lambda evaluator: Direct().run(evaluator, None), batched_problem, budget)
    assert _same_journal(plain, batched)
    assert batched.nfev == plain.nfev == budget
    assert batched.nit == plain.nit
    assert batched.best[0].tobytes() == plain.best[0].tobytes()
    assert sum(batched_problem.batches) == budget  # nothing evaluated beyond the budget
    assert max(batched_problem.batches) > 1  # and the batches are real
    assert len(batched_problem.batches) < budget // 2


def test_a_resumed_run_serves_its_journal_then_prefetches():
    budget = 200
    full = _run(lambda evaluator: Direct().run(evaluator, None), _Counting(_smooth), budget)
    arrays = full.journal.arrays()
    cut = 57  # inside a rectangle
    partial = Journal.from_arrays({"sizes": arrays["sizes"][:cut],
                                   "designs": arrays["designs"][:cut],
                                   "objectives": arrays["objectives"][:cut],
                                   "constraints": arrays["constraints"][:cut],
                                   "seconds": arrays["seconds"]})
    problem = _Counting(_smooth)
    resumed = _run(lambda evaluator: Direct().run(evaluator, None), problem, budget,
                   replay=partial)
    assert _same_journal(full, resumed)
    assert sum(problem.batches) == budget - cut  # the replay's designs are not evaluated


def test_unserved_prefetches_are_dropped_and_never_counted():
    problem = _Counting(_smooth)
    evaluator = Evaluator(problem, 10)
    designs = LOWER + np.outer(np.linspace(0.1, 0.9, 4), UPPER - LOWER)
    evaluator.prefetch(designs)
    assert evaluator.nfev == 0 and not evaluator.journal.designs
    evaluator(designs[1])
    evaluator.prefetch(designs[2:])  # drops designs[0], never asked for
    evaluator(designs[0])
    assert problem.batches == [4, 2, 1]
    assert evaluator.nfev == 2
    assert evaluator.journal.arrays()["designs"].tobytes() == designs[[1, 0]].tobytes()


def test_direct_on_the_suspension_problem_is_the_plain_run_to_the_bit():
    """The truck's statlin problem: the designs' values do not depend on their batch."""
    from ridecli import api

    budget = 60
    problem = api.suspension_problem().problem
    batches = []

    class Counted:
        lower, upper = problem.lower, problem.upper

        def evaluate(self, designs):
            batches.append(len(designs))
            return problem.evaluate(designs)

    plain = _run(_plain_direct, problem, budget)
    batched = _run(lambda evaluator: Direct().run(evaluator, None), Counted(), budget)
    assert _same_journal(plain, batched)
    assert batched.nfev == plain.nfev == budget and batched.nit == plain.nit
    assert sum(batches) == budget and len(batches) < budget // 2  # batched, none wasted
