"""Stages overlapped across processes (issue 13), against the same work in this process alone:

- ``concurrent.run``'s ``before`` (``ride optimise`` builds its time-domain problem while the
  spawned lanes start and run): an error there stops every lane before this process's jobs
  started;
- ``beside.Shared`` (``ride reproduce``'s sweep, every other speed in the process beside):
  the sweep's result to the bit of the sweep in this process.
"""

import copy
import multiprocessing

import numpy as np
import pytest

from ridecli import studies
from ridecli.algorithms import ALGORITHMS, concurrent
from ridecli.studies import optimisation
from ridecli.studies.beside import Beside, Shared


class Started:
    """An iteration callback that leaves a file for each job it saw start (picklable)."""

    def __init__(self, folder, name):
        self.path = folder / name

    def __call__(self, evaluator):
        self.path.touch()


def _refuse():
    raise ValueError("refused before the optimisers")


@pytest.mark.slow
def test_an_error_before_the_jobs_stops_every_lane_before_this_process_jobs(tmp_path):
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    problem = optimisation.build_problem(setup)
    jobs = [concurrent.Job(name, optimisation.make_algorithm(name, setup.optimise.algorithms),
                           40, np.random.SeedSequence([0, ALGORITHMS[name].seed_index]),
                           on_iteration=Started(tmp_path, name)) for name in ("pso", "ga")]
    earlier = set(multiprocessing.active_children())  # another test's lanes may be ending
    with pytest.raises(ValueError, match="refused before the optimisers"):
        concurrent.run(problem, jobs, 2, before=_refuse)
    # pso, this process's, never started; ga's spawned lane may have run some iterations,
    # and is gone
    assert not (tmp_path / "pso").exists()
    assert set(multiprocessing.active_children()) <= earlier
    order = []
    results = concurrent.run(problem, jobs[:1], 1, before=lambda: order.append("before"))
    assert order == ["before"] and results["pso"].nfev == 40


@pytest.mark.slow
def test_a_sweep_shared_with_the_process_beside_equals_the_sweep_here():
    setup = studies.load_setup(
        run_defaults=studies.SWEEP_DEFAULTS,
        options=[("test", "run", ("duration",), 4.0), ("test", "run", ("transient",), 1.0),
                 ("test", "run", ("speeds",), "40:80:20"),
                 ("test", "run", ("realisations",), 8)])  # 8: numpy's pairwise-sum blocks
    design = copy.deepcopy(setup.documents["vehicle"])
    design["suspension"]["front"]["stiffness"] = 380000.0
    alone = studies.sweep(setup, design)
    beside = Beside(str, [])  # no stage of its own: only the shared speeds
    try:
        shared = studies.sweep(setup, design, executor=Shared(beside, "sweep"))
    finally:
        beside.close()
    assert shared.to_dict() == alone.to_dict()
