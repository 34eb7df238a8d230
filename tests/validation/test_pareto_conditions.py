"""``ride pareto`` over an operating-condition set (``conditions`` in the pareto config): each
objective the aggregate over the conditions, against each condition run as its own plain
single-condition ``ride pareto`` and the textbook aggregates; a one-condition set against the
plain run; bad condition blocks as one line."""

import copy
import json

import numpy as np
import pytest
from typer.testing import CliRunner

import ridecli
from ridecli import studies
from ridecli.cli import app
from ridecli.studies import pareto as study
from tests.conftest import CONFIGS, check_document

QUARTER = CONFIGS / "quarter-car.yaml"
#: The unladen load case of the quarter car: vehicle path -> value.
UNLADEN = {("bodies", "body", "mass"): 1400, ("static_load", "front"): 1400}
LOADS = {"laden": {"weight": 1}, "unladen": {"weight": 3, "set": {
    ".".join(path): value for path, value in UNLADEN.items()}}}
ROADS = {"B": {"weight": 1}, "D": {"weight": 2}}
SPEEDS, SPEED_WEIGHTS = [40, 80], [1, 2]


def config(**conditions):
    """The quarter car's pareto config (frequency method, no constraints), small budget."""
    document = {"variables": {
        "kfs": {"path": "suspension.front.stiffness", "lower": 100000, "upper": 400000},
        "cf": {"path": "suspension.front.damping", "lower": 1000, "upper": 12000}},
        "objectives": ["aw_seat", "dtl_front"], "constraints": [], "speeds": SPEEDS,
        "method": "frequency", "damping": "equivalent", "population": 10, "budget": 30}
    if conditions:
        document["conditions"] = conditions
    return document


def condition_values(designs, load, road, speed, tmp_path, every_constraint=False):
    """Each design's (aw_seat, dtl_front) at one condition, by a plain single-condition ride
    pareto run of that vehicle, road and speed marking the design's vehicle file, and whether
    it keeps there the constraints kept (none, or with ``every_constraint`` all the vehicle
    has)."""
    files = []
    for i, design in enumerate(designs):
        vehicle = copy.deepcopy(design)
        for path, value in UNLADEN.items() if load == "unladen" else ():
            node = vehicle
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = value
        path = tmp_path / f"{load}-{road}-{speed}-{i}.yaml"
        path.write_text(json.dumps(vehicle))  # JSON is YAML
        files.append(path)
    overrides = [f"road.class={road}"] + ([f"{'.'.join(p)}={v}" for p, v in UNLADEN.items()]
                                          if load == "unladen" else [])
    plain = {**config(), "speeds": [speed], "budget": 4, "population": 4}
    if every_constraint:
        del plain["constraints"]
    found = ridecli.pareto(plain, vehicle=QUARTER, compare=files, overrides=overrides)
    return (np.array([[c["aw_seat"], c["dtl_front"]] for c in found.compared]),
            np.array([c["feasible"] for c in found.compared]))


@pytest.mark.parametrize("aggregate", ["mean", "mean_sd", "worst"])
def test_aggregates_against_each_condition_run_alone(aggregate, tmp_path):
    result = ridecli.pareto(config(aggregate=aggregate, k=2.0, loads=LOADS, roads=ROADS,
                                   speed_weights=SPEED_WEIGHTS), vehicle=QUARTER, seed=3)
    check_document(result.to_dict())
    assert type(result).from_dict(result.to_dict()).to_dict() == result.to_dict()
    names = list(result.chosen)
    designs = [result.designs[name] for name in names]
    rows = [result.evaluations[result.chosen[name]] for name in names]
    values, weights = [], []
    for load, load_case in LOADS.items():
        for road, road_case in ROADS.items():
            for speed, speed_weight in zip(SPEEDS, SPEED_WEIGHTS, strict=True):
                values.append(condition_values(designs, load, road, speed, tmp_path)[0])
                weights.append(load_case["weight"] * road_case["weight"] * speed_weight)
    values, weights = np.stack(values, axis=-1), np.array(weights, dtype=float)  # (D, 2, C)
    assert len(weights) == 8 and result.settings["conditions"] == 8
    assert np.all(np.ptp(values, axis=-1) > 0)  # the conditions differ: the test can tell
    mean = np.sum(values * weights, axis=-1) / np.sum(weights)
    sd = np.sqrt(np.sum(weights * (values - mean[..., None]) ** 2, axis=-1) / np.sum(weights))
    expected = {"mean": mean, "mean_sd": mean + 2.0 * sd, "worst": values.max(axis=-1)}[aggregate]
    found = np.array([[row["aw_seat"], row["dtl_front"]] for row in rows])
    # the same exact linear solution on the same quadrature nodes (each condition's original's)
    # for both: equal to rounding; 1e-12 allows for the order of the weighted sums
    np.testing.assert_allclose(found, expected, rtol=1e-12)
    # conditions.csv's records: each chosen design at each condition, as run alone
    records = result.conditions
    assert len(records) == len(names) * 8
    for d, name in enumerate(names):
        mine = [r for r in records if r["design"] == name]
        assert [r["weight"] for r in mine] == list(weights)
        np.testing.assert_allclose([[r["aw_seat"], r["dtl_front"]] for r in mine],
                                   values[d].T, rtol=1e-12)  # as above


