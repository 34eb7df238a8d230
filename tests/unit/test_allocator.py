"""The allocator's settings for the frequency methods' batches (ridecli.allocator, issue 13):
in force on this glibc host, once per process, and what they are for: megabyte arrays freed
together come back without the kernel's page faults for fresh memory."""

import resource

import numpy as np

from ridecli import allocator


def _faults_of_rounds(rounds, arrays=5, size=3 * 2**20):
    """Minor page faults of ``rounds`` rounds that fill ``arrays`` arrays of ``size`` bytes,
    all alive at once, then free them (a statlin step's temporaries)."""
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(rounds):
        held = [np.ones(size // 8) for _ in range(arrays)]
        del held
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before


def test_settings_are_in_force_once_per_process():
    assert allocator.keep_freed_memory() is True
    assert allocator.keep_freed_memory() is True  # again: nothing more is done
    assert allocator._applied == [True]


def test_freed_blocks_are_reused_without_page_faults():
    allocator.keep_freed_memory()
    _faults_of_rounds(2)  # the heap grows to hold them once
    # 10 rounds of 15 MB: 38,400 faults of 4 kB pages if each round's memory were new (glibc's
    # defaults trim a heap top above twice the largest block freed: 6 MB here); with the
    # blocks kept, a few dozen for the interpreter's own allocations
    assert _faults_of_rounds(10) < 2000
