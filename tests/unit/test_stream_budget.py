"""The time method's memory estimate follows the streamed bound (issue 13): a long record
costs one block and the Wk weighting's overlap, not its length."""

import numpy as np

from ridecli import budget, responses
from ridecli.responses import RunSettings
from ridecli.solvers import time as time_solver


def test_a_streamed_record_holds_one_block_and_its_overlap():
    # 1 kHz: a block of 2^16 samples and 8.192 s + 4.096 s of overlap
    assert time_solver.held_samples(3_595_000, 1000.0) == 65_536 + 8_192 + 4_096
    assert time_solver.held_samples(55_000, 1000.0) == 55_000  # kept whole
    assert time_solver.held_samples(3_595_000, 1000.0, records=True) == 3_595_000
    # 10 kHz: the block is three times 16.384 s + 4.096 s (204 800 samples, blocks.BLOCK_SPAN)
    assert time_solver.block_length(1e4) == 3 * 204_800


def test_the_chunk_of_a_long_drive_follows_the_block(truck, class_c_road, monkeypatch):
    """An hour's drive under a 200 MB budget: its records of 3.6e6 samples x 96 bytes (345
    MB each) were refused; one block and overlap (7.5 MB each) leave room for 13 systems
    per call beside the 2 x 48 MB of one road profile."""
    settings = RunSettings(np.array([60.0]) / 3.6, 3600.0, 5.0, 1e-3, 0, 1, "time",
                           "nonlinear")
    monkeypatch.setattr(budget, "memory_budget", lambda: 200e6)
    chunk = responses.time_chunk(1, settings.time_settings, None, class_c_road, [truck],
                                 settings, 0.01, None)
    held = 77_824 * time_solver.BYTES_PER_SAMPLE  # 65 536 + 8 192 + 4 096
    profile = 8.0 * 2 * (np.ceil(time_solver.required_length(
        responses.build_batch([truck], settings.speeds, "nonlinear"),
        settings.time_settings) / 0.01) + 1)
    assert chunk == int((200e6 - profile) // held)
    assert chunk == 13


def test_fast_length_is_the_smallest_product_of_2_3_and_5_not_below():
    # Brute force: the next integer at or above n whose only prime factors are 2, 3 and 5.
    from ridecli.comfort import fast_length

    def smooth(m):
        for p in (2, 3, 5):
            while m % p == 0:
                m //= p
        return m == 1

    for n in [1, 2, 7, 97, 20_480, 65_537, 73_884, 78_001, 86_016, 123_457]:
        expected = next(m for m in range(n, 2 * n + 2) if smooth(m))
        assert fast_length(n) == expected, n
