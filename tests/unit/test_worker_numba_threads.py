"""A worker process's one numba thread (ridecli/algorithms/executors.py ``_install``, issue
13): set without importing numba where it is not loaded yet (a statlin lane never needs it),
by the variable numba reads at its import; set directly where it is loaded. A new interpreter
for each, since this one has numba loaded."""

import subprocess
import sys

import pytest

from ridecli.bench_common import child_environment

NOT_LOADED = """
import sys
from ridecli.algorithms import executors
executors._install(None)
assert "numba" not in sys.modules, "numba imported"
import numba
print(numba.get_num_threads())
"""

LOADED = """
import numba
from ridecli.algorithms import executors
executors._install(None)
print(numba.get_num_threads())
"""


@pytest.mark.slow
@pytest.mark.parametrize("script", [NOT_LOADED, LOADED], ids=["not-loaded", "loaded"])
def test_a_worker_has_one_numba_thread(script):
    environment = child_environment()
    environment["NUMBA_NUM_THREADS"] = "2"  # as on a 2-core host, whatever this host has
    run = subprocess.run([sys.executable, "-c", script], env=environment, capture_output=True,
                         text=True, check=False)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "1"
