"""Robust design over operating conditions (``optimise.conditions``, issue 11).

The aggregate of a design is compared with each condition run as its own single-condition
problem (the configs with that condition's overrides given as ``--set``, one objective speed),
aggregated here by the textbook formulas; a one-condition set reproduces the plain problem to
the bit.
"""

import json
import math

import numpy as np
import pytest
from conftest import CONFIGS, interrupt_when, ride

from ridecli.studies import load_setup
from ridecli.studies.conditions import RobustProblem
from ridecli.studies.optimisation import build_problem

SECTIONS = ("vehicle", "road", "run", "optimise")
QUARTER = CONFIGS / "quarter-car.yaml"
QUARTER_OPTIMISE = CONFIGS / "optimise-quarter-car.yaml"

#: Two load cases of the quarter car and two roads; with speeds 40 and 80 km/h, 8 conditions.
LOADS = {"laden": (1.0, []),
         "unladen": (3.0, ["bodies.body.mass=1400", "static_load.front=1400"])}
ROADS = {"B": (1.0, ["road.class=B"]), "D": (0.5, ["road.class=D", "constraints.dtl_max=0.9"])}
SPEEDS = {40.0: 2.0, 80.0: 1.0}
CONDITIONS = ("optimise.conditions={loads: {laden: {weight: 1}, unladen: {weight: 3, set: "
              "{bodies.body.mass: 1400, static_load.front: 1400}}}, roads: {B: {weight: 1}, "
              "D: {weight: 0.5, set: {constraints.dtl_max: 0.9}}}, speed_weights: [2, 1]%s}")


def robust(aggregate):
    extra = f", aggregate: {aggregate}, k: 1.5" if aggregate else ""
    setup = load_setup(vehicle=QUARTER, optimise=QUARTER_OPTIMISE, sections=SECTIONS,
                       overrides=[CONDITIONS % extra, "optimise.objective.speeds=[40, 80]"])
    return build_problem(setup)


def designs(problem, count=5, seed=3):
    rng = np.random.default_rng(seed)
    return problem.lower + rng.random((count, len(problem.lower))) * (
        problem.upper - problem.lower)


def independent():
    """Each condition as its own single-condition problem, with its weight."""
    found = []
    for load_weight, load_set in LOADS.values():
        for road_weight, road_set in ROADS.values():
            for speed, speed_weight in SPEEDS.items():
                setup = load_setup(vehicle=QUARTER, optimise=QUARTER_OPTIMISE,
                                   sections=SECTIONS, overrides=[
                                       *load_set, *road_set,
                                       f"optimise.objective.speeds=[{speed}]"])
                found.append((load_weight * road_weight * speed_weight, build_problem(setup)))
    return found


@pytest.fixture(scope="module")
def per_condition():
    problem = robust(None)
    x = designs(problem)
    values = [(weight, *single.evaluate(x)) for weight, single in independent()]
    return x, values


def test_eight_conditions_in_order(per_condition):
    problem = robust(None)
    assert isinstance(problem, RobustProblem)
    assert [c.name for c in problem.conditions] == [
        f"{load}_{road.lower()}_{speed:g}kmh" for load in LOADS for road in ROADS
        for speed in SPEEDS]
    assert list(problem.condition_weights) == [w for w, _, _ in per_condition[1]]


@pytest.mark.parametrize("aggregate", ["mean", "mean_sd", "worst"])
def test_aggregate_equals_the_conditions_run_alone(per_condition, aggregate):
    x, values = per_condition
    problem = robust(aggregate if aggregate != "mean" else None)  # mean is the default
    objective, constraints = problem.evaluate(x)
    for d in range(len(x)):
        pairs = [(w, f[d]) for w, f, _ in values]
        total = sum(w for w, _ in pairs)
        mean = sum(w * f for w, f in pairs) / total
        if aggregate == "mean":
            expected = mean
        elif aggregate == "mean_sd":
            expected = mean + 1.5 * math.sqrt(sum(w * (f - mean) ** 2 for w, f in pairs)
                                              / total)
        else:
            expected = max(f for _, f in pairs)
        # the same sums in another order: equal to a few ulps of values near 3
        assert objective[d] == pytest.approx(expected, rel=1e-13, abs=0)
    # each constraint is the worst over the conditions: exact (a maximum rounds nothing)
    np.testing.assert_array_equal(constraints, np.max([g for _, _, g in values], axis=0))


def test_the_conditions_differ(per_condition):
    """The test above would be vacuous if the overrides changed nothing."""
    _, values = per_condition
    objectives = np.array([f for _, f, _ in values])
    assert np.ptp(objectives[:, 0]) > 0.05  # designs' objectives spread over the conditions


