"""Constraint verdicts with their standard errors (issue 9): a time-domain constraint (eq. 26
from the road realisations) carries the SE of its mean and is ``uncertain`` within 2 SE of its
limit; one road gives no SE and says so; a measured road repeated is one realisation."""

import csv
import json
import math

import numpy as np
import pytest
from conftest import SHORT, by_name, ride

from ridecli.responses import RunSettings, evaluate
from ridecli.road import OrnsteinUhlenbeckRoad, RoadSpectrum

LIMIT = 1 / 3


def _constraint(value, error=None, roads=None, lower=-math.inf, upper=LIMIT):
    from ridecli.constraints import Constraint

    return Constraint("dtl_rear@60km/h", "26", value, lower, upper, "-", error, roads)


@pytest.mark.parametrize(("offset", "verdict", "satisfied"), [
    (-1, "uncertain", None), (+1, "uncertain", None),  # within 2 SE: neither yes nor no
    (-3, "yes", True), (+3, "no", False),
])
def test_a_sampled_value_within_two_standard_errors_of_its_limit_is_uncertain(
        offset, verdict, satisfied):
    error = 0.01
    found = _constraint(LIMIT + offset * error, error, roads=8)
    record = found.as_dict()
    assert record["verdict"] == verdict and record["satisfied"] is satisfied
    assert record["standard_error"] == error


def test_the_nearer_limit_of_a_two_sided_constraint_decides():
    near_lower = _constraint(0.051, 0.001, roads=4, lower=0.05, upper=0.11)
    assert near_lower.as_dict()["verdict"] == "uncertain"
    assert _constraint(0.08, 0.001, roads=4, lower=0.05, upper=0.11).as_dict()["verdict"] == "yes"


def test_one_road_or_a_deterministic_value_has_no_error():
    one_road = _constraint(LIMIT - 1e-6, float("nan"), roads=1).as_dict()
    assert one_road["verdict"] == "yes (1 road, no SE)" and one_road["standard_error"] is None
    assert one_road["satisfied"] is True
    over = _constraint(LIMIT + 1e-6, float("nan"), roads=1).as_dict()
    assert over["verdict"] == "no (1 road, no SE)" and over["satisfied"] is False
    deterministic = _constraint(LIMIT - 1e-6).as_dict()  # statlin: yes/no as before
    assert deterministic["verdict"] == "yes" and deterministic["standard_error"] is None


def test_the_reported_dtl_error_is_the_spread_of_the_per_road_values(truck):
    """The SE of simulate's eq. (26) equals std(ddof=1)/sqrt(R) of the per-road DTL computed
    here road by road: realisation r is child r of SeedSequence(seed), i.e.
    SeedSequence(seed, spawn_key=(r,)) (numpy's spawn), on a 300 m class-C profile (road.length
    fixes it). Tolerance 1e-9: the same kernel per system; only the order of the mean and
    standard-deviation sums can differ."""
    seed, roads = 5, 3
    result = ride("simulate", "--seed", seed, "--realisations", roads, "--set", "road.length=300",
                  "--json", *SHORT)
    assert result.returncode == 0, result.stderr
    constraints = by_name(json.loads(result.stdout)["constraints"])
    road = OrnsteinUhlenbeckRoad(RoadSpectrum(256e-6))  # class C, method ou (the defaults)
    settings = RunSettings(np.array([60 / 3.6]), 8.0, 2.0, 0.001, seed, 1, "time", "nonlinear")
    values = {"front": [], "rear": []}
    for r in range(roads):
        child = np.random.SeedSequence(seed, spawn_key=(r,))
        profile = road.generate(300.0, 0.01, np.random.default_rng(child), 1)
        evaluation = evaluate([truck], road, settings, profiles=profile)
        for axle in values:
            values[axle].append(float(evaluation.samples[f"dtl_{axle}"][0, 0, 0]))
    for axle, per_road in values.items():
        record = constraints[f"dtl_{axle}@60km/h"]
        assert record["value"] == pytest.approx(np.mean(per_road), rel=1e-9)
        assert record["standard_error"] == pytest.approx(
            np.std(per_road, ddof=1) / np.sqrt(roads), rel=1e-9)
        near = abs(record["margin"]) <= 2 * record["standard_error"]
        assert (record["verdict"] == "uncertain") == near
    assert constraints["frequency_rear"]["standard_error"] is None  # eq. (25): deterministic
    assert constraints["frequency_rear"]["verdict"] == "yes"


