"""Compiling the time kernel's two variants at once, into numba's disk cache.

Used by :func:`ridecli.solvers.kernel.load`. On a cache miss the first kernel is compiled in
this process while a new interpreter compiles the second into the cache, from which this
process then loads it: on a 2-core host the wall time of the slower of the two instead of
their sum. If that interpreter fails, or no cache directory is writable, or no core is idle
for it (:func:`_spare_core`), this process compiles the second itself, with the same
result.

Processes that load the kernels at the same time (two ``ride`` commands started at once on a
fresh install, the workers of a test run) take turns (:func:`cache_lock`): the first
compiles, the others wait for it and then load what it wrote to the cache.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import time
from pathlib import Path

from numba.core import event

try:
    import fcntl
except ImportError:  # no flock on this platform: each process compiles on its own
    fcntl = None

#: The lock file :func:`cache_lock` holds, in the kernels' cache directory.
LOCK_NAME = "kernel.compile.lock"

#: How long a process waits for the lock before it says that it waits [s]: loading both
#: kernels from the cache holds it for about 0.1-0.3 s, a compile for 10-25 s.
WAIT_PATIENCE = 1.0


class _Announcer(event.Listener):
    """Calls ``announce`` once, when numba starts compiling after its cache missed."""

    def __init__(self, announce):
        self.announce = announce
        self.done = False

    def on_start(self, event):
        """A dispatcher begins compiling: the first time, announce it."""
        if not self.done:
            self.done = True
            self.announce()

    def on_end(self, event):
        """Nothing to do when a compilation ends."""


def _compile_apart(kernel):
    """A new interpreter compiling ``kernel`` of :mod:`ridecli.solvers.kernel` into the disk
    cache, its output discarded."""
    root = str(Path(__file__).resolve().parents[2])  # the directory holding this ridecli
    code = (f"import sys; sys.path.insert(0, {root!r}); from ridecli.solvers import kernel; "
            f"kernel.{kernel.py_func.__name__}.compile(kernel.KERNEL_SIGNATURE)")
    return subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _spare_core():
    """Whether a core is idle for a second interpreter: at least two cores for this process
    and a load average (the last minute's) below their count less one. On a busy host the
    two compiles would share the same cores, and the second interpreter's own start (about
    1.5 s of CPU) made it slower than one after the other: 28 s of wall time against 23 s
    at a load average of 3 on 2 cores, 13 s against 19 s at 2."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    if not cores or cores < 2:
        return False
    try:
        return os.getloadavg()[0] <= cores - 1
    except (AttributeError, OSError):  # no load average on this platform
        return True


@contextlib.contextmanager
def cache_lock(directory, waiting=None, patience=WAIT_PATIENCE):
    """Hold an exclusive ``fcntl.flock`` on :data:`LOCK_NAME` in the cache ``directory`` for
    the ``with`` block, waiting while another process holds it: that process is loading or
    compiling the same cache, and once it is done this one loads what it wrote instead of
    compiling it again.

    ``waiting`` (optional) is called once if the lock is still held by another process after
    ``patience`` seconds [s]: a load from the cache holds it well under that, so only a
    compile makes this process say why it waits.

    Without a directory (``None``: no disk cache), a lock file that cannot be made there, or a
    file system or platform without ``flock``, nothing is locked: each process then compiles
    on its own, as it must without a shared cache.
    """
    descriptor = None
    if directory is not None and fcntl is not None:
        try:
            descriptor = os.open(os.path.join(directory, LOCK_NAME), os.O_RDWR | os.O_CREAT,
                                 0o644)
            _take(descriptor, waiting, patience)  # released when the descriptor closes
        except OSError:  # not writable, or no lock support (e.g. some network file systems)
            if descriptor is not None:
                os.close(descriptor)
            descriptor = None
    try:
        yield
    finally:
        if descriptor is not None:
            os.close(descriptor)


def _take(descriptor, waiting, patience):
    """``flock`` ``descriptor`` exclusively: trying every 20 ms for ``patience`` seconds, then
    calling ``waiting`` (if given) and waiting for it without a limit."""
    deadline = time.monotonic() + patience
    while True:
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return
        except BlockingIOError:
            if time.monotonic() >= deadline:
                break
            time.sleep(0.02)
    if waiting is not None:
        waiting()
    fcntl.flock(descriptor, fcntl.LOCK_EX)


def compile_both(first, second, signature, announce, apart=True, waiting=None):
    """Load the dispatchers ``first`` and ``second`` for ``signature`` from numba's cache, or
    compile them, holding the cache's :func:`cache_lock` (another process loading them waits,
    then loads what this one compiled); then refuse any other signature.

    Parameters
    ----------
    first, second : numba dispatcher
        Cached dispatchers of :mod:`ridecli.solvers.kernel` (``second`` by its name there).
    signature : tuple
        Their one signature.
    announce : callable
        Called just before the first compile, only when a cache missed, with whether the two
        compile at once in two processes (``apart`` and a core idle for it).
    apart : bool
        Whether, when the first one's cache misses, a new interpreter compiles the second
        meanwhile (only useful with a writable cache), if a core is idle for it.
    waiting : callable, optional
        Called when another process has held the cache's lock for :data:`WAIT_PATIENCE`
        (it is compiling them): this one waits to load what it compiles.

    Returns
    -------
    bool
        Whether anything was compiled.
    """
    others = []  # the other interpreter, started when the first kernel's cache missed
    compiling_first = [True]

    def compiling():
        together = apart and compiling_first[0] and _spare_core()
        announce(together)
        if together:
            others.append(_compile_apart(second))

    announcer = _Announcer(compiling)
    with cache_lock(getattr(first._cache, "_cache_path", None),  # None: no disk cache
                    waiting):
        try:
            with event.install_listener("numba:compile", announcer):
                first.compile(signature)
                compiling_first[0] = False
                for process in others:
                    process.wait()
                second.compile(signature)  # from the cache the other interpreter filled
        finally:
            for process in others:  # interrupted: not left compiling
                if process.poll() is None:
                    process.kill()
                    process.wait()
    for dispatcher in (first, second):
        dispatcher.disable_compile()  # any other argument types are a bug of the caller
    return announcer.done
