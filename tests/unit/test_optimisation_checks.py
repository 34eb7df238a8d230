"""Table 3's time-domain check made as the best designs come in
(ridecli/studies/optimisation_checks.py, issue 13), against the check of the whole batch at
once (``distinct_details``, as before), to the bit; ``concurrent.run``'s ``meanwhile``,
which calls it while the spawned lanes run; and a run refused by its time-domain problem,
built while the spawned lanes run, leaves none of their checkpoints."""

import time

import numpy as np
import pytest
from test_distinct_details import SHORT  # a short drive: the time method's paths, cheaply

from ridecli import studies
from ridecli.algorithms import ALGORITHMS, concurrent
from ridecli.algorithms.base import Result
from ridecli.errors import ConfigError, SimulationError
from ridecli.studies import optimisation, optimisation_checks
from ridecli.studies.optimisation_checks import TimeChecks
from ridecli.studies.problem import distinct_details


@pytest.fixture(scope="module")
def final():
    # 4 roads: one design alone is 4 systems (each run alone on 2 threads or more:
    # kernel.group_count), the 4 designs of the whole batch 16 (vector groups on up to 5
    # threads): both kernel paths meet here on this 2-core host
    setup = studies.load_setup(
        sections=("vehicle", "road", "run", "optimise"),
        options=[*SHORT, ("test", "optimise", ("final_realisations",), 4)])
    return optimisation.final_problem(setup)


def _designs(final):
    corner, upper = final.lower.copy(), final.upper.copy()
    inside = (final.lower + final.upper) / 2
    third = final.lower + (final.upper - final.lower) / 3
    return corner, upper, inside, third


def _results(*designs):
    return {f"run{i}": Result(x=x, fun=0.0, violation=0.0, nfev=1, nit=1, success=True,
                              message="", wall_time=0.0, history=[], failed=np.zeros((0, 0)))
            for i, x in enumerate(designs)}


def _bits(value):
    return np.ascontiguousarray(value, dtype=float).tobytes()


def _same(found, whole):
    for key in ("objective", "terms", "per_realisation"):
        assert found[key].shape == whole[key].shape, key
        assert _bits(found[key]) == _bits(whole[key]), key
    assert found["reasons"] == whole["reasons"]
    assert [[c.as_dict() for c in row] for row in found["constraints"]] == [
        [c.as_dict() for c in row] for row in whole["constraints"]]


def test_designs_checked_as_they_come_give_the_whole_batch(final):
    corner, upper, inside, third = _designs(final)
    prepared = []
    checks = TimeChecks(lambda: final, lambda: prepared.append(len(checks.rows)))
    assert checks(_results(corner)) is True and prepared == [0]  # prepare first
    assert checks(_results(corner)) is True  # one design alone: its 4 systems alone
    assert checks(_results(corner, upper, inside)) is True  # the two not checked yet
    assert len(checks.rows) == 3 and prepared == [0]
    assert checks(_results(corner, upper, inside)) is False  # nothing left to do
    # Table 3's batch: the original first, repeats, and a design not checked yet
    designs = np.array([final.original, inside, corner, third, corner, upper])
    _same(checks.details(final, designs), distinct_details(final, designs))


def test_an_early_check_refused_leaves_the_whole_batch_to_the_end(final, monkeypatch):
    corner, upper, _, _ = _designs(final)
    calls = []

    def refuse(problem, designs):
        calls.append(len(designs))
        raise SimulationError("refused")

    monkeypatch.setattr(optimisation_checks, "distinct_details", refuse)
    checks = TimeChecks(lambda: final)  # nothing to prepare
    assert checks(_results(corner)) is True and checks.refused and checks.rows == {}
    assert checks(_results(corner, upper)) is False  # no further early check
    assert calls == [1]
    with pytest.raises(SimulationError, match="refused"):  # table3 meets it, as before
        checks.details(final, np.array([final.original, corner, upper]))
    assert calls == [1, 3]


def test_no_early_check_when_the_time_problem_could_not_be_built():
    prepared = []
    checks = TimeChecks(lambda: SimulationError("the original diverged"),
                        lambda: prepared.append(True))
    assert checks(_results(np.zeros(3))) is True and prepared == [True]  # prepare still
    assert checks(_results(np.zeros(3))) is False and checks.rows == {}


class Waits:
    """``meanwhile``: records the runs it was given (picklable is not needed: it runs here)."""

    def __init__(self):
        self.seen = []

    def __call__(self, results):
        self.seen.append(sorted(results))
        return False


@pytest.mark.slow
def test_meanwhile_sees_this_process_runs_while_the_spawned_lane_runs():
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    problem = optimisation.build_problem(setup)

    def jobs():  # pso here (the first of equal costs), ga in the spawned lane
        return [concurrent.Job(name, optimisation.make_algorithm(name, setup.optimise.algorithms),
                               40, np.random.SeedSequence([0, ALGORITHMS[name].seed_index]))
                for name in ("pso", "ga")]

    waits = Waits()
    side = concurrent.run(problem, jobs(), 2, meanwhile=waits)
    serial = concurrent.run(problem, jobs(), 1, meanwhile=waits)
    # the spawned lane starts an interpreter (~0.5 s) before its 40 evaluations (~0.05 s), so
    # this process's run ends first and waits; never called once every run has ended, nor
    # with one lane
    assert waits.seen and all(seen == ["pso"] for seen in waits.seen)
    for name in ("pso", "ga"):
        assert _bits(side[name].x) == _bits(serial[name].x), name


@pytest.mark.slow
def test_a_run_refused_by_its_time_problem_leaves_no_checkpoint(tmp_path, monkeypatch):
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"),
                               options=[("test", "optimise", ("budget",), 400),
                                        ("test", "optimise", ("lanes",), 2)])
    out = tmp_path / "run"

    def refuse(setup):  # once the spawned lane has made a checkpoint (it runs meanwhile)
        deadline = time.monotonic() + 60  # a lane starts within seconds even on a busy host
        while not (out / optimisation.CHECKPOINTS / "ga.npz").exists():
            assert time.monotonic() < deadline, "the spawned lane made no checkpoint"
            time.sleep(0.01)
        raise ConfigError("objective.terms: refused")

    monkeypatch.setattr(optimisation, "final_problem", refuse)
    with pytest.raises(ConfigError, match="refused"):
        optimisation.optimise(setup, ["pso", "ga"], out)  # pso here, ga spawned
    assert not (out / optimisation.CHECKPOINTS).exists()
    assert not (out / optimisation.MANIFEST).exists()
