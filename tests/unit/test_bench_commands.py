"""The subprocess helpers of ``python -m ridecli.bench``'s commands and memory figures, on
runs that take about a second each (those marked ``slow``: a new interpreter each)."""

import math
import subprocess

import pytest

from ridecli.bench_commands import clean_clone, command_seconds, suite_seconds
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


def _git(*arguments, cwd):
    return subprocess.run(["git", *arguments], cwd=cwd, capture_output=True, text=True,
                          check=True).stdout.strip()


def test_the_suite_is_timed_in_a_clone_of_the_committed_head(tmp_path):
    """What CI tests: the committed files (not an uncommitted edit, not a compiled cache left
    in the checkout), with the specification's ``shared`` folder beside them."""
    root, shared = tmp_path / "project", tmp_path / "shared"
    root.mkdir()
    shared.mkdir()
    (shared / "spec.md").write_text("model")
    (root / "committed.py").write_text("x = 1\n")
    _git("init", "-q", cwd=root)
    _git("add", "committed.py", cwd=root)
    _git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "one", cwd=root)
    (root / "committed.py").write_text("x = 2\n")  # uncommitted
    (root / "__pycache__").mkdir()
    (root / "__pycache__" / "kernel.nbi").write_bytes(b"cache")
    clone, commit = clean_clone(root, tmp_path / "clean")
    assert (clone / "committed.py").read_text() == "x = 1\n"
    assert not (clone / "__pycache__").exists()
    assert (clone.parent / "shared" / "spec.md").read_text() == "model"
    assert commit == _git("rev-parse", "--short", "HEAD", cwd=root)
    with pytest.raises(SystemExit, match="cannot clone"):
        clean_clone(tmp_path / "clean", tmp_path / "elsewhere")  # no repository there
