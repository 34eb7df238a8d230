"""Every command's JSON (``--json`` and the ``*.json`` files of ``--out``), and every committed
JSON of ``results/``, against the one documented schema (docs/schema/ride-output.schema.json,
docs/json.md), and the rules a JSON Schema cannot state: every key of ``rows`` (and of each
section with units) has its unit, and the CSV headers are ``name [unit]`` of the units map.

The runs are small (frequency or statlin methods, short time runs, tiny budgets): the layout is
under test here, not the numbers.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import jsonschema
import pytest
from typer.testing import CliRunner

from ridecli.cli import app

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = json.loads((ROOT / "docs" / "schema" / "ride-output.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)

#: Short time-domain runs: two roads of 4 s after a 1 s transient.
SHORT = ["--duration", "4", "--transient", "1", "--realisations", "2"]

COMMANDS = {
    "simulate": ["simulate", "--method", "frequency", "--speeds", "40,80"],
    "simulate-time": ["simulate", "--speeds", "60", *SHORT],
    "simulate-statlin": ["simulate", "--method", "statlin", "--speeds", "60"],
    "compare-damping": ["compare-damping", "--speeds", "40,80", *SHORT],
    "sweep": ["sweep", "--method", "statlin", "--speeds", "40,80"],
    "optimise": ["optimise", "--algo", "pso,direct", "--budget", "40",
                 "--final-realisations", "2", "--set", "run.duration=4",
                 "--set", "run.transient=1"],
}


def check(document):
    """Schema errors and the units rule of one document."""
    errors = sorted(VALIDATOR.iter_errors(document), key=lambda error: list(error.path))
    assert not errors, "; ".join(f"{list(e.path)}: {e.message[:200]}" for e in errors[:5])
    for row in document["rows"]:
        assert set(row) <= set(document["units"]), set(row) - set(document["units"])
    for name, units in document["section_units"].items():
        section = document[name]
        keys = set(section) if isinstance(section, dict) else set().union(*map(set, section))
        assert set(units) <= keys, (name, set(units) - keys)


def run(arguments, tmp_path=None):
    result = CliRunner().invoke(app, arguments)
    assert result.exit_code == 0, result.output
    return result


@pytest.mark.parametrize("name", COMMANDS)
def test_json_output_follows_the_schema(name):
    document = json.loads(run([*COMMANDS[name], "--json"]).stdout)
    assert document["schema_version"] == 1
    assert document["command"] == COMMANDS[name][0]
    check(document)


def test_written_files_follow_the_schema_and_csv_headers_come_from_the_units(tmp_path):
    sweep_design = None
    for name in ("simulate", "compare-damping", "optimise"):
        out = tmp_path / name
        run([*COMMANDS[name], "--out", str(out)])
        for path in out.glob("*.json"):
            check(json.loads(path.read_text()))
        if name == "optimise":
            sweep_design = out / "best-pso.yaml"
    simulate = json.loads((tmp_path / "simulate" / "simulate.json").read_text())
    with open(tmp_path / "simulate" / "simulate.csv") as stream:
        header = next(csv.reader(stream))
    expected = [("speed" if key == "speed_kmh" else key) + ("" if unit is None else f" [{unit}]")
                for key, unit in simulate["units"].items()]
    assert header == expected
    run(["sweep", "--method", "statlin", "--speeds", "40,80", "--design", str(sweep_design),
         "--out", str(tmp_path / "sweep")])
    document = json.loads((tmp_path / "sweep" / "table4.json").read_text())
    check(document)
    assert {row["row"] for row in document["table4"]} == {"Original", "Optimized",
                                                         "Fall ratio (%)"}


def test_reproduce_record_follows_the_schema(tmp_path):
    """reproduce.json after a quick run; its stages' files are checked above."""
    run(["reproduce", "--quick", "--out", str(tmp_path), "--budget", "40"])
    for path in [tmp_path / "reproduce.json", *tmp_path.glob("*/*.json")]:
        check(json.loads(path.read_text()))


@pytest.mark.parametrize("path", sorted((ROOT / "results").rglob("*.json")),
                         ids=lambda path: str(path.relative_to(ROOT)))
def test_committed_results_follow_the_schema(path):
    check(json.loads(path.read_text()))


def test_a_document_with_units_inside_keys_is_refused():
    """The schema is not vacuous: the old layout (keys with spaces and units) fails it."""
    document = {"schema_version": 1, "ride_version": "0", "command": "simulate", "config": {},
                "seed": 0, "units": {"speed_kmh": "km/h"}, "section_units": {},
                "rows": [{"speed_kmh": 60.0, "c_eq suspension.front": 1.0}]}
    assert list(VALIDATOR.iter_errors(document))
