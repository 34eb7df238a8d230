"""Every command's JSON (``--json`` and the ``*.json`` files of ``--out``), and every committed
JSON of ``results/``, against the one documented schema (docs/schema/ride-output.schema.json,
docs/json.md), and the rules a JSON Schema cannot state: every key of ``rows`` (and of each
section with units) has its unit, and the CSV headers are ``name [unit]`` of the units map.

reproduce.json is checked by tests/cli/test_reproduce_command.py on its quick run. The runs
are small (frequency or statlin methods, short time runs, tiny budgets): the layout is
under test here, not the numbers.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from conftest import VALIDATOR, check_document
from typer.testing import CliRunner

from ridecli.cli import app

ROOT = Path(__file__).resolve().parents[2]

#: Short time-domain runs: two roads of 4 s after a 1 s transient.
SHORT = ["--duration", "4", "--transient", "1", "--realisations", "2"]

COMMANDS = {
    "simulate": ["simulate", "--method", "frequency", "--speeds", "40,80"],
    "simulate-time": ["simulate", "--speeds", "60", *SHORT],
    "simulate-statlin": ["simulate", "--method", "statlin", "--speeds", "60"],
    "simulate-event": ["simulate", "--road", str(ROOT / "configs" / "road-bump.yaml"),
                       "--duration", "8", "--transient", "2", "--set", "road.event.start=60"],
    "compare-damping": ["compare-damping", "--speeds", "40,80", *SHORT],
    "sweep": ["sweep", "--method", "statlin", "--speeds", "40,80"],
    "sweep-designs": ["sweep", "--method", "statlin", "--speeds", "40,80", "--design",
                      str(ROOT / "results" / "optimise" / "best-pso.yaml"), "--design",
                      str(ROOT / "results" / "optimise" / "best-ga.yaml")],
    "optimise": ["optimise", "--algo", "pso,direct", "--budget", "40",
                 "--final-realisations", "2", "--set", "run.duration=4",
                 "--set", "run.transient=1"],
    "sensitivity": ["sensitivity", "--method", "morris", "--samples", "4"],
    "optimise-robust": ["optimise", "--algo", "pso", "--budget", "20", "--final-realisations",
                        "1", "--vehicle", str(ROOT / "configs" / "quarter-car.yaml"),
                        "--config", str(ROOT / "configs" / "optimise-quarter-car.yaml"),
                        "--speeds", "40,80", "--set", "run.duration=4", "--set",
                        "run.transient=1", "--set", "optimise.conditions={loads: {laden: {}, "
                        "unladen: {set: {bodies.body.mass: 1400, static_load.front: 1400}}}, "
                        "roads: {B: {}, D: {}}, aggregate: worst}"],
    "pareto": ["pareto", "--vehicle", "configs/quarter-car.yaml", "--config",
               "configs/pareto-quarter-car.yaml", "--budget", "60", "--population", "20"],
    "pareto-robust": ["pareto", "--vehicle", "configs/quarter-car.yaml", "--config",
                      "configs/pareto-robust-quarter-car.yaml", "--budget", "20",
                      "--population", "10"],
    "frf": ["frf", "--design", str(ROOT / "results" / "optimise" / "best-pso.yaml"),
            "--frequencies", "0.5:20:40"],
    "frf-statlin": ["frf", "--damping", "nonlinear", "--frequencies", "0.5:20:40"],
    "modes": ["modes"],
    "modes-nonlinear": ["modes", "--vehicle", "configs/tandem.yaml", "--damping", "nonlinear",
                        "--speed", "80"],
    "damper-fit": ["damper", "fit", str(ROOT / "configs" / "damper-bench.csv")],
    "damper-plot": ["damper", "plot", "--vehicle", str(ROOT / "configs" / "tandem.yaml")],
}


def run(arguments):
    result = CliRunner().invoke(app, arguments)
    assert result.exit_code == 0, result.output
    return result


@pytest.mark.parametrize("name", COMMANDS)
def test_json_output_follows_the_schema(name):
    document = json.loads(run([*COMMANDS[name], "--json"]).stdout)
    assert document["schema_version"] == 1
    arguments = COMMANDS[name]  # a sub-app's command is named by both words: damper-fit
    assert document["command"] == ("-".join(arguments[:2]) if arguments[0] == "damper"
                                   else arguments[0])
    check_document(document)


@pytest.mark.slow
def test_written_files_follow_the_schema_and_csv_headers_come_from_the_units(tmp_path):
    sweep_design = None
    for name in ("simulate", "compare-damping", "optimise", "pareto", "modes"):
        out = tmp_path / name
        run([*COMMANDS[name], "--out", str(out)])
        for path in _documents(out):
            check_document(json.loads(path.read_text()))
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
    check_document(document)
    assert {row["row"] for row in document["table4"]} == {"Original", "Optimized",
                                                         "Fall ratio (%)"}


def _documents(folder):
    """The JSON documents under a folder, without ride's hidden bookkeeping (.ride-files.json,
    which is not an output)."""
    return sorted(path for path in folder.rglob("*.json") if not path.name.startswith("."))


@pytest.mark.parametrize("path", _documents(ROOT / "results"),
                         ids=lambda path: str(path.relative_to(ROOT)))
def test_committed_results_follow_the_schema(path):
    check_document(json.loads(path.read_text()))


def test_a_document_with_units_inside_keys_is_refused():
    """The schema is not vacuous: the old layout (keys with spaces and units) fails it."""
    document = {"schema_version": 1, "ride_version": "0", "command": "simulate", "config": {},
                "seed": 0, "units": {"speed_kmh": "km/h"}, "section_units": {},
                "rows": [{"speed_kmh": 60.0, "c_eq suspension.front": 1.0}]}
    assert list(VALIDATOR.iter_errors(document))
