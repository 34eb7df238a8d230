"""ride pareto on the command line and as a library function: its files, the designs it
writes against ride simulate, resuming, and bad input as one line."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import ridecli
from ridecli import studies
from ridecli.cli import app
from ridecli.studies import pareto as study
from tests.conftest import CONFIGS, check_document, interrupt_when, ride

QUARTER = ["pareto", "--vehicle", str(CONFIGS / "quarter-car.yaml"), "--config",
           str(CONFIGS / "pareto-quarter-car.yaml")]


def invoke(arguments):
    return CliRunner().invoke(app, [str(a) for a in arguments])


def test_quarter_car_files_and_designs(tmp_path):
    out = tmp_path / "front"
    result = invoke([*QUARTER, "--budget", "120", "--population", "20", "--out", out])
    assert result.exit_code == 0, result.output
    names = {path.name for path in out.iterdir() if not path.name.startswith(".")}
    assert names == {"pareto.csv", "pareto.json", "evaluations.csv", "pareto.png",
                     "convergence.csv", "convergence.png", "design-knee.yaml",
                     "design-min_aw_seat.yaml", "design-min_dtl_front.yaml"}
    document = json.loads((out / "pareto.json").read_text())
    check_document(document)
    assert document["nfev"] == 120 and len(document["evaluations"]) == 120
    assert document["constraints"] == []  # the config keeps none: every design is feasible
    assert all(e["feasible"] for e in document["evaluations"])
    header = (out / "pareto.csv").read_text().splitlines()[0]
    assert header == "evaluation,kfs [N/m],cf [N s/m],aw_seat [m/s^2],dtl_front [-]"
    # no row is dominated by any evaluated design (a brute-force check of the front)
    every = np.array([[e["aw_seat"], e["dtl_front"]] for e in document["evaluations"]])
    for row in document["rows"]:
        point = np.array([row["aw_seat"], row["dtl_front"]])
        assert not np.any(np.all(every <= point, axis=1) & np.any(every < point, axis=1))
    # the knee's vehicle file, simulated by ride simulate, gives the knee's objectives
    knee = document["evaluations"][document["chosen"]["knee"]]
    simulated = invoke(["simulate", "--vehicle", out / "design-knee.yaml", "--method",
                        "frequency", "--damping", "equivalent", "--json"])
    assert simulated.exit_code == 0, simulated.output
    row = json.loads(simulated.stdout)["rows"][0]
    # the same exact solution at the same speed, but ride simulate integrates on quadrature
    # nodes fitted to the knee, the study on the original's (fixed, so that a design's value
    # does not depend on its batch): they differ by 5.5e-5 here; 2e-4 leaves a margin
    assert row["aw_seat"] == pytest.approx(knee["aw_seat"], rel=2e-4)
    assert row["dtl_front"] == pytest.approx(knee["dtl_front"], rel=2e-4)
    # marked on a front (--compare) it is evaluated as the front's designs are: the same
    # values (YAML keeps every float's digits; 1e-12 allows for summation order only)
    marked = invoke([*QUARTER, "--budget", "20", "--population", "20", "--compare",
                     out / "design-knee.yaml", "--json"])
    assert marked.exit_code == 0, marked.output
    compared = json.loads(marked.stdout)["compared"][0]
    assert compared["kfs"] == knee["kfs"] and compared["feasible"]
    assert compared["aw_seat"] == pytest.approx(knee["aw_seat"], rel=1e-12)
    assert compared["dtl_front"] == pytest.approx(knee["dtl_front"], rel=1e-12)


def _setup(budget=80):
    return studies.load_setup(CONFIGS / "quarter-car.yaml", sections=(
        "vehicle", "road", "run", "pareto"), pareto=CONFIGS / "pareto-quarter-car.yaml",
        overrides=[f"pareto.budget={budget}", "pareto.population=20"])


def test_resume_after_an_interruption_gives_the_uninterrupted_run(tmp_path):
    whole = study.pareto(_setup())

    def interrupt(name, nfev, budget, *_):
        if nfev >= 40:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        study.pareto(_setup(), tmp_path, progress=interrupt)
    assert (tmp_path / study.CHECKPOINT).exists() and (tmp_path / study.MANIFEST).exists()
    with pytest.raises(ridecli.ConfigError, match="--resume"):  # not started over silently
        study.pareto(_setup(), tmp_path)
    resumed = study.pareto(_setup(), tmp_path, resume=True)
    assert resumed.rows == whole.rows and resumed.evaluations == whole.evaluations


@pytest.mark.slow
def test_ctrl_c_then_resume_on_the_command_line(tmp_path):
    out = tmp_path / "run"
    arguments = [*QUARTER, "--budget", "400", "--population", "20"]
    code, stderr = interrupt_when([*arguments, "--out", out], out / study.CHECKPOINT)
    assert code == 130, stderr
    assert f"ride pareto --resume {out}" in stderr
    refused = invoke(["pareto", "--resume", out, "--budget", "10"])
    assert refused.exit_code == 2 and "drop --budget" in refused.output
    resumed = invoke(["pareto", "--resume", out, "--json"])
    assert resumed.exit_code == 0, resumed.output
    whole = invoke([*arguments, "--json"])
    assert json.loads(resumed.stdout)["evaluations"] == json.loads(whole.stdout)["evaluations"]
    assert not (out / study.CHECKPOINT).exists() and (out / "pareto.csv").exists()


def test_api_same_seed_same_front_and_objectives_as_a_list():
    a = ridecli.pareto(CONFIGS / "pareto-quarter-car.yaml", ["aw_seat", "dtl_front"], 60,
                       vehicle=CONFIGS / "quarter-car.yaml", population=20, seed=5)
    b = ridecli.pareto(CONFIGS / "pareto-quarter-car.yaml", "aw_seat,dtl_front", 60,
                       vehicle=CONFIGS / "quarter-car.yaml", population=20, seed=5)
    assert a.rows == b.rows and a.nfev == 60


def test_objectives_per_speed_and_summed_against_ride_simulate():
    front = ridecli.pareto(CONFIGS / "pareto-quarter-car.yaml",
                           ["aw_seat@40", "aw_seat@100", "dtl_front", "aw_seat@40+aw_seat@100"],
                           20, vehicle=CONFIGS / "quarter-car.yaml", population=20,
                           speeds="40,100")
    assert [o["column"] for o in front.objectives] == [
        "aw_seat_at_40kmh", "aw_seat_at_100kmh", "dtl_front",
        "aw_seat_at_40kmh_plus_aw_seat_at_100kmh"]
    rows = ridecli.simulate(vehicle=CONFIGS / "quarter-car.yaml", method="frequency",
                            damping="equivalent", speeds="40,100").rows
    original = front.original
    # the same exact solution of the original on the same quadrature nodes: to rounding
    assert original["aw_seat_at_40kmh"] == pytest.approx(rows[0]["aw_seat"], rel=1e-12)
    assert original["aw_seat_at_100kmh"] == pytest.approx(rows[1]["aw_seat"], rel=1e-12)
    assert original["dtl_front"] == pytest.approx(
        (rows[0]["dtl_front"] + rows[1]["dtl_front"]) / 2, rel=1e-12)  # the mean over speeds
    assert original["aw_seat_at_40kmh_plus_aw_seat_at_100kmh"] == pytest.approx(
        rows[0]["aw_seat"] + rows[1]["aw_seat"], rel=1e-12)


@pytest.mark.parametrize("arguments, expected", [
    (["--objectives", "aw_seat,foo"], "[objectives] expected a response of the vehicle"),
    (["--objectives", "aw_seat"], "[objectives] expected at least two objectives"),
    (["--objectives", "aw_seat+dtl_front,sws_front"], "[objectives -> 0] expected a sum of "
                                                      "responses of one unit"),
    (["--set", "pareto.constraints=[dtl_rear]"], "[constraints -> 0] expected a constraint"),
    (["--compare", "/nonexistent/best.yaml"], "/nonexistent/best.yaml: cannot read"),
    (["--objectives", "aw_seat@80,dtl_front"], "[objectives -> 0] objective aw_seat@80: "
                                               "expected a speed among the objective speeds"),
    (["--method", "frequency", "--damping", "nonlinear"], "[method, damping] method "
                                                          "'frequency' solves the linear"),
    # one objective twice, written two ways (review of issue 11): at one speed key is key@speed
    (["--objectives", "aw_seat,aw_seat@60"], "[objectives -> 1] expected each objective "
                                             "once, got aw_seat@60, the same as aw_seat"),
    (["--objectives", "dtl_front,sws_front+sws_front"], "[objectives -> 1] objective "
                                                        "sws_front+sws_front: expected each "
                                                        "part once"),
    (["--objectives", "aw_seat@40+aw_seat@80,aw_seat@80+aw_seat@40", "--speeds", "40,80"],
     "[objectives -> 1] expected each objective once"),
])
def test_bad_input_is_one_line(arguments, expected):
    result = invoke([*QUARTER, "--budget", "20", *arguments])
    assert result.exit_code == 1, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], result.stderr


@pytest.mark.parametrize("vehicle", ["vehicle.yaml", "tandem.yaml"])
def test_every_truck_runs_the_default_study(vehicle):
    result = invoke(["pareto", "--vehicle", CONFIGS / vehicle, "--budget", "40", "--json"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    check_document(document)
    assert document["algorithm"] == "nsga3" and document["nfev"] == 40
    assert len(document["constraints"]) == 7  # eqs. (24)-(26) of both axles, all kept


@pytest.mark.slow
def test_workers_give_the_serial_run_to_the_bit():
    arguments = [*QUARTER, "--budget", "60", "--population", "20", "--json"]
    serial, parallel = invoke(arguments), invoke([*arguments, "--workers", "2"])
    assert serial.exit_code == 0 and parallel.exit_code == 0, parallel.output
    assert json.loads(serial.stdout)["evaluations"] == json.loads(parallel.stdout)["evaluations"]


def test_a_compared_design_keeps_the_document_in_the_schema():
    """--compare adds a 'compared' section whose units name only keys its records have (a
    marked design has no evaluation number; the schema check used to fail on it)."""
    result = invoke([*QUARTER, "--budget", "60", "--population", "20", "--json",
                     "--compare", str(CONFIGS / "quarter-car.yaml")])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["compared"] and "evaluation" not in document["section_units"]["compared"]
    check_document(document)


def test_compare_refuses_a_design_of_another_vehicle_before_the_run():
    """A quarter-car front does not mark a truck design (review of issue 11): one line naming
    the file, and no evaluation spent (the budget below would take minutes on the truck)."""
    done = ride("pareto", "--vehicle", "configs/quarter-car.yaml", "--config",
                "configs/pareto-quarter-car.yaml", "--compare",
                "results/optimise/best-pso.yaml", "--budget", "100000")
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines() == [
        "error: results/optimise/best-pso.yaml: [bodies, links] expected a design of the "
        "study's vehicle (its bodies and links), got another vehicle's"]


def test_a_tyre_load_constraint_by_its_name_without_speed_is_kept_at_every_speed():
    """``constraints: [dtl_front]`` keeps eq. (26) at each objective speed (review of issue 11:
    the name without its speed was refused, so a condition set could keep it only by keeping
    every constraint)."""
    result = invoke([*QUARTER, "--speeds", "40,80", "--budget", "20", "--population", "10",
                     "--set", "pareto.constraints=[dtl_front]", "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["constraints"] == [
        {"constraint": "dtl_front@40km/h"}, {"constraint": "dtl_front@80km/h"}]


def test_over_conditions_a_constraint_by_its_name_holds_at_every_condition():
    robust = ["pareto", "--vehicle", "configs/quarter-car.yaml", "--config",
              "configs/pareto-robust-quarter-car.yaml", "--budget", "60", "--population", "20"]
    refused = invoke([*robust, "--set", "pareto.constraints=[dtl_front@40km/h]"])
    assert refused.exit_code == 1 and "[constraints -> 0] constraint dtl_front@40km/h: " \
        "expected no @speed with conditions" in refused.stderr
    # class B only (class D's tyre loads exceed 1/3 everywhere in the box)
    result = invoke([*robust, "--set", "pareto.constraints=[dtl_front]", "--set",
                     "pareto.conditions.roads={B: {weight: 1}}", "--json"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["constraints"] == [{"constraint": "dtl_front"}]
    assert document["rows"], "no feasible design: the test would prove nothing"
    records = document["conditions"]
    assert {record["condition"] for record in records} == {
        f"{load}_b_{speed}kmh" for load in ("laden", "unladen") for speed in (40, 80)}
    assert all(record["feasible"] for record in records)  # the chosen designs, everywhere


def test_the_api_writes_out_and_resumes_an_interrupted_run(tmp_path):
    """``ridecli.pareto(out=..., resume=...)`` as ``--out`` and ``--resume``: the resumed
    run's files equal an uninterrupted run's, byte for byte (review of issue 11: only the
    command line had them)."""
    def interrupt(name, nfev, budget, *_):
        if nfev >= 40:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        study.pareto(_setup(), tmp_path / "run", progress=interrupt)
    with pytest.raises(ridecli.ConfigError, match="drop budget"):
        ridecli.pareto(resume=tmp_path / "run", budget=10)
    resumed = ridecli.pareto(resume=tmp_path / "run")
    whole = ridecli.pareto(CONFIGS / "pareto-quarter-car.yaml", vehicle=CONFIGS /
                           "quarter-car.yaml", budget=80, population=20, out=tmp_path / "whole")
    assert resumed.to_dict() == whole.to_dict()
    for name in ("pareto.csv", "pareto.json", "evaluations.csv", "design-knee.yaml"):
        assert (tmp_path / "run" / name).read_bytes() == (tmp_path / "whole" / name
                                                          ).read_bytes(), name
    assert not (tmp_path / "run" / study.CHECKPOINT).exists()
