"""ride sweep (issue 5): Table 4 against its own definition, the paired errors against a
bootstrap over realisations, and a one-speed sweep against `simulate`."""

import numpy as np
import pytest
from conftest import ROOT

from ridecli import config, study
from ridecli.responses import evaluate

DESIGN = ROOT / "results" / "optimise" / "best-pso.yaml"  # a committed optimum


@pytest.fixture(scope="module")
def document():
    setup = study.load_setup(run_options={"speeds": "40,70,100", "realisations": 4,
                                          "duration": 10.0, "transient": 2.0, "seed": 2})
    return study.sweep(setup, DESIGN)


def test_fall_ratios_follow_from_the_original_and_optimized_rows(document):
    columns = [c for c in document["columns"] if c != "Average (%)"]
    rows = {(row["quantity"], row["row"]): row for row in document["table4"]}
    for term in study.TABLE4_TERMS:
        quantity = next(q for q, _ in rows if q.startswith(term + " "))
        original, optimised = rows[(quantity, "Original")], rows[(quantity, "Optimized")]
        fall = rows[(quantity, "Fall ratio (%)")]
        for column in columns:
            expected = (original[column] - optimised[column]) / original[column] * 100
            assert fall[column] == pytest.approx(expected, rel=1e-12, abs=1e-12)
        assert fall["Average (%)"] == pytest.approx(np.mean([fall[c] for c in columns]),
                                                    rel=1e-12)


def test_paired_errors_match_a_bootstrap_over_realisations():
    setup = study.load_setup(run_options={"speeds": "40,80", "realisations": 24,
                                          "duration": 8.0, "transient": 2.0, "seed": 9})
    vehicles = [config.to_vehicle(setup.vehicle),
                config.to_vehicle(config.load("vehicle", DESIGN)[0])]
    evaluation = evaluate(vehicles, config.to_road(setup.road), config.to_run(setup.run))
    rng = np.random.default_rng(0)
    for key in ("aw_seat", "dtl_rear"):
        samples = evaluation.samples[key]
        found = study.fall_ratio(samples[0], samples[1])
        draws = rng.integers(0, 24, (4000, 24))  # resample realisations, pairs kept together
        boot = [study.fall_ratio(samples[0][:, d], samples[1][:, d]) for d in draws]
        ratio_spread = np.std([b["ratio"] for b in boot], axis=0)
        average_spread = np.std([b["average"] for b in boot])
        # the bootstrap's spread of a mean over R samples is sqrt((R-1)/R) = 0.98 of the
        # analytic error on the same data; 4000 draws fix it to about 1 %; the delta method's
        # neglected second-order terms are below 1 % at these SEs: 12 % is generous
        assert ratio_spread == pytest.approx(found["ratio_se"], rel=0.12), key
        assert average_spread == pytest.approx(found["average_se"], rel=0.12), key


def test_one_speed_sweep_equals_simulate():
    options = {"speeds": "60", "realisations": 2, "duration": 8.0, "transient": 2.0, "seed": 3}
    swept = study.sweep(study.load_setup(run_options=options), DESIGN)
    simulated = study.simulate(study.load_setup(run_options=options))["rows"][0]
    rows = {(row["quantity"].split()[1], row["row"]): row for row in swept["table4"]}
    for key in study.TABLE4_TERMS.values():
        assert rows[(key, "Original")]["60 km/h"] == simulated[key]  # the same roads: exact
    assert swept["rows"]["Original"][0] == simulated
