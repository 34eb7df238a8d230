"""The kernel cache's lock across processes (ridecli/solvers/compiling.py ``cache_lock``): two
processes loading the kernels at once compile them once, the second waiting for the first and
then loading its cache; without a directory to lock nothing is locked and nothing fails."""

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from ridecli.solvers import compiling

ROOT = Path(__file__).resolve().parents[2]

#: Takes the lock file without waiting, in a new interpreter (no numba: a few milliseconds);
#: exits 1 when another process holds it.
TRY_LOCK = textwrap.dedent("""
    import fcntl, os, sys
    descriptor = os.open(sys.argv[1], os.O_RDWR)
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        raise SystemExit(1)
""")

#: Stand-ins for the two kernels, cached in the directory of this program, loaded by
#: ``compile_both`` as ``kernel.load`` does. argv: the file the compiling process makes when
#: it announces, and whether this process waits for that file before it loads.
STAND_IN = textwrap.dedent("""
    import pathlib, sys, time

    import numba

    from ridecli.solvers import compiling

    @numba.njit(cache=True)
    def first(x):
        return x + 1.0

    @numba.njit(cache=True)
    def second(x):
        return x * 2.0

    announced = pathlib.Path(sys.argv[1])

    def announce(together):
        print("announced", flush=True)
        announced.write_text("")
        time.sleep(0.5)  # still compiling when the other process asks (it polls each 10 ms)

    if sys.argv[2] == "after":
        deadline = time.monotonic() + 120
        while not announced.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
    compiled = compiling.compile_both(first, second, (numba.float64,), announce, apart=False)
    print("compiled" if compiled else "loaded", first(1.0), second(1.0), flush=True)
""")


def _tries_lock(path):
    """Whether another process can take the lock file ``path`` at once."""
    return subprocess.run([sys.executable, "-c", TRY_LOCK, str(path)],
                          timeout=60).returncode == 0


def test_the_lock_keeps_another_process_out_until_it_is_released(tmp_path):
    lock = tmp_path / compiling.LOCK_NAME
    with compiling.cache_lock(tmp_path):
        assert lock.exists()
        assert not _tries_lock(lock)  # held: the other process would wait
    assert _tries_lock(lock)  # released with the block


def test_nothing_is_locked_without_a_directory_where_a_lock_file_can_be_made(tmp_path):
    """No disk cache (None), or a cache "directory" that is a file (nothing can be made in
    it, even by root): the block runs without a lock instead of failing."""
    with compiling.cache_lock(None):
        pass
    not_a_directory = tmp_path / "cache"
    not_a_directory.write_bytes(b"")
    with compiling.cache_lock(not_a_directory):
        pass
    assert list(tmp_path.iterdir()) == [not_a_directory]


@pytest.mark.slow
def test_two_processes_loading_at_once_compile_once(tmp_path):
    """The second process asks while the first compiles (after its announcement): it waits for
    the lock, then loads the first's cache, announcing nothing. Without the lock it finds
    the cache empty and compiles (and announces) too."""
    program = tmp_path / "stand_in.py"
    program.write_text(STAND_IN)
    environment = {**os.environ, "PYTHONPATH": str(ROOT)}
    announced = tmp_path / "announced"
    processes = [subprocess.Popen([sys.executable, str(program), str(announced), order],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                  cwd=tmp_path, env=environment)
                 for order in ("first", "after")]
    outputs = [process.communicate(timeout=300) for process in processes]
    assert [process.returncode for process in processes] == [0, 0], outputs
    assert outputs[0][0].split("\n") == ["announced", "compiled 2.0 2.0", ""]
    assert outputs[1][0] == "loaded 2.0 2.0\n"  # waited, then loaded: no announcement
    assert (tmp_path / "__pycache__" / compiling.LOCK_NAME).exists()


#: Holds the lock file argv[1] for argv[2] seconds, in a new interpreter; prints "held" once
#: it holds it.
HOLD_LOCK = textwrap.dedent("""
    import fcntl, os, sys, time
    descriptor = os.open(sys.argv[1], os.O_RDWR | os.O_CREAT)
    fcntl.flock(descriptor, fcntl.LOCK_EX)
    print("held", flush=True)
    time.sleep(float(sys.argv[2]))
""")


def _held_by_another(path, seconds):
    """A process holding the lock file ``path`` for ``seconds``, once it holds it."""
    process = subprocess.Popen([sys.executable, "-c", HOLD_LOCK, str(path), str(seconds)],
                               stdout=subprocess.PIPE, text=True)
    assert process.stdout.readline() == "held\n"
    return process


def test_a_process_says_once_that_it_waits_for_another_ones_compile(tmp_path):
    """Held past the patience (a compile): ``waiting`` is called once, and the lock is taken
    only when the other process lets it go."""
    holder = _held_by_another(tmp_path / compiling.LOCK_NAME, 1.0)
    held = time.monotonic()
    calls = []
    with compiling.cache_lock(tmp_path, lambda: calls.append(time.monotonic() - held),
                              patience=0.2):
        taken = time.monotonic() - held
    assert len(calls) == 1
    # said after the patience, while the other held it; taken when it let go, 1 s after it
    # said so (less the pipe's latency, well below 0.1 s)
    assert 0.2 <= calls[0] < taken
    assert taken >= 0.9
    holder.wait()


def test_a_short_hold_passes_without_a_word(tmp_path):
    """Held for less than the patience (another process loading from the cache): the lock is
    taken without calling ``waiting``; a free lock neither."""
    holder = _held_by_another(tmp_path / compiling.LOCK_NAME, 0.3)
    held = time.monotonic()
    calls = []
    with compiling.cache_lock(tmp_path, lambda: calls.append(True), patience=5.0):
        assert time.monotonic() - held >= 0.2  # it did wait for the other (0.3 s, less latency)
    with compiling.cache_lock(tmp_path, lambda: calls.append(True), patience=0.0):
        pass
    assert calls == []
    holder.wait()
