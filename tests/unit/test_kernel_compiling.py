"""Compiling the kernel's two variants at once (ridecli/solvers/compiling.py), on small
dispatchers standing in for them: the announcement comes once, a second interpreter is started
only when the first variant compiles, and when it fails this process compiles the second
variant itself. (The real kernels compiled from an empty cache, by a new interpreter too, are
tests/unit/test_imports.py's read-only-package test.)"""

import subprocess
import sys

import numba
from numba import types

from ridecli.solvers import compiling


def _dispatchers():
    """Two fresh dispatchers, neither compiled."""

    @numba.njit
    def first(x):
        return x + 1.0

    @numba.njit
    def second(x):
        return x * 2.0

    return first, second


def _failing(started):
    """A stand-in for the second interpreter that fails at once, recording its kernel."""

    def start(kernel):
        started.append(kernel)
        return subprocess.Popen([sys.executable, "-c", "raise SystemExit(1)"])

    return start


def test_a_failed_second_interpreter_leaves_the_second_variant_to_this_process(monkeypatch):
    first, second = _dispatchers()
    started, announced = [], []
    monkeypatch.setattr(compiling, "_compile_apart", _failing(started))
    monkeypatch.setattr(compiling, "_spare_core", lambda: True)
    compiled = compiling.compile_both(first, second, (types.float64,), announced.append)
    assert compiled and announced == [True]  # once, for both, compiled at once
    assert started == [second]  # started when the first compiled, for the second
    assert first(1.0) == 2.0 and second(1.0) == 2.0  # both compiled, here
    assert len(first.signatures) == len(second.signatures) == 1


def test_no_second_interpreter_without_a_cache_to_share_or_an_idle_core(monkeypatch):
    started = []
    monkeypatch.setattr(compiling, "_compile_apart", _failing(started))
    monkeypatch.setattr(compiling, "_spare_core", lambda: True)
    first, second = _dispatchers()
    announced = []
    assert compiling.compile_both(first, second, (types.float64,), announced.append,
                                  apart=False)
    monkeypatch.setattr(compiling, "_spare_core", lambda: False)
    first, second = _dispatchers()
    assert compiling.compile_both(first, second, (types.float64,), announced.append)
    assert announced == [False, False]  # announced as compiled one after the other
    assert started == []
    assert second(2.0) == 4.0


def test_a_core_is_spare_below_the_cores_less_one_of_load(monkeypatch):
    monkeypatch.setattr(compiling.os, "sched_getaffinity", lambda pid: {0, 1}, raising=False)
    for load, spare in ((0.5, True), (1.0, True), (1.6, False), (3.0, False)):
        monkeypatch.setattr(compiling.os, "getloadavg", lambda load=load: (load, 0.0, 0.0))
        assert compiling._spare_core() is spare, load
    monkeypatch.setattr(compiling.os, "sched_getaffinity", lambda pid: {0}, raising=False)
    monkeypatch.setattr(compiling.os, "getloadavg", lambda: (0.0, 0.0, 0.0))
    assert compiling._spare_core() is False  # one core: nothing to share


def test_the_announcement_names_the_time_of_the_way_it_compiles(monkeypatch):
    """Two processes at once take COMPILE_SECONDS[True] (13 s measured), one after the other
    COMPILE_SECONDS[False] (20 s): the announcement says the figure of the way chosen."""
    from ridecli.solvers import kernel
    from ridecli.solvers import time as time_solver

    said = []
    monkeypatch.setattr(time_solver, "on_compile", said.append)
    for together in (True, False):
        monkeypatch.setattr(kernel, "load",
                            lambda announce, waiting, together=together: announce(together))
        time_solver._kernel()
    assert said[0].endswith(f": ~{time_solver.COMPILE_SECONDS[True]} s")
    assert said[1].endswith(f": ~{time_solver.COMPILE_SECONDS[False]} s")
    assert time_solver.COMPILE_SECONDS[True] < time_solver.COMPILE_SECONDS[False]
    # waiting for another process's compile: at most the time of one after the other
    monkeypatch.setattr(kernel, "load", lambda announce, waiting: waiting())
    time_solver._kernel()
    assert said[2].startswith("waiting for another process compiling the simulation kernel")
    assert said[2].endswith(f": up to ~{time_solver.COMPILE_SECONDS[False]} s")


def test_threads_loading_the_kernel_at_once_compile_it_once(monkeypatch):
    """Two threads in ``kernel.load`` at once: the second waits for the first's load instead
    of compiling again (which raised "compilation disabled" once the first had refused any
    further compile: a simulation on one thread while another warmed the kernel up)."""
    import threading
    import time

    from ridecli.solvers import kernel

    calls = []

    def compile_both(*arguments, **options):
        calls.append(threading.get_ident())
        time.sleep(0.05)  # still loading when the other thread asks (it starts at once)
        return True

    monkeypatch.setattr(kernel, "_state", {"loaded": False})
    monkeypatch.setattr(kernel, "compile_both", compile_both)
    threads = [threading.Thread(target=kernel.load, args=(lambda together: None,))
               for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(calls) == 1 and kernel._state["loaded"]