def test_one_condition_reproduces_the_plain_problem_to_the_bit():
    plain = build_problem(load_setup(sections=SECTIONS))
    single = build_problem(load_setup(sections=SECTIONS,
                                      overrides=["optimise.conditions={}"]))
    assert isinstance(single, RobustProblem) and len(single.conditions) == 1
    x = designs(plain, count=6)
    for a, b in zip(plain.evaluate(x), single.evaluate(x), strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.slow
def test_robust_run_writes_the_conditions_table(tmp_path):
    out = tmp_path / "run"
    result = ride("optimise", "--algo", "pso", "--vehicle", str(QUARTER), "--config",
                  str(QUARTER_OPTIMISE), "--budget", "40", "--final-realisations", "1",
                  "--speeds", "40,80", "--set", CONDITIONS % "", "--out", str(out), "--json")
    assert result.returncode == 0, result.stderr[-2000:]
    document = json.loads(result.stdout)
    assert document["objective"]["conditions"] == 8
    table = document["conditions"]
    assert len(table) == 2 * 8  # Original and PSO at every condition
    assert {row["design"] for row in table} == {"Original", "PSO"}
    original = [row for row in table if row["design"] == "Original"]
    assert all(row["objective"] == pytest.approx(3.0, rel=1e-12) for row in original)
    header = (out / "conditions.csv").read_text().splitlines()[0]
    assert header.startswith("design,condition,load,road,speed [km/h],weight [-],objective [-]"
                             ",f1 aw_seat [m/s^2],f2 sws_front [mm],f4 dtl_front [-]")
    # the time-domain check is the aggregate too: the original's is 3 by construction
    assert document["rows"][0]["time_objective"] == pytest.approx(3.0, rel=1e-12)


@pytest.mark.parametrize(("conditions", "expected"), [
    ({"loads": {"a": {"set": {"bodies.frame.mas": 1}}}},
     "conditions.loads.a: [bodies -> frame -> mas] unknown field"),
    ({"loads": {"a": {"set": {"bodies.frame.mass": -1}}}},
     "conditions.loads.a: [bodies -> frame -> mass] Input should be greater than 0, got -1"),
    ({"speed_weights": [1, 2]}, ": [conditions -> speed_weights] expected a weight per "
     "objective speed (1), got 2"),
    ({"loads": {}}, ": [conditions -> loads] "),
    ({"roads": {"B": {"weight": 0}}}, ": [conditions -> roads] "),
    ({"aggregate": "median"}, ": [conditions -> aggregate] "),
    ({"loads": {"a": {"set": {"run.duration": 3}}}},
     ": [conditions -> loads -> a -> set -> run.duration] expected a vehicle or road.* path"),
    ({"loads": {"a": {"set": {"suspension.front.stiffness": 4e5}}}},
     "[conditions -> loads -> a -> set -> suspension.front.stiffness] expected a field that "
     "is no design variable, got that of 'kfs'"),
    ({"loads": {"a_b": {}, "a": {}}, "roads": {"c": {}, "b_c": {}}},
     ": [conditions] expected case names that make distinct condition names, got "
     "'a_b_c_60kmh' twice"),
    ({"roads": {"X": {"set": {"road.class": "Z"}}}},
     "conditions.roads.X: [class] Input should be 'A'"),
])
def test_bad_condition_sets_are_one_line_errors(tmp_path, conditions, expected):
    from ridecli import config

    document = config.default_document("optimise") | {"conditions": conditions}
    path = tmp_path / "robust.yaml"
    path.write_text(config.yaml_text(document))
    result = ride("optimise", "--algo", "pso", "--budget", "10", "--config", str(path))
    assert result.returncode == 1
    line = result.stderr.strip()
    assert "\n" not in line and "Traceback" not in line, result.stderr
    assert line.startswith(f"error: {path}"), line
    assert expected in line, line


def test_best_designs_are_the_vehicle_as_configured():
    """best-<algo>.yaml is the configured vehicle with the design, whichever case is first."""
    setup = load_setup(vehicle=QUARTER, optimise=QUARTER_OPTIMISE, sections=SECTIONS,
                       overrides=["optimise.conditions={loads: {light: {set: "
                                  "{bodies.body.mass: 1400, static_load.front: 1400}}}}"])
    problem = build_problem(setup)
    document = problem.build.document_of(problem.upper)
    assert document["bodies"]["body"]["mass"] == 2000  # configs/quarter-car.yaml's
    assert document["static_load"]["front"] == 2000
    assert document["suspension"]["front"]["stiffness"] == problem.upper[0]


@pytest.mark.slow
def test_a_robust_run_resumes_after_ctrl_c_to_the_same_result(tmp_path):
    out = tmp_path / "run"
    arguments = ["optimise", "--algo", "ga,pso", "--budget", "120", "--final-realisations", "1",
                 "--vehicle", str(QUARTER), "--config", str(QUARTER_OPTIMISE), "--speeds",
                 "40,80", "--set", CONDITIONS % ", aggregate: worst"]
    code, stderr = interrupt_when([*arguments, "--out", out], out / "checkpoints" / "pso.npz")
    assert code == 130, stderr
    resumed = ride("optimise", "--resume", str(out), "--json")
    assert resumed.returncode == 0, resumed.stderr
    reference = ride(*arguments, "--json")
    first, second = json.loads(resumed.stdout), json.loads(reference.stdout)
    for document in (first, second):
        for record in document["rows"] + document["results"]:
            record.pop("wall_time")
    for key in ("rows", "results", "conditions", "constraints"):
        assert first[key] == second[key], key
