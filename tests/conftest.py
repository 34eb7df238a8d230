"""Shared fixtures: the shipped configs as numeric vehicles and the paper's road."""

import contextlib
import json
import signal
import subprocess
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

import jsonschema
import pytest

from ridecli import config
from ridecli.road import OrnsteinUhlenbeckRoad, RoadSpectrum

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"

#: Shorter runs for command-line tests: 8 s with a 2 s transient keep the suite fast.
SHORT = ["--set", "run.duration=8", "--set", "run.transient=2"]


def ride_process(*arguments):
    """Run ``python -m ridecli`` with arguments in a new process; the completed process."""
    return subprocess.run([sys.executable, "-m", "ridecli", *arguments], capture_output=True,
                          text=True, cwd=ROOT, timeout=300)


def interrupt_when(arguments, appears, timeout=120):
    """Run ``python -m ridecli`` with arguments, press Ctrl-C (SIGINT) as soon as the file
    ``appears`` exists; returns (exit code, stderr)."""
    process = subprocess.Popen([sys.executable, "-m", "ridecli", *map(str, arguments)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               cwd=ROOT)
    deadline = time.monotonic() + timeout
    while not appears.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=timeout)
    return process.returncode, stderr


@dataclass
class Completed:
    """What a command left: exit code, standard output and standard error."""

    returncode: int
    stdout: str
    stderr: str


def ride(*arguments, env=None):
    """Run the ``ride`` command line in this process (the whole CLI: parsing, error handling,
    exit codes; without a new interpreter per call, which kept the suite slow), with ``env``
    added to the environment (e.g. ``{"COLUMNS": "80"}``).

    An exception that escaped the CLI is turned into its traceback on stderr, as the real
    process would print it, so tests that forbid tracebacks still catch it.
    """
    from typer.testing import CliRunner

    from ridecli.cli import app

    with contextlib.chdir(ROOT):  # relative paths as in README, whatever pytest's directory
        result = CliRunner().invoke(app, [str(argument) for argument in arguments], env=env)
    stderr = result.stderr
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        stderr += "Traceback (most recent call last):\n" + "".join(
            traceback.format_exception(result.exception))
    return Completed(result.exit_code, result.stdout, stderr)


def load_vehicle(name):
    """Numeric vehicle of ``configs/<name>.yaml``."""
    vehicle_config, _ = config.load("vehicle", CONFIGS / f"{name}.yaml")
    return config.to_vehicle(vehicle_config)


@pytest.fixture(scope="session")
def truck():
    return load_vehicle("vehicle")


@pytest.fixture(scope="session")
def tandem():
    return load_vehicle("tandem")


@pytest.fixture(scope="session")
def quarter_car():
    return load_vehicle("quarter-car")


@pytest.fixture(scope="session")
def class_c_road():
    return OrnsteinUhlenbeckRoad(RoadSpectrum(256e-6))


def by_name(records, key="constraint"):
    """A JSON section's records (a list) by their name field: name -> record."""
    return {record[key]: record for record in records}


#: The JSON Schema of every output document (docs/json.md).
VALIDATOR = jsonschema.Draft202012Validator(json.loads(
    (ROOT / "docs" / "schema" / "ride-output.schema.json").read_text()))


def comparable_table3(document):
    """A Table 3 document (``ride optimise --json``) without the wall times, the one thing
    that legitimately differs between two runs of the same settings."""
    for row in document["rows"]:
        row.pop("wall_time")
    for result in document["results"]:
        result.pop("wall_time")
    return {key: document[key] for key in ("rows", "results", "convergence", "constraints")}


def check_document(document):
    """Assert that an output document follows the schema, and the rules it cannot state: every
    key of ``rows`` has a unit, and so has every key of a section's units map."""
    errors = sorted(VALIDATOR.iter_errors(document), key=lambda error: list(error.path))
    assert not errors, "; ".join(f"{list(e.path)}: {e.message[:200]}" for e in errors[:5])
    for row in document["rows"]:
        assert set(row) <= set(document["units"]), set(row) - set(document["units"])
    for name, units in document["section_units"].items():
        section = document[name]
        if not section:  # e.g. table4_average of a sweep without a compared design
            continue
        keys = set(section) if isinstance(section, dict) else set().union(*map(set, section))
        assert set(units) <= keys, (name, set(units) - keys)
