"""A spawned lane of ``concurrent.run``, and a worker of ``--workers``' process pool, starts
with Ctrl-C and SIGTERM blocked (ridecli/algorithms/executors.py, ``signals_held``): Ctrl-C at
a terminal reaches the whole
process group, and ``ride optimise --algo all --out DIR`` interrupted 0.8 s after its start
printed, besides its one line, 27 lines of the lane's interpreter stopped in its imports
("Fatal Python error: init_import_site", review of issue 13's session). Source: the kernel's
record of each process's blocked signals (/proc/PID/status, SigBlk), before and after."""

import multiprocessing
import signal
from pathlib import Path

import numpy as np
import pytest

from ridecli import studies
from ridecli.algorithms import ALGORITHMS, concurrent, executors
from ridecli.studies import optimisation


def _blocked(pid):
    """The signals process ``pid`` blocks (its threads' common SigBlk mask)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigBlk:"):
            mask = int(line.split()[1], 16)
            return {number for number in range(1, 65) if mask >> (number - 1) & 1}
    raise AssertionError(f"no SigBlk in /proc/{pid}/status")


@pytest.mark.slow
def test_spawned_lanes_start_with_ctrl_c_and_sigterm_blocked():
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    problem = optimisation.build_problem(setup)
    jobs = [concurrent.Job(name, optimisation.make_algorithm(name, setup.optimise.algorithms),
                           40, np.random.SeedSequence([0, ALGORITHMS[name].seed_index]))
            for name in ("pso", "ga")]
    earlier = set(multiprocessing.active_children())  # another test's lanes may be ending
    masks = []

    def before():  # the lane is spawned by now, its interpreter starting (~0.5 s)
        masks.extend(_blocked(lane.pid)
                     for lane in set(multiprocessing.active_children()) - earlier)

    here = _blocked("self")
    concurrent.run(problem, jobs, 2, before=before)
    assert len(masks) == 1 and {signal.SIGINT, signal.SIGTERM} <= masks[0], masks
    assert _blocked("self") == here  # this process's mask as it was


@pytest.mark.slow
def test_a_process_pools_workers_start_with_ctrl_c_and_sigterm_blocked():
    """The pool spawns its workers as the first batch's chunks are submitted; they keep the
    mask they started with (their initializer then ignores both signals)."""
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    problem = optimisation.build_problem(setup)
    here = _blocked("self")
    pool = executors.ProcessExecutor(problem, 2)
    try:
        designs = np.stack([problem.lower, problem.upper])  # one chunk for each worker
        pool.evaluate(problem, designs)
        masks = [_blocked(worker.pid) for worker in pool.pool._processes.values()]
    finally:
        pool.close()
    assert len(masks) == 2 and all({signal.SIGINT, signal.SIGTERM} <= mask for mask in masks)
    assert _blocked("self") == here
