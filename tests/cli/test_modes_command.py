"""``ride modes`` on the command line: every shipped vehicle with both damping models, its
JSON against the schema, the --out files, the linearisation against statlin's own
coefficients, and bad input (one line with the field path, exit 1; bad usage exit 2)."""

import csv
import json

import pytest
import yaml
from conftest import CONFIGS, check_document, ride

#: Vehicle files: every configs/*.yaml with bodies (today quarter-car, tandem, vehicle).
VEHICLES = sorted(path.stem for path in CONFIGS.glob("*.yaml")
                  if "bodies" in (yaml.safe_load(path.read_text()) or {}))


def _document(*arguments):
    result = ride("modes", *arguments, "--json")
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    return json.loads(result.stdout)


def _coordinates(name):
    """Heave of every body and pitch of those with an inertia: the vehicle's coordinates."""
    bodies = yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())["bodies"]
    return len(bodies) + sum("pitch_inertia" in body for body in bodies.values())


@pytest.mark.parametrize("damping", ["equivalent", "nonlinear"])
@pytest.mark.parametrize("name", VEHICLES)
def test_every_vehicle_has_a_mode_per_coordinate(name, damping):
    document = _document("--vehicle", CONFIGS / f"{name}.yaml", "--damping", damping)
    check_document(document)
    count = _coordinates(name)
    assert [row["mode"] for row in document["rows"]] == list(range(1, count + 1))
    frequencies = [row["frequency"] for row in document["rows"]]
    assert frequencies == sorted(frequencies) and frequencies[0] > 0
    assert len(document["shapes"]) == count * count
    oscillating = [m for m in document["damped_modes"] if m["kind"] == "oscillating"]
    assert 2 * len(oscillating) + len(document["damped_modes"]) - len(oscillating) == 2 * count
    assert document["damping"] == damping
    assert ("statlin" in document) == (damping == "nonlinear")


def test_the_truck_modes_are_named_by_body_and_motion():
    names = [row["name"] for row in _document()["rows"]]
    for expected in ("frame bounce", "seat heave", "front axle hop", "rear axle hop",
                     "cab pitch"):
        assert expected in names
    tandem = [row["name"] for row in _document("--vehicle", CONFIGS / "tandem.yaml")["rows"]]
    assert "rear bogie pitch" in tandem and "rear bogie hop" in tandem


def test_nonlinear_damping_uses_statlins_coefficients_at_the_speed():
    """--damping nonlinear at 80 km/h equals the equivalent model with the links' damping set
    to the c_eq that ride simulate --method statlin reports at 80 km/h."""
    simulated = ride("simulate", "--method", "statlin", "--speeds", "80", "--json")
    assert simulated.returncode == 0, simulated.stderr
    coefficients = {r["link"]: r["c_eq"] for r in json.loads(simulated.stdout)["statlin"]}
    linearised = _document("--damping", "nonlinear", "--speed", "80")
    assert linearised["speed_kmh"] == 80.0
    assert {r["link"]: r["c_eq"] for r in linearised["statlin"]} == coefficients
    overrides = [item for link, value in coefficients.items()
                 for item in ("--set", f"{link}.damping={value!r}")]
    by_hand = _document(*overrides)
    assert by_hand["damped_modes"] == linearised["damped_modes"]
    assert by_hand["rows"] != _document()["rows"]  # the damping did change


def test_a_speed_with_equivalent_damping_is_noted_not_silently_ignored():
    result = ride("modes", "--speed", "80")
    assert result.returncode == 0, result.stderr
    assert "applies to damping nonlinear only" in result.stderr
    assert json.loads(ride("modes", "--speed", "80", "--json").stdout)["rows"] == _document()[
        "rows"]


@pytest.mark.slow
def test_out_writes_the_tables_the_json_and_the_figure(tmp_path):
    out = tmp_path / "modes"
    result = ride("modes", "--vehicle", CONFIGS / "tandem.yaml", "--out", out)
    assert result.returncode == 0, result.stderr
    document = json.loads((out / "modes.json").read_text())
    check_document(document)
    assert (out / "modes.png").read_bytes().startswith(b"\x89PNG")
    for name, records, units in (
            ("modes.csv", document["rows"], document["units"]),
            ("damped-modes.csv", document["damped_modes"],
             document["section_units"]["damped_modes"]),
            ("mode-shapes.csv", document["shapes"], document["section_units"]["shapes"])):
        with open(out / name) as stream:
            table = list(csv.reader(stream))
        assert table[0] == [key if unit is None else f"{key} [{unit}]"
                            for key, unit in units.items()]
        assert len(table) == 1 + len(records)


@pytest.mark.parametrize(("arguments", "expected"), [
    (["--speed", "-5"], "--speed -5: [speeds]"),
    (["--set", "bodies.cab.mass=-1"], "--set bodies.cab.mass=-1: [bodies -> cab -> mass]"),
    (["--damping", "nonlinear", "--set", "run.speeds=40,80"],
     "--set run.speeds=40,80: [speeds] expected one speed"),
    (["--set", "optimise.budget=10"], "this command reads no optimise config"),
])
def test_bad_input_is_one_line_with_the_field_path(arguments, expected):
    result = ride("modes", *arguments)
    assert result.returncode == 1
    assert expected in result.stderr and "Traceback" not in result.stderr
    assert result.stderr.count("\n") == 1
    assert result.stdout == ""


def test_bad_usage_exits_2():
    result = ride("modes", "--damping", "linear")
    assert result.returncode == 2 and "Traceback" not in result.stderr


def test_a_road_given_with_equivalent_damping_is_noted():
    """The road matters to --damping nonlinear only; given with equivalent damping it is
    noted, as --speed is (review of issue 12: it was ignored silently)."""
    done = ride("modes", "--vehicle", "configs/quarter-car.yaml", "--road",
                "configs/road-class-d.yaml")
    assert done.returncode == 0, done.stderr
    assert "note: the road applies to damping nonlinear only" in done.stderr