def test_every_constraint_must_hold_at_every_condition(tmp_path):
    robust = config(loads=LOADS, roads=ROADS, speed_weights=SPEED_WEIGHTS)
    del robust["constraints"]  # all the quarter car has: eqs. (24)-(25) front, eq. (26)
    result = ridecli.pareto(robust, vehicle=QUARTER, compare=[QUARTER], budget=10)
    names = ["static_deflection_front", "frequency_front", "dtl_front"]
    assert [c["constraint"] for c in result.constraints] == names  # eq. (26) at each speed
    assert result.chosen == {} and result.conditions == []  # none keeps eq. (26) on D
    vehicle = ridecli.load_vehicle(QUARTER).model_dump(mode="json", by_alias=True,
                                                      exclude_none=True)
    feasible = [condition_values([vehicle], load, road, speed, tmp_path, True)[1][0]
                for load in LOADS for road in ROADS for speed in SPEEDS]
    assert any(feasible) and not all(feasible)  # so "every" and "any" differ here
    assert result.compared[0]["feasible"] is False
    assert not any(e["feasible"] for e in result.evaluations)


def test_one_condition_reproduces_the_plain_run_to_the_bit():
    plain = {**config(), "speeds": [60]}
    one = {**plain, "conditions": {"aggregate": "mean_sd", "k": 1.5}}  # SD 0 over one
    a = ridecli.pareto(plain, vehicle=QUARTER, seed=2)
    b = ridecli.pareto(one, vehicle=QUARTER, seed=2)
    assert b.rows == a.rows and b.evaluations == a.evaluations and b.chosen == a.chosen
    assert b.original == a.original and b.convergence == a.convergence
    assert a.conditions is None and "conditions" not in a.to_dict()
    assert [r["condition"] for r in b.conditions] == ["nominal_nominal_60kmh"] * len(b.chosen)


def test_resume_over_conditions_gives_the_uninterrupted_run(tmp_path):
    def setup():
        return studies.load_setup(QUARTER, sections=("vehicle", "road", "run", "pareto"),
                                  pareto=CONFIGS / "pareto-robust-quarter-car.yaml",
                                  overrides=["pareto.budget=40", "pareto.population=10"])

    def interrupt(name, nfev, budget, *_):
        if nfev >= 20:
            raise KeyboardInterrupt

    whole = study.pareto(setup())
    with pytest.raises(KeyboardInterrupt):
        study.pareto(setup(), tmp_path, progress=interrupt)
    resumed = study.pareto(setup(), tmp_path, resume=True)
    assert resumed.evaluations == whole.evaluations and resumed.conditions == whole.conditions


def test_cli_writes_conditions_csv_and_compares_over_the_set(tmp_path):
    out = tmp_path / "robust"
    arguments = ["pareto", "--vehicle", QUARTER, "--config",
                 CONFIGS / "pareto-robust-quarter-car.yaml", "--budget", "20",
                 "--population", "10", "--compare", QUARTER]
    result = CliRunner().invoke(app, [str(a) for a in [*arguments, "--out", out]])
    assert result.exit_code == 0, result.output
    document = json.loads((out / "pareto.json").read_text())  # the schema: test above
    assert len(document["conditions"]) == 8 * len(document["chosen"])
    header = (out / "conditions.csv").read_text().splitlines()[0]
    assert header == ("design,evaluation,condition,load,road,speed [km/h],weight [-],"
                      "aw_seat [m/s^2],dtl_front [-],feasible")
    # the original vehicle file marked over the set is the original design's aggregate
    # (the same evaluations of the same vehicles: to rounding)
    compared, original = document["compared"][0], document["original"][0]
    assert compared["aw_seat"] == pytest.approx(original["aw_seat"], rel=1e-12)
    assert compared["dtl_front"] == pytest.approx(original["dtl_front"], rel=1e-12)


@pytest.mark.parametrize("arguments, expected", [
    (["--set", "pareto.conditions.aggregate=median"],
     "[conditions -> aggregate] "),
    (["--set", "pareto.conditions.speed_weights=[1]"],
     "[conditions -> speed_weights] expected a weight per speed (2), got 1"),
    (["--set", "pareto.conditions.loads.heavy.set={suspension.front.stiffness: 1}"],
     "[conditions -> loads -> heavy -> set -> suspension.front.stiffness] expected a field "
     "that is no design variable"),
    (["--set", "pareto.conditions.loads.heavy.set={bodies.body.mass: -1}"],
     "conditions.loads.heavy: [bodies -> body -> mass] Input should be greater than 0"),
    (["--objectives", "aw_seat@40,dtl_front"],
     "[objectives -> 0] objective aw_seat@40: expected no @speed with conditions"),
])
def test_bad_conditions_are_one_line(arguments, expected):
    result = CliRunner().invoke(app, [str(a) for a in [
        "pareto", "--vehicle", QUARTER, "--config", CONFIGS / "pareto-robust-quarter-car.yaml",
        "--budget", "10", "--population", "10", *arguments]])
    assert result.exit_code == 1, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], result.stderr
