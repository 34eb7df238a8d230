"""Eq. (22)'s terms as part of the optimise config (issue 9): the default is the paper's
f1..f5, a vehicle without a term's response is a one-line error naming the config field, and
the quarter car optimises over the terms it has, with eqs. (24)-(25) of its one axle."""

import json

import numpy as np
import pytest
from conftest import CONFIGS, SHORT, by_name, ride

from ridecli import config

QUARTER = ["--vehicle", str(CONFIGS / "quarter-car.yaml")]
QUARTER_OPTIMISE = [*QUARTER, "--config", str(CONFIGS / "optimise-quarter-car.yaml")]
TINY = ["--budget", "40", "--final-realisations", "2", "--algo", "pso", *SHORT]


def _one_line_error(result):
    assert result.returncode == 1, result.stdout + result.stderr
    assert "Traceback" not in result.stderr
    # every refusal comes before the optimisers run (the time-domain check's terms too), so
    # stderr holds the error alone, no progress line before it
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    return lines[0]


def test_the_default_terms_are_the_papers_with_their_si_factors():
    """The built-in optimise config's terms give exactly the paper's (key, factor) pairs:
    the working spaces in mm count in metres (README: the raw objective sums m/s^2, m, m, -, -)."""
    from ridecli.studies.problem import TERMS, objective_terms

    optimise, _ = config.load("optimise")
    assert objective_terms(optimise.objective.terms) == TERMS
    assert TERMS == {"f1": ("aw_seat", 1.0), "f2": ("sws_front", 1e-3),
                     "f3": ("sws_rear", 1e-3), "f4": ("dtl_front", 1.0),
                     "f5": ("dtl_rear", 1.0)}


def test_a_term_the_vehicle_lacks_is_one_line_naming_field_response_and_responses(tmp_path):
    """Front-only variables on the quarter car with the default (truck) terms: before, a
    KeyError 'sws_rear' traceback."""
    front_only = tmp_path / "front.yaml"
    front_only.write_text("variables:\n  kfs: {path: suspension.front.stiffness, "
                          "lower: 184500, upper: 225500}\n")
    line = _one_line_error(ride("optimise", *QUARTER, "--config", front_only, *TINY))
    assert line.startswith(f"error: {front_only}: [objective -> terms -> f3]")  # its source
    assert "[objective -> terms -> f3]" in line and "'sws_rear'" in line
    assert "sws_front" in line and "dtl_front" in line  # the responses the vehicle has


@pytest.mark.parametrize(("override", "expected"), [
    ("optimise.objective.terms={}", "[objective -> terms] expected at least one term"),
    ("optimise.objective.terms.f2=foo", "[objective -> terms -> f2]"),
    ("optimise.objective.weights.f3=2", "[objective -> weights] expected weights of the terms "
                                        "(f1, f2, f4), got f3"),
    ("optimise.objective.terms.f6=lift_off", "[objective -> terms -> f6] expected a response "
                                             "that is positive"),
])
def test_bad_terms_and_weights_are_one_line_errors(override, expected):
    line = _one_line_error(ride("optimise", *QUARTER_OPTIMISE, "--set", override, *TINY))
    assert line.startswith(f"error: --set {override}: ")  # the override that set it
    assert expected in line


def test_the_default_variables_on_the_quarter_car_name_the_missing_rear():
    line = _one_line_error(ride("optimise", *QUARTER, *TINY))
    assert line.startswith("error: built-in optimise config: [variables -> krs -> path]")
    assert "[variables -> krs -> path]" in line and "no suspension.rear" in line


def test_quarter_car_raw_objective_is_the_sum_of_its_terms_by_simulate():
    """The original's raw objective equals aw + sws/1000 + dtl from `ride simulate --method
    statlin` at 60 km/h. Tolerance 3e-4: simulate and the problem place their quadrature
    panels differently, both within 1.5e-4 of a finer grid (tests/validation/test_problem.py);
    a wrong factor (mm not made m) or a missing term would be off by far more."""
    result = ride("optimise", *QUARTER_OPTIMISE, *TINY, "--objective", "raw", "--json")
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    original = document["rows"][0]
    simulated = ride("simulate", *QUARTER, "--method", "statlin", "--speeds", "60", "--json")
    assert simulated.returncode == 0, simulated.stderr
    row = json.loads(simulated.stdout)["rows"][0]
    expected = row["aw_seat"] + row["sws_front"] / 1000 + row["dtl_front"]
    assert document["units"]["objective"] == "SI sum"
    assert original["objective"] == pytest.approx(expected, rel=3e-4)
    assert [term["column"] for term in document["terms"]] == ["f1", "f2", "f4"]
    best = document["rows"][1]  # its feasibility is that of its own constraint records
    assert best["feasible"] == all(
        c["satisfied"] for c in document["constraints"]
        if c["design"] == best["design"] and c["evaluation"] != "time")


def test_quarter_car_normalised_objective_of_the_original_is_its_number_of_terms():
    result = ride("optimise", *QUARTER_OPTIMISE, *TINY, "--json")
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["rows"][0]["objective"] == pytest.approx(3.0, rel=1e-12)


def test_the_quarter_car_has_eqs_24_25_of_its_front_axle_by_hand():
    """One axle: its static deflection and frequency (K = k/2, two springs: deflection
    m g / k), no stiffness ratio (which needs both axles)."""
    result = ride("simulate", *QUARTER, "--method", "statlin", "--json")
    assert result.returncode == 0, result.stderr
    constraints = by_name(json.loads(result.stdout)["constraints"])
    assert list(constraints) == ["static_deflection_front", "frequency_front",
                                 "dtl_front@60km/h"]
    assert constraints["static_deflection_front"]["value"] == pytest.approx(
        2000 * 9.81 / 205000, rel=1e-12)
    assert constraints["frequency_front"]["value"] == pytest.approx(
        np.sqrt(205000 / 2000) / (2 * np.pi), rel=1e-12)


def test_a_quarter_car_sweep_shows_the_terms_it_has_and_says_which_it_left_out():
    """Before: KeyError 'sws_rear'. Table 4's f1 equals simulate's aw_seat over the same
    roads (same seed and realisations: the same profiles, so equal to rounding)."""
    few = ["--speeds", "60", "--realisations", "2", *SHORT]
    result = ride("sweep", *QUARTER, *few, "--json")
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    quantities = list(dict.fromkeys((row["term"], row["response"], row["unit"])
                                    for row in document["table4"]))
    assert quantities == [("f1", "aw_seat", "m/s^2"), ("f2", "sws_front", "mm"),
                          ("f4", "dtl_front", "-")]
    assert any("f3 sws_rear, f5 dtl_rear" in note for note in document["notes"])
    simulated = json.loads(ride("simulate", *QUARTER, *few, "--json").stdout)
    assert document["table4"][0]["speed_kmh"] == 60
    assert document["table4"][0]["value"] == pytest.approx(
        simulated["rows"][0]["aw_seat"], rel=1e-12)
    printed = ride("sweep", *QUARTER, *few)
    assert printed.returncode == 0 and "note: Table 4 leaves out f3" in printed.stderr
