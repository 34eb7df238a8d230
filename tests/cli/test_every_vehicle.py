"""Every shipped vehicle through every command (issue 9): each vehicle file in configs/ with
each simulate method, compare-damping, optimise (PSO and DIRECT, with the vehicle's shipped
optimise config) and sweep with and without the optimise run's best design. Short runs, tiny
budgets, 2 realisations: smoke tests with cross-checks between commands."""

import csv
import json

import pytest
import yaml
from conftest import CONFIGS, SHORT, ride

#: Vehicle files: every configs/*.yaml with bodies (today quarter-car, tandem, vehicle).
VEHICLES = sorted(path.stem for path in CONFIGS.glob("*.yaml")
                  if "bodies" in (yaml.safe_load(path.read_text()) or {}))
FEW = ["--realisations", "2", "--speeds", "40,60", *SHORT]


def _optimise_config(name):
    """The vehicle's shipped optimise config: optimise-<name>.yaml, else the paper's."""
    own = CONFIGS / f"optimise-{name}.yaml"
    return own if own.exists() else CONFIGS / "optimise.yaml"


def _ok(result):
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    return result


@pytest.fixture(scope="module", params=VEHICLES)
def optimised(request, tmp_path_factory):
    """(vehicle name, --vehicle arguments, the optimise run's directory)."""
    name = request.param
    vehicle = ["--vehicle", str(CONFIGS / f"{name}.yaml")]
    out = tmp_path_factory.mktemp(f"optimise-{name}")
    _ok(ride("optimise", *vehicle, "--config", _optimise_config(name), "--algo", "pso,direct",
             "--budget", "40", "--set", "optimise.algorithms.pso.population=10",
             "--final-realisations", "2", "--out", out, *SHORT))
    return name, vehicle, out


@pytest.mark.parametrize("method", ["time", "frequency", "statlin"])
def test_simulate_every_method_has_the_constraints_of_its_axles(optimised, method):
    name, vehicle, _ = optimised
    document = json.loads(_ok(ride("simulate", *vehicle, "--method", method, *FEW,
                                   "--json")).stdout)
    config = yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())
    axles = [axle for axle in ("front", "rear")
             if axle in config["suspension"] and axle in config["static_load"]]
    expected = [f"static_deflection_{axle}" for axle in axles]
    expected += ["stiffness_ratio"] * (len(axles) == 2)
    expected += [f"frequency_{axle}" for axle in axles]
    dtl = [key[4:] for key in document["rows"][0] if key.startswith("dtl_")
           and not key.endswith("_se")]
    expected += [f"dtl_{axle}@{speed}km/h" for axle in dtl for speed in (40, 60)]
    assert [c["constraint"] for c in document["constraints"]] == expected
    for record in document["constraints"]:
        assert (record["standard_error"] is not None) == (method == "time"
                                                          and record["equation"] == "26")


def test_compare_damping(optimised):
    _, vehicle, _ = optimised
    document = json.loads(_ok(ride("compare-damping", *vehicle, *FEW, "--json")).stdout)
    assert {row["model"] for row in document["rows"]} >= {"nonlinear", "equivalent", "statlin"}


def test_optimise_writes_table3_constraints_and_best_designs(optimised):
    name, _, out = optimised
    with open(out / "table3.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert [row["design"] for row in rows] == ["Original", "PSO", "DIRECT"]
    with open(out / "constraints.csv") as handle:
        constraints = list(csv.DictReader(handle))
    assert {row["verdict"] for row in constraints} <= {"yes", "no", "uncertain"}
    assert (out / "best-pso.yaml").exists() and (out / "best-direct.yaml").exists()


def test_sweep_with_and_without_the_best_design(optimised):
    """The original's Table 4 rows are the same with and without --design (the same roads);
    the Optimized f1 row equals simulate of the best design over those roads (to rounding)."""
    _, vehicle, out = optimised
    alone = json.loads(_ok(ride("sweep", *vehicle, *FEW, "--json")).stdout)
    design = out / "best-pso.yaml"
    paired = json.loads(_ok(ride("sweep", *vehicle, *FEW, "--design", design,
                                 "--json")).stdout)
    original = [row for row in paired["table4"] if row["row"] == "Original"]
    assert original == alone["table4"]
    optimized = [row for row in paired["table4"] if row["row"] == "Optimized"
                 and row["term"] == "f1"]
    simulated = json.loads(_ok(ride("simulate", "--vehicle", design, *FEW, "--json")).stdout)
    assert {row["response"] for row in optimized} == {"aw_seat"}
    for mine, row in zip(optimized, simulated["rows"], strict=True):
        assert mine["speed_kmh"] == row["speed_kmh"]
        assert mine["value"] == pytest.approx(row["aw_seat"], rel=1e-12)


def test_road_exports_the_profile():
    """`ride road` takes no vehicle (its default length is the built-in truck's need)."""
    result = _ok(ride("road", "--length", "20"))
    assert result.stdout.splitlines()[0] == "distance [m],elevation [m]"
    assert len(result.stdout.splitlines()) == 1 + 2001
