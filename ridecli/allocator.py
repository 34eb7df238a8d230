"""The C allocator's settings for the frequency methods' batches (issue 13).

A statlin batch of 40 designs makes and frees arrays of a few megabytes each at every step
(the ``(B, 2n, nf)`` resolvent, modal amplitudes and their products: 40 x 14 x 352 complex
values are 3.2 MB). glibc's ``malloc`` maps such blocks afresh from the kernel and returns them
on ``free``: its threshold for that adapts only to the largest block freed so far, and the top
of its heap is trimmed above twice that. In a process that has freed nothing larger, every
step paid the kernel's page faults for new memory: 29 % of a 40-design batch's CPU time in a
fresh interpreter (0.50 against 0.36 ms per design, 2-3 % of that from other trims; 153,000
minor faults against 25,300), and no change of any result: the allocator decides where an
array lives, never the arithmetic on it. A process whose thresholds had already adapted (the
spawned lane of ``ride optimise --algo all``) faulted no more without these settings.

Applied by the solvers that make those arrays, :func:`ridecli.solvers.statlin.solve` and
:func:`ridecli.solvers.frequency.solve`, at their first call in a process.
"""

from __future__ import annotations

import sys

#: ``mallopt`` parameters (glibc's ``malloc.h``).
M_TRIM_THRESHOLD = -1
M_MMAP_THRESHOLD = -3

#: Blocks up to this size come from the heap, kept for the next arrays [bytes] (glibc's
#: largest adaptive threshold on 64-bit hosts, so the heap never holds a block it would not
#: have held after freeing one of that size).
MMAP_THRESHOLD = 32 * 2**20

#: Free memory at the heap's top up to this size stays with the process [bytes] (twice the
#: mapping threshold, the ratio glibc keeps when it adapts them).
TRIM_THRESHOLD = 2 * MMAP_THRESHOLD

_applied = []  # non-empty once keep_freed_memory() has run in this process


def keep_freed_memory():
    """Have glibc keep freed blocks of up to :data:`MMAP_THRESHOLD` for reuse, once per
    process; nothing on a C library without ``mallopt`` (not glibc, not Linux).

    Returns
    -------
    bool
        Whether the settings are in force.
    """
    if not _applied:
        _applied.append(_set_thresholds())
    return _applied[0]


def _set_thresholds():
    """``mallopt`` of both thresholds; False where the C library has no ``mallopt``."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):  # a C library without it (musl)
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)
                and mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))
