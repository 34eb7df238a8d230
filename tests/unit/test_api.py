"""The public API: docs/api.md's examples run as written, the API gives the command line's
documents and errors, and ``import ridecli`` stays light."""

from __future__ import annotations

import doctest
import subprocess
import sys

import pytest
from conftest import ROOT, ride

import ridecli


def test_the_examples_of_docs_api_md_run():
    failures, tried = doctest.testfile(
        str(ROOT / "docs" / "api.md"), module_relative=False,
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert tried > 30 and failures == 0


def test_simulate_equals_the_command_line_document():
    """The CLI is the reference here: its --json against the API's to_dict (provenance and
    numbers, every key)."""
    printed = ride("simulate", "--method", "statlin", "--speeds", "40,80", "--seed", "3",
                   "--json")
    assert printed.returncode == 0, printed.stderr
    from ridecli.output.storage import json_text

    document = ridecli.simulate(method="statlin", speeds=[40, 80], seed=3).to_dict()
    assert json_text(document) == printed.stdout


def test_a_config_as_a_mapping_equals_the_same_file():
    from ridecli import config

    document = config.read_yaml(ROOT / "configs" / "quarter-car.yaml")
    by_file = ridecli.simulate(ROOT / "configs" / "quarter-car.yaml", method="frequency")
    by_mapping = ridecli.simulate(document, method="frequency")
    from ridecli.output.storage import json_text

    assert json_text(by_mapping.rows) == json_text(by_file.rows)  # NaN as null: comparable


@pytest.mark.parametrize(("call", "arguments"), [
    (lambda: ridecli.simulate(method="exact"), ("simulate", "--set", "run.method=exact")),
    (lambda: ridecli.optimise(budget=0), ("optimise", "--budget", "0")),
])
def test_bad_arguments_raise_the_command_line_message(call, arguments):
    printed = ride(*arguments)
    assert printed.returncode != 0
    with pytest.raises(ridecli.ConfigError) as raised:
        call()
    # the message names the field path as the command line's does (its label may differ:
    # --set run.method=exact there, --method exact here)
    assert str(raised.value).split(": ", 1)[1] in printed.stderr


def test_unknown_algorithm_is_one_config_error():
    with pytest.raises(ridecli.ConfigError, match="unknown algorithm 'xx'"):
        ridecli.optimise(algo="xx")


def test_import_ridecli_is_light():
    code = ("import sys, time; t = time.perf_counter(); import ridecli; "
            "print(time.perf_counter() - t, *(name in sys.modules for name in "
            "('numpy', 'pydantic', 'scipy', 'matplotlib')))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True, cwd=ROOT)
    seconds, *loaded = result.stdout.split()
    assert loaded == ["False"] * 4
    # 0.03 s measured on this machine; 0.3 s is the target and leaves room for a
    # loaded host
    assert float(seconds) < 0.3
    assert sorted(ridecli.__all__) == sorted(dir(ridecli))


def test_to_frame_without_pandas_says_how_to_get_it(monkeypatch):
    result = ridecli.simulate(method="frequency")
    monkeypatch.setitem(sys.modules, "pandas", None)  # an import of it now fails
    with pytest.raises(ImportError, match=r"pip install 'ridecli\[pandas\]'"):
        result.to_frame()


def test_every_result_has_a_frame_and_a_figure():
    """to_frame has a column per key of the rows (or of the history) and a row per record;
    plot gives a matplotlib figure."""
    from matplotlib.figure import Figure

    short = {"duration": 4, "transient": 1}
    run = ridecli.optimise(budget=40, final_realisations=2,
                           overrides=["run.duration=4", "run.transient=1"])
    results = [ridecli.simulate(method="statlin", speeds=[40, 80]),
               ridecli.compare_damping(speeds=60, realisations=2, **short),
               ridecli.sweep(method="statlin", speeds=[40, 80]), run]
    for result in results:
        frame = result.to_frame()
        assert len(frame) == len(result.rows), type(result).__name__
        assert set(frame.columns) == set().union(*map(set, result.rows))
        assert isinstance(result.plot(), Figure)
    pso = run.results["pso"]
    assert len(pso.to_frame()) == pso.nit and isinstance(pso.plot(), Figure)