def test_one_road_says_no_error_can_be_given():
    """Before: dtl_rear 0.3466 'NO' as if certain."""
    result = ride("simulate", "--json", *SHORT)
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    rear = by_name(document["constraints"])["dtl_rear@60km/h"]
    assert rear["standard_error"] is None
    assert rear["verdict"] == ("yes" if rear["value"] <= LIMIT else "no") + " (1 road, no SE)"
    assert any("no standard error" in note for note in document["notes"])
    printed = ride("simulate", *SHORT)
    assert "(1 road, no SE)" in printed.stdout and "note: one road realisation" in printed.stderr


def test_statlin_constraints_are_deterministic_yes_or_no():
    result = ride("simulate", "--method", "statlin", "--json")
    assert result.returncode == 0, result.stderr
    for name, record in by_name(json.loads(result.stdout)["constraints"]).items():
        assert record["standard_error"] is None, name
        assert record["verdict"] == ("yes" if record["satisfied"] else "no"), name


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    folder = tmp_path_factory.mktemp("road")
    result = ride("road", "--length", "400", "--out", folder)
    assert result.returncode == 0, result.stderr
    path = folder / "road.csv"
    return ["--set", "road.method=file", "--set", f"road.file={path}"]


def test_a_measured_road_repeated_is_one_realisation(measured):
    """Before: realisations 4 and every standard error 0 (the same profile four times)."""
    result = ride("simulate", *measured, "--realisations", "4", "--json", *SHORT)
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert document["realisations"] == 1
    assert not [key for key in document["rows"][0] if key.endswith("_se")]
    constraints = by_name(document["constraints"])
    for name in ("dtl_front@60km/h", "dtl_rear@60km/h"):
        assert constraints[name]["standard_error"] is None
        assert constraints[name]["verdict"].endswith("(1 road, no SE)")
    assert any("measured road is one realisation" in note for note in document["notes"])
    printed = ride("simulate", *measured, "--realisations", "4", *SHORT)
    assert printed.returncode == 0 and "±" not in printed.stdout


def test_a_measured_road_sweep_has_no_standard_errors(measured):
    result = ride("sweep", *measured, "--speeds", "40,60", "--json", *SHORT)
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert document["realisations"] == 1
    assert all(row["standard_error"] is None for row in document["table4"])
    assert any("measured road" in note for note in document["notes"])


def test_optimise_constraints_csv_carries_errors_and_verdicts(tmp_path):
    """The time rows of the original equal simulate's over the same roads (the final check
    drives the roads simulate draws with the same seed and realisations): value and SE to
    1e-9 (same kernel, summation order only)."""
    out = tmp_path / "optimise"
    result = ride("optimise", "--algo", "pso", "--budget", "40", "--final-realisations", "3",
                  "--out", out, *SHORT)
    assert result.returncode == 0, result.stderr
    with open(out / "constraints.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert {"standard_error", "verdict", "satisfied"} <= set(rows[0])
    for row in rows:
        if row["evaluation"] == "statlin" or row["equation"] != "26":
            assert row["standard_error"] == "" and row["verdict"] in ("yes", "no"), row
            assert row["satisfied"] == str(row["verdict"] == "yes")
        else:
            error, margin = float(row["standard_error"]), float(row["margin"])
            assert (row["verdict"] == "uncertain") == (abs(margin) <= 2 * error), row
            if row["verdict"] == "uncertain":
                assert row["satisfied"] == ""
    simulated = json.loads(ride("simulate", "--realisations", "3", "--json", *SHORT).stdout)
    simulated["constraints"] = by_name(simulated["constraints"])
    original = {row["constraint"]: row for row in rows
                if row["design"] == "Original" and row["evaluation"] == "time"}
    for name in ("dtl_front@60km/h", "dtl_rear@60km/h"):
        assert float(original[name]["value"]) == pytest.approx(
            simulated["constraints"][name]["value"], rel=1e-9)
        assert float(original[name]["standard_error"]) == pytest.approx(
            simulated["constraints"][name]["standard_error"], rel=1e-9)
