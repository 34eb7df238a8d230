"""Whole commands' wall time against B, in ``python -m ridecli.bench`` (``--only commands``;
issue 13): ``ride reproduce`` warm (a new interpreter, a fresh temporary ``--out``, after one
unmeasured run that warms the disk caches and the compiled kernel's), ``ride optimise --algo
all`` (the same way; skipped by ``--no-optimise``), and with ``--suite`` the test suite
(``python -m pytest -q`` in a new interpreter, in a clean clone of the checkout's committed
HEAD, whose kernel compiles as in CI: minutes, not run by default). B is solve_ivp's seconds
per 60 s of driving, measured in the same run.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ridecli.bench_common import ROOT, child_environment, run_python

#: The commands timed: label and ``ride``'s arguments before ``--out DIR``.
COMMANDS = {"reproduce": ("-q", "reproduce"), "optimise": ("-q", "optimise", "--algo", "all")}


def command_seconds(arguments, warm_up=True):
    """Wall time of ``python -m ridecli ARGUMENTS --out DIR`` with a fresh temporary DIR,
    after one unmeasured run when ``warm_up`` [s]."""
    with tempfile.TemporaryDirectory(prefix="ride-bench-") as directory:
        if warm_up:
            run_python(["-m", "ridecli", *arguments, "--out", Path(directory) / "warm-up"])
        return run_python(["-m", "ridecli", *arguments, "--out", Path(directory) / "timed"])


def run(baseline, optimise=True):
    """Time and print the commands against B (``baseline`` [s]); returns ``{label:
    seconds}``. ``ride optimise`` runs after ``ride reproduce`` (which optimises too), so
    its caches are warm without a run of its own."""
    figures = {"reproduce": command_seconds(COMMANDS["reproduce"])}
    if optimise:
        figures["optimise"] = command_seconds(COMMANDS["optimise"], warm_up=False)
    for label, seconds in figures.items():
        print(f"ride {' '.join(COMMANDS[label][1:])} (warm, new interpreter, temporary --out): "
              f"{seconds:.1f} s = {seconds / baseline:.2f} B")
    return figures


def suite_seconds(arguments=(), root=ROOT):
    """Wall time of ``python -m pytest -q -p no:cacheprovider ARGUMENTS`` at ``root`` (first
    on ``PYTHONPATH``, so that its own ``ridecli`` is tested) [s], whether it passed, and its
    summary line (the last line pytest printed)."""
    start = time.perf_counter()
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                          *arguments], cwd=root, env=child_environment(root),
                         capture_output=True, text=True, check=False)
    seconds = time.perf_counter() - start
    lines = run.stdout.strip().splitlines() or run.stderr.strip().splitlines() or ["no output"]
    return seconds, run.returncode == 0, lines[-1]


def clean_clone(root, directory):
    """A ``git clone`` of ``root``'s committed HEAD in ``directory``, with the ``shared``
    folder beside ``root`` (the specification some tests read) copied beside it: the
    checkout CI tests, with no compiled kernel in its cache. Returns the clone's root and
    its commit; SystemExit when ``root`` is not a git checkout."""
    clone = Path(directory) / root.name
    run = subprocess.run(["git", "clone", "-q", str(root), str(clone)], capture_output=True,
                         text=True, check=False)
    if run.returncode != 0:
        raise SystemExit(f"--suite: cannot clone {root} ({run.stderr.strip()[-200:]})")
    shared = root.parent / "shared"
    if shared.is_dir():
        shutil.copytree(shared, Path(directory) / "shared")
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=clone,
                            capture_output=True, text=True, check=True).stdout.strip()
    return clone, commit


def suite(baseline):
    """Time and print the test suite's default selection in a clean clone (issue 13: "the
    test suite <= B in a clean clone"; the kernel compiled in it, as in CI) against B;
    returns ``suite`` [s] and ``suite_passed``."""
    if not (ROOT / "tests").is_dir():
        raise SystemExit(f"--suite: no tests/ in {ROOT} (run it from a clone)")
    with tempfile.TemporaryDirectory(prefix="ride-bench-suite-") as directory:
        clone, commit = clean_clone(ROOT, directory)
        seconds, passed, summary = suite_seconds(root=clone)
    print(f"test suite, python -m pytest -q in a clean clone of {ROOT} at {commit}: "
          f"{seconds:.0f} s = {seconds / baseline:.2f} B ({summary})"
          f"{'' if passed else ' FAILED'}")
    return {"suite": seconds, "suite_passed": passed}
