"""The subprocess helpers of ``python -m ridecli.bench``'s commands and memory figures, on
runs that take about a second each (those marked ``slow``: a new interpreter each)."""

import math

import pytest

from ridecli.bench_commands import command_seconds, suite_seconds
from ridecli.bench_common import run_python
from ridecli.bench_memory import peak_growth


def test_a_failed_child_stops_the_benchmark_with_its_exit_code_and_stderr():
    with pytest.raises(SystemExit, match=r"failed \(exit 3\): boom"):
        run_python(["-c", "import sys; sys.stderr.write('boom'); sys.exit(3)"])


@pytest.mark.slow
def test_a_command_runs_with_a_fresh_output_directory():
    seconds = command_seconds(("-q", "simulate", "--method", "frequency", "--damping",
                               "equivalent"), warm_up=False)
    assert 0 < seconds < 60  # a failed or refused --out would have raised SystemExit


@pytest.mark.slow
def test_the_suite_timer_reports_a_failure_with_pytest_summary(tmp_path):
    (tmp_path / "test_one.py").write_text("def test_passes():\n    assert True\n\n"
                                         "def test_fails():\n    assert False\n")
    seconds, passed, summary = suite_seconds(("test_one.py",), root=tmp_path)
    assert not passed and "1 failed, 1 passed" in summary and seconds > 0


@pytest.mark.slow
def test_the_memory_child_reports_its_growth():
    growth = peak_growth(6.0)  # the shortest drive past the default 5 s transient
    assert math.isfinite(growth) and growth >= 0  # ru_maxrss never falls
