"""When ``ride optimise`` spawns a lane (ridecli/studies/optimisation.py ``lanes``, issue 13):
only where the runs the lane would take are estimated at as much CPU as its start, unless
``optimise.lanes`` says how many; the expected counts are worked out here by hand from the
stated constants and the longest-first plan, not taken from the code's output."""

import os

import pytest
import yaml
from conftest import CONFIGS, ride

from ridecli import studies
from ridecli.algorithms import PAPER_ALGORITHMS, concurrent
from ridecli.studies import optimisation, reproduction


def _lanes(monkeypatch, budget, names, *overrides):
    monkeypatch.setattr(os, "cpu_count", lambda: 2)  # this host's cores, whatever CI has
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"),
                               overrides=overrides)
    problem = optimisation.build_problem(setup)
    jobs = [concurrent.Job(name, optimisation.make_algorithm(name, setup.optimise.algorithms),
                           budget, 0) for name in names]
    return optimisation.lanes(setup, names, jobs, problem)


def test_a_spawned_lane_must_have_the_work_of_its_start(monkeypatch):
    # statlin at one speed: 0.5 ms an evaluation, a lane's start 0.9 s. pso and ga cost the
    # same, ga goes to the spawned lane: it pays from 0.9 / 0.5e-3 = 1800 evaluations (one
    # either side of the tie, which rounding could put either way)
    assert _lanes(monkeypatch, 1799, ["pso", "ga"]) == 1
    assert _lanes(monkeypatch, 1801, ["pso", "ga"]) == 2
    # DIRECT (2.2 budgets) stays here; the lane's cs, ga and pso: 3 x 2000 x 0.5 ms = 3 s
    assert _lanes(monkeypatch, 2000, PAPER_ALGORITHMS) == 2
    # README's example of a small run: pso's 30 evaluations, 15 ms, beside DIRECT
    assert _lanes(monkeypatch, 30, ["direct", "pso"]) == 1
    # three speeds cost three times one (ga's lane: 600 x 1.5 ms = 0.9 s, from 600)
    assert _lanes(monkeypatch, 601, ["pso", "ga"], "optimise.objective.speeds=[40,60,80]") == 2
    assert _lanes(monkeypatch, 599, ["pso", "ga"], "optimise.objective.speeds=[40,60,80]") == 1


def test_the_time_method_costs_by_the_seconds_driven(monkeypatch):
    # 0.2 ms per second driven: 8 s, 1.6 ms an evaluation; a lane's start with the kernel's
    # load 1.6 s, so ga's lane pays from 1000 evaluations; 60 s: from 134 (0.2 x 60 x 134 ms
    # = 1.608 s, 133: 1.596 s)
    time = ["optimise.objective.method=time", "run.duration=8", "run.transient=2"]
    assert _lanes(monkeypatch, 999, ["pso", "ga"], *time) == 1
    assert _lanes(monkeypatch, 1001, ["pso", "ga"], *time) == 2
    assert _lanes(monkeypatch, 133, ["pso", "ga"], "optimise.objective.method=time") == 1
    assert _lanes(monkeypatch, 134, ["pso", "ga"], "optimise.objective.method=time") == 2


def test_a_robust_problem_costs_every_condition():
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"),
                               optimise=CONFIGS / "optimise-robust.yaml")
    problem = optimisation.build_problem(setup)
    speeds = sum(len(single.settings.speeds) for single in problem.problems)
    assert len(problem.problems) == 18 and speeds >= 18  # every condition, each its speeds
    assert optimisation.evaluation_seconds(problem) == pytest.approx(0.5e-3 * speeds, rel=1e-12)


def test_optimise_lanes_chooses_and_an_executor_keeps_one(monkeypatch):
    assert _lanes(monkeypatch, 30, ["pso", "ga"], "optimise.lanes=2") == 2  # whatever the work
    assert _lanes(monkeypatch, 30, ["pso", "ga"], "optimise.lanes=5") == 2  # one per algorithm
    assert _lanes(monkeypatch, 2000, PAPER_ALGORITHMS, "optimise.lanes=1") == 1
    assert _lanes(monkeypatch, 2000, PAPER_ALGORITHMS, "optimise.lanes=2",
                  "run.executor=serial") == 1  # the executor's batches, the runs in turn
    # ride reproduce's stages (no jobs: the paper's studies) get a process beside this one,
    # unless optimise.lanes is 1
    for lanes, expected in (("auto", 2), ("1", 1), ("2", 2)):
        setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"),
                                   overrides=[f"optimise.lanes={lanes}"])
        assert optimisation.lanes(setup, reproduction.STAGES) == expected, lanes


