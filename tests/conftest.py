"""Shared fixtures: the shipped configs as numeric vehicles and the paper's road."""

import contextlib
import json
import os
import signal
import subprocess
import sys
import threading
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


#: Whether this run leaves out the tests marked ``slow`` (a StashKey of the pytest config).
LEAVES_OUT_SLOW = pytest.StashKey[bool]()

#: The controller's thread loading or compiling the kernel (a StashKey of the pytest config).
WARM_UP = pytest.StashKey[threading.Thread]()


def _default_selection(config):
    """True when pytest was given no paths, ``-m`` or ``-k``: the everyday ``python -m pytest``
    then leaves out the tests marked ``slow``, which ``python -m pytest -m slow`` (README's test
    command runs both) or naming their file or node runs."""
    sources = (pytest.Config.ArgsSource.TESTPATHS, pytest.Config.ArgsSource.INVOCATION_DIR)
    return (config.args_source in sources
            and not config.option.markexpr and not config.option.keyword)


@pytest.hookimpl(tryfirst=True)  # before pytest-xdist's own, which reads the option
def pytest_cmdline_main(config):
    """Every core by default (pytest-xdist's ``-n auto``) unless ``-n`` is given; without
    pytest-xdist (not installed, or ``-p no:xdist``) the tests run in this process."""
    worker = hasattr(config, "workerinput") or "PYTEST_XDIST_WORKER" in os.environ
    if (not worker and config.pluginmanager.has_plugin("xdist")
            and config.option.numprocesses is None):  # a worker starts no workers of its own
        config.option.numprocesses = "auto"


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "slow: a long validation or end-to-end run (>= 1 s): left out of the default "
                   "run, run by `python -m pytest -m slow` and in CI (issue 13)")
    worker = getattr(config, "workerinput", None)  # pytest-xdist: the controller decided
    config.stash[LEAVES_OUT_SLOW] = (worker["ride_leaves_out_slow"] if worker is not None
                                     else _default_selection(config))
    if worker is None and not config.option.collectonly:
        distributed = (getattr(config.option, "dist", "no") != "no"  # pytest-xdist's test
                       and bool(getattr(config.option, "tx", None)))
        config.stash[WARM_UP] = _warm_up_kernel(
            beside_workers=distributed and config.stash[LEAVES_OUT_SLOW])


def pytest_unconfigure(config):
    """Wait for the kernel's compile, if it still runs (a run of a few tests, or stopped by
    ``-x``): the cache is then whole, and the second interpreter not left compiling."""
    warm_up = config.stash.get(WARM_UP, None)
    if warm_up is not None:
        warm_up.join()


def _warm_up_kernel(beside_workers):
    """Load the kernel, or compile it once, here in the controller: otherwise the one-line
    announcement lands in whichever test first simulates.

    ``beside_workers`` (pytest-xdist's workers run every test, this process none; the
    default selection): a compile goes on in a thread while the workers start, collect and
    run the tests that need no kernel (in a clean checkout it took 13-20 s of wall time
    before any worker started, a core partly idle). A worker that needs the kernel
    meanwhile waits for the compile's cache lock
    (:func:`ridecli.solvers.compiling.cache_lock`), then loads the cache. The workers start
    once the compile holds that lock (its announcement) or the load is over. Otherwise the
    kernel is loaded before any test: without workers the tests run in this process (some
    replace the kernel's loading), and the slow tests hold deadlines (e.g. test_dask's 30 s
    for a cluster whose workers load the kernel) that a compile would eat into.

    Returns
    -------
    threading.Thread or None
        The thread compiling or loading the kernel (None: loaded already).
    """
    from ridecli.solvers import compiling
    from ridecli.solvers import time as time_solver

    if not beside_workers:
        time_solver.warmup()
        return None
    holding = threading.Event()  # the compile holds the lock, or the load is over
    announce = time_solver.on_compile

    def announced(message):
        announce(message)
        holding.set()

    def warm_up():
        try:
            time_solver.warmup()
        finally:
            holding.set()

    time_solver.on_compile = announced  # this process runs no test that reads it
    # The two kernels compile at once in two processes whatever the load average: the
    # workers that wait for the compile leave it their cores (one after the other, a core
    # would be idle while every worker waits).
    compiling._spare_core = lambda: True
    thread = threading.Thread(target=warm_up, name="kernel warm-up", daemon=True)
    thread.start()
    holding.wait()
    return thread


@pytest.hookimpl(optionalhook=True)
def pytest_configure_node(node):
    """pytest-xdist: give each worker the controller's choice (a worker sees no testpaths)."""
    node.workerinput["ride_leaves_out_slow"] = node.config.stash[LEAVES_OUT_SLOW]


def pytest_report_header(config):
    if config.stash[LEAVES_OUT_SLOW]:
        return "the tests marked slow are left out: `python -m pytest -m slow` runs them"
    return None


def pytest_collection_modifyitems(config, items):
    if not config.stash[LEAVES_OUT_SLOW]:
        return
    slow = [item for item in items if item.get_closest_marker("slow") is not None]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [item for item in items if item.get_closest_marker("slow") is None]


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
