"""``ride sensitivity`` on the command line and in the API: the files it writes, their layout,
Morris effects against a brute-force one-at-a-time check, bad input (issue 11)."""

import csv
import json

import numpy as np
import pytest
from conftest import CONFIGS, check_document, ride

import ridecli
from ridecli import studies
from ridecli.studies.optimisation import build_problem

QUARTER = ["--vehicle", "configs/quarter-car.yaml", "--config",
           "configs/optimise-quarter-car.yaml"]


def test_out_writes_csv_json_and_png_as_one_unit(tmp_path):
    completed = ride("sensitivity", *QUARTER, "--samples", "16", "--seed", "4", "--out",
                     str(tmp_path))
    assert completed.returncode == 0, completed.stderr
    document = json.loads((tmp_path / "sensitivity.json").read_text())
    check_document(document)
    assert document["command"] == "sensitivity" and document["seed"] == 4
    assert document["evaluations"] == 16 * (4 + 2)  # N (d + 2), d = 4 variables
    # one row per variable and response: 4 variables x f1, f2, f4
    assert [(row["variable"], row["term"]) for row in document["rows"]] == [
        (v, t) for t in ("f1", "f2", "f4") for v in ("kfs", "cf1", "cf2", "cf3")]
    with open(tmp_path / "sensitivity.csv") as stream:
        header = next(csv.reader(stream))
    assert header == ["variable", "term", "response", "speed [km/h]", "s1 [-]", "s1_conf [-]",
                      "st [-]", "st_conf [-]"]
    assert (tmp_path / "sensitivity.png").read_bytes()[:4] == b"\x89PNG"
    manifest = json.loads((tmp_path / ".ride-files.json").read_text())
    assert manifest["sensitivity"]["files"] == ["sensitivity.csv", "sensitivity.json",
                                                "sensitivity.png"]


def test_the_api_gives_the_command_line_document():
    completed = ride("sensitivity", "--method", "morris", *QUARTER, "--samples", "6", "--json")
    assert completed.returncode == 0, completed.stderr
    result = ridecli.sensitivity(method="morris", samples=6, vehicle="configs/quarter-car.yaml",
                                 config="configs/optimise-quarter-car.yaml")
    assert json.loads(completed.stdout) == json.loads(json.dumps(result.to_dict()))


def test_morris_mean_effects_against_a_one_at_a_time_change():
    """mu against a brute-force check made here: each variable moved alone from its lower to its
    upper bound at the original design, the change of each term over its original value. The
    responses are nearly linear over this +-10 % box, so the mean elementary effect (the average
    slope times the range) estimates that change; the tolerance is 4 standard errors of mu, the
    mean of r = 32 effects of spread sigma (4 sigma / sqrt(32))."""
    trajectories = 32
    result = ridecli.sensitivity(method="morris", samples=trajectories,
                                 vehicle="configs/quarter-car.yaml",
                                 config="configs/optimise-quarter-car.yaml")
    setup = studies.load_setup("configs/quarter-car.yaml", optimise=(
        "configs/optimise-quarter-car.yaml"), sections=("vehicle", "road", "run", "optimise"))
    problem = build_problem(setup)
    for v, name in enumerate(setup.optimise.variables):
        designs = np.repeat(problem.original[None], 2, axis=0)
        designs[:, v] = problem.lower[v], problem.upper[v]
        terms = problem.details(designs)["terms"][:, 0, :] / problem.reference[0]
        change = dict(zip(problem.terms, terms[1] - terms[0], strict=True))
        for row in (row for row in result.rows if row["variable"] == name):
            assert abs(row["mu"] - change[row["term"]]) < 4 * row["sigma"] / np.sqrt(
                trajectories), (name, row, change)


