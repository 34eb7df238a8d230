"""Where SeatStream's weightings live (issue 13's fifth round): the FFT lengths that recur in
every streamed record in the process's bounded comfort.recurring_weightings, a record's last
block's own lengths with the record only, so that what the process holds does not grow with
the records' lengths; the statistics are the same to the bit either way.

Source: the lengths SeatStream's docstrings state, computed here (comfort.fast_length and
fast_length_below of the blocks given), and a stream whose every weighting is computed
afresh (comfort.weightings_at) for the bits.
"""

import numpy as np

from ridecli import comfort, seat_stream

RATE = 1000.0  # [Hz]
BLOCK = 30_000  # longer than the overlap (12 288 samples at 1 kHz): its middle by its FFT


def _streamed(record, lengths, afresh=False, monkeypatch=None):
    """SeatStream's statistics of ``record`` in blocks of ``lengths``, the last given as
    such; ``afresh``: every weighting computed anew (no process-wide cache)."""
    stream = seat_stream.SeatStream(record.shape[0], RATE)
    if afresh:
        monkeypatch.setattr(seat_stream, "recurring_weightings", comfort.weightings_at)
    edges = np.cumsum([0, *lengths])
    for index, (start, stop) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
        block = np.ascontiguousarray(record[:, start:stop])
        stream.add(block, comfort.fast_length_below(block.shape[1]),
                   last=index == len(lengths) - 1)
    return stream, stream.finish()


def test_only_the_recurring_lengths_stay_with_the_process(monkeypatch):
    """Three records of two whole blocks and a last one of 5 000, 7 000 and 9 000 samples:
    the process keeps the block's periodogram length and the two starts' overlap-save
    lengths (memory + overlap, two overlaps), 3 entries whatever the last blocks; each
    record keeps its last block's periodogram and at-once lengths; the bits are those of
    weightings computed afresh."""
    comfort.recurring_weightings.cache_clear()
    memory = int(np.ceil(comfort.WK_MEMORY * RATE))
    overlap = memory + int(np.ceil(comfort.WK_LOOKAHEAD * RATE))
    rng = np.random.default_rng(3)
    for last in (5_000, 7_000, 9_000):
        record = rng.standard_normal((3, 2 * BLOCK + last))
        stream, found = _streamed(record, [BLOCK, BLOCK, last])
        assert comfort.recurring_weightings.cache_info().currsize == 3
        assert set(stream.weighting_cache) == {comfort.fast_length_below(last),
                                              comfort.fast_length(overlap + last)}
        _, expected = _streamed(record, [BLOCK, BLOCK, last], afresh=True,
                                monkeypatch=monkeypatch)
        monkeypatch.undo()
        for key in found:
            assert np.array_equal(found[key], expected[key]), key
    assert comfort.fast_length(memory + overlap) != comfort.fast_length(2 * overlap)
    assert comfort.recurring_weightings.cache_info().maxsize == 6  # the bound stated [bytes]
