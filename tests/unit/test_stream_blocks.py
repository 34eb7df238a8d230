"""The blocks of a streamed record (issue 13: cost linear in the duration): fixed lengths of
fast FFT factors, the last block's periodograms over a fast length.

Sources: brute force over the integers (the fast lengths); the periodogram of each block
computed here by numpy's FFT and Parseval (SeatStream's accumulated aw)."""

import numpy as np

from ridecli import comfort, seat_stream
from ridecli.solvers import time as time_solver


def _smooth(m, primes):
    for p in primes:
        while m % p == 0:
            m //= p
    return m == 1


def test_fast_length_below_is_the_largest_product_of_2_3_5_and_7_not_above():
    for n in [1, 2, 11, 97, 1_000, 20_479, 49_464, 58_928, 63_334, 65_536, 123_457]:
        expected = next(m for m in range(n, 0, -1) if _smooth(m, (2, 3, 5, 7)))
        assert comfort.fast_length_below(n) == expected, n


def test_blocks_are_whole_blocks_and_the_rest():
    """At 1 kHz blocks of 2^16 samples and the rest; a record up to a block is one block; at
    a rate whose three Wk overlaps are not a fast length (1/0.7 ms: 87 774 samples) the
    block is the next length of factors 2, 3 and 5."""
    assert time_solver._block_edges(65_536, 1000.0) == [0, 65_536]
    assert time_solver._block_edges(200_000, 1000.0) == [0, 65_536, 131_072, 196_608,
                                                         200_000]
    rate = 1.0 / 7e-4
    # three times the weighting's overlap with the 16.384 s memory it had until issue 13's
    # fifth round (blocks.BLOCK_SPAN): the memory shortened, the blocks did not move
    overlaps = 3 * (int(np.ceil(16.384 * rate)) + int(np.ceil(comfort.WK_LOOKAHEAD * rate)))
    block = time_solver.block_length(rate)
    assert overlaps == 87_774 and _smooth(block, (2, 3, 5))
    assert block == next(m for m in range(overlaps, 2 * overlaps) if _smooth(m, (2, 3, 5)))


def _mean_square(values, rate, weighting):
    """Mean square of ``values`` (n,) weighted by ``weighting`` by its own FFT (Parseval)."""
    n = values.size
    power = np.abs(np.fft.fft(values)) ** 2 / n**2  # two-sided
    frequency = np.abs(np.fft.fftfreq(n, 1.0 / rate))
    return np.sum(power * np.abs(weighting(frequency)) ** 2)


def test_periodograms_over_the_samples_given():
    """Two blocks, the second's periodograms over its first 48 020 samples of 48 032 (its
    fast length): aw is the root of the mean of the blocks' weighted mean squares weighted
    by the samples used; the RMS still counts every sample."""
    rate = 1000.0
    record = np.random.default_rng(8).standard_normal((1, 65_536 + 48_032))
    stream = seat_stream.SeatStream(1, rate)
    stream.add(record[:, :65_536], 65_536)
    stream.add(record[:, 65_536:], comfort.fast_length_below(48_032))
    found = stream.finish()
    assert comfort.fast_length_below(48_032) == 48_020
    for key, weighting in (("aw_seat", comfort.paper_weighting),
                           ("aw_seat_wk", comfort.wk_weighting)):
        expected = np.sqrt((65_536 * _mean_square(record[0, :65_536], rate, weighting)
                            + 48_020 * _mean_square(record[0, 65_536:65_536 + 48_020], rate,
                                                    weighting)) / (65_536 + 48_020))
        # two FFTs of the same samples (real and complex): rounding only, 1e-12
        assert np.isclose(found[key][0], expected, rtol=1e-12, atol=0.0), key
    assert np.isclose(found["seat_rms"][0], np.sqrt(np.mean(record**2)), rtol=1e-12, atol=0.0)
