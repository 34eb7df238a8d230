"""Algorithms side by side (ridecli/algorithms/concurrent.py, issue 13): the lanes are filled
longest first, and a run in a spawned lane gives the serial run's result to the bit, its
progress messages included, since each run has its own seed and evaluator."""

import numpy as np
import pytest

from ridecli import studies
from ridecli.algorithms import ALGORITHMS, PAPER_ALGORITHMS, concurrent
from ridecli.algorithms.base import CheckpointError, Journal
from ridecli.studies import optimisation

BUDGET = 60  # a few iterations of each algorithm: statlin evaluations of ~1 ms


@pytest.fixture(scope="module")
def setup():
    return studies.load_setup(sections=("vehicle", "road", "run", "optimise"))


@pytest.fixture(scope="module")
def problem(setup):
    return optimisation.build_problem(setup)


def _jobs(setup, names=PAPER_ALGORITHMS):
    return [concurrent.Job(name, optimisation.make_algorithm(name, setup.optimise.algorithms),
                           BUDGET, np.random.SeedSequence([0, ALGORITHMS[name].seed_index]))
            for name in names]


def test_lanes_take_the_longest_run_first(setup):
    jobs = _jobs(setup)  # cs, direct, ga, pso; DIRECT costs 2.2 batched algorithms' budgets
    assert concurrent.lanes(jobs, 1) == [[0, 1, 2, 3]]  # one lane: the order given
    # by hand: DIRECT (2.2) to lane 0, then cs, ga, pso (1 each) to the less loaded lane 1
    assert concurrent.lanes(jobs, 2) == [[1], [0, 2, 3]]
    # three lanes: DIRECT, then cs to lane 1, ga to lane 2, pso to lane 1 (ties: lowest)
    assert concurrent.lanes(jobs, 3) == [[1], [0, 3], [2]]


def _recorder():
    seen = {}

    def progress(name, nfev, budget, best, best_feasible):
        seen.setdefault(name, []).append((nfev, budget, best, best_feasible))

    return seen, progress


def _bits(value):
    return np.ascontiguousarray(value, dtype=float).tobytes()


@pytest.mark.slow
def test_side_by_side_runs_equal_the_serial_runs(setup, problem):
    serial_seen, serial_progress = _recorder()
    serial = concurrent.run(problem, _jobs(setup), 1, progress=serial_progress)
    seen, progress = _recorder()
    side = concurrent.run(problem, _jobs(setup), 2, progress=progress)
    assert list(side) == list(PAPER_ALGORITHMS)  # the order of the jobs, not of the lanes
    for name in PAPER_ALGORITHMS:
        one, other = serial[name], side[name]
        assert _bits(one.x) == _bits(other.x), name
        assert (_bits([one.fun, one.violation]) == _bits([other.fun, other.violation])), name
        assert (one.nfev, one.nit, one.message) == (other.nfev, other.nit, other.message)
        assert _bits([list(entry.values()) for entry in one.history]) == _bits(
            [list(entry.values()) for entry in other.history]), name
        # every iteration's message reached this process, in order (NaN-safe by bits)
        assert _bits(serial_seen[name]) == _bits(seen[name]), name
        assert seen[name][-1][0] == BUDGET


def test_an_error_in_a_spawned_lane_names_its_run(setup, problem):
    jobs = _jobs(setup, ["pso", "ga"])  # equal costs: pso in this process, ga spawned
    bogus = Journal([np.zeros((3, problem.lower.size))], [np.zeros(3)], [np.zeros((3, 1))])
    jobs[1].replay, jobs[1].where = bogus, "ga.npz"
    with pytest.raises(CheckpointError, match=r"^ga\.npz: the checkpoint does not match"):
        concurrent.run(problem, jobs, 2)
