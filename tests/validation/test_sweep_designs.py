"""ride sweep with several designs (issue 12): each design's fall ratios and paired standard
errors against the original, against a direct computation from the same road realisations in
the test, and the same as a sweep of that design alone."""

import numpy as np
import pytest
import yaml
from conftest import CONFIGS, ROOT

from ridecli import config, studies
from ridecli.responses import evaluate

DESIGN = ROOT / "results" / "optimise" / "best-pso.yaml"  # a committed optimum
OPTIONS = {"speeds": "40,80", "realisations": 6, "duration": 5.0, "transient": 1.0, "seed": 4}


@pytest.fixture(scope="module")
def designs(tmp_path_factory):
    """The committed optimum and a softer front spring of the original, as files."""
    document = yaml.safe_load((CONFIGS / "vehicle.yaml").read_text())
    document["suspension"]["front"]["stiffness"] = 300000.0
    softer = tmp_path_factory.mktemp("designs") / "soft-front.yaml"
    softer.write_text(yaml.safe_dump(document, sort_keys=False))  # link order kept
    return [DESIGN, softer]


@pytest.fixture(scope="module")
def swept(designs):
    return studies.sweep(studies.load_setup(run_options=OPTIONS), designs)


def test_each_design_has_its_label_rows_and_averages(swept):
    assert swept.designs == ["Original", "best-pso", "soft-front"]
    assert swept.design_file is None
    assert [entry["design"] for entry in swept.compared_designs] == ["best-pso", "soft-front"]
    assert {(row["design"], row["term"]) for row in swept.table4_average} == {
        (label, term) for label in ("best-pso", "soft-front") for term in studies.TABLE4_TERMS}
    assert set(swept.to_dict()["config"]["designs"]) == {"best-pso", "soft-front"}


def test_fall_ratios_and_paired_errors_match_a_direct_computation(swept, designs):
    setup = studies.load_setup(run_options=OPTIONS)
    vehicles = [config.to_vehicle(setup.vehicle)] + [
        config.to_vehicle(config.load("vehicle", path)[0]) for path in designs]
    evaluation = evaluate(vehicles, config.to_road(setup.road), config.to_run(setup.run))
    cells = {(row["term"], row["design"], row["row"], row["speed_kmh"]): row
             for row in swept.table4}
    averages = {(row["term"], row["design"]): row for row in swept.table4_average}
    realisations = OPTIONS["realisations"]
    for term, key in studies.TABLE4_TERMS.items():
        original = evaluation.samples[key][0]  # (speeds, realisations)
        for d, label in enumerate(swept.designs[1:], start=1):
            compared = evaluation.samples[key][d]
            # paired: realisation i of both designs is the same road; the ratio of means
            # r = mean(b)/mean(a) has the delta-method error std(b_i - r a_i)/(sqrt(R) mean(a))
            ratio = compared.mean(axis=1) / original.mean(axis=1)
            residual = (compared - ratio[:, None] * original) / original.mean(axis=1)[:, None]
            error = residual.std(axis=1, ddof=1) / np.sqrt(realisations)
            average_error = residual.mean(axis=0).std(ddof=1) / np.sqrt(realisations)
            for s, speed in enumerate(swept.speeds_kmh):
                cell = cells[(term, label, "Fall ratio (%)", speed)]
                # the same arithmetic on the same samples, in another order: rounding only
                assert cell["value"] == pytest.approx(100 * (1 - ratio[s]), rel=1e-9, abs=1e-9)
                assert cell["standard_error"] == pytest.approx(100 * error[s], rel=1e-9)
            average = averages[(term, label)]
            assert average["average"] == pytest.approx(np.mean(100 * (1 - ratio)), rel=1e-9)
            assert average["standard_error"] == pytest.approx(100 * average_error, rel=1e-9)
    # the unpaired error would be several times larger: pairing is what the test is about
    f1 = cells[("f1", "best-pso", "Fall ratio (%)", 80.0)]["standard_error"]
    a = evaluation.samples["aw_seat"][0][1]
    b = evaluation.samples["aw_seat"][1][1]
    unpaired = 100 * np.mean(b) / np.mean(a) * np.hypot(
        a.std(ddof=1) / a.mean(), b.std(ddof=1) / b.mean()) / np.sqrt(realisations)
    assert f1 < unpaired


def test_each_design_equals_its_sweep_alone(swept, designs):
    """A design's rows do not depend on the other designs swept with it: the one-design
    sweep (labelled Optimized) has the same values, its simulation being independent."""
    alone = studies.sweep(studies.load_setup(run_options=OPTIONS), designs[1])
    assert alone.designs == ["Original", "Optimized"]
    mine = [row for row in swept.table4 if row["design"] in ("Original", "soft-front")]
    theirs = alone.table4
    assert len(mine) == len(theirs)
    for a, b in zip(mine, theirs, strict=True):
        assert (a["term"], a["speed_kmh"]) == (b["term"], b["speed_kmh"])
        # each system's RK4 run is independent of the batch: the same to the last bits
        assert a["value"] == pytest.approx(b["value"], rel=1e-12)