def test_a_small_run_spawns_no_process(monkeypatch):
    def refused(*arguments, **keywords):
        raise AssertionError("a lane was spawned")

    monkeypatch.setattr(concurrent, "ProcessPoolExecutor", refused)
    arguments = ["optimise", "--algo", "direct,pso", "--budget", "30", "--final-realisations",
                 "1", "--set", "run.duration=4", "--set", "run.transient=1"]
    result = ride(*arguments)
    assert result.returncode == 0, result.stderr
    forced = ride(*arguments, "--set", "optimise.lanes=2")  # the patch does catch a spawn
    assert forced.returncode != 0 and "a lane was spawned" in forced.stderr


@pytest.mark.parametrize("value", ["0", "-1", "1.5", "true", "many"])
def test_a_bad_lanes_value_is_one_line_naming_the_override(value):
    result = ride("optimise", "--algo", "pso", "--budget", "10", "--set", f"optimise.lanes={value}")
    assert result.returncode == 1 and "Traceback" not in result.stderr, result.stderr
    line, = result.stderr.strip().splitlines()
    assert line.startswith(f"error: --set optimise.lanes={value}: [lanes] expected auto or a "
                           "whole number of processes, at least 1, got "), line


def test_a_bad_lanes_value_in_a_file_names_the_file(tmp_path):
    path = tmp_path / "optimise.yaml"
    document = yaml.safe_load((CONFIGS / "optimise.yaml").read_text())
    path.write_text(yaml.safe_dump({**document, "lanes": "several"}))
    result = ride("optimise", "--config", path, "--algo", "pso", "--budget", "10")
    assert result.returncode == 1 and "Traceback" not in result.stderr, result.stderr
    assert result.stderr.strip() == (f"error: {path}: [lanes] expected auto or a whole number "
                                      "of processes, at least 1, got 'several'")


def test_a_checkpoint_resumes_whatever_the_lanes():
    """``optimise.lanes`` says where the runs go, never what they compute: a checkpoint's
    fingerprint is the same for any value, and for a record from before the field existed;
    a field that changes the results still changes it."""
    from ridecli.studies.optimisation import _checkpoint_stamp

    record = {"config": {"run": {"seed": 1, "executor": None},
                         "optimise": {"budget": 30, "lanes": "auto"}}, "version": "x"}
    def stamp(**optimise):
        return _checkpoint_stamp({**record, "config": {**record["config"],
                                                       "optimise": optimise}}, "pso")
    assert stamp(budget=30, lanes="auto") == stamp(budget=30, lanes=2) == stamp(budget=30)
    assert stamp(budget=31, lanes="auto") != stamp(budget=30, lanes="auto")


def test_a_resumed_run_costs_only_what_its_checkpoint_leaves(monkeypatch):
    """A resumed run replays its checkpoint's evaluations from the journal: a run 1500 of
    2000 evaluations in has 500 left, which pay no lane (0.5 ms x 500 = 0.25 s < 0.9 s), where
    the same run from the start does (2000: 1 s)."""
    import numpy as np

    from ridecli.algorithms.base import Journal

    def job(name, done):
        replay = None if done is None else Journal([np.zeros((done, 2))], [np.zeros(done)],
                                                    [np.zeros((done, 0))])
        return concurrent.Job(name, optimisation.make_algorithm(name, setup.optimise.algorithms),
                              2000, 0, replay)

    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    problem = optimisation.build_problem(setup)
    assert job("pso", 1500).cost == 500 and job("pso", None).cost == 2000
    assert job("pso", 2500).cost == 0  # a finished run's checkpoint: nothing left
    for done, expected in ((None, 2), (1500, 1)):
        jobs = [job("pso", done), job("ga", done)]
        assert optimisation.lanes(setup, ["pso", "ga"], jobs, problem) == expected
