"""Work a study no longer repeats (issue 13), against the work done in full, to the bit:

- Table 3's time-domain check simulates each distinct design once and takes the original's
  values from the problem's construction (``problem.distinct_details``); the reference is
  ``details`` of the whole batch, repeats and original included, in one call;
- per-speed evaluations joined (``speed_tasks.join``, how ``ride reproduce`` shares the
  sweep's speeds with the process beside) against one evaluation of every speed: the same
  values laid out alike, so that means over the realisations round alike.
"""

import numpy as np
import pytest

from ridecli import config as configuration
from ridecli import studies
from ridecli.responses import evaluate, time_profiles
from ridecli.studies import optimisation, speed_tasks
from ridecli.studies.events import stationary_road
from ridecli.studies.problem import distinct_details

#: A short drive: the time method's code paths at a fraction of the default's cost.
SHORT = [("test", "run", ("duration",), 4.0), ("test", "run", ("transient",), 1.0)]


@pytest.fixture(scope="module")
def final():
    setup = studies.load_setup(
        sections=("vehicle", "road", "run", "optimise"),
        options=[*SHORT, ("test", "optimise", ("final_realisations",), 2)])
    return optimisation.final_problem(setup)


def _bits(value):
    return np.ascontiguousarray(value, dtype=float).tobytes()


def test_distinct_designs_once_give_the_whole_batch(final):
    corner = final.lower.copy()
    inside = (final.lower + final.upper) / 2
    # repeats, the original twice and not first: every mapping back to the batch is exercised
    designs = np.array([corner, final.original, inside, corner, final.original])
    whole = final.details(designs, failures="report")
    distinct = distinct_details(final, designs)
    for key in ("objective", "terms"):
        assert _bits(distinct[key]) == _bits(whole[key]), key
    assert _bits(distinct["per_realisation"]) == _bits(final.realisation_objectives(whole))
    assert distinct["reasons"] == whole["reasons"]
    assert [[c.as_dict() for c in row] for row in distinct["constraints"]] == [
        [c.as_dict() for c in row] for row in whole["constraints"]]


def test_the_original_alone_is_not_simulated_again(final, monkeypatch):
    def refuse(*arguments, **keywords):
        raise AssertionError("simulated again")

    monkeypatch.setattr(final, "details", refuse)
    found = distinct_details(final, final.original[None])
    # every term over itself is 1 exactly: the objective is the sum of the weights
    assert found["objective"][0] == np.sum(final.weights)


@pytest.mark.slow
def test_speeds_joined_equal_one_evaluation_of_every_speed():
    setup = studies.load_setup(
        run_defaults=studies.SWEEP_DEFAULTS,
        options=[*SHORT, ("test", "run", ("speeds",), "40:80:20"),
                 ("test", "run", ("realisations",), 8)])  # 8: numpy's pairwise-sum blocks
    vehicle = configuration.to_vehicle(setup.vehicle)
    road, settings = stationary_road(setup), configuration.to_run(setup.run)
    keywords = {"dx": setup.road.dx, "length": setup.road.length, "spectra": True}
    whole = evaluate([vehicle], road, settings, **keywords)
    profiles = time_profiles([vehicle], road, settings, setup.road.dx, setup.road.length)
    tasks = speed_tasks.SpeedTasks([([vehicle], settings, {**keywords,
                                                           "profiles": profiles})], road)
    (parts,) = tasks.evaluate(tasks.rows())
    joined = speed_tasks.join(list(parts), settings.speeds)
    for key, values in whole.samples.items():
        assert joined.samples[key].strides == values.strides, key
        assert _bits(joined.samples[key]) == _bits(values), key
        assert _bits(joined.mean(key)) == _bits(whole.mean(key)), key
        assert _bits(joined.standard_error(key)) == _bits(whole.standard_error(key)), key
    assert joined.info["seat_psd"].strides == whole.info["seat_psd"].strides
    assert _bits(joined.info["seat_psd"].mean(axis=2)) == _bits(
        whole.info["seat_psd"].mean(axis=2))