def test_bad_input_is_one_line_naming_the_field():
    for arguments, expected in (
            (["--samples", "1"], "--samples 1: expected 2 to"),
            (["--set", "optimise.variables.kfs.lower=500000"],
             "--set optimise.variables.kfs.lower=500000: [variables -> kfs]"),
            (["--vehicle", "configs/quarter-car.yaml"], "[variables -> krs -> path]")):
        completed = ride("sensitivity", *arguments)
        assert completed.returncode == 1, completed.stderr
        assert expected in completed.stderr and "Traceback" not in completed.stderr
        assert len(completed.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_at_the_committed_optimum_every_bound_is_active(tmp_path):
    """results/optimise/best-pso.yaml is the paper's corner (README, Findings): springs at
    their lower bounds, damper parameters at their upper ones; active-bounds.csv says so."""
    completed = ride("sensitivity", "--method", "morris", "--samples", "2", "--design",
                     "results/optimise/best-pso.yaml", "--out", str(tmp_path))
    assert completed.returncode == 0, completed.stderr
    with open(tmp_path / "active-bounds.csv") as stream:
        rows = list(csv.DictReader(stream))
    assert list(rows[0]) == ["variable", "active", "position [-]", "term", "response",
                             "elasticity [-]", "gain_per_percent_range [%]"]
    active = {row["variable"]: row["active"] for row in rows}
    assert active == {"kfs": "lower", "krs": "lower", **{name: "upper" for name in (
        "cf1", "cf2", "cf3", "cr1", "cr2", "cr3")}}
    # at the optimum no bound can be widened at a loss of the objective
    assert all(float(row["gain_per_percent_range [%]"]) > 0 for row in rows
               if row["term"] == "objective")
    check_document(json.loads((tmp_path / "sensitivity.json").read_text()))


def test_a_design_without_the_variables_is_one_line():
    completed = ride("sensitivity", "--design", "configs/quarter-car.yaml")
    assert completed.returncode == 1
    assert "configs/quarter-car.yaml" in completed.stderr and "krs" in completed.stderr
    assert len(completed.stderr.strip().splitlines()) == 1


def test_a_config_with_operating_conditions_is_refused_in_one_line():
    """A robust optimise config has no per-speed terms to take indices of (review of issue
    11: it used to end in a traceback)."""
    done = ride("sensitivity", "--config", str(CONFIGS / "optimise-robust.yaml"), "--method",
                "morris", "--samples", "2")
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines() == [done.stderr.strip()]
    assert "optimise-robust.yaml: [conditions]" in done.stderr


def test_a_pareto_config_gives_its_box_and_the_responses_its_objectives_name(tmp_path):
    """``ride sensitivity --config configs/pareto-wide.yaml`` (issue 11's example): the eight
    variables with the wide box, the five response keys of its three objectives at 60 km/h,
    and each response's value at the original design equal to what ``ride simulate`` reports
    for that vehicle by the same method (statlin: the same model by another command; rel 1e-5,
    statlin's fixed-point tolerance on every equivalent coefficient, where the two routes may
    stop an iteration apart)."""
    done = ride("sensitivity", "--config", str(CONFIGS / "pareto-wide.yaml"), "--method",
                "morris", "--samples", "2", "--json")
    assert done.returncode == 0, done.stderr
    document = json.loads(done.stdout)
    check_document(document)
    assert set(document["config"]) == {"vehicle", "road", "run", "pareto"}
    assert [v["name"] for v in document["variables"]] == ["kfs", "krs", "cf1", "cf2", "cf3",
                                                           "cr1", "cr2", "cr3"]
    assert document["variables"][0]["lower"] == 246000
    responses = {r["response"]: r for r in document["responses"]}
    assert set(responses) == {"aw_seat", "sws_front", "sws_rear", "dtl_front", "dtl_rear"}
    simulated = ride("simulate", "--method", "statlin", "--speeds", "60", "--json")
    assert simulated.returncode == 0, simulated.stderr
    row = json.loads(simulated.stdout)["rows"][0]
    units = json.loads(simulated.stdout)["units"]
    for key, response in responses.items():
        assert response["speed_kmh"] == 60 and response["unit"] == units[key]
        assert response["original"] == pytest.approx(row[key], rel=1e-5), key


def test_a_pareto_config_with_operating_conditions_is_refused_in_one_line():
    done = ride("sensitivity", "--vehicle", "configs/quarter-car.yaml", "--config",
                str(CONFIGS / "pareto-robust-quarter-car.yaml"), "--samples", "2")
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines() == [done.stderr.strip()]
    assert "pareto-robust-quarter-car.yaml: [conditions]" in done.stderr


def test_active_bounds_under_a_pareto_config_report_no_weighted_sum():
    """A pareto config has no eq. (22): its active bounds list its responses only (review
    of issue 12: a row labelled eq. (22) was reported for the sum of its raw responses)."""
    done = ride("sensitivity", "--config", str(CONFIGS / "pareto-wide.yaml"), "--method",
                "morris", "--samples", "2", "--design", "results/optimise/best-pso.yaml",
                "--json")
    assert done.returncode == 0, done.stderr
    terms = {record["term"] for record in json.loads(done.stdout)["active_bounds"]}
    assert terms == {"aw_seat", "sws_front", "sws_rear", "dtl_front", "dtl_rear"}
